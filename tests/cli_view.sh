#!/bin/bash
# cli_view.sh CDPR SRC — `cdpr view`: the replay page of the paper's full 265 s run is one
# self-contained file under 5 MB of at most 3000 frames whose data match the time series (frames,
# plot envelopes, tower tips rebuilt from the tensions); the same run gives the same bytes; options
# act; sagging ropes are stored along their catenaries (tests/view_sag_ref.py); bad directories, broken time
# series and bad options are reported with exit status 2; `cdpr run` into the directory again removes the old page. (tests/cli_view_browser.sh opens it in a browser.)
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# expect_bad NAME PATTERN CMD...: exit status 2 and PATTERN in stderr
expect_bad() {
    local name=$1 pat=$2 rc=0
    shift 2
    "$@" >"$T/out" 2>"$T/err" || rc=$?
    [ $rc -eq 2 ] || fail "$name: exit status $rc, expected 2 ($(head -c 300 "$T/err"))"
    grep -q -- "$pat" "$T/err" || fail "$name: stderr lacks '$pat': $(head -c 300 "$T/err")"
}

# ---- the paper's whole run (265 s at 100 Hz) ----
"$CDPR" run --quiet -o "$T/paper" >/dev/null || die "cdpr run failed"
"$CDPR" view "$T/paper" >"$T/view.txt" 2>"$T/view.err" || { cat "$T/view.err"; die "cdpr view exited $?"; }
cat "$T/view.txt"
H=$T/paper/replay.html
[ -s "$H" ] || die "no replay.html"
[ -s "$T/view.err" ] && fail "cdpr view printed on stderr: $(head -c 300 "$T/view.err")"
size=$(wc -c <"$H")
[ "$size" -lt 5000000 ] || fail "replay.html is $size bytes (target: under 5 MB)"
grep -q "replay: $T/paper/replay.html" "$T/view.txt" || fail "the message does not name the page"
ls -a "$T/paper" | grep -q '\.tmp$' && fail "a temporary file was left in the directory"

# self-contained: no external script, style sheet, image or frame; the page's code loads nothing
grep -Eiq '<(script|link|img|iframe)[^>]* (src|href)=' "$H" && fail "replay.html refers to an external file"
grep -Eq 'fetch\(|XMLHttpRequest|import\(' "$SRC/viewer/replay.js" && fail "viewer/replay.js loads something"
python3 -c 'import sys; h = open(sys.argv[1], encoding="utf-8").read()
sys.exit(0 if all(open(f, encoding="utf-8").read() in h for f in sys.argv[2:]) else 1)' "$H" \
    /usr/share/javascript/three/three.min.js /usr/share/javascript/three/examples/js/controls/OrbitControls.js ||
    fail "three.min.js and OrbitControls.js (libjs-three) are not inlined whole"
[ "$(grep -c '</script>' "$H")" -eq 5 ] || fail "expected 5 script blocks (three, controls, data, summary, page)"

# the data against the time series, computed here from timeseries.csv
python3 - "$H" "$T/paper/timeseries.csv" "$T/view.txt" <<'EOF' || fail "the page's data do not match the time series (above)"
import csv, json, math, re, sys
html, series, msg = sys.argv[1], sys.argv[2], open(sys.argv[3]).read()
D = json.loads(re.search(r'<script type="application/json" id="cdpr-data">(.*?)</script>', open(html).read(), re.S).group(1))
rows = list(csv.reader(open(series)))
head, rows = rows[0], [list(map(float, r)) for r in rows[1:]]
col = {n: i for i, n in enumerate(head)}
bad = []
def check(ok, what):
    if not ok: bad.append(what); print("FAIL " + what)
