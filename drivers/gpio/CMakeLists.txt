# pickline::gpio: trigger / ready / fault lines. libgpiod's v1 API when pkg-config finds 1.x
# (Debian 12); a v2 backend would sit beside it, chosen the same way.
add_library(pickline_gpio STATIC gpio_lines.cpp)
add_library(pickline::gpio ALIAS pickline_gpio)
pickline_target_defaults(pickline_gpio)
target_link_libraries(pickline_gpio PUBLIC pickline::core)
if(GPIOD_FOUND AND GPIOD_VERSION VERSION_LESS 2.0)
  target_compile_definitions(pickline_gpio PRIVATE PICKLINE_HAVE_GPIOD_V1=1)
  target_link_libraries(pickline_gpio PRIVATE PkgConfig::GPIOD)
endif()
