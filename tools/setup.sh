#!/usr/bin/env bash
# Installs the Debian packages pathwarp needs (once), configures CMake (Release)
# into build/ and builds. Idempotent and fast when nothing changed.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev
  libmujoco-dev libmujoco-samples libqhull-dev libosmesa6-dev
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev libpng-dev
  libassimp-dev
  libompl-dev  # issue 10: Reeds-Shepp distances checked against OMPL's (tests/ompl)
  slurm-wlm munge
  pybind11-dev python3-dev python3-numpy python3-pytest python3-yaml python3-matplotlib  # Python module (python/)
  chromium python3-pil  # the HTML report's test in a headless browser (tests/report/)
)

# callers may ask for more (tools/bench.sh: the OMPL comparison's packages)
read -r -a extra <<< "${PATHWARP_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${PATHWARP_CMAKE_ARGS:-}
fi
cmake --build build -j "$jobs"
