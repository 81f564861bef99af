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

# pickline::instances: bunch and bifurcate-stem instances (instances.hpp) from a label map.
add_library(pickline_instances STATIC label_instances.cpp)
add_library(pickline::instances ALIAS pickline_instances)
pickline_target_defaults(pickline_instances)
target_link_libraries(pickline_instances PUBLIC pickline::morphology pickline::segmentation pickline::core)
