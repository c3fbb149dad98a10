#!/usr/bin/env python3
"""A controller written in Python, in the engine's loop at every 1 kHz sample, against the paper's PID.

The paper's final configuration (section IV: wind pulsations, the two-channel filters, the torsional damper,
noisy sensors) is run twice: with the paper's two PID processes (III.D), and with them switched off
(control.enabled = false) and this block in their place. The block reads the built-in estimator's output
(the vertical error ez of eq. 8-15 and each upper anchor's height error dz_b of eq. 16-17, unfiltered) and
drives the upper cables by pure integral action with a speed limit, then a first-order winch lag:
    lift_{k+1}   = lift_k   - ki   dt ez_k                      (all upper cables together)
    tilt_i,{k+1} = tilt_i,k - ki_t dt (dz_b,i - mean dz_b)       (each upper cable, zero mean)
    command_i    = -(lift + tilt_i),  each integrator step limited to v_max dt,
    correction_i += (1 - exp(-dt/tau)) (command_i - correction_i)
(the algorithm of examples/embed/custom_controller.c, line for line). Its memory lives in the block's state
array, so that Simulation.save/restore and reset include it, and it records its common lift as a column.

Usage: custom_controller.py [DURATION_S]   (default: the whole 265 s run)
Prints the RMS of e_z, e_roll and e_pitch of both runs and the wall time per sample of the Python block.
"""
import math
import sys
import time

import cdpr

FINAL = {"control.enabled": True, "sensors.ideal": False, "wind.enabled": True, "filter.enabled": True,
         "damper.enabled": True}


def limited(step, limit):
    return limit if step > limit else (-limit if step < -limit else step)


class IntegralLift(cdpr.Block):
    stage = "control"
    closes_loop = True
    columns = ("lift",)

    def __init__(self, ki=0.5, ki_t=1.0, v_max=0.01, tau=0.05):
        self.ki, self.ki_t, self.v_max, self.tau = ki, ki_t, v_max, tau
        self.calls = 0

    def prepare(self, scenario):
        self.upper = [c["index"] - 1 for c in scenario.cables if c["role"] == "upper"]
        self.n_state = 1 + 2 * len(self.upper)  # lift, then each upper cable's tilt, then its winch output

    def start(self, sim):
        self.dt = sim.sample_period
        self.follow = 1.0 - math.exp(-self.dt / self.tau) if self.tau > 0.0 else 1.0

    def sample(self, sim, t):
        self.calls += 1
        x, n, dz, corr = self.state, len(self.upper), sim.estimate_dz_b, sim.correction
        if sim.estimate_valid:  # integrate; hold while the estimate cannot be trusted
            limit = self.v_max * self.dt
            x[0] += limited(-self.ki * self.dt * sim.estimate_ez, limit)
            mean = 0.0
            for i in self.upper:
                mean += dz[i] / n
            for k, i in enumerate(self.upper):
                x[1 + k] += limited(-self.ki_t * self.dt * (dz[i] - mean), limit)
        for k, i in enumerate(self.upper):
            x[1 + n + k] += self.follow * (-(x[0] + x[1 + k]) - x[1 + n + k])
            corr[i] = x[1 + n + k]
        self.values[0] = x[0]


def main(duration=None):
    sets = dict(FINAL)
    if duration:
        sets["simulation.duration"] = float(duration)
    t0 = time.perf_counter()
    pid = cdpr.run(set=sets)
    t_pid = time.perf_counter() - t0
    block = IntegralLift()
    t0 = time.perf_counter()
    mine = cdpr.run(set={**sets, "control.enabled": False}, blocks=[block])
    t_mine = time.perf_counter() - t0
    print(f"{'':24} {'RMS e_z (mm)':>13} {'RMS e_roll (deg)':>17} {'RMS e_pitch (deg)':>18}")
    for name, r in (("paper's PID (III.D)", pid), ("integral lift (Python)", mine)):
        e = r.summary["errors"]
        print(f"{name:24} {1e3 * e['ez']['rms']:13.3f} {math.degrees(e['eroll']['rms']):17.5f} "
              f"{math.degrees(e['epitch']['rms']):18.5f}")
    samples = block.calls
    print(f"{samples} samples; wall time {t_pid:.2f} s with the C PID, {t_mine:.2f} s with the Python block: "
          f"{1e6 * (t_mine - t_pid) / samples:.1f} us per sample more")
    return pid, mine


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
