# pickline::image_io: PNG read/write into caller-owned buffers (libspng), for replay and tools.
add_library(pickline_image_io STATIC png.cpp)
add_library(pickline::image_io ALIAS pickline_image_io)
pickline_target_defaults(pickline_image_io)
target_link_libraries(pickline_image_io PUBLIC pickline::core PRIVATE PkgConfig::SPNG)
