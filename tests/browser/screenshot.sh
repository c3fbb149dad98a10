#!/bin/bash
# screenshot.sh RUN_DIR OUT.png [PARAMS] [WIDTHxHEIGHT] — a picture of RUN_DIR/replay.html (written
# by `cdpr view`) as headless Chromium draws it, with the page's parameters PARAMS (default t=50%:
# mid-run; see docs/viewer.md). docs/figures/replay.png is made with
#   build/cdpr paper -o paper-results && bash tests/browser/screenshot.sh paper-results/runs/final docs/figures/replay.png
set -euo pipefail
dir=$1
out=$2
params=${3:-t=50%}
size=${4:-1600x900}
[ -s "$dir/replay.html" ] || { echo "screenshot.sh: $dir/replay.html missing (run cdpr view $dir)" >&2; exit 2; }
browser=
for b in chromium-headless-shell chromium; do
    command -v "$b" >/dev/null && { browser=$b; break; }
done
[ -n "$browser" ] || { echo "screenshot.sh: no headless Chromium (apt-get install chromium-headless-shell)" >&2; exit 1; }
prof=$(mktemp -d)
trap 'rm -rf "$prof"' EXIT
abs=$(cd "$dir" && pwd)
"$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --disable-extensions --user-data-dir="$prof" \
    --use-angle=swiftshader --enable-unsafe-swiftshader --force-device-scale-factor=1 --hide-scrollbars \
    --window-size="${size/x/,}" --virtual-time-budget=3000 --screenshot="$out" "file://$abs/replay.html#$params" \
    >/dev/null 2>"$prof/log" || { tail -5 "$prof/log" >&2; exit 1; }
[ -s "$out" ] || { echo "screenshot.sh: no picture written" >&2; exit 1; }
echo "$out"
