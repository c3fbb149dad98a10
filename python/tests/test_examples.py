"""python/examples: Fig. 3 reproduces the paper run's numbers; the Python controller beats the PID on RMS e_z."""
import os
import sys

import pytest

from conftest import SOURCE_DIR

sys.path.insert(0, os.path.join(SOURCE_DIR, "python", "examples"))
import custom_controller  # noqa: E402
import fig03  # noqa: E402


def readme_row(label):
    """A row of the README's results table (written by scripts/update-docs.sh from `cdpr paper`)."""
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        for line in f:
            if line.startswith(f"| {label} |"):
                return [float(c) for c in line.strip().strip("|").split("|")[1:]]
    raise AssertionError(f"no README row {label!r}")


def test_fig03_reproduces_the_paper_runs(tmp_path):
    out = tmp_path / "fig03.png"
    stats = fig03.main(str(out))
    assert out.stat().st_size > 20000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for label, run in (("no compensation", "open_loop"), ("compensated (III.D)", "compensated")):
        row = readme_row(label)
        rms_ez, est_err = stats[run]
        assert f"{rms_ez:.3g}" == f"{row[2]:.3g}"  # e_z (mm), three significant digits as the README prints
        assert f"{est_err:.3g}" == f"{row[6]:.3g}"  # estimator error (mm)


def test_the_python_controller_beats_the_pid_on_rms_ez(capsys):
    pid, mine = custom_controller.main()
    final = readme_row("final: + realistic sensor noise (IV)")
    assert f"{1e3 * pid.summary['errors']['ez']['rms']:.3g}" == f"{final[2]:.3g}"  # the paper's PID, as the README
    assert mine.summary["errors"]["ez"]["rms"] < 0.75 * pid.summary["errors"]["ez"]["rms"]
    assert mine.summary["status"] == ("complete_with_warnings" if mine.summary["warnings"] else "complete")
