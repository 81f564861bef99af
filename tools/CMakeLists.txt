# Host-side programs. Each folder's own CMakeLists.txt adds its executable.
set(PICKLINE_TOOL_PARTS scenegen evaluate overlay monitor bench gmm citrus handeye)
foreach(part IN LISTS PICKLINE_TOOL_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
