# bench/http: the monitor's HTTP side: rendering cost alone (bench_http_render,
# run by make bench), and bench_http.sh against the live processes (/metrics
# at 1000 vehicles, alert latency with and without live views).
add_executable(bench_http_render bench_http_render.c)
target_link_libraries(bench_http_render PRIVATE tiltwin_monitor_http m)
