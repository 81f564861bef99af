pickline_test(pickline_link_tests SOURCES serial_port_test.cpp can_socket_test.cpp candump_log_test.cpp
              LIBS pickline::link)
