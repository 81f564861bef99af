# One folder per part, mirroring algorithms/.
set(PICKLINE_TEST_ALGORITHMS_PARTS registration morphology skeleton clustering fitting segmentation detection pipelines)
foreach(part IN LISTS PICKLINE_TEST_ALGORITHMS_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
