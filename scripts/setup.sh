#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Idempotent:
# runs `apt-get update` only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev nlohmann-json3-dev doctest-dev libcli11-dev libyaml-cpp-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libosmesa6-dev libegl-dev libbenchmark-dev libtbb-dev libzstd-dev
  openssl
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
# Node.js and npm, for the tests' independent decoders (any packaged build).
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The decoders the tests check recordings with, none of them ours
# (Foxglove's MCAP reader, ROS 2 definitions and CDR; tests/ros2_decoders),
# at the versions package-lock.json pins; again only when that file changed.
decoders="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/ros2_decoders"
if [ ! -f "$decoders/node_modules/.package-lock.json" ] ||
   [ "$decoders/package-lock.json" -nt "$decoders/node_modules/.package-lock.json" ]; then
  echo "setup: installing the test decoders (npm ci in tests/ros2_decoders)"
  (cd "$decoders" && npm ci --no-audit --no-fund --loglevel=error)
else
  echo "setup: test decoders present"
fi
