#!/usr/bin/env bash
# Fuzzes the parsers of untrusted input with clang's libFuzzer, under
# AddressSanitizer and UBSan: the run config (tests/fuzz/fuzz_config.cpp),
# a ROS map (fuzz_ros_map.cpp) and a teammate's map snapshot off the wire
# (fuzz_map_wire.cpp). Each runs SECONDS (default 60) from its corpus in
# tests/fuzz/corpus/; then the corpus is cut to the inputs that add
# coverage (libFuzzer's -merge=1), the hand-made seed-* files kept. A crash
# is written to build-fuzz/ and ends the script non-zero.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/setup.sh
command -v clang++ >/dev/null || { echo "fuzz: needs clang (apt-get install clang)" >&2; exit 1; }
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRENDEZVOUS_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
targets=(config ros_map map_wire)
cmake --build build-fuzz -j2 --target "${targets[@]/#/fuzz_}"
export ASAN_OPTIONS=detect_leaks=0
for target in "${targets[@]}"; do
  corpus="tests/fuzz/corpus/${target}" found="build-fuzz/found-${target}" kept="build-fuzz/kept-${target}"
  rm -rf "$found" "$kept" && mkdir -p "$found" "$kept"
  echo "fuzz: $target for ${seconds} s"
  (cd build-fuzz && "./bin/fuzz_${target}" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
     -print_final_stats=1 "../$found" "../$corpus")
  "build-fuzz/bin/fuzz_${target}" -merge=1 "$kept" "$corpus" "$found" 2>/dev/null
  find "$corpus" -type f ! -name 'seed-*' -delete
  cp -n "$kept"/* "$corpus"/
  echo "fuzz: $target corpus: $(ls "$corpus" | wc -l) inputs"
done