F, n = D["frames"], D["frames"]["n"]
N = len(rows)
check(D["run"]["rows"] == N, "rows %d, the CSV has %d" % (D["run"]["rows"], N))
check(n <= 3000, "%d frames, at most 3000" % n)
stride = D["run"]["stride"]
check(stride == math.ceil((N - 1) / 2999), "stride %d" % stride)
idx = list(range(0, N, stride))
if idx[-1] != N - 1: idx.append(N - 1)
check(len(idx) == n, "frames %d, expected %d" % (n, len(idx)))
nc = len(D["robot"]["cables"])
U = F["units"]
worst = {}
for k, r in enumerate(idx):
    row = rows[r]
    check(abs(F["t"][k] - row[col["t"]]) < 1e-9, "frame %d time" % k) if k % 500 == 0 else None
    for i in range(nc):
        e = abs(F["tension"][k * nc + i] * U["tension"] - row[col["cable%d_tension" % (i + 1)]])
        worst["tension"] = max(worst.get("tension", 0), e)
    for j, name in enumerate(["ex", "ey", "ez"]):
        e = abs(F["err_pos"][3 * k + j] * U["err_pos"] - row[col[name]])
        worst["err_pos"] = max(worst.get("err_pos", 0), e)
    for j, name in enumerate(["x_ref", "y_ref", "z_ref"]):
        e = abs(F["ref_pos"][3 * k + j] * U["ref_pos"] - row[col[name]])
        worst["ref_pos"] = max(worst.get("ref_pos", 0), e)
    # each tower's top: the last of its samples; its length is the recorded deflection
    off, S = 0, sum(len(t["samples"]) for t in D["robot"]["towers"])
    for j, t in enumerate(D["robot"]["towers"]):
        top = off + len(t["samples"]) - 1
        dx, dy = F["deflection"][k * 2 * S + 2 * top] * U["deflection"], F["deflection"][k * 2 * S + 2 * top + 1] * U["deflection"]
        e = abs(math.hypot(dx, dy) - row[col["tower%d_deflection" % (j + 1)]])
        worst["tip"] = max(worst.get("tip", 0), e)
        off += len(t["samples"])
