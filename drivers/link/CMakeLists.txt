# pickline::link: byte and frame transports to the end-effector controller — a termios serial line,
# a SocketCAN socket and candump-format logs. The protocol on top lives in firmware/.
add_library(pickline_link STATIC serial_port.cpp can_socket.cpp candump_log.cpp)
add_library(pickline::link ALIAS pickline_link)
pickline_target_defaults(pickline_link)
target_link_libraries(pickline_link PUBLIC pickline::core)
