# bench/: speed benchmarks (not timed tests); scripts/bench.sh runs them all.
foreach(area kin model plant monitor system)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
