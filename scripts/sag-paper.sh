#!/usr/bin/env bash
# sag-paper.sh CDPR PAPER_DIR OUT — what the ropes' weight does to the paper robot (issue 14, item 4), from the model.
#
# PAPER_DIR is the output of `cdpr paper` (its open_loop and compensated runs: massless straight cables). This
# script runs the same two runs with sagging cables (sag: irvine, Dyneema 975 kg/m^3), once with the paper's
# estimator and once with control.estimator.sag_correction, and the same two runs of examples/pulleys.yaml (cables
# over 0.15 m swivel pulleys; its filter on, as examples/paper.yaml's) straight, sagging, and sagging with the
# sag-aware estimator, and writes into OUT:
#   block.sag-paper   the Markdown table of docs/model.md ("What sag does to the paper robot");
#   values            sag:CASE:KEY<TAB>VALUE lines for the prose (CASE straight | sag | corrected | pulleys |
#                     pulleys_sag | pulleys_corrected; KEY start_ez,
#                     ez, est, comp_ez, comp_est in mm, 3 significant digits; up_min, up_max, low_min, low_max
#                     in N);
#   sag_paper.png     the figure docs/figures/sag_paper.png (gnuplot): e_z and the estimate along the open loop,
#                     e_z of the compensated runs.
# scripts/update-docs.sh calls it; it changes nothing itself.
set -euo pipefail
cdpr=$1
paper=$2
out=$3
mkdir -p "$out"
for r in open_loop compensated; do
    [ -s "$paper/runs/$r/summary.json" ] || { echo "sag-paper.sh: $paper/runs/$r: not made (run cdpr paper)" >&2; exit 2; }
done
sag=(--set robot.cable_defaults.sag=irvine --set robot.cable_defaults.density=975)
"$cdpr" paper --only open_loop,compensated --no-run-plots --quiet "${sag[@]}" -o "$out/sag" >/dev/null 2>"$out/sag.err" ||
    { cat "$out/sag.err" >&2; echo "sag-paper.sh: cdpr paper with sag failed" >&2; exit 1; }
"$cdpr" paper --only open_loop,compensated --no-run-plots --quiet "${sag[@]}" --set control.estimator.sag_correction=true \
    -o "$out/corrected" >/dev/null 2>"$out/corrected.err" ||
    { cat "$out/corrected.err" >&2; echo "sag-paper.sh: cdpr paper with sag and sag_correction failed" >&2; exit 1; }

pulleys="$(cd "$(dirname "$0")/.." && pwd)/examples/pulleys.yaml"
"$cdpr" paper "$pulleys" --only open_loop,compensated --no-run-plots --quiet --set filter.enabled=true \
    -o "$out/pulleys" >/dev/null 2>"$out/pulleys.err" ||
    { cat "$out/pulleys.err" >&2; echo "sag-paper.sh: cdpr paper examples/pulleys.yaml failed" >&2; exit 1; }
"$cdpr" paper "$pulleys" --only open_loop,compensated --no-run-plots --quiet --set filter.enabled=true "${sag[@]}" \
    -o "$out/pulleys_sag" >/dev/null 2>"$out/pulleys_sag.err" ||
    { cat "$out/pulleys_sag.err" >&2; echo "sag-paper.sh: cdpr paper examples/pulleys.yaml with sag failed" >&2; exit 1; }
"$cdpr" paper "$pulleys" --only open_loop,compensated --no-run-plots --quiet --set filter.enabled=true "${sag[@]}" \
    --set control.estimator.sag_correction=true -o "$out/pulleys_corrected" >/dev/null 2>"$out/pulleys_corrected.err" ||
    { cat "$out/pulleys_corrected.err" >&2; echo "sag-paper.sh: cdpr paper examples/pulleys.yaml with sag and sag_correction failed" >&2; exit 1; }

python3 - "$paper/runs" "$out/sag/runs" "$out/corrected/runs" "$out/pulleys/runs" "$out/pulleys_sag/runs" \
    "$out/pulleys_corrected/runs" "$out" <<'PY'
import csv, json, sys
dirs = dict(zip(("straight", "sag", "corrected", "pulleys", "pulleys_sag", "pulleys_corrected"), sys.argv[1:7]))
out = sys.argv[7]

def g3(v):
    """3 significant digits, trailing zeros kept, never fewer than the integer digits."""
    a = abs(v)
    if a >= 99.95:
        return "%.0f" % v
    if a >= 9.995:
        return "%.1f" % v
    return ("%#.3g" % v).rstrip(".")

def roles(run):
    text = open(run + "/resolved.yaml").read()
    return [line.split(":")[1].strip() for line in text.splitlines() if line.strip().startswith("role:")]

