# The hand-written sd_notify protocol against a unix datagram socket bound by the test, and
# the watchdog's schedule with injected time (no sleeps).
gimbal_add_test(linux_sd_notify_tests SOURCES sd_notify_test.cpp service_notifier_test.cpp
                LIBS gimbal::platform_systemd)