check(worst["tension"] <= 0.05 + 1e-9, "tensions within 0.05 N of the CSV (worst %.3g N)" % worst["tension"])
check(worst["err_pos"] <= 0.5e-6 + 1e-12, "position errors within 0.5 um (worst %.3g m)" % worst["err_pos"])
check(worst["ref_pos"] <= 0.5e-4 + 1e-12, "targets within 0.05 mm (worst %.3g m)" % worst["ref_pos"])
check(worst["tip"] <= 1e-7, "tower tips within 0.1 um of tower*_deflection (worst %.3g m)" % worst["tip"])
# the tip rebuilt from the pose and the tensions before rounding: the command's own figure
m = re.search(r"tips within ([0-9.e+-]+) m", msg)
check(m and float(m.group(1)) < 1e-9, "the command's rebuilt tips agree with the recorded deflections to 1 nm: %s" % (m and m.group(1)))
# the plots: bucket b holds min and max of its rows exactly (4 significant digits)
P = D["plots"]
B = P["n"]
scale = {"ez": 1e3, "eroll": 180 / math.pi, "epitch": 180 / math.pi, "eyaw": 180 / math.pi}
for s in P["series"]:
    c = col[s["key"]]
    for b in (0, 1, B // 2, B - 1):
        part = [rows[r][c] * scale[s["key"]] for r in range(N) if min(int(r * B / N), B - 1) == b]
        lo, hi = min(part), max(part)
        check(abs(s["min"][b] - lo) <= 5e-4 * max(abs(lo), 1e-12) + 1e-300 and abs(s["max"][b] - hi) <= 5e-4 * max(abs(hi), 1e-12) + 1e-300,
              "%s bucket %d: min/max %g/%g, the rows give %g/%g" % (s["key"], b, s["min"][b], s["max"][b], lo, hi))
check([s["key"] for s in P["series"]] == ["ez", "eroll", "epitch", "eyaw"], "plot series e_z, e_roll, e_pitch, e_yaw")
# automatic factors: the largest deflection drawn as about 5 % of a 15 m tower, a 1-2-5 number
dm = max(rows[r][col["tower%d_deflection" % (j + 1)]] for r in range(N) for j in range(4))
K = D["scales"]["deflection"]
check(K * dm <= 0.05 * 15 < 2.5 * K * dm, "deflection factor %g for %.3g m" % (K, dm))
sys.exit(1 if bad else 0)
EOF

# same run, same bytes
cp "$H" "$T/first.html"
"$CDPR" view "$T/paper" --quiet || fail "second cdpr view failed"
cmp -s "$H" "$T/first.html" || fail "the same run gave a different replay.html"

# options
"$CDPR" view "$T/paper" --quiet --frames 100 --deflection-scale 7 --error-scale=3 || fail "cdpr view with options failed"
grep -q '"scales":{"deflection":7,"error":3,' "$H" || fail "the factors are not in the page: $(grep -o '"scales":{[^}]*' "$H" | head -c 200)"
grep -q '"frames":{"n":100,' "$H" || fail "--frames 100: $(grep -o '"frames":{"n":[0-9]*' "$H")"
"$CDPR" view --help | grep -q "deflection-scale" || fail "--help does not describe the options"

# bad options and bad directories
expect_bad "no directory" "which run" "$CDPR" view
expect_bad "unknown option" "unknown option" "$CDPR" view "$T/paper" --colour red
expect_bad "missing value" "missing the value" "$CDPR" view "$T/paper" --frames
expect_bad "frames too few" "--frames: '5'" "$CDPR" view "$T/paper" --frames 5
expect_bad "bad scale" "--deflection-scale: '-1'" "$CDPR" view "$T/paper" --deflection-scale -1
expect_bad "scale junk" "--error-scale: '2x'" "$CDPR" view "$T/paper" --error-scale 2x
expect_bad "two directories" "more than one" "$CDPR" view "$T/paper" "$T/paper"
expect_bad "not a run" "no timeseries.csv" "$CDPR" view "$T"
mkdir -p "$T/norobot" && cp "$T/paper/timeseries.csv" "$T/norobot/"
expect_bad "no resolved.yaml" "resolved.yaml: missing" "$CDPR" view "$T/norobot"

# a broken time series: a number that is not, a short row, time going back, another robot
mkdir -p "$T/broken"
cp "$T/paper/resolved.yaml" "$T/paper/summary.json" "$T/broken/"
head -50 "$T/paper/timeseries.csv" >"$T/broken/timeseries.csv"
sed -i '5s/^\([^,]*\),[^,]*,/\1,abc,/' "$T/broken/timeseries.csv"
expect_bad "not a number" "timeseries.csv:5:[0-9]*: x: not a number" "$CDPR" view "$T/broken"
head -50 "$T/paper/timeseries.csv" >"$T/broken/timeseries.csv"
sed -i '7s/,[^,]*$//' "$T/broken/timeseries.csv"
expect_bad "short row" "timeseries.csv:7:[0-9]*: .*fewer fields" "$CDPR" view "$T/broken"
{ head -20 "$T/paper/timeseries.csv"; sed -n 10p "$T/paper/timeseries.csv"; } >"$T/broken/timeseries.csv"
expect_bad "time back" "timeseries.csv:21: t:" "$CDPR" view "$T/broken"
"$CDPR" run --quiet "$SRC/examples/small.yaml" --set simulation.duration=1 -o "$T/small" >/dev/null || fail "small run failed"
cp "$T/small/resolved.yaml" "$T/broken/resolved.yaml"
head -50 "$T/paper/timeseries.csv" >"$T/broken/timeseries.csv"
expect_bad "another robot" "more cables than resolved.yaml's robot" "$CDPR" view "$T/broken"
ls -a "$T/broken" | grep -q replay && fail "a failed cdpr view left a page: $(ls -a "$T/broken")"

# a robot with a fixed anchor and a box platform (examples/small.yaml) works too
"$CDPR" view "$T/small" --quiet || fail "cdpr view of examples/small.yaml's run failed"
grep -q '"tower":-1' "$T/small/replay.html" || fail "the fixed anchor is missing"
# the platform's solid comes back from its inertia: the paper's drum (r 0.4 m, 0.5 m tall) and the
# box of tests/browser/hexa12.yaml (1.2 x 1.0 x 0.4 m)
grep -q '"platform":{"solid":"cylinder","center":\[0,0,0\],"radius":0.4,"size":\[[^]]*,0.5\]' "$T/first.html" ||
    fail "the paper's platform is not the 0.4 m x 0.5 m drum: $(grep -o '"platform":{[^}]*' "$T/first.html")"
"$CDPR" run --quiet "$SRC/tests/browser/hexa12.yaml" --set simulation.duration=1 -o "$T/hexa" >/dev/null || fail "hexa12 run failed"
"$CDPR" view "$T/hexa" --quiet || fail "cdpr view of hexa12 failed"
grep -q '"platform":{"solid":"box","center":\[0,0,0\],"radius":0,"size":\[1.2,1,0.4\]' "$T/hexa/replay.html" ||
    fail "hexa12's platform is not the 1.2 x 1.0 x 0.4 m box: $(grep -o '"platform":{[^}]*' "$T/hexa/replay.html")"

# sagging ropes (examples/large-sag.yaml: 24 mm Dyneema, 975 kg/m^3, E 130 GPa, activation 5, 2e5 1/m): the
# shapes the page stores agree with tests/view_sag_ref.py's catenaries from the rows' tensions, rest lengths and
# poses; the towers rebuilt from the ropes' horizontal tensions are the recorded ones (so no warning)
"$CDPR" run --quiet "$SRC/examples/large-sag.yaml" --set simulation.duration=20 -o "$T/sag" >/dev/null 2>&1 ||
    fail "large-sag run failed"
"$CDPR" view "$T/sag" >"$T/sag.txt" 2>"$T/sag.err" || fail "cdpr view of the large-sag run failed: $(cat "$T/sag.err")"
[ -s "$T/sag.err" ] && fail "cdpr view of sagging ropes printed on stderr: $(head -c 300 "$T/sag.err")"
tips=$(sed -n 's/.*tips within \([0-9.e+-]*\) m.*/\1/p' "$T/sag.txt")
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 1e-9 else 1)" "${tips:-nan}" ||
    fail "sagging ropes: the rebuilt tower tips differ from the recorded ones by ${tips:-?} m (1 nm allowed)"
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
"$PY" "$SRC/tests/view_sag_ref.py" "$T/sag/replay.html" "$T/sag/timeseries.csv" 130e9 0.024 975 5 2e5 ||
    fail "the sagging ropes' shapes in the page differ from the reference catenaries (above)"