vals, series = {}, {}
for case, d in dirs.items():
    s_ol = json.load(open(d + "/open_loop/summary.json"))
    s_c = json.load(open(d + "/compensated/summary.json"))
    rl = roles(d + "/open_loop")
    ten = s_ol["tensions"]
    up = [ten["cable%d" % (i + 1)] for i, r in enumerate(rl) if r == "upper"]
    low = [ten["cable%d" % (i + 1)] for i, r in enumerate(rl) if r == "lower"]
    rows = {}
    for run in ("open_loop", "compensated"):
        with open("%s/%s/timeseries.csv" % (d, run)) as f:
            rows[run] = [(float(r["t"]), float(r["ez"]), float(r["ez_est"])) for k, r in enumerate(csv.DictReader(f))]
    series[case] = rows
    v = vals[case] = {}
    v["start_ez"] = g3(1e3 * rows["open_loop"][0][1])
    v["ez"] = g3(1e3 * s_ol["errors"]["ez"]["rms"])
    v["est"] = g3(1e3 * s_ol["errors"]["ez_est_error"]["rms"])
    v["comp_ez"] = g3(1e3 * s_c["errors"]["ez"]["rms"])
    v["comp_est"] = g3(1e3 * s_c["errors"]["ez_est_error"]["rms"])
    v["up_min"] = "%.0f" % min(t["min"] for t in up)
    v["up_max"] = "%.0f" % max(t["max"] for t in up)
    v["low_min"] = "%.0f" % min(t["min"] for t in low)
    v["low_max"] = "%.0f" % max(t["max"] for t in low)

with open(out + "/values", "w") as f:
    for case, v in vals.items():
        for k, x in v.items():
            f.write("sag:%s:%s\t%s\n" % (case, k, x))
label = {"straight": ("massless, straight (the paper)", "the paper's (eq. 8-15)"),
         "sag": ("sagging (Irvine), 975 kg/m³", "the paper's (eq. 8-15)"),
         "corrected": ("sagging (Irvine), 975 kg/m³", "`sag_correction: true`"),
         "pulleys": ("massless, straight, over 0.15 m pulleys (`examples/pulleys.yaml`)",
                     "the paper's (eq. 11-15, least squares from the exit points)"),
         "pulleys_sag": ("sagging (Irvine), 975 kg/m³, over 0.15 m pulleys", "the paper's (eq. 11-15, least squares "
                         "from the straight ropes' exit points)"),
         "pulleys_corrected": ("sagging (Irvine), 975 kg/m³, over 0.15 m pulleys", "`sag_correction: true` (the "
                               "catenaries to their tangent exit points)")}
with open(out + "/block.sag-paper", "w") as f:
    f.write("| cables | estimator | start e_z (mm) | open loop: e_z RMS (mm) | upper tensions (N) "
            "| lower tensions (N) | open loop: estimator error RMS (mm) | compensated: e_z RMS (mm) "
            "| compensated: estimator error RMS (mm) |\n")
    f.write("|---|---|---:|---:|---:|---:|---:|---:|---:|\n")
    for case, v in vals.items():
        f.write("| %s | %s | %s | %s | %s … %s | %s … %s | %s | %s | %s |\n" % (
            label[case][0], label[case][1], v["start_ez"], v["ez"], v["up_min"], v["up_max"], v["low_min"],
            v["low_max"], v["est"], v["comp_ez"], v["comp_est"]))
# every 10th row (10 Hz) for the figure: t, e_z and the estimate of each case, mm
for run in ("open_loop", "compensated"):
    with open("%s/%s.dat" % (out, run), "w") as f:
        f.write("# t ez_straight est_straight ez_sag est_sag ez_corrected est_corrected ez_pulleys est_pulleys "
                "ez_pulleys_sag est_pulleys_sag ez_pulleys_corrected est_pulleys_corrected (mm)\n")
        n = min(len(series[c][run]) for c in dirs)
        for k in range(0, n, 10):
            t = series["straight"][run][k][0]
            f.write("%.2f" % t)
            for c in dirs:
                f.write(" %.6g %.6g" % (1e3 * series[c][run][k][1], 1e3 * series[c][run][k][2]))
            f.write("\n")
PY

gnuplot <<EOF
set terminal pngcairo size 900,720 font "sans,10"
set output "$out/sag_paper.png"
set multiplot layout 2,1
set grid
set key below horizontal
set xlabel "t (s)"
set ylabel "mm"
set title "Open loop, paper path: true e_z and the estimate Δh of eq. 8-15 (ropes 975 kg/m³, point anchors)"
set yrange [-20:80]
plot "$out/open_loop.dat" u 1:2 w l lw 2 lc rgb "#1f77b4" t "e_z, massless", \
     "$out/open_loop.dat" u 1:4 w l lw 2 lc rgb "#d62728" t "e_z, sagging", \
     "$out/open_loop.dat" u 1:5 w l lw 1 dt 2 lc rgb "#ff7f0e" t "estimate, sagging, paper's", \
     "$out/open_loop.dat" u 1:7 w l lw 1 dt 3 lc rgb "#2ca02c" t 'estimate, sagging, sag\_correction'
set title "Compensated (III.D): e_z"
set yrange [-120:20]
plot "$out/compensated.dat" u 1:2 w l lw 2 lc rgb "#1f77b4" t "massless", \
     "$out/compensated.dat" u 1:4 w l lw 1 lc rgb "#ff7f0e" t "sagging, paper's estimator", \
     "$out/compensated.dat" u 1:6 w l lw 1 lc rgb "#2ca02c" t 'sagging, sag\_correction'
unset multiplot
EOF
[ -s "$out/sag_paper.png" ] || { echo "sag-paper.sh: gnuplot drew no figure" >&2; exit 1; }
