#!/usr/bin/env python3
"""What a controller written in Python costs per sample (docs/python.md): CPU time (time.process_time, best of
N) of 60 s of the paper's final configuration at 1 kHz (60,000 samples) with the C PID alone, with a Python
block that does nothing added, and with the PID switched off and python/examples' IntegralLift in its place.

Usage: PYTHONPATH=python CDPR_LIBRARY=build/libcdpr-io.so python3 bench/python_controller.py [N]
"""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "python", "examples"))
import cdpr  # noqa: E402
from custom_controller import IntegralLift  # noqa: E402

SETS = {"simulation.duration": 60, "control.enabled": True, "sensors.ideal": False, "wind.enabled": True,
        "filter.enabled": True, "damper.enabled": True}


class Nothing(cdpr.Block):
    stage, closes_loop = "observe", False

    def sample(self, sim, t):
        pass


def cpu(sets, blocks):
    t0 = time.process_time()
    cdpr.run(set=sets, blocks=blocks() if blocks else ())
    return time.process_time() - t0


def main(n):
    samples = 60000
    base = min(cpu(SETS, None) for _ in range(n))
    empty = min(cpu(SETS, lambda: [Nothing()]) for _ in range(n))
    lift = min(cpu({**SETS, "control.enabled": False}, lambda: [IntegralLift()]) for _ in range(n))
    print(f"cdpr {cdpr.__version__}, {samples} samples, CPU best of {n}")
    print(f"C PID alone (the engine's closed loop): {base:.3f} s = {1e6 * base / samples:.2f} us per sample")
    print(f"+ a Python block that does nothing:     {empty:.3f} s: +{1e6 * (empty - base) / samples:.2f} us per sample")
    print(f"IntegralLift (Python) instead of the PID: {lift:.3f} s: +{1e6 * (lift - base) / samples:.2f} us per sample")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
