#!/usr/bin/env python3
"""Fig. 3 of the paper (section III.C) from Python, notebook style: the vertical error the estimator of
eq. 8-15 computes from the lower cables' force sensors against the true one, with the PID compensation of
III.D (the estimate follows the error down to a fraction of a millimetre) and without it (a constant ~1 cm
sag, seen by the estimate within tens of micrometres). The runs are `cdpr paper`'s "compensated" and
"open_loop" (cli/cmd_paper.c: ideal sensors, no wind, no damper).

Usage: fig03.py [OUT.png] [DURATION_S]     (default fig03.png, the whole 265 s run)
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import cdpr  # noqa: E402

RUNS = {  # the runs of Fig. 3, as `cdpr paper` sets them
    "compensated": {"control.enabled": True, "sensors.ideal": True, "wind.enabled": False, "damper.enabled": False},
    "open_loop": {"control.enabled": False, "sensors.ideal": True, "wind.enabled": False, "damper.enabled": False},
}


def main(out="fig03.png", duration=None):
    fig, axes = plt.subplots(len(RUNS), 1, figsize=(9, 6.5), sharex=True, constrained_layout=True)
    stats = {}
    for ax, (name, sets) in zip(axes, RUNS.items()):
        if duration:
            sets = {**sets, "simulation.duration": float(duration)}
        r = cdpr.run(set=sets)
        t, ez, est = r.t, 1e3 * r["ez"], 1e3 * r["ez_est"]
        ax.plot(t, ez, color="#D55E00", lw=1.2, label="true $e_z$")
        ax.plot(t, est, color="#0072B2", lw=1.0, ls="--", label=r"estimate $\Delta h$ (eq. 8-15)")
        err = r.summary["errors"]
        stats[name] = (1e3 * err["ez"]["rms"], 1e3 * err["ez_est_error"]["rms"])
        ax.set_title(f"run {name}: RMS $e_z$ {stats[name][0]:.3g} mm, RMS estimate - true {stats[name][1]:.3g} mm")
        ax.set_ylabel("vertical error (mm)")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Fig. 3, III.C - estimation of the vertical position error")
    fig.savefig(out, dpi=110)
    for name, (rms, est) in stats.items():
        print(f"{name}: RMS e_z {rms:.3g} mm, RMS estimator error {est:.3g} mm")
    print(f"wrote {out}")
    return stats


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig03.png", sys.argv[2] if len(sys.argv) > 2 else None)
