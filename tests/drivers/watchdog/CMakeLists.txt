pickline_test(pickline_watchdog_tests SOURCES systemd_notify_test.cpp LIBS pickline::watchdog)
