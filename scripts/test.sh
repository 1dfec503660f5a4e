#!/usr/bin/env bash
# Builds and runs the whole test suite (doctest cases through ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600
