# tests/service/: the programs as systemd services: sd_notify (READY,
# watchdog pings, STOPPING) to a socket of the test's own, SIGTERM within
# 1 s with DDS Security on; `systemd-analyze verify` on the installed units.
add_executable(notify_listen notify_listen.c)
target_link_libraries(notify_listen PRIVATE tiltwin_base)
tiltwin_next_domain(service_dom)
add_test(NAME service_notify COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/notify.sh ${PROJECT_SOURCE_DIR} ${service_dom}
         $<TARGET_FILE:notify_listen> $<TARGET_FILE:tiltwin-plant> $<TARGET_FILE:tiltwin-twin>
         $<TARGET_FILE:tiltwin-monitor>)
set_tests_properties(service_notify PROPERTIES TIMEOUT 60 LABELS "service;dds")
add_test(NAME service_units_verify COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/units_verify.sh ${PROJECT_BINARY_DIR})
set_tests_properties(service_units_verify PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS service)
