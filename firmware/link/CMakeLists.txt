# pickline::controller_link: the protocol over the link transports (serial, CAN, candump log).
add_library(pickline_controller_link STATIC command_intake.cpp controller_link.cpp)
add_library(pickline::controller_link ALIAS pickline_controller_link)
pickline_target_defaults(pickline_controller_link)
target_link_libraries(pickline_controller_link PUBLIC pickline::protocol pickline::link pickline::core)
