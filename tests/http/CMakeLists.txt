# tests/http/: the HTTP library's exposition writer and address parsing
# (the server itself is tested against the real processes: tests/system).
tiltwin_unit_test(test_http_prom test_http_prom.c tiltwin_http)
tiltwin_unit_test(test_http_share test_http_share.c tiltwin_http)
# promtool (Debian package prometheus) on the shipped alert rules: their unit tests.
find_program(PROMTOOL promtool REQUIRED)
add_test(NAME prometheus_rules COMMAND ${PROMTOOL} test rules tiltwin-rules.test.yml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/config/prometheus)
add_test(NAME prometheus_config COMMAND ${PROMTOOL} check config prometheus.yml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/config/prometheus)
