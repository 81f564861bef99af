# One folder per segmenter, mirroring algorithms/segmentation/.
set(PICKLINE_TEST_SEGMENTATION_PARTS dnn gmm)
foreach(part IN LISTS PICKLINE_TEST_SEGMENTATION_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

pickline_test(pickline_instances_tests SOURCES label_instances_test.cpp LIBS pickline::instances)
