#!/usr/bin/env python3
"""gain_margin.py CDPR [--loop vertical_pid|attitude_pid] [--filter true|false] [--set KEY=VALUE]...
— the gain margins of the compensation loops on the plant, by simulation.

For each process of the controller (vertical_pid: the height, attitude_pid: the tilt), with and
without the filter of III.E, both gains (kp, ki) are multiplied by g and examples/paper.yaml is run
without wind and damper, ideal sensors, the platform held still (at (0, 0, 4) m for the height, at
(2, 1, 4) m for the tilt, where the tilt is excited), output and rate limits lifted, for 40 s. The
loop is called unstable at g when the oscillation of e_z (or roll) about its 1 s moving mean does not
decay (its RMS in 35-40 s is above 0.9 times that in 15-20 s) or ends above 1e-4 (m, rad: a limit
cycle held by the saturated winches; the stable runs end near 1e-8), or when the estimate went
invalid during the run (the oscillation grew until, e.g., the tilt passed control.estimator.tilt_max; the
compensation then holds and the oscillation dies out with the loop open). The margin is bracketed by doubling, then bisected (in log g)
to a bracket of 10 %. Prints one line per run and the brackets (docs/estimation.md quotes them).
--loop and --filter pick one case; each --set is passed to every run (e.g. control.estimator.kind=cables).
A second use: `growth` is imported by tests/embed_loop_response.sh to check the margin that
examples/embed/loop_response measures by sine injection.
"""
import csv, json, math, os, subprocess, sys, tempfile

LOOPS = {"vertical_pid": ((0.01, 0.5), "[0, 0, 4]", "ez"), "attitude_pid": ((0.01, 1.0), "[2, 1, 4]", "eroll")}


def growth(cdpr, root, tmp, pid, filt, g, extra=()):
    (kp, ki), center, col = LOOPS[pid]
    out = os.path.join(tmp, "%s_%s_%g" % (pid, filt, g))
    args = [cdpr, "run", os.path.join(root, "examples/paper.yaml"), "--quiet", "--force", "-o", out,
            "--set", "simulation.duration=40", "--set", "wind.enabled=false", "--set", "damper.enabled=false",
            "--set", "sensors.ideal=true", "--set", "filter.enabled=" + filt,
            "--set", "trajectory.kind=hold", "--set", "trajectory.center=" + center,
            "--set", "control.%s.kp=%.17g" % (pid, g * kp), "--set", "control.%s.ki=%.17g" % (pid, g * ki),
            "--set", "control.%s.out_min=-10" % pid, "--set", "control.%s.out_max=10" % pid,
            "--set", "control.%s.rate_max=0" % pid]
    for kv in extra:
        args += ["--set", kv]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:  # a run that fails (a cable reeled past zero, ...) is unstable too
        return math.inf, 0.0
    # so is one whose oscillation grew until the estimate went invalid (a tilt beyond tilt_max, ...): the
    # compensation then holds its outputs, the loop is open and the oscillation decays by itself
    codes = {w["code"] for w in json.load(open(os.path.join(out, "summary.json"))).get("warnings", [])}
    if any(c.startswith("estimator_invalid") or c == "compensation_held" for c in codes):
        return math.inf, 0.0
    rows = list(csv.reader(open(os.path.join(out, "timeseries.csv"))))
    h = rows[0]
    t = [float(x[h.index("t")]) for x in rows[1:]]
    v = [float(x[h.index(col)]) for x in rows[1:]]
    n, w = len(v), 50  # 1 s at the 100 Hz output rate: the moving mean over +-0.5 s
    pre = [0.0]
    for x in v:
        pre.append(pre[-1] + x)
    osc = [v[k] - (pre[min(n, k + w + 1)] - pre[max(0, k - w)]) / (min(n, k + w + 1) - max(0, k - w)) for k in range(n)]

    def rms(t0, t1):
        s = [osc[k] ** 2 for k in range(n) if t0 <= t[k] < t1]
        return math.sqrt(sum(s) / len(s))

    a, b = rms(15, 20), rms(35, 40)
    return b / a if a > 0 else (math.inf if b > 0 else 0.0), b


def main():
    args = sys.argv[1:]
    if not args or args[0].startswith("-"):
        sys.exit(__doc__)
    cdpr = os.path.abspath(args.pop(0))
    loops, filters, extra = list(LOOPS), ["false", "true"], []
    while args:
        opt = args.pop(0)
        if opt == "--loop" and args and args[0] in LOOPS:
            loops = [args.pop(0)]
        elif opt == "--filter" and args and args[0] in ("true", "false"):
            filters = [args.pop(0)]
        elif opt == "--set" and args:
            extra.append(args.pop(0))
        else:
            sys.exit(__doc__)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with tempfile.TemporaryDirectory() as tmp:
        for pid in loops:
            for filt in filters:
                lo, hi, g = None, None, 1.0
                while hi is None or lo is None:
                    ratio, amp = growth(cdpr, root, tmp, pid, filt, g, extra)
                    unstable = ratio > 0.9 or amp > 1e-4
                    print("%s filter=%s g=%.4g: oscillation grew by %.3g (final RMS %.3g)" % (pid, filt, g, ratio, amp), flush=True)
                    if unstable:
                        hi = g
                    else:
                        lo = g
                    if hi is None:
                        g *= 2.0
                    elif lo is None:
                        g /= 2.0
                    if g > 256 or g < 1 / 256:
                        break
                while lo is not None and hi is not None and hi / lo > 1.1:
                    g = math.sqrt(lo * hi)
                    ratio, amp = growth(cdpr, root, tmp, pid, filt, g, extra)
                    print("%s filter=%s g=%.4g: oscillation grew by %.3g (final RMS %.3g)" % (pid, filt, g, ratio, amp), flush=True)
                    if ratio > 0.9 or amp > 1e-4:
                        hi = g
                    else:
                        lo = g
                print("%s filter=%s: gain margin between %s and %s" % (pid, filt, lo, hi), flush=True)


if __name__ == "__main__":
    main()
