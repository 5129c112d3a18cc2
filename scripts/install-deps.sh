#!/usr/bin/env bash
# Installs every Debian 12 package Stewart Workbench needs to build, test,
# fuzz, benchmark and render headlessly. Idempotent: when everything is
# already installed it touches nothing and returns in a second or two, so it
# also works as a normal user on a prepared machine. Otherwise run it as root.
set -euo pipefail

packages=(
  # Toolchain
  build-essential g++ cmake ninja-build pkg-config git ca-certificates
  clang libclang-rt-14-dev clang-format
  # Engine: linear algebra, project files, multibody dynamics, optimisation.
  # libbullet-dev ships bullet.pc and bullet-float64.pc (double precision).
  libeigen3-dev nlohmann-json3-dev libbullet-dev coinor-libipopt-dev
  # Graphics: Dear ImGui (with stb), GLFW window, OSMesa offscreen context,
  # GL headers (GL/gl.h, GL/glcorearb.h), Mesa's llvmpipe driver for GLX
  # under Xvfb, and a font for the GUI.
  libimgui-dev libstb-dev libglfw3-dev libosmesa6-dev libgl-dev libegl-dev
  libgl1-mesa-dri libglx-mesa0 fonts-dejavu-core
  # Images and video (PNG frames, H.264 MP4 through FFmpeg's libraries)
  libpng-dev zlib1g-dev
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libswresample-dev
  # Tests and benchmarks (python3 runs CI's benchmark guard, scripts/check_bench_targets.py)
  libgtest-dev libgmock-dev libbenchmark-dev python3
  # CalculiX (ccx), which loads the worst-case load cases' FE includes in a test
  calculix-ccx
  # CLI
  libcli11-dev libfmt-dev
  # A display for GUI tests on machines without one (xvfb-run needs xauth)
  xvfb xauth
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "installed" ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: re-run as root (e.g. sudo bash scripts/setup.sh run) to install them" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${packages[@]}"

# Every package must now be present; a renamed or unavailable one fails here.
still_missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "installed" ]] || still_missing+=("$p")
done
if [[ ${#still_missing[@]} -ne 0 ]]; then
  echo "install-deps: still missing after apt-get: ${still_missing[*]}" >&2
  exit 1
fi
if ! pkg-config --exists bullet-float64; then
  echo "install-deps: bullet-float64.pc not found (expected in libbullet-dev)" >&2
  exit 1
fi
echo "install-deps: done"
