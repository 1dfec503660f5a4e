#!/usr/bin/env bash
# The main job on the built-in default: one robot explores the Ring building
# with frontier-based exploration; writes out/ring/result.json and trajectories.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/rendezvous run --config config/ring.json --out out/ring
