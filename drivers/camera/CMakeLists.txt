# pickline::camera: the camera source interface (CameraSource, RgbdFrame, CameraFormat) and the
# live sources: V4L2 RGB-D cameras (always built: only kernel headers) and libcamera colour
# cameras (built when pkg-config finds libcamera; PICKLINE_HAVE_LIBCAMERA tells users).
add_library(pickline_camera STATIC
  camera_source.cpp
  v4l2_rgbd_source.cpp
  v4l2_stream.cpp
  video_device_ops.cpp
  yuyv_to_rgb.cpp)
add_library(pickline::camera ALIAS pickline_camera)
pickline_target_defaults(pickline_camera)
target_link_libraries(pickline_camera PUBLIC pickline::core)
if(LIBCAMERA_FOUND)
  target_sources(pickline_camera PRIVATE libcamera_source.cpp)
  target_compile_definitions(pickline_camera PUBLIC PICKLINE_HAVE_LIBCAMERA=1)
  target_link_libraries(pickline_camera PRIVATE PkgConfig::LIBCAMERA)
endif()
