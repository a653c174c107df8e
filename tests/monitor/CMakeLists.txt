# tests/monitor/: unit tests of the monitor core and a DDS test driving the real tiltwin-monitor.
tiltwin_unit_test(test_mon_tilt test_mon_tilt.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_core test_mon_core.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_divergence test_mon_divergence.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_log test_mon_log.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_retain test_mon_retain.c tiltwin_monitor_core)
tiltwin_unit_test(test_mon_crash test_mon_crash.c tiltwin_monitor_core)
# Memory and log stay flat over 10^5 raised-and-cleared alerts (core and log; bench/monitor runs 10^6).
add_test(NAME test_mon_growth COMMAND bench_mon_growth --alerts 100000 --check)
# Under AddressSanitizer freed memory waits in its quarantine (256 MB) before
# it is reused, which reads as growth: the quarantine is off for this test.
set_tests_properties(test_mon_growth PROPERTIES TIMEOUT 60 ENVIRONMENT "ASAN_OPTIONS=quarantine_size_mb=0")

# Over DDS: a synthetic plant+twin publisher and a late Alert reader drive the real tiltwin-monitor.
add_executable(mon_testpub mon_testpub.c)
target_link_libraries(mon_testpub PRIVATE tiltwin_wire CycloneDDS::ddsc m)
add_executable(mon_alertdump mon_alertdump.c)
target_link_libraries(mon_alertdump PRIVATE tiltwin_monitor_core tiltwin_wire CycloneDDS::ddsc)
tiltwin_next_domain(mon_dds_domain)
add_test(NAME test_mon_dds
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_mon_dds.sh $<TARGET_FILE:tiltwin-monitor>
                 $<TARGET_FILE:mon_testpub> $<TARGET_FILE:mon_alertdump> ${mon_dds_domain}
                 ${CMAKE_CURRENT_BINARY_DIR}/mon_dds)
set_tests_properties(test_mon_dds PROPERTIES TIMEOUT 90)
tiltwin_next_domain(mon_twin_domain)
add_test(NAME test_mon_twin
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_mon_twin.sh $<TARGET_FILE:tiltwin-monitor>
                 $<TARGET_FILE:mon_testpub> ${mon_twin_domain} ${CMAKE_CURRENT_BINARY_DIR}/mon_twin)
set_tests_properties(test_mon_twin PROPERTIES TIMEOUT 60)
tiltwin_next_domain(mon_window_domain)
add_test(NAME test_mon_window
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_mon_window.sh $<TARGET_FILE:tiltwin-monitor>
                 $<TARGET_FILE:mon_testpub> $<TARGET_FILE:mon_alertdump> ${mon_window_domain}
                 ${CMAKE_CURRENT_BINARY_DIR}/mon_window)
set_tests_properties(test_mon_window PROPERTIES TIMEOUT 60)
