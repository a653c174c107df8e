# bench/monitor/: speed of the monitor core at fleet scale (prints medians; not a test).
add_executable(bench_mon_core bench_mon_core.c)
target_link_libraries(bench_mon_core PRIVATE tiltwin_monitor_core m)
