#!/usr/bin/env python3
"""Controllers written in Python, in the engine's loop at every 1 kHz sample, against the paper's PID.

IntegralLift is the algorithm of examples/embed/custom_controller.c, line for line (the tests check that it
gives the C program's digits): it reads the built-in estimator's output (the vertical error ez of eq. 8-15
and each upper anchor's height error dz_b of eq. 16-17, unfiltered) and drives the upper cables by pure
integral action with a speed limit, then a first-order winch lag:
    lift_{k+1}   = lift_k   - ki   dt ez_k                      (all upper cables together)
    tilt_i,{k+1} = tilt_i,k - ki_t dt (dz_b,i - mean dz_b)       (each upper cable, zero mean)
    command_i    = -(lift + tilt_i),  each integrator step limited to v_max dt,
    correction_i += (1 - exp(-dt/tau)) (command_i - correction_i).
Its memory lives in the block's state array, so that Simulation.save/restore and reset include it, and it
records its common lift as a column.

FeedforwardLift adds what the paper's PID does not have: the model. Before the run it asks the library's
elasto-static forward kinematics (cdpr.fk_elastic: elastic cables and bending towers solved together) how
much the upper cables must be reeled in, along the trajectory, for the platform to rest on its target; it
applies that lift from the first sample (eased in over 0.5 s, so as not to ring the 4 Hz vertical mode) and
leaves the estimator's integral only the rest, with a gain ten times lower.

main() runs the paper's final configuration (section IV: wind pulsations, the two-channel filters, the
torsional damper, noisy sensors) with the paper's two PID processes (III.D), then with them switched off
(control.enabled = false) and a Python block in their place, and prints the RMS errors (the paper's table
metric, over the whole run) and the CPU time per sample the Python block costs.

Usage: custom_controller.py [DURATION_S] [integral|feedforward]   (default: the whole 265 s run, feedforward)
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
        extra = self.extra_lift(t)
        lift = x[0] if extra == 0.0 else x[0] + extra
        for k, i in enumerate(self.upper):
            x[1 + n + k] += self.follow * (-(lift + x[1 + k]) - x[1 + n + k])
            corr[i] = x[1 + n + k]
        self.values[0] = x[0]

    def extra_lift(self, t):
        """m of common lift beyond the integral's (none here)."""
        return 0.0


class FeedforwardLift(IntegralLift):
    """IntegralLift with a feedforward lift from the model (cdpr.fk_elastic) along the trajectory."""

    columns = ("lift", "feedforward")

    def __init__(self, ki=0.05, ki_t=1.0, v_max=0.01, tau=0.05, ease=0.5, table_step=5.0):
        super().__init__(ki, ki_t, v_max, tau)
        self.ease, self.table_step = ease, table_step

    def prepare(self, scenario):
        super().prepare(scenario)
        n = max(2, int(math.ceil(scenario.duration / self.table_step)) + 1)
        self.times = [scenario.duration * k / (n - 1) for k in range(n)]
        self.lifts = [self.static_lift(scenario, t) for t in self.times]

    def static_lift(self, scenario, t):
        """m of reel-in of every upper cable that puts the static equilibrium at the target's height (secant)."""
        target = scenario.target(t)
        l0 = cdpr.rest_lengths(scenario, target)

        def height_error(u):
            l = l0.copy()
            l[self.upper] -= u
            return cdpr.fk_elastic(scenario, l)["pose"][2] - target[2]
        u0, f0 = 0.0, height_error(0.0)
        u1 = -f0
        f1 = height_error(u1)
        for _ in range(3):
            if f1 == f0:
                break
            u0, f0, u1 = u1, f1, u1 - f1 * (u1 - u0) / (f1 - f0)
            f1 = height_error(u1)
        return u1

    def extra_lift(self, t):
        """The static lift at t, interpolated in the table, eased in from zero over the first `ease` seconds."""
        k = min(int(t / self.times[-1] * (len(self.times) - 1)), len(self.times) - 2)
        a = (t - self.times[k]) / (self.times[k + 1] - self.times[k])
        ff = self.lifts[k] + a * (self.lifts[k + 1] - self.lifts[k])
        ff *= 0.5 - 0.5 * math.cos(math.pi * t / self.ease) if t < self.ease else 1.0
        self.values[1] = ff
        return ff


def main(duration=None, kind="feedforward"):
    sets = dict(FINAL)
    if duration:
        sets["simulation.duration"] = float(duration)
    t0 = time.process_time()
    pid = cdpr.run(set=sets)
    t_pid = time.process_time() - t0
    block = FeedforwardLift() if kind == "feedforward" else IntegralLift()
    mine_sets = {**sets, "control.enabled": False}
    t0 = time.process_time()
    mine = cdpr.run(set=mine_sets, blocks=[block])
    t_mine = time.process_time() - t0
    name = f"{type(block).__name__} (Python)"
    print(f"{'':26} {'RMS e_z (mm)':>13} {'after 10 s':>11} {'RMS e_roll (deg)':>17} {'RMS e_pitch (deg)':>18}")
    for label, r in (("paper's PID (III.D)", pid), (name, mine)):
        e = r.summary["errors"]
        print(f"{label:26} {1e3 * e['ez']['rms']:13.3f} {1e3 * r.rms('ez', 10.0):11.3f} "
              f"{math.degrees(e['eroll']['rms']):17.5f} {math.degrees(e['epitch']['rms']):18.5f}")
    samples = block.calls
    print(f"{samples} samples; CPU {t_pid:.2f} s with the C PID, {t_mine:.2f} s with the Python block "
          f"(its feedforward table included): {1e6 * (t_mine - t_pid) / samples:.1f} us per sample more")
    return pid, mine


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] != "-" else None,
         sys.argv[2] if len(sys.argv) > 2 else "feedforward")
