#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UBSan) in build-fuzz/
# and fuzzes each for SECONDS (default 25) from a seed corpus made at run time
# in a temporary folder: the target's regression corpus (tests/fuzz/corpus/),
# the example projects, the GUI test scripts and, where ../shared/data exists,
# copies of the real recordings. Nothing is written into the repository's
# corpus folders. Any finding (crash, sanitizer report, uncaught exception,
# leak, timeout, out-of-memory) stops with a non-zero exit; the reproducer is
# in build-fuzz/artifacts/.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
#   TARGET: project_loader c3d_reader marker_csv_reader pose_trace_reader
#           surrogate_reader gui_script_reader (default: all)
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"

seconds=${1:-25}
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  targets=(project_loader c3d_reader marker_csv_reader pose_trace_reader surrogate_reader gui_script_reader)
fi

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
  -DSTEWART_BUILD_FUZZERS=ON -DSTEWART_BUILD_TESTS=OFF -DSTEWART_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p build-fuzz/artifacts
data=../shared/data

# Seeds of one target, copied into $work/<target>; libFuzzer adds what it finds there.
seed_corpus() {
  local target=$1 corpus=$work/$1
  mkdir -p "$corpus"
  cp tests/fuzz/corpus/"$target"/* "$corpus"/
  case $target in
    project_loader) cp projects/*.json "$corpus"/ ;;
    gui_script_reader) cp tests/gui/scripts/*.txt "$corpus"/ ;;
    c3d_reader) if [[ -d $data/c3d ]]; then cp "$data"/c3d/*.c3d "$corpus"/; fi ;;
    # The chest recording is 1.6 MB: its first 64 KiB (header and ~80 frames) make the seed.
    marker_csv_reader)
      for csv in "$data"/chest/*.csv; do
        if [[ -f $csv ]]; then head -c 65536 "$csv" >"$corpus/head_$(basename "$csv")"; fi
      done ;;
  esac
}

# Inputs longer than this are not generated (seeds are cut there): projects
# are kilobytes, recordings are bounded so that each run stays fast.
max_len() {
  case $1 in
    project_loader) echo 32768 ;;
    gui_script_reader) echo 8192 ;;
    *) echo 65536 ;;
  esac
}

for target in "${targets[@]}"; do
  echo "== fuzz: $target for ${seconds} s =="
  seed_corpus "$target"
  # A crash, sanitizer report, leak, timeout or abort makes libFuzzer exit non-zero.
  build-fuzz/tests/fuzz_"$target" "$work/$target" \
    -max_total_time="$seconds" -max_len="$(max_len "$target")" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$repo_root/build-fuzz/artifacts/$target-"
done
echo "fuzz: no findings in ${targets[*]}"
