#!/usr/bin/env bash
# Fuzzes the dataset and result readers with libFuzzer for SECONDS (default
# 600), seeded with tests/fuzz/seeds and a simulated dataset. Exits non-zero
# on any crash, hang (> 10 s on one input) or sanitizer report; findings are
# left in build-fuzz/findings/.
#   bash scripts/fuzz.sh 600
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN="${1:-600}"
if [ -z "${HANDEYE_NO_INSTALL:-}" ]; then
  SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang libclang-rt-14-dev
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHANDEYE_FUZZ=ON -DHANDEYE_BUILD_TESTS=OFF -DHANDEYE_BUILD_BENCHMARKS=OFF \
  -DHANDEYE_BUILD_TOOLS=OFF
cmake --build build-fuzz --target dataset_fuzzer -j2
corpus=build-fuzz/corpus
mkdir -p "$corpus" build-fuzz/findings
cp tests/fuzz/seeds/* "$corpus"/
if [ -x build/bin/handeye ]; then
  build/bin/handeye simulate --out=build-fuzz/sim --views=4 >/dev/null && \
    cp build-fuzz/sim/dataset.yaml "$corpus"/simulated.yaml
fi
build-fuzz/bin/dataset_fuzzer "$corpus" -max_total_time="$SECONDS_TO_RUN" \
  -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -artifact_prefix=build-fuzz/findings/ -print_final_stats=1
