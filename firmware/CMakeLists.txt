# The firmware: configuration, start-up, frame loop, link protocol. Each folder adds its part.
set(PICKLINE_FIRMWARE_PARTS config protocol link app)
foreach(part IN LISTS PICKLINE_FIRMWARE_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
