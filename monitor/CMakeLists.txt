# monitor/: tiltwin-monitor, alerts from the twin's predictions against what the plant did.
# tiltwin_monitor_core is the pure logic (no DDS calls; tilt from tiltwin_model; hysteresis, alert
# state machines, alert log and the alerts it keeps, options); tiltwin-monitor is the DDS glue.
add_library(tiltwin_monitor_core STATIC
  twmon_tilt.c twmon_hyst.c twmon_alert.c twmon_log.c twmon_core.c twmon_config.c twmon_event.c twmon_stale.c
  twmon_divergence.c twmon_state.c twmon_estimate.c twmon_truth.c twmon_report.c twmon_opts.c
  twmon_retain.c twmon_recorder.c twmon_snapshot.c)
target_include_directories(tiltwin_monitor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_monitor_core PUBLIC tiltwin_wire tiltwin_model PkgConfig::CJSON m)

add_executable(tiltwin-monitor main.c)
target_link_libraries(tiltwin-monitor PRIVATE tiltwin_monitor_core tiltwin_wire CycloneDDS::ddsc)
install(TARGETS tiltwin-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# tiltwin_monitor_http: /metrics, the JSON API and the live view over tiltwin_http;
# the live view's static files are shipped data (config/web, installed in share/tiltwin/web).
add_library(tiltwin_monitor_http STATIC twmon_http.c twmon_api.c twmon_metrics.c)
target_include_directories(tiltwin_monitor_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_monitor_http PUBLIC tiltwin_monitor_core tiltwin_http)
target_link_libraries(tiltwin-monitor PRIVATE tiltwin_monitor_http)
