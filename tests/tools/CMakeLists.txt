# One folder per part, mirroring tools/.
set(PICKLINE_TEST_TOOLS_PARTS scenegen evaluate overlay monitor bench soak gmm segtrain dettrain handeye)
foreach(part IN LISTS PICKLINE_TEST_TOOLS_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
