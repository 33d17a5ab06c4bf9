# benchmarks: see harness.sh
