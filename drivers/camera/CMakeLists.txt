# pickline::camera: the camera source interface (CameraSource, RgbdFrame, CameraFormat) that the
# replay source now, and V4L2 / libcamera sources later, implement.
add_library(pickline_camera STATIC camera_source.cpp)
add_library(pickline::camera ALIAS pickline_camera)
pickline_target_defaults(pickline_camera)
target_link_libraries(pickline_camera PUBLIC pickline::core)
