#!/usr/bin/env bash
# Builds and runs the benchmarks: engine ones pinned to one core, rendering
# ones unpinned (llvmpipe uses two threads). The console
# table goes to stdout, the full results to build/bench.json. Extra arguments
# go to the benchmark program (e.g. --benchmark_filter=Ik).
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"

if [[ ! -f build/CMakeCache.txt ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j"$(nproc)" --target stewart_bench stewart_render_bench

taskset -c 0 build/tests/stewart_bench --benchmark_min_time=0.5 \
  --benchmark_out=build/bench.json --benchmark_out_format=json "$@"
# Rendering: not pinned, so llvmpipe draws with its two threads (LP_NUM_THREADS=2).
LP_NUM_THREADS=2 build/tests/stewart_render_bench --benchmark_min_time=0.5 \
  --benchmark_out=build/bench-render.json --benchmark_out_format=json "$@"
echo "bench: JSON results in $repo_root/build/bench.json and build/bench-render.json"
