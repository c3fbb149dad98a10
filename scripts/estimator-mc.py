#!/usr/bin/env python3
"""estimator-mc.py CDPR [N] [-j J] [--duration S] — the estimators over a Monte Carlo of model errors.
estimator-mc.py --redraw — the table and the figure again from bench/results/estimator_mc.csv.
estimator-mc.py --table — the table of bench/results/estimator_mc.csv as docs/estimation.md must show it.
estimator-mc.py CDPR --draw K [--duration S] — draw K's rows, as the CSV has them (tests/cli_estimator_mc.sh).

Each draw k = 1..N is one robot as built (model_error.seed = k; normal draws with the standard deviations
below: per tower, per cable, per lower anchor, for the platform) with its own sensor noise and wind
(sensors.seed = wind.seed = k), on the paper's final configuration (examples/paper.yaml: closed loop,
filters, wind, damper, default sensors) over the whole trajectory unless --duration says otherwise. Per draw
it runs the open loop (the estimators observe) and the closed loop with each estimator kind, and reads each
run's summary.json. It writes bench/results/estimator_mc.csv (one row per run), the table between the
markers of docs/estimation.md and docs/figures/estimator_mc.png (the error distributions; gnuplot).
"""
import csv, json, math, os, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

SIGMAS = {"tower_compliance_sigma": 0.05, "cable_modulus_sigma": 0.10, "lower_anchor_height_sigma": 0.005,
          "platform_mass_sigma": 0.02}
KINDS = ["paper", "cables"]
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- estimator-mc table: begin (scripts/estimator-mc.py; do not edit) -->"
END = "<!-- estimator-mc table: end -->"


