# pickline::watchdog: systemd readiness and watchdog notifications.
add_library(pickline_watchdog STATIC systemd_notify.cpp)
add_library(pickline::watchdog ALIAS pickline_watchdog)
pickline_target_defaults(pickline_watchdog)
target_link_libraries(pickline_watchdog PUBLIC pickline::core)
