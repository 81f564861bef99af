# The live camera sources against an emulated UVC device (emulated_uvc.hpp); libcamera's own test
# runs where pickline was built with libcamera.
set(PICKLINE_CAMERA_TEST_SOURCES emulated_uvc.cpp v4l2_rgbd_source_test.cpp yuyv_to_rgb_test.cpp)
if(LIBCAMERA_FOUND)
  list(APPEND PICKLINE_CAMERA_TEST_SOURCES libcamera_source_test.cpp)
endif()
pickline_test(pickline_camera_tests
  SOURCES ${PICKLINE_CAMERA_TEST_SOURCES}
  LIBS pickline::camera)
