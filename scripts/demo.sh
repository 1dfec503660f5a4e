#!/usr/bin/env bash
# The main job on the built-in default: a deployment over Cyclone DDS
# (loopback only). A simulator process and three agent processes, one per
# robot; the robots start apart in the Ring building and explore with
# frontier-based rendezvous (FBR) until they form one cluster, at 20x real
# time. Writes out/ring-fbr-3-dds/result.json and trajectories.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/rendezvous launch --config config/ring-fbr-3.json --rtf 20 --out out/ring-fbr-3-dds
