"""The engine's step API from Python: stepping, save/restore/reset determinism, a controller in the loop."""
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import cdpr
from conftest import CLI, SOURCE_DIR

sys.path.insert(0, os.path.join(SOURCE_DIR, "python", "examples"))
from custom_controller import IntegralLift  # noqa: E402

FINAL = {"simulation.duration": 4}  # the paper's final configuration: noisy sensors, wind, filters, damper


def bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


def test_steps_are_sample_periods():
    with cdpr.Simulation(set=FINAL) as sim:
        assert sim.sample_period == 1e-3  # closed loop at simulation.sample_rate = 1 kHz
        for k in range(1, 251):
            assert sim.step()
            assert sim.t == k / 1000  # the engine's instants: k / f_s, one correctly rounded division
        assert sim.advance_to(3.9995)
        n = 0
        while sim.step():
            n += 1
        assert n == 1 and sim.t == 4.0
        assert not sim.advance_to(5.0)  # out of range


def test_save_restore_continues_bit_for_bit():
    with cdpr.Simulation(set=FINAL) as sim:
        sim.advance_to(1.0)
        saved = sim.save()
        sim.advance_to(2.5)
        y1, T1, c1 = sim.state.copy(), sim.tension.copy(), sim.correction.copy()
        rows1 = sim.run().data
        sim.restore(saved)
        assert sim.t == 1.0
        sim.advance_to(2.5)
        assert np.array_equal(bits(sim.state), bits(y1))
        assert np.array_equal(bits(sim.tension), bits(T1))
        assert np.array_equal(bits(sim.correction), bits(c1))
        assert np.array_equal(bits(sim.run().data), bits(rows1))


def test_reset_gives_the_run_again():
    fresh = cdpr.run(set=FINAL)
    with cdpr.Simulation(set=FINAL) as sim:
        sim.advance_to(2.0)
        sim.reset()
        again = sim.run()
    assert np.array_equal(bits(again.data), bits(fresh.data))
    assert again.summary["errors"] == fresh.summary["errors"]


def test_a_python_controller_saves_and_restores_with_the_run():
    sets = {**FINAL, "control.enabled": False}
    block = IntegralLift()
    with cdpr.Simulation(set=sets, blocks=[block]) as sim:
        sim.advance_to(1.5)
        saved, state = sim.save(), block.state.copy()
        assert state[0] != 0.0  # it has lifted
        first = sim.run()
        sim.restore(saved)
        assert np.array_equal(bits(block.state), bits(state))
        second = sim.run()
    assert np.array_equal(bits(first.data), bits(second.data))
    assert first["lift"][-1] == block.state[0]  # its column, recorded from its values
    assert first.summary["status"] == ("complete_with_warnings" if first.summary["warnings"] else "complete")


def test_the_python_controller_is_the_c_example_line_for_line():
    # examples/embed/custom_controller.c prints the RMS of ez after 10 s without and with its block; the Python
    # port (python/examples/custom_controller.py) in the same scenario must print the same digits
    exe = os.path.join(os.path.dirname(CLI), "examples", "embed", "custom_controller")
    out = subprocess.run([exe, "20"], capture_output=True, text=True, check=True).stdout
    c_open, c_closed, c_lift = re.search(r"([\d.]+) mm without compensation, ([\d.]+) mm with .* lift ([-\d.]+) mm",
                                         out).groups()
    sets = {"simulation.duration": 20, "control.enabled": False, "wind.enabled": False, "damper.enabled": False}

    def rms_after_10(r):
        s, n = 0.0, 0
        for t, ez in zip(r.t, r["ez"]):  # the C program's sum, in its order
            if t >= 10.0:
                s += ez * ez
                n += 1
        return math.sqrt(s / n)
    block = IntegralLift()
    closed = cdpr.run(set=sets, blocks=[block])
    opened = cdpr.run(set=sets)
    assert f"{1e3 * rms_after_10(opened):.3f}" == c_open
    assert f"{1e3 * rms_after_10(closed):.3f}" == c_closed
    assert f"{1e3 * block.state[0]:.2f}" == c_lift
    assert rms_after_10(closed) < rms_after_10(opened) / 10


def test_a_function_as_controller_and_the_views():
    seen = []

    def hold(sim, t):  # a CONTROL block: pull the four upper cables in by 1 mm from t = 0.5 s
        seen.append((t, sim.estimate_ez, sim.tension.copy()))
        sim.correction[:4] = -1e-3 if t >= 0.5 else 0.0
    sets = {"simulation.duration": 1, "control.enabled": False, "wind.enabled": False}
    r = cdpr.run(set=sets, blocks=hold)
    assert len(seen) == 1001 and seen[0][0] == 0.0 and seen[-1][0] == 1.0
    assert np.all(r["cable1_correction"][r.t >= 0.5] == -1e-3)
    assert np.all(r["cable1_correction"][r.t < 0.5] == 0.0)
    assert np.all(r["cable3_correction"][r.t >= 0.5] == -1e-3)
    # the tension the block saw at a row's time is the one recorded there
    k = 70
    t, _, T = seen[k * 10]
    assert r.t[k] == pytest.approx(t, abs=1e-15)  # 700 * (1 / 1000) against 70 / 100
    assert T == pytest.approx([r[f"cable{i}_tension"][k] for i in range(1, 9)], rel=1e-12)


def test_an_exception_in_a_block_stops_the_run():
    def bad(sim, t):
        if t >= 0.25:
            raise ZeroDivisionError("no")
    with pytest.raises(cdpr.SimulationError) as e:
        cdpr.run(set={"simulation.duration": 2}, blocks=bad)
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    assert e.value.result.t[-1] < 0.26 and e.value.result.status == "failed"


def test_an_exception_in_a_blocks_start_is_raised():
    class B(cdpr.Block):
        def start(self, sim):
            raise KeyError("gains")

        def sample(self, sim, t):
            pass
    with pytest.raises(KeyError):
        cdpr.Simulation(set={"simulation.duration": 1}, blocks=[B()])
