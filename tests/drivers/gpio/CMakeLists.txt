pickline_test(pickline_gpio_tests SOURCES gpio_lines_test.cpp LIBS pickline::gpio)
