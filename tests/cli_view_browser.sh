#!/bin/bash
# cli_view_browser.sh CDPR SRC — the replay page of `cdpr view` in a real browser: headless Chromium
# (Debian's chromium-headless-shell or chromium, software WebGL) opens replay.html from disk with no
# network, at t = 0 and at mid-run; tests/browser/check_replay.py reads the screenshots: no JavaScript
# error, the towers and cables drawn where an independent projection puts them, in the colours of
# their tensions (sagging ropes along their catenaries), the plots' cursor at the time and moving with it;
# a robot of 12 cables on 6 towers
# shows 12 cables. The browser is required: without it this test fails (scripts/bootstrap.sh installs it).
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }

browser=
for b in chromium-headless-shell chromium; do
    command -v "$b" >/dev/null && { browser=$b; break; }
done
[ -n "$browser" ] || die "no headless Chromium: the browser test needs chromium-headless-shell (apt-get install chromium-headless-shell)"
command -v python3 >/dev/null || die "python3 is needed to read the screenshots"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# chrome URL OUT MODE: MODE screenshot (OUT.png) or dom (OUT.html); a fresh profile per call, no network.
# (One call with both --screenshot and --dump-dom hung now and then on a loaded machine: two calls.)
chrome() {
    local prof args rc try
    for try in 1 2; do
        prof=$(mktemp -d "$T/profile.XXXX")
        args=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
              --disable-component-update --disable-sync --disable-extensions --user-data-dir="$prof"
              --use-angle=swiftshader --enable-unsafe-swiftshader --force-device-scale-factor=1 --hide-scrollbars
              --window-size=1600,900 --virtual-time-budget=3000 --enable-logging=stderr --v=0)
        if [ "$3" = screenshot ]; then
            timeout 180 "$browser" "${args[@]}" --screenshot="$2" "$1" >/dev/null 2>"$2.log"
        else
            timeout 180 "$browser" "${args[@]}" --dump-dom "$1" >"$2" 2>"$2.log"
        fi
        rc=$?
        [ $rc -eq 124 ] || break
        echo "note: $browser timed out on $1 ($3, try $try)"
    done
    [ $rc -eq 0 ] || { tail -5 "$2.log"; fail "$browser exited $rc on $1"; }
    # uncaught exceptions appear in the browser's log even if the page could not record them
    if grep -a "CONSOLE" "$2.log" | grep -qai "uncaught\|error"; then
        grep -a "CONSOLE" "$2.log" | grep -ai "uncaught\|error" | head -3
        fail "JavaScript errors in the console while loading $1"
    fi
}

# shoot DIR T COLOR NAME: screenshot and DOM of DIR/replay.html at time T
shots=()
shoot() {
    local url="file://$1/replay.html#t=$2&color=$3"
    chrome "$url" "$T/$4.png" screenshot
    chrome "$url" "$T/$4.html" dom
    [ -s "$T/$4.png" ] || fail "no screenshot $4"
    shots+=("$2:$3:$T/$4.png:$T/$4.html")
}

# replay DIR WHAT RUN-ARGS...: `cdpr run RUN-ARGS` into $T/DIR and its page (WHAT names it in messages)
replay() {
    local dir=$1 what=$2
    shift 2
    "$CDPR" run --quiet "$@" -o "$T/$dir" >/dev/null 2>"$T/$dir.err" || { tail -3 "$T/$dir.err"; die "cdpr run ($what) failed"; }
    "$CDPR" view "$T/$dir" --quiet || die "cdpr view ($what) failed"
    shots=()
}
# check_shots DIR WHAT: tests/browser/check_replay.py on the shots taken since replay
check_shots() {
    python3 "$SRC/tests/browser/check_replay.py" "$T/$1/replay.html" "${shots[@]}" || fail "the replay of $2 (above)"
}

# the paper's robot, 30 s: at t = 0 and mid-run
replay paper "the paper's robot" --set simulation.duration=30
shoot "$T/paper" 0 tension paper_t0
shoot "$T/paper" 15 tension paper_mid
check_shots paper "the paper's robot"

# the paper's robot over swivel pulleys: each rope drawn from its pulley's exit point (frames' "exit")
replay pulleys "pulleys" "$SRC/examples/pulleys.yaml" --set simulation.duration=30
shoot "$T/pulleys" 15 tension pulleys_mid
check_shots pulleys "the robot over pulleys"

# the large robot's ropes hang 1.3 m below their chords: each drawn along its catenary (frames' "sag")
replay sag "large-sag" "$SRC/examples/large-sag.yaml" --set simulation.duration=20
shoot "$T/sag" 10 tension sag_mid
check_shots sag "sagging ropes"

# slack cables: the paper's robot with its lower cables pretensioned to 50 N only goes slack on
# two of them; they must be drawn dashed in the slack colour where they are
replay slack "slack" --set simulation.duration=30 --set simulation.pretension.lower=50
shoot "$T/slack" 25 tension slack
check_shots slack "slack cables"
n_slack=$(grep -o 'data-slack="[0-9]*"' "$T/slack.html" | grep -o '[0-9]*')
[ "${n_slack:-0}" -ge 1 ] || fail "no slack cable in the slack run at t = 25 s (data-slack=${n_slack:-none})"

# 12 cables on 6 towers: coloured by tension, then each cable in its own colour
replay hexa "hexa12" "$SRC/tests/browser/hexa12.yaml" --set simulation.duration=12
shoot "$T/hexa" 6 tension hexa_tension
shoot "$T/hexa" 6 cable hexa_cable
check_shots hexa "12 cables"

# how long the page took to be ready (navigation start to the first frame drawn; figure, not a test)
grep -o 'data-times="[^"]*"' "$T/paper_mid.html" | sed 's/&quot;/"/g; s/^/paper page, ms since navigation: /'

if [ "${CDPR_KEEP_SHOTS:-}" ]; then mkdir -p "$CDPR_KEEP_SHOTS" && cp "$T"/*.png "$CDPR_KEEP_SHOTS"/; fi
[ $fails -eq 0 ] && { echo "cli_view_browser: all passed"; exit 0; }
echo "cli_view_browser: $fails failed"
exit 1
