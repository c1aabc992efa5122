#!/usr/bin/env bash
# Opens a gnathos report in headless Chromium and checks that it rendered:
#   1. every <img> decoded (the page's script writes data-images-decoded / data-images-total
#      on <body>; read back with --dump-dom), and there is at least one image;
#   2. the screenshot is not blank (>= 2 % non-white pixels, >= 64 distinct colours).
# Installs Debian's chromium if missing (needs root + apt). Exit 0 = pass.
#
# usage: tools/browser_check.sh [REPORT.html]
#   Without an argument, builds the sample report (example report_demo) and checks it.
# env:   CARGO_TARGET_DIR honoured; OUT (default: a temp dir) keeps screenshot + DOM dump.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
crate="$(dirname "$here")"
out="${OUT:-$(mktemp -d)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"   # absolute: the checks below run from the crate folder

run_example() {
  (cd "$crate" && cargo run -q -p gnathos-report --example report_demo -- "$@")
}

if [[ $# -ge 1 ]]; then
  report="$(realpath "$1")"
else
  run_example write "$out/sample" >/dev/null
  report="$out/sample/report.html"
fi
[[ -f "$report" ]] || { echo "FAIL: no report at $report" >&2; exit 1; }

browser=""
for b in chromium chromium-browser google-chrome; do
  if command -v "$b" >/dev/null 2>&1; then browser="$b"; break; fi
done
if [[ -z "$browser" ]]; then
  echo "chromium not found: installing Debian's chromium" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium >/dev/null
  browser=chromium
fi

flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --hide-scrollbars --virtual-time-budget=5000)

profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
"$browser" "${flags[@]}" --user-data-dir="$profile" --dump-dom "file://$report" \
  >"$out/dom.html" 2>"$out/chromium-dom.log" || true
profile2="$(mktemp -d)"
trap 'rm -rf "$profile" "$profile2"' EXIT
"$browser" "${flags[@]}" --user-data-dir="$profile2" --window-size=1200,2000 \
  --screenshot="$out/screenshot.png" "file://$report" >"$out/chromium-shot.log" 2>&1 || true

decoded="$(grep -o 'data-images-decoded="[0-9]*"' "$out/dom.html" | head -1 | grep -o '[0-9]*' || true)"
total="$(grep -o 'data-images-total="[0-9]*"' "$out/dom.html" | head -1 | grep -o '[0-9]*' || true)"
if [[ -z "$decoded" || -z "$total" ]]; then
  echo "FAIL: the page's image count was not found in the DOM dump ($out/dom.html)" >&2
  exit 1
fi
echo "images decoded: $decoded of $total"
if [[ "$total" -lt 1 || "$decoded" -ne "$total" ]]; then
  echo "FAIL: $decoded of $total images decoded" >&2
  exit 1
fi
[[ -s "$out/screenshot.png" ]] || { echo "FAIL: no screenshot ($out/chromium-shot.log)" >&2; exit 1; }
run_example check-screenshot "$out/screenshot.png"
echo "PASS: $report (screenshot $out/screenshot.png)"
