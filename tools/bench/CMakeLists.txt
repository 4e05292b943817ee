# Benchmarks: run by hand, each prints its figures (see tools/bench/README.md).
