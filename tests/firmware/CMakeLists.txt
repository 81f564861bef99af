# One folder per part, mirroring firmware/.
set(PICKLINE_TEST_FIRMWARE_PARTS config app protocol link)
foreach(part IN LISTS PICKLINE_TEST_FIRMWARE_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
