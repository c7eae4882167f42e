#!/usr/bin/env bash
# Installs every Debian package rvinav needs, builds Release into build/, then the libFuzzer harnesses and
# their seeds into build-fuzz/ (scripts/fuzz.sh --build-only): the suite's `fuzz` tests run each harness.
# Usage: scripts/setup.sh [--no-install] [--jobs N]
set -euo pipefail
cd "$(dirname "$0")/.."

install=1
jobs=2
while [ $# -gt 0 ]; do
  case "$1" in
    --no-install) install=0 ;;
    --jobs) jobs="$2"; shift ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

PACKAGES=(
  build-essential cmake pkg-config ccache
  libtorch-dev libopenblas0-openmp libblas-dev  # cblas.h for the model's batched attention products
  libembree-dev librecast-dev libtinygltf-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  liblmdb-dev liblink-grammar-dev link-grammar libgloo-dev zlib1g-dev libcairo2-dev libpng-dev libstb-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev  # scripts/fuzz.sh (libFuzzer) and scripts/sanitize.sh (ASan + UBSan)
  fonts-dejavu-core  # cairo draws figure text with it
  libcpp-httplib-dev  # `rvinav serve` (src/serve/http_server.cpp)
  libavcodec-dev libavformat-dev libswscale-dev  # `rvinav eval --video`: H.264 (libx264) in MP4
  ffmpeg chromium  # tests: ffprobe reads the videos back; headless Chromium loads the viewer's pages
  python3  # scripts/fuzz.sh writes its seeds and the viewer's fuzz data folder with it
)

if [ "$install" = 1 ]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""
    [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
echo "setup.sh: built build/rvinav"
# The suite runs every harness for a short fixed budget (ctest -L fuzz; docs/RELIABILITY.md) and fails
# without them. The seeds read the shared VLN-CE split ($RVINAV_SHARED, like the tests).
JOBS="$jobs" bash scripts/fuzz.sh --build-only
