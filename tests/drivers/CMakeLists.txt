# One folder per part, mirroring drivers/.
set(PICKLINE_TEST_DRIVERS_PARTS image_io replay camera link gpio watchdog)
foreach(part IN LISTS PICKLINE_TEST_DRIVERS_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
