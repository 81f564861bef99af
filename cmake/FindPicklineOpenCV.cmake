# Finds OpenCV core, imgproc and dnn from Debian's per-module packages
# (libopencv-{core,imgproc,dnn}-dev), which ship neither OpenCVConfig.cmake nor opencv4.pc; the
# meta package that does conflicts between amd64 and arm64. Defines pickline::opencv.
find_path(PICKLINE_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(_pickline_opencv_libs)
foreach(module core imgproc dnn)
  find_library(PICKLINE_OPENCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  list(APPEND _pickline_opencv_libs ${PICKLINE_OPENCV_${module}_LIBRARY})
endforeach()
if(NOT TARGET pickline::opencv)
  add_library(pickline::opencv INTERFACE IMPORTED)
  set_target_properties(pickline::opencv PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${PICKLINE_OPENCV_INCLUDE_DIR}"
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${PICKLINE_OPENCV_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_pickline_opencv_libs}")
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(PicklineOpenCV DEFAULT_MSG PICKLINE_OPENCV_INCLUDE_DIR
                                  PICKLINE_OPENCV_core_LIBRARY)
