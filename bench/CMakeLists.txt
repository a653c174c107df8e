# bench/: speed benchmarks (not timed tests); scripts/bench.sh runs them all.