grep -q '"sag":null' "$T/first.html" || fail "the paper's massless ropes carry sag shapes"

# cdpr run --view: the run and its page in one go; a time series the page cannot read is refused first
"$CDPR" run --quiet --view --set simulation.duration=2 -o "$T/rv" >"$T/rv.txt" 2>&1 || fail "cdpr run --view failed: $(cat "$T/rv.txt")"
grep -q "^replay: $T/rv/replay.html" "$T/rv.txt" && [ -s "$T/rv/replay.html" ] || fail "cdpr run --view wrote no page: $(cat "$T/rv.txt")"
expect_bad "run --view npy" "output.format: the replay" "$CDPR" run --quiet --view --set output.format=npy -o "$T/rv2"
[ -e "$T/rv2/summary.json" ] && fail "cdpr run --view ran although its time series cannot be replayed"

# cdpr paper: the final configuration's replay, linked from results.md; no replay for the other runs
"$CDPR" paper --only final,open_loop --no-run-plots --set simulation.duration=5 -o "$T/pp" --quiet >"$T/pp.txt" 2>&1 ||
    fail "cdpr paper failed: $(tail -3 "$T/pp.txt")"
[ -s "$T/pp/runs/final/replay.html" ] || fail "cdpr paper wrote no runs/final/replay.html"
[ -e "$T/pp/runs/open_loop/replay.html" ] && fail "cdpr paper wrote a replay for open_loop"
grep -q '\[runs/final/replay.html\](runs/final/replay.html)' "$T/pp/results.md" || fail "results.md does not link the replay"
grep -q "^replay:  $T/pp/runs/final/replay.html" "$T/pp.txt" || fail "cdpr paper does not say where the replay is"

# a new run in the directory removes the old page
"$CDPR" run --quiet --set simulation.duration=1 -o "$T/paper" >/dev/null || fail "rerun failed"
[ -e "$H" ] && fail "a stale replay.html survived a new run in the directory"

[ $fails -eq 0 ] && { echo "cli_view: all passed"; exit 0; }
echo "cli_view: $fails failed"
exit 1
