#!/usr/bin/env bash
# The main job on the built-in default: three robots start apart in the Ring
# building, explore with frontier-based rendezvous (FBR) until they form one
# cluster; writes out/ring-fbr-3/result.json and trajectories.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/rendezvous run --config config/ring-fbr-3.json --out out/ring-fbr-3
