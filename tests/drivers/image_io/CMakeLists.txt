pickline_test(pickline_image_io_tests SOURCES png_test.cpp LIBS pickline::image_io)
