#!/usr/bin/env bash
# One-command set-up on a fresh Debian 12 machine (run as root there):
#   bash scripts/setup.sh run    install deps, build, run the example 8-DOF project
#   bash scripts/setup.sh test   install deps, build, run the whole test suite
# Both are idempotent and may be run from any directory.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"

usage() {
  echo "usage: bash scripts/setup.sh run|test" >&2
  exit 2
}
[[ $# -eq 1 ]] || usage
mode=$1
[[ "$mode" == run || "$mode" == test ]] || usage

jobs=${STEWART_BUILD_JOBS:-$(nproc)}

bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"

case "$mode" in
  run)
    build/app/stewart run projects/dlr_8dof.json --out results/dlr_8dof
    if [[ ! -f results/dlr_8dof/results.json ]]; then
      echo "setup: the run finished but results/dlr_8dof/results.json is missing" >&2
      exit 1
    fi
    echo "setup: results written to $repo_root/results/dlr_8dof/results.json"
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"$jobs"
    ;;
esac
