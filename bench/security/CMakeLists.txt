# bench/security: DDS Security's cost, secured against plain in the same run
# (bench_security.sh): tw_rtt's round trip on tiltwin's topics, and the
# twin's CPU per sample at 100 vehicles (bench/system's tw_loadgen).
add_executable(tw_rtt tw_rtt.c)
target_link_libraries(tw_rtt PRIVATE tiltwin_wire CycloneDDS::ddsc m)
