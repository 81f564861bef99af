add_executable(pickline-monitor main.cpp)
pickline_target_defaults(pickline-monitor)
target_link_libraries(pickline-monitor PRIVATE pickline::link pickline::target_encoding)
install(TARGETS pickline-monitor RUNTIME DESTINATION bin)
