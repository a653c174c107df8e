# bench/model: cost of the margins for one state and of 3 s tilt predictions.
add_executable(bench_model bench_model.c)
target_link_libraries(bench_model PRIVATE tiltwin_model m)
target_compile_definitions(bench_model PRIVATE TILTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
