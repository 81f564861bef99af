pickline_test(pickline_driver_tests
  SOURCES png_test.cpp
  LIBS pickline::image_io)
