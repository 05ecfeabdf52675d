#!/usr/bin/env bash
# Renders a QA report page (io/report/report_html.h) to a PNG with headless
# Chromium, offline: a fresh throw-away profile, no network services.
#
#   scripts/report_screenshot.sh REPORT.html OUT.png [HEIGHT_PX]
#
# The window is 1280 px wide and HEIGHT_PX tall (default 6000; the page
# below that height is cut off). Chromium is $CHROMIUM, else `chromium` or
# `chromium-browser` on the PATH (Debian: apt-get install chromium).
# Exit codes: 0 the PNG was written; 2 bad arguments; 1 Chromium failed
# (its log is printed).
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 REPORT.html OUT.png [HEIGHT_PX]" >&2
  exit 2
fi
report=$1
out=$2
height=${3:-6000}
if [[ ! -f "$report" ]]; then
  echo "$report: cannot read: no such file" >&2
  exit 2
fi
if ! [[ "$height" =~ ^[0-9]+$ ]] || (( height < 100 )); then
  echo "HEIGHT_PX: expected an integer >= 100, got '$height'" >&2
  exit 2
fi
chromium=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
if [[ -z "$chromium" ]]; then
  echo "chromium not found (set CHROMIUM or install the chromium package)" >&2
  exit 1
fi

report_abs=$(realpath "$report")
out_abs=$(realpath -m "$out")
profile=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$profile" "$log"' EXIT
rm -f "$out_abs"

if ! timeout 180 "$chromium" --headless --no-sandbox --disable-gpu \
    --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --hide-scrollbars \
    --user-data-dir="$profile" --window-size="1280,$height" \
    --screenshot="$out_abs" "file://$report_abs" >"$log" 2>&1; then
  cat "$log" >&2
  echo "$chromium failed on $report" >&2
  exit 1
fi
if [[ ! -s "$out_abs" ]]; then
  cat "$log" >&2
  echo "$chromium wrote no screenshot to $out" >&2
  exit 1
fi
