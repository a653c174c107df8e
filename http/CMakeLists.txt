# http/: the processes' read-only HTTP side (libmicrohttpd in its own threads):
# the server, the snapshot exchange between the DDS loop and the HTTP threads,
# the Prometheus text exposition and the response buffer. Knows nothing of
# tiltwin's data: the twin and the monitor render their own snapshots.
pkg_check_modules(MHD REQUIRED IMPORTED_TARGET libmicrohttpd)
find_package(Threads REQUIRED)
add_library(tiltwin_http STATIC twh_buf.c twh_prom.c twh_share.c twh_server.c)
target_include_directories(tiltwin_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_http PUBLIC tiltwin_base PkgConfig::MHD Threads::Threads m)
