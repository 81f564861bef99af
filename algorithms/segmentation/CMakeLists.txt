# pickline::segmentation: the Segmenter interface (segmenter.hpp); each implementation is a part
# of its own (pickline::<part>) so that a firmware without one does not link it.
add_library(pickline_segmentation INTERFACE)
add_library(pickline::segmentation ALIAS pickline_segmentation)
target_link_libraries(pickline_segmentation INTERFACE pickline::core)

set(PICKLINE_SEGMENTATION_PARTS dnn gmm)
foreach(part IN LISTS PICKLINE_SEGMENTATION_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
