# bench/: speed benchmarks (not timed tests); scripts/bench.sh runs them all.
foreach(area kin model plant monitor system topic http security)
  add_subdirectory(${area})
endforeach()
