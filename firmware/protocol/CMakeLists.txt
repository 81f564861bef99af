# pickline::protocol: the wire protocol in dependency-free C99, shared with the controller's firmware.
add_library(pickline_protocol STATIC pickline_protocol.c)
add_library(pickline::protocol ALIAS pickline_protocol)
set_target_properties(pickline_protocol PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
pickline_c_target_defaults(pickline_protocol)
target_include_directories(pickline_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Targets to wire messages (C++ side only).
add_library(pickline_target_encoding STATIC target_encoding.cpp message_text.cpp)
add_library(pickline::target_encoding ALIAS pickline_target_encoding)
pickline_target_defaults(pickline_target_encoding)
target_link_libraries(pickline_target_encoding PUBLIC pickline::protocol pickline::core)
