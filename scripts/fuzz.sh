#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer for SECONDS (default 600) per target:
# the dataset and result readers (io/formats) and the ViSP,
# industrial_calibration, CSV, time-stamped streams and OpenCV FileStorage
# pairs importers (io/import), the image decoder through its dispatch (image)
# and its TIFF, WebP, BMP and PNM decoders one by one (io/vision), and the
# URDF robot reader (io/formats, target urdf). Each target is seeded
# with tests/fuzz/seeds/<target>/ (the dataset target also with a simulated
# dataset). The targets run one after another unless JOBS (default 1) says
# how many may run at once. Exits non-zero on any crash, hang (> TIMEOUT s,
# default 10, on one input) or sanitizer report; findings are left in build-fuzz/findings/,
# each target's log in build-fuzz/logs/.
#   bash scripts/fuzz.sh 600                 # ten minutes per target
#   TARGETS="csv visp" bash scripts/fuzz.sh 60
#   TIMEOUT=60 nice -n 19 bash scripts/fuzz.sh   # on a loaded machine: a
#     niced fuzzer can wait > 10 s for the CPU on an input that takes ms
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN="${1:-600}"
TARGETS="${TARGETS:-dataset result visp industrial csv streams opencv_pairs image tiff webp bmp pnm urdf}"
JOBS="${JOBS:-1}"
TIMEOUT="${TIMEOUT:-10}"
if [ -z "${HANDEYE_NO_INSTALL:-}" ]; then
  SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang libclang-rt-14-dev
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHANDEYE_FUZZ=ON -DHANDEYE_BUILD_TESTS=OFF -DHANDEYE_BUILD_BENCHMARKS=OFF \
  -DHANDEYE_BUILD_TOOLS=OFF
binaries=()
for t in $TARGETS; do binaries+=("${t}_fuzzer"); done
cmake --build build-fuzz --target "${binaries[@]}" -j2
mkdir -p build-fuzz/findings build-fuzz/logs

run_one() {
  local t="$1"
  local corpus="build-fuzz/corpus/$t"
  mkdir -p "$corpus"
  cp tests/fuzz/seeds/"$t"/* "$corpus"/
  if [ "$t" = dataset ] && [ -x build/bin/handeye ]; then
    build/bin/handeye simulate --out=build-fuzz/sim --views=4 >/dev/null && \
      cp build-fuzz/sim/dataset.yaml "$corpus"/simulated.yaml
  fi
  build-fuzz/bin/"${t}_fuzzer" "$corpus" -max_total_time="$SECONDS_TO_RUN" \
    -timeout="$TIMEOUT" -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix=build-fuzz/findings/"$t"- -print_final_stats=1 \
    >build-fuzz/logs/"$t".log 2>&1
}

status=0
pids=()
names=()
for t in $TARGETS; do
  run_one "$t" &
  pids+=($!); names+=("$t")
  if [ "${#pids[@]}" -ge "$JOBS" ]; then
    if ! wait "${pids[0]}"; then echo "FAIL ${names[0]}"; status=1; fi
    pids=("${pids[@]:1}"); names=("${names[@]:1}")
  fi
done
for i in "${!pids[@]}"; do
  if ! wait "${pids[$i]}"; then echo "FAIL ${names[$i]}"; status=1; fi
done
for t in $TARGETS; do
  echo "== $t: $(grep -E '^stat::number_of_executed_units' build-fuzz/logs/$t.log |
    awk '{print $2}') runs, $(ls build-fuzz/corpus/$t | wc -l) corpus files"
done
exit $status