def run(cdpr, k, kind, closed, duration, tmp):
    out = os.path.join(tmp, f"{k}-{kind}-{int(closed)}")
    sets = [f"model_error.{key}={v}" for key, v in SIGMAS.items()]
    sets += [f"model_error.seed={k}", f"sensors.seed={k}", f"wind.seed={k}", f"control.estimator.kind={kind}",
             f"control.enabled={'true' if closed else 'false'}", "output.format=none"]
    if duration > 0:
        sets.append(f"simulation.duration={duration}")
    cmd = [cdpr, "run", "-o", out, "--quiet"] + [a for s in sets for a in ("--set", s)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    def rms(name):
        return find(s, name)["rms"]
    return {"draw": k, "estimator": kind, "loop": "closed" if closed else "open", "duration_s": duration,
            "ez_rms_mm": 1e3 * rms("ez"), "eroll_rms_mrad": 1e3 * rms("eroll"), "epitch_rms_mrad": 1e3 * rms("epitch"),
            "est_err_rms_mm": 1e3 * rms("ez_est_error"), "est_err_max_mm": 1e3 * find(s, "ez_est_error")["max_abs"]}


def find(d, name):
    """The entry `name` ({"rms": ..., "max_abs": ...}) anywhere in the summary."""
    if isinstance(d, dict):
        if name in d and isinstance(d[name], dict) and "rms" in d[name]:
            return d[name]
        for v in d.values():
            r = find(v, name)
            if r is not None:
                return r
    return None


def quantile(xs, q):
    xs = sorted(xs)
    i = q * (len(xs) - 1)
    lo = int(math.floor(i))
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (i - lo) * (xs[hi] - xs[lo])


def table(rows, n, duration):
    """The Markdown table: per estimator and loop, the estimator error over the draws, and the compensation
    ratios (open-loop RMS over closed-loop RMS of the same draw)."""
    by = {(r["draw"], r["estimator"], r["loop"]): r for r in rows}
    lines = [f"Monte Carlo over {n} robots as built ({', '.join(f'{k} {v:g}' for k, v in SIGMAS.items())}; "
             f"normal draws), default sensors, wind and damper; "
             + ("the whole trajectory (265 s)" if duration <= 0 else f"the first {duration:g} s of the trajectory")
             + ". Estimator error = RMS over the run of ez_est - ez; over the draws: RMS of those, median and the worst draw; compensation = open-loop RMS / closed-loop RMS of the same robot, the smallest over the draws.",
             "",
             "| estimator | loop | estimator error, RMS over draws (mm) | median (mm) | worst draw (mm) | worst instant (mm) "
             "| e_z RMS (mm) | compensation e_z, worst draw | roll | pitch |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for kind in KINDS:
        for loop in ("open", "closed"):
            rs = [by[(k, kind, loop)] for k in range(1, n + 1)]
            e = [r["est_err_rms_mm"] for r in rs]
            tot = math.sqrt(sum(x * x for x in e) / len(e))
            ez = math.sqrt(sum(r["ez_rms_mm"] ** 2 for r in rs) / len(rs))
            if loop == "closed":
                ratios = [[by[(k, kind, "open")][c] / by[(k, kind, "closed")][c] for k in range(1, n + 1)]
                          for c in ("ez_rms_mm", "eroll_rms_mrad", "epitch_rms_mrad")]
                rt = [f"{min(x):.1f}" for x in ratios]
            else:
                rt = ["", "", ""]
            lines.append(f"| {kind} | {loop} | {tot:.3g} | {quantile(e, 0.5):.3g} | {max(e):.3g} | "
                         f"{max(r['est_err_max_mm'] for r in rs):.3g} | {ez:.3g} | {rt[0]} | {rt[1]} | {rt[2]} |")
    return "\n".join(lines) + "\n"


def figure(rows, n, path):
    """Sorted per-draw estimator errors (an empirical distribution) of each estimator, closed and open loop."""
    with tempfile.TemporaryDirectory() as d:
        series = []
        for kind in KINDS:
            for loop in ("closed", "open"):
                e = sorted(r["est_err_rms_mm"] for r in rows if r["estimator"] == kind and r["loop"] == loop)
                f = os.path.join(d, f"{kind}-{loop}.dat")
                with open(f, "w") as o:
                    for i, x in enumerate(e):
                        o.write(f"{x:.9g} {(i + 0.5) / len(e):.6g}\n")
                series.append((f, f"{kind}, {loop} loop"))
        plot = ", ".join(f"'{f}' using 1:2 with steps lw 2 dt {1 if 'closed' in t else 2} title '{t}'" for f, t in series)
        script = (f"set terminal pngcairo size 900,520 font ',11' noenhanced\nset output '{path}'\nset logscale x\n"
                  f"set xlabel 'RMS estimator error of one robot as built, |ez_est - ez| (mm)'\n"
                  f"set ylabel 'fraction of the {n} draws'\nset key bottom right\nset grid\nset yrange [0:1]\n"
                  f"set title 'Estimator error under model error (tower compliance, rope modulus, lower anchors, mass)'\n"
                  f"plot {plot}\n")
        subprocess.run(["gnuplot"], input=script, text=True, check=True)


def load(res):
    rows = [dict(r, **{k: float(r[k]) for k in r if k.endswith(("mm", "mrad", "_s"))}) for r in csv.DictReader(open(res))]
    for r in rows:
        r["draw"] = int(r["draw"])
    return rows, max(r["draw"] for r in rows), rows[0]["duration_s"]


def main():
    args = sys.argv[1:]
    if not args:
        raise SystemExit(__doc__)
    res = os.path.join(ROOT, "bench", "results", "estimator_mc.csv")
    if args[0] in ("--table", "--redraw"):
        rows, n, duration = load(res)
        if args[0] == "--redraw":
            write_outputs(rows, n, duration)
        else:
            sys.stdout.write(table(rows, n, duration))
        return
    cdpr, n, jobs, duration, draw = os.path.abspath(args[0]), 20, 2, 0.0, 0
    rest = args[1:]
    i = 0
    while i < len(rest):
        if rest[i] == "-j":
            jobs = int(rest[i + 1]); i += 2
        elif rest[i] == "--draw":
            draw = int(rest[i + 1]); i += 2
        elif rest[i] == "--duration":
            duration = float(rest[i + 1]); i += 2
        else:
            n = int(rest[i]); i += 1
    draws = [draw] if draw else range(1, n + 1)
    with tempfile.TemporaryDirectory() as tmp:
        todo = [(k, kind, closed) for k in draws for kind in KINDS for closed in (False, True)]
        with ThreadPoolExecutor(jobs) as pool:
            rows = list(pool.map(lambda a: run(cdpr, a[0], a[1], a[2], duration, tmp), todo))
    if draw:
        w = csv.DictWriter(sys.stdout, fieldnames=list(rows[0].keys()), lineterminator="\n")
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
        return
    with open(res, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    rows, n, duration = load(res)
    write_outputs(rows, n, duration)


def write_outputs(rows, n, duration):
    """The table into docs/estimation.md (and stdout), the figure into docs/figures."""
    t = table(rows, n, duration)
    doc = os.path.join(ROOT, "docs", "estimation.md")
    s = open(doc).read()
    a, b = s.index(BEGIN) + len(BEGIN), s.index(END)
    open(doc, "w").write(s[:a] + "\n" + t + s[b:])
    figure(rows, n, os.path.join(ROOT, "docs", "figures", "estimator_mc.png"))
    sys.stdout.write(t)


if __name__ == "__main__":
    main()
