# bench/monitor/: speed of the monitor core at fleet scale (prints medians; not a test), and its memory
# and log size over many alerts.
add_executable(bench_mon_core bench_mon_core.c)
target_link_libraries(bench_mon_core PRIVATE tiltwin_monitor_core m)
# Memory and log size over 10^6 raised-and-cleared alerts (core and log, no DDS); tests/monitor runs it smaller.
add_executable(bench_mon_growth bench_mon_growth.c)
target_link_libraries(bench_mon_growth PRIVATE tiltwin_monitor_core m)
