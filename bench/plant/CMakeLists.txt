# bench/plant: real-time factor of the ODE plant, one vehicle and fleets.
add_executable(bench_plant bench_plant.c)
target_link_libraries(bench_plant PRIVATE tiltwin_plant m)
target_compile_definitions(bench_plant PRIVATE TILTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
