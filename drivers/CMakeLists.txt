# One library per driver. Each folder's own CMakeLists.txt defines pickline::<driver>.
set(PICKLINE_DRIVER_PARTS image_io replay camera link gpio watchdog)
foreach(part IN LISTS PICKLINE_DRIVER_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
