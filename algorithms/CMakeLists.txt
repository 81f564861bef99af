# One library per part. Each folder's own CMakeLists.txt defines pickline::<part>.
set(PICKLINE_ALGORITHM_PARTS core registration morphology skeleton clustering fitting segmentation
    detection pipelines)
foreach(part IN LISTS PICKLINE_ALGORITHM_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
