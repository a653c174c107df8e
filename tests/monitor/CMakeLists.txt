# tests/monitor/: unit tests of the monitor core and a DDS test driving the real tiltwin-monitor.
tiltwin_unit_test(test_mon_tilt test_mon_tilt.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_core test_mon_core.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_log test_mon_log.c tiltwin_monitor_core)
