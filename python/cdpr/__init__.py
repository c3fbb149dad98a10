"""cdpr from Python: scenarios, runs, the engine's step API with controllers written in Python, and the
analyses (inverse and forward kinematics, statics, tension distribution, workspace, modes).

A thin binding over the installed C library (libcdpr-io, through cffi in ABI mode: no compiler is needed
at import). Arrays come back as NumPy arrays; a run's time series is one (columns x rows) array filled by
the library, and `Result.timeseries` maps every column name to a view of its row (no copies).

    import cdpr
    r = cdpr.run(set={"simulation.duration": 20})
    r.timeseries["ez"].std(), r.summary["stats"]["ez"]["rms"]

Units are SI, angles in radians (poses are x, y, z, roll, pitch, yaw). docs/python.md has the whole API.
"""

import json
import math
import os
import time as _time

import numpy as np

from ._ffi import ffi, lib, LIBRARY_PATH

__all__ = ["Scenario", "Simulation", "Block", "Result", "ScenarioError", "SimulationError", "load", "run",
           "ik", "fk", "fk_elastic", "tension_distribution", "stiffness", "modes", "workspace", "rest_lengths",
           "paper_scenario", "format_double", "version", "LIBRARY_PATH"]

__version__ = ffi.string(lib.cdpr_version()).decode()


def version():
    """The library's version and the commit it was built from."""
    return __version__, ffi.string(lib.cdpr_build_commit()).decode()


class Diagnostic(tuple):
    """One problem of a scenario: (file, line, col, path, message); line and col are 0 when unknown."""

    __slots__ = ()

    def __new__(cls, file, line, col, path, message):
        return tuple.__new__(cls, (file, line, col, path, message))

    file = property(lambda s: s[0])
    line = property(lambda s: s[1])
    col = property(lambda s: s[2])
    path = property(lambda s: s[3])
    message = property(lambda s: s[4])

    def __str__(self):
        where = f"{self.file}:{self.line}:{self.col}" if self.line > 0 else self.file
        return f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"


def _parse_diagnostic(line):
    # FILE:LINE:COL: path: message, or FILE: path: message (no position); FILE may hold ':' (a path), so the
    # position is found as the first ':<digits>:<digits>: '
    import re
    m = re.match(r"^(.*?):(\d+):(\d+): (.*)$", line)
    if m:
        file, ln, col, rest = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
    else:
        file, _, rest = line.partition(": ")
        ln = col = 0
    path, sep, message = rest.partition(": ")
    if not sep or " " in path:
        path, message = "", rest
    return Diagnostic(file, ln, col, path, message)


class ScenarioError(ValueError):
    """A scenario that cannot be loaded or set up. str() is every problem, one per line, as the command
    prints them: FILE:LINE:COL: field.path: message; .diagnostics holds them as Diagnostic tuples."""

    def __init__(self, text):
        self.text = text.rstrip("\n")
        self.diagnostics = [_parse_diagnostic(l) for l in self.text.split("\n") if l]
        super().__init__(self.text)


class SimulationError(RuntimeError):
    """A run that failed numerically or was stopped by a block; .result holds the rows computed before."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


def _take_string(p):
    if p == ffi.NULL:
        return ""
    try:
        return ffi.string(p).decode()
    finally:
        lib.cdpr_ffi_free(p)


# ---- scenarios ----

def _yaml_scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if not math.isfinite(v):
            raise ValueError(f"cdpr: {v} is not a finite number")
        return repr(v)
    if v is None:
        return "null"
    if isinstance(v, str):
        return json.dumps(v)  # a double-quoted YAML scalar
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_yaml_scalar(x) for x in v) + "]"
    raise TypeError(f"cdpr: cannot write {type(v).__name__} {v!r} in a scenario")


def _is_scalar_list(v):
    return isinstance(v, (list, tuple, np.ndarray)) and all(not isinstance(x, dict) for x in v) and \
        all(not isinstance(x, (list, tuple, np.ndarray)) or _is_scalar_list(x) for x in v)


def _to_yaml(d, indent=0):
    """Block-style YAML of nested dicts and lists, one key per line, so that a problem's line names its key."""
    pad = " " * indent
    out = []
    for k, v in d.items():
        if isinstance(v, dict):
            out.append(f"{pad}{k}:")
            out.append(_to_yaml(v, indent + 2))
        elif isinstance(v, (list, tuple)) and not _is_scalar_list(v):
            out.append(f"{pad}{k}:")
            for item in v:
                if isinstance(item, dict):
                    body = _to_yaml(item, indent + 4).split("\n")
                    out.append(f"{pad}  - {body[0].lstrip()}")
                    out.extend(body[1:])
                else:
                    out.append(f"{pad}  - {_yaml_scalar(item)}")
        else:
            out.append(f"{pad}{k}: {_yaml_scalar(v)}")
    return "\n".join(l for l in out if l != "")


def _overrides(sets):
    if sets is None:
        return []
    if isinstance(sets, dict):
        return [f"{k}={v if isinstance(v, str) else _yaml_scalar(v)}" for k, v in sets.items()]
    if isinstance(sets, str):
        return [sets]
    return [str(s) for s in sets]


def _looks_like_yaml(s):
    return "\n" in s or (": " in s and not os.path.exists(s)) or s.lstrip().startswith("{")


class Scenario:
    """A loaded scenario with its robot model and trajectory.

    scenario: None (the paper's, embedded in the library), a path, YAML text, a dict (the file's structure),
    or a Scenario (taken as it is, unless set is given: then reloaded from its resolved YAML).
    set: overrides {"simulation.duration": 20, "robot.cables[2].E": 120e9} (or a list of "key=value"),
    applied in order. Raises ScenarioError with FILE:LINE:COL: field.path: message for every problem."""

    def __init__(self, scenario=None, set=None):
        sets = _overrides(set)
        file = text = name = None
        if isinstance(scenario, Scenario):
            text, name = scenario.resolved_yaml, scenario.source
        elif isinstance(scenario, dict):
            text, name = _to_yaml(scenario) + "\n", "<dict>"
        elif isinstance(scenario, os.PathLike):
            file = os.fspath(scenario)
        elif isinstance(scenario, str):
            if _looks_like_yaml(scenario):
                text, name = scenario, "<string>"
            else:
                file = scenario
        elif scenario is not None:
            raise TypeError("cdpr: a scenario is None, a path, YAML text, a dict or a Scenario")
        keep = [ffi.new("char[]", s.encode()) for s in sets]
        arr = ffi.new("char *[]", keep) if keep else ffi.NULL
        msg = ffi.new("char **")
        enc = lambda s: ffi.new("char[]", s.encode()) if s is not None else ffi.NULL
        f, t, n = enc(file), enc(text), enc(name)
        h = lib.cdpr_ffi_load(f, t, n, arr, len(keep), msg)
        if h == ffi.NULL:
            raise ScenarioError(_take_string(msg[0]))
        self._h = ffi.gc(h, lib.cdpr_ffi_scenario_free)
        self._model = lib.cdpr_ffi_model(h)
        self.source = ffi.string(lib.cdpr_ffi_source(h)).decode()
        self.n_cables = lib.cdpr_ffi_n_cables(h)
        self.n_towers = lib.cdpr_ffi_n_towers(h)
        self.duration = lib.cdpr_ffi_duration(h)
        self.cables = []
        prox, dist = ffi.new("double[3]"), ffi.new("double[3]")
        for i in range(self.n_cables):
            nm = lib.cdpr_ffi_cable_name(h, i)
            lib.cdpr_ffi_cable_anchors(h, i, prox, dist)
            self.cables.append({"index": i + 1, "name": ffi.string(nm).decode() if nm != ffi.NULL else None,
                                "role": ("other", "upper", "lower")[lib.cdpr_ffi_cable_role(h, i)],
                                "proximal": np.array(list(prox)), "distal": np.array(list(dist))})

    @property
    def resolved_yaml(self):
        """Every parameter in effect, as YAML (what resolved.yaml holds)."""
        return _take_string(lib.cdpr_ffi_resolved_yaml(self._h))

    def target(self, t):
        """The target pose at time t (s): x, y, z (m), roll, pitch, yaw (rad)."""
        out = np.empty(6)
        lib.cdpr_ffi_target(self._h, float(t), ffi.from_buffer("double[]", out))
        return out

    def run(self, blocks=(), chunk=10000):
        """Runs the scenario to its end: Result (see cdpr.run)."""
        with Simulation(self, blocks=blocks) as sim:
            return sim.run(chunk=chunk)

    def __repr__(self):
        return f"<cdpr.Scenario {self.source}: {self.n_cables} cables, {self.n_towers} towers>"


def load(scenario=None, set=None):
    """Scenario(scenario, set); a Scenario without overrides is returned as it is."""
    if isinstance(scenario, Scenario) and not set:
        return scenario
    return Scenario(scenario, set)


def paper_scenario():
    """The YAML text of the paper's scenario embedded in the library (examples/paper.yaml)."""
    return Scenario().resolved_yaml


def format_double(v, precision=10):
    """v as the CSV writer prints it ("%.*g" in the C locale, -0 as 0): the text of timeseries.csv."""
    buf = ffi.new("char[40]")
    n = lib.cdpr_format_double(buf, float(v), int(precision))
    if n < 0:
        raise ValueError("cdpr: precision must be 1..17")
    s = ffi.string(buf, n).decode()
    return "0" if s == "-0" else s


# ---- results ----

class Result:
    """A run: .timeseries (column name -> NumPy array, views of .data), .data (columns x rows), .columns,
    .summary (summary.json as a dict), .warnings (the run's warnings as dicts), .status, .message."""

    def __init__(self, columns, data, summary, warnings, status, message):
        self.columns = list(columns)
        self.data = data
        self.timeseries = {c: data[k] for k, c in enumerate(self.columns)}
        self.summary = summary
        self.warnings = warnings
        self.status = status
        self.message = message

    def __getitem__(self, name):
        return self.timeseries[name]

    @property
    def t(self):
        return self.timeseries["t"]

    def rms(self, column, t_from=None):
        """RMS of a column (over the rows at t >= t_from)."""
        x = self.timeseries[column]
        if t_from is not None:
            x = x[self.t >= t_from]
        return float(np.sqrt(np.mean(x * x)))

    def __repr__(self):
        return f"<cdpr.Result {self.status}: {self.data.shape[1]} rows x {len(self.columns)} columns>"


# ---- the engine and the caller's blocks ----

_STAGES = {"sense": 0, "estimate": 1, "filter": 2, "control": 3, "observe": 4}


class Block:
    """A block of the caller's, sampled by the engine in its loop (include/cdpr/block.h).

    Subclass and set: stage ("sense", "estimate", "filter", "control" or "observe"), closes_loop (True: its
    sample writes sim.correction and the loop runs at simulation.sample_rate), n_state (doubles in self.state,
    saved and restored with the run: keep the controller's memory there so that Simulation.save/restore
    and reset cover it), columns (names of output columns recorded from self.values at every row).
    prepare(scenario) is called before the simulation is built (size n_state and columns there), start(sim)
    once while it is built (sim.sample_period is the period; the views are usable; state is zero: set its
    initial values here), then sample(sim, t) at every sample, the first at t = 0 while the simulation is
    built when a block closes the loop. Inside sample, sim's views (sim.estimate_ez, sim.estimate_dz_b, sim.tension, ...) hold
    the values at t, and a CONTROL block writes sim.correction (m, added to each cable's rest length)."""

    stage = "control"
    closes_loop = True
    n_state = 0
    columns = ()
    state = None   # NumPy view of the n_state doubles, set when the simulation is built
    values = None  # NumPy view of the column values, likewise

    def prepare(self, scenario):
        """Called before the simulation is built: size n_state and columns for the robot here."""

    def start(self, sim):
        """Called once while the simulation is built, before the first sample."""

    def sample(self, sim, t):
        raise NotImplementedError


class _FunctionBlock(Block):
    def __init__(self, fn):
        self.fn = fn

    def sample(self, sim, t):
        self.fn(sim, t)


def _view(ptr, n, writable=False):
    if ptr == ffi.NULL:
        return None
    a = np.frombuffer(ffi.buffer(ptr, 8 * n), dtype=np.float64)
    if not writable:
        a.flags.writeable = False
    return a


class Simulation:
    """One run of a scenario, driven by the caller: step(), advance_to(t), next_row(), run(), save(),
    restore(), reset(). blocks: Block instances (or functions f(sim, t), taken as CONTROL blocks that close
    the loop) called by the engine at every sample, after the built-in blocks.

    Views (NumPy arrays into the engine's memory, valid for the simulation's life, current after every step
    and inside a block's sample): state (15: centre of mass, quaternion w x y z, velocity, angular velocity,
    damper), tension, length, rest_length, correction (writable), tower_tip (towers x 3), estimate_dz_b,
    dz_b, readings_tension, readings_rise, readings_rpy; scalars estimate_ez, ez, estimate_valid."""

    def __init__(self, scenario=None, set=None, blocks=()):
        self.scenario = load(scenario, set)
        if callable(blocks) or isinstance(blocks, Block):
            blocks = [blocks]
        self.blocks = [b if isinstance(b, Block) else _FunctionBlock(b) for b in blocks]
        spec, names = [], []
        for b in self.blocks:
            b.prepare(self.scenario)
            if b.stage not in _STAGES:
                raise ValueError(f"cdpr: block stage {b.stage!r}: one of {', '.join(_STAGES)}")
            spec += [_STAGES[b.stage], 1 if b.closes_loop else 0, int(b.n_state), len(b.columns)]
            names += list(b.columns)
        self._error = None
        self._sim = None
        self._cb = ffi.callback("int(void *, int, int, double, cdpr_sim *, double *, double *)", self._block_call,
                                onerror=self._on_error)
        keep = [ffi.new("char[]", s.encode()) for s in names]
        msg = ffi.new("char **")
        h = lib.cdpr_ffi_sim_create(self.scenario._h, len(self.blocks), ffi.new("int[]", spec) if spec else ffi.NULL,
                                    ffi.new("char *[]", keep) if keep else ffi.NULL,
                                    self._cb if self.blocks else ffi.NULL, ffi.NULL, msg)
        if h == ffi.NULL:
            text = _take_string(msg[0])
            self._raise_pending()  # a block's start raised: that is the cause
            raise ScenarioError(text)
        self._h = h
        if self._sim is None:
            self._bind(lib.cdpr_ffi_sim_engine(h))
        self.columns = [ffi.string(lib.cdpr_ffi_sim_column(h, k)).decode()
                        for k in range(lib.cdpr_ffi_sim_n_columns(h))]
        self.n_rows = lib.cdpr_sim_row_count(self._sim)
        self._pose = ffi.new("double[6]")
        self._state_size = lib.cdpr_sim_state_size(self._sim)
        self._raise_pending()

    @property
    def _eng(self):
        if self._sim is None:
            raise ValueError("cdpr: the simulation is closed")
        return self._sim

    def _bind(self, engine):
        """The views of the engine's memory: made at the first call of a block (its start, while the engine is
        built) or after the build."""
        self._sim = engine
        n = ffi.new("int *")

        def v(name, writable=False):
            p = lib.cdpr_ffi_view(engine, name.encode(), n)
            return _view(p, n[0], writable)
        self.duration = lib.cdpr_sim_duration(engine)
        self.sample_period = lib.cdpr_sim_sample_period(engine)
        self.state = v("state")
        self.tension = v("tension")
        self.length = v("length")
        self.length_rate = v("length_rate")
        self.rest_length = v("rest_length")
        self.correction = v("correction", writable=True)
        self.tower_tip = v("tower_tip").reshape(-1, 3)
        self.dz_b = v("dz_b")
        self.estimate_dz_b = v("estimate.dz_b")
        self.estimate_lstar = v("estimate.lstar")
        self.readings_tension = v("readings.tension")
        self.readings_rise = v("readings.rise")
        self.readings_rpy = v("readings.rpy")
        self._ez = v("ez")
        self._est_ez = v("estimate.ez")
        self._est_valid = lib.cdpr_ffi_int_view(engine, b"estimate.valid")
        self._has_est = lib.cdpr_ffi_int_view(engine, b"has_estimate")

    # the engine calls this for each of the caller's blocks: at its start, then at each sample
    def _block_call(self, user, k, event, t, engine, state, values):
        b = self.blocks[k]
        if event == 0:
            if self._sim is None:
                self._bind(engine)
            b.state = _view(state, int(b.n_state), writable=True)
            b.values = _view(values, len(b.columns), writable=True)
            b.start(self)
        else:
            b.sample(self, t)
        return 0

    def _on_error(self, exc_type, exc, tb):
        if self._error is None:
            self._error = exc.with_traceback(tb) if exc is not None else exc_type()
        return 1

    def _raise_pending(self):
        if self._error is not None:
            e, self._error = self._error, None
            raise e

    _VIEWS = ("state", "tension", "length", "length_rate", "rest_length", "correction", "tower_tip", "dz_b",
              "estimate_dz_b", "estimate_lstar", "readings_tension", "readings_rise", "readings_rpy", "_ez", "_est_ez")

    def close(self):
        """Frees the engine (also done when the object is collected). The views become copies of their last
        values, so nothing reads freed memory."""
        if getattr(self, "_h", None) is not None:
            for name in self._VIEWS:
                if getattr(self, name, None) is not None:
                    setattr(self, name, getattr(self, name).copy())
            for b in self.blocks:
                if b.state is not None:
                    b.state, b.values = b.state.copy(), b.values.copy()
            self._est_valid = ffi.new("int *", self._est_valid[0])
            self._has_est = ffi.new("int *", self._has_est[0])
            lib.cdpr_ffi_sim_free(self._h)
            self._h = None
            self._sim = None

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _live(self):
        if self._h is None:
            raise ValueError("cdpr: the simulation is closed")
        return self._h

    # ---- scalars ----
    @property
    def t(self):
        """Simulated time now (s)."""
        return lib.cdpr_sim_time(self._eng)

    @property
    def pose(self):
        """Pose of the platform origin now: x, y, z (m), roll, pitch, yaw (rad)."""
        lib.cdpr_ffi_sim_pose(self._live(), self._pose)
        return np.frombuffer(ffi.buffer(self._pose), dtype=np.float64).copy()

    @property
    def estimate_ez(self):
        """The estimator's vertical error (m) at the last sample (eq. 8-15)."""
        return float(self._est_ez[0])

    @property
    def ez(self):
        """The vertical error the controllers act on (after the filter block), m."""
        return float(self._ez[0])

    @property
    def estimate_valid(self):
        """True when there is an estimate and no invalidating flag is set."""
        return bool(self._has_est[0]) and bool(self._est_valid[0])

    @property
    def stats(self):
        """The engine's counters."""
        out = ffi.new("double[8]")
        lib.cdpr_ffi_sim_stats(self._live(), out)
        keys = ("t", "steps", "rhs_evals", "error_test_fails", "resets", "samples", "tower_failures",
                "init_residual")
        return {k: (out[i] if k in ("t", "init_residual") else int(out[i])) for i, k in enumerate(keys)}

    @property
    def warnings(self):
        """The run's warnings so far: code, cable, tower (1-based, 0 none), first_t, last_t, count, duration (s),
        extreme, message (docs/summary.md#warnings)."""
        out = []
        for k in range(lib.cdpr_sim_warning_count(self._eng)):
            w = lib.cdpr_sim_warning(self._eng, k)
            out.append({"code": ffi.string(w.code).decode(), "cable": w.cable, "tower": w.tower,
                        "first_t": w.first_t, "last_t": w.last_t, "count": w.count, "duration": w.duration,
                        "extreme": w.extreme,
                        "message": ffi.string(w.message).decode()})
        return out

    # ---- driving ----
    def _check(self, st, what):
        self._raise_pending()
        if st == 0:
            return True
        if st == -8:  # CDPR_ERR_RANGE: the end of the run (or a time out of range)
            return False
        raise SimulationError(f"{what}: {ffi.string(lib.cdpr_sim_error(self._eng)).decode()}")

    def step(self):
        """Advances one sample period. False at the end of the run."""
        return self._check(lib.cdpr_sim_step(self._eng), "step")

    def advance_to(self, t):
        """Advances to time t (s), sampling on the way. False when t is out of range."""
        return self._check(lib.cdpr_sim_advance_to(self._eng, float(t)), "advance_to")

    def set_state(self, y):
        """Replaces the plant's state (15 values) at the current time, e.g. a push; restarts the integrator."""
        y = np.ascontiguousarray(y, dtype=np.float64)
        if y.shape != (15,):
            raise ValueError("cdpr: a state has 15 entries")
        if lib.cdpr_sim_set_state(self._eng, ffi.from_buffer("double[]", y)) != 0:
            raise ValueError("cdpr: the state has a value that is not finite")

    def save(self):
        """The run state (plant, every block's state including the caller's n_state doubles, random streams,
        integrator, warnings) as bytes."""
        buf = bytearray(self._state_size)
        if lib.cdpr_sim_save(self._eng, ffi.from_buffer(buf), len(buf)) != 0:
            raise SimulationError("save failed")
        return bytes(buf)

    def restore(self, saved):
        """Returns to a state from save(); continuing then gives the bytes the saved run gave. The summary
        statistics start again (summary() and run() cover the rows after it)."""
        if lib.cdpr_ffi_sim_restore(self._live(), ffi.from_buffer(saved), len(saved)) != 0:
            raise ValueError("cdpr: not a state saved from this simulation")

    def reset(self):
        """Back to the start (right after the sample at t = 0), without rebuilding; the statistics start again.
        The caller's blocks' state arrays return with the engine's (their other attributes do not)."""
        if lib.cdpr_ffi_sim_reset(self._live()) != 0:
            raise SimulationError("reset failed")

    def next_row(self):
        """The next output row as an array (len(columns)), or None at the end."""
        row = np.empty(len(self.columns))
        n = lib.cdpr_ffi_sim_rows(self._live(), ffi.from_buffer("double[]", row), 1, 0, 1)
        self._raise_pending()
        self._check_status()
        return row if n == 1 else None

    def _check_status(self, result=None):
        if lib.cdpr_ffi_sim_status(self._live()) < 0:
            raise SimulationError(ffi.string(lib.cdpr_ffi_sim_message(self._live())).decode(), result)

    def summary(self):
        """summary.json of the rows computed so far, as a dict."""
        return json.loads(_take_string(lib.cdpr_ffi_sim_summary_json(self._live())))

    def run(self, chunk=10000):
        """Computes every remaining row: Result. The library writes the rows into one (columns x rows)
        array; between chunks of rows Python may be interrupted (Ctrl-C leaves a Result with status
        "interrupted" in the KeyboardInterrupt's .result)."""
        nc, total = len(self.columns), self.n_rows
        data = np.empty((nc, total))
        ptr = ffi.from_buffer("double[]", data)
        done = 0
        try:
            while done < total:
                n = lib.cdpr_ffi_sim_rows(self._live(), ptr, total, done, min(chunk, total - done))
                done += n
                if self._error is not None or lib.cdpr_ffi_sim_status(self._live()) != 0:
                    break
            if done == total:  # the rows are all there; one more call sees the end
                lib.cdpr_ffi_sim_rows(self._live(), ffi.NULL, 0, 0, 1)
        except KeyboardInterrupt as e:
            e.result = self._result(data, done)
            raise
        result = self._result(data, done)
        if self._error is not None:
            err, self._error = self._error, None
            raise SimulationError(f"a block raised {type(err).__name__}: {err}", result) from err
        self._check_status(result)
        return result

    def _result(self, data, n):
        s = self.summary()
        return Result(self.columns, data[:, :n], s, self.warnings, s.get("status"), s.get("message", ""))


def run(scenario=None, set=None, blocks=()):
    """Runs a scenario (None: the paper's embedded scenario; a path, YAML text, a dict or a Scenario) with
    overrides set={"key": value}: a Result with .timeseries (every CSV column name -> NumPy array, the values
    `cdpr run` writes, unrounded), .summary (summary.json as a dict) and .warnings. blocks: the caller's
    blocks (see Block), e.g. a controller in Python. Raises ScenarioError for bad input and SimulationError
    (with .result) for a run that fails."""
    return Simulation(scenario, set, blocks).run()


# ---- analyses ----

def _pose(p):
    p = np.asarray(p, dtype=np.float64).reshape(-1)
    if p.shape != (6,):
        raise ValueError("cdpr: a pose is x, y, z (m), roll, pitch, yaw (rad)")
    return ffi.new("cdpr_pose *", {"p": {"x": p[0], "y": p[1], "z": p[2]}, "rpy": list(p[3:])})[0]


def _pose_array(c):
    return np.array([c.p.x, c.p.y, c.p.z, c.rpy[0], c.rpy[1], c.rpy[2]])


def _per_cable(sc, values, what):
    v = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
    if v.shape != (sc.n_cables,):
        raise ValueError(f"cdpr: {what}: one value per cable ({sc.n_cables})")
    return v


def _buf(a):
    return ffi.from_buffer("double[]", a)


def rest_lengths(scenario, pose):
    """The open-loop rest lengths (m) for a target pose by the scenario's rule (simulation.rest_lengths)."""
    sc = load(scenario)
    l0 = np.empty(sc.n_cables)
    p = np.ascontiguousarray(pose, dtype=np.float64)
    if lib.cdpr_ffi_rest_lengths(sc._h, _buf(p), _buf(l0)) != 0:
        raise ValueError("cdpr: the cables cannot hold the platform at this pose")
    return l0


_TD_STATUS = ("ok", "method-failed", "infeasible", "undecided", "not-applicable")


def _distribution(sc, method, f_min=None, f_max=None, reference=None):
    d = lib.cdpr_default_distribution_def()
    m = ffi.new("int *")
    if lib.cdpr_td_method_from_name(method.encode(), m) != 0:
        raise ValueError(f"cdpr: unknown tension distribution method {method!r} (closed-form, "
                         "improved-closed-form, min-norm, closest, barycentre)")
    d.method = m[0]
    keep = []
    for field, v in (("f_min", f_min), ("f_max", f_max), ("reference", reference)):
        if v is not None:
            a = _per_cable(sc, v, field)
            keep.append(a)
            setattr(d, field, _buf(a))
    out = ffi.new("cdpr_distribution **")
    err = ffi.new("char[512]")
    if lib.cdpr_distribution_create(sc._model, ffi.new("cdpr_distribution_def *", d), out, err, 512) != 0:
        raise ValueError("cdpr: " + ffi.string(err).decode())
    return ffi.gc(out[0], lib.cdpr_distribution_destroy)


def tension_distribution(scenario, pose, method="improved-closed-form", wrench=None, f_min=None, f_max=None,
                         reference=None):
    """Tensions (N) within the cables' bounds holding the platform's weight plus wrench (N, N*m about the
    platform origin, world) at pose with rigid towers (include/cdpr/distribution.h): dict with tensions,
    status, exists, rank, residual, min_margin, limiting_cable (1-based, 0 none), limiting_bound,
    capacity_margin, f_min, f_max; sagging cables pull along their catenaries' end tangents (sag_iterations
    solves on the linearised pulls, sag_settled)."""
    sc = load(scenario)
    d = _distribution(sc, method, f_min, f_max, reference)
    p = _pose(pose)
    w = np.empty(6)
    lib.cdpr_gravity_wrench(sc._model, p, _buf(w))
    if wrench is not None:
        w = w + np.asarray(wrench, dtype=np.float64)
    w = np.ascontiguousarray(w)
    T = np.empty(sc.n_cables)
    r = ffi.new("cdpr_td_result *")
    lib.cdpr_distribution_solve(d, p, _buf(w), 1, _buf(T), r)
    lo, hi = ffi.new("double *"), ffi.new("double *")
    bounds = []
    for i in range(sc.n_cables):
        lib.cdpr_distribution_bounds(d, i, lo, hi)
        bounds.append((lo[0], hi[0]))
    return {"tensions": T, "status": _TD_STATUS[r.status], "exists": bool(r.exists), "rank": r.rank,
            "residual": r.residual, "min_margin": r.min_margin, "limiting_cable": r.limiting_cable + 1,
            "limiting_bound": r.limiting_bound, "capacity_margin": r.capacity_margin, "iterations": r.iterations,
            "sag_iterations": r.sag_iterations, "sag_settled": bool(r.sag_settled),
            "f_min": np.array([b[0] for b in bounds]), "f_max": np.array([b[1] for b in bounds]),
            "method": method}


def ik(scenario, pose, method="improved-closed-form"):
    """Inverse kinematics at a pose (x, y, z m; roll, pitch, yaw rad): dict with vectors (cables x 3, eq. 1:
    l_i = a_i - R b_i - r), lengths |l_i|, jt (cables x 6: the columns of the structure matrix J^T of eq. 2,
    force then moment about the platform origin) and distribution (tension_distribution at the pose)."""
    sc = load(scenario)
    p = _pose(pose)
    n = sc.n_cables
    l = ffi.new("cdpr_vec3[]", n)
    length = np.empty(n)
    jt = np.empty((n, 6))
    lib.cdpr_cable_vectors(sc._model, p, l, _buf(length))
    lib.cdpr_structure_matrix(sc._model, p, _buf(jt))
    vectors = np.frombuffer(ffi.buffer(l), dtype=np.float64).reshape(n, 3).copy()
    return {"pose": _pose_array(p), "vectors": vectors, "lengths": length, "jt": jt,
            "distribution": tension_distribution(sc, pose, method)}


def fk(scenario, lengths, guess=None, search_others=False):
    """Rigid forward kinematics (include/cdpr/fk.h): the pose whose geometric cable lengths are lengths (m).
    dict with pose, converged, residual_rms, residual_max, iterations, rank, sigma_min, sigma_max,
    locally_unique, other_solutions, other (a pose; pose is the one nearer the guess or estimate), ambiguous (the
    start about as near both), box_lo, box_hi, estimate."""
    sc = load(scenario)
    L = _per_cable(sc, lengths, "lengths")
    r = ffi.new("cdpr_fk_result *")
    g = ffi.new("cdpr_pose *", _pose(guess)) if guess is not None else ffi.NULL
    st = lib.cdpr_fk_rigid(sc._model, _buf(L), g, 1 if search_others else 0, r)
    if st == -1:
        raise ValueError("cdpr: fk needs at least 6 cables and positive, finite lengths")
    return {"pose": _pose_array(r.pose), "estimate": _pose_array(r.estimate), "converged": bool(r.converged),
            "residual_rms": r.residual_rms, "residual_max": r.residual_max, "iterations": r.iterations,
            "rank": r.rank, "sigma_min": r.sigma_min, "sigma_max": r.sigma_max,
            "locally_unique": bool(r.locally_unique), "other_solutions": r.other_solutions,
            "other": _pose_array(r.other) if r.other_solutions > 0 else None, "ambiguous": bool(r.ambiguous),
            "box_lo": np.array([r.box_lo.x, r.box_lo.y, r.box_lo.z]),
            "box_hi": np.array([r.box_hi.x, r.box_hi.y, r.box_hi.z])}


class _Work:
    def __init__(self, sc):
        self.p = ffi.gc(lib.cdpr_plant_work_create(sc._model), lib.cdpr_plant_work_destroy)


def _vec3(v):
    v = [0.0, 0.0, 0.0] if v is None else [float(x) for x in v]
    return ffi.new("cdpr_vec3 *", {"x": v[0], "y": v[1], "z": v[2]})[0]


def fk_elastic(scenario, rest_lengths, force=None, moment=None, guess=None):
    """Elasto-static forward kinematics: the pose at which the platform rests under gravity and an external
    force (N) and moment (N*m about the centre of mass, world) for rest lengths (m), with elastic cables and
    bending towers solved together. dict with pose, tensions, relative_residual, stable,
    min_stiffness_eigenvalue, converged."""
    sc = load(scenario)
    L = _per_cable(sc, rest_lengths, "rest_lengths")
    w = _Work(sc)
    T = np.empty(sc.n_cables)
    r = ffi.new("cdpr_fk_elastic_result *")
    g = ffi.new("cdpr_pose *", _pose(guess)) if guess is not None else ffi.NULL
    st = lib.cdpr_fk_elastic(sc._model, w.p, _buf(L), _vec3(force), _vec3(moment), g, _buf(T), r)
    if st == -1:
        raise ValueError("cdpr: rest lengths must be positive and finite")
    return {"pose": _pose_array(r.pose), "estimate": _pose_array(r.estimate), "tensions": T,
            "relative_residual": r.relative_residual, "stable": bool(r.stable),
            "min_stiffness_eigenvalue": r.min_stiffness_eigenvalue, "converged": st == 0}


def stiffness(scenario, pose, rest_lengths=None):
    """The 6 x 6 static stiffness at pose (include/cdpr/statics.h): K[i, j] = -d wrench_i / d x_j, x the
    centre-of-mass displacement (world) and a small rotation vector; rest lengths default to the scenario's
    rule for the pose (a pose that is not an equilibrium of them still has a stiffness)."""
    sc = load(scenario)
    L = _per_cable(sc, rest_lengths if rest_lengths is not None else globals()["rest_lengths"](sc, pose),
                   "rest_lengths")
    K = np.empty((6, 6))
    if lib.cdpr_static_stiffness(sc._model, _Work(sc).p, _buf(L), _pose(pose), _buf(K)) != 0:
        raise ValueError("cdpr: the stiffness is not finite at this pose")
    return K


def modes(scenario, pose=None, rest_lengths=None, damper=True, solve_equilibrium=True):
    """The plant linearised at its static equilibrium near pose (default: the trajectory's start) under rest
    lengths (default: the scenario's rule for the pose), as `cdpr modes` (include/cdpr/modes.h): dict with
    pose (the equilibrium), relative_residual, K, C, M (n_dof x n_dof), K_asymmetry, stable, coordinates and,
    by ascending frequency, frequency_hz, damped_frequency_hz, damping_ratio, lam (complex eigenvalues),
    shape and energy (modes x n_dof), dominant (coordinate names), rigid_body, overdamped."""
    sc = load(scenario)
    if pose is None:
        pose = sc.target(0.0)
    L = _per_cable(sc, rest_lengths if rest_lengths is not None else globals()["rest_lengths"](sc, pose),
                   "rest_lengths")
    d = lib.cdpr_default_linearise_def()
    d.solve_equilibrium = 1 if solve_equilibrium else 0
    d.with_damper = 1 if damper else 0
    lin = ffi.new("cdpr_linearisation *")
    st = lib.cdpr_linearise(sc._model, _Work(sc).p, _buf(L), _pose(pose), ffi.new("cdpr_linearise_def *", d), lin)
    if st != 0:
        raise SimulationError(f"modes: {ffi.string(lib.cdpr_status_string(st)).decode()}")
    n, nm = lin.n_dof, lin.n_modes
    mat = lambda A: np.array(list(A)[: n * n]).reshape(n, n)
    ms = [lin.modes[k] for k in range(nm)]
    return {"pose": _pose_array(lin.pose), "relative_residual": lin.relative_residual, "n_dof": n,
            "K": mat(lin.K), "C": mat(lin.C), "M": mat(lin.M), "K_asymmetry": lin.K_asymmetry,
            "stable": bool(lin.stable),
            "coordinates": [ffi.string(lib.cdpr_mode_coordinate_name(k)).decode() for k in range(n)],
            "frequency_hz": np.array([m.frequency_hz for m in ms]),
            "damped_frequency_hz": np.array([m.damped_frequency_hz for m in ms]),
            "damping_ratio": np.array([m.damping_ratio for m in ms]),
            "lam": np.array([complex(m.lambda_re, m.lambda_im) for m in ms]),
            "shape": np.array([list(m.shape)[:n] for m in ms]),
            "energy": np.array([list(m.energy)[:n] for m in ms]),
            "dominant": [ffi.string(lib.cdpr_mode_coordinate_name(m.dominant)).decode() for m in ms],
            "rigid_body": np.array([bool(m.rigid_body) for m in ms]),
            "overdamped": np.array([bool(m.overdamped) for m in ms])}


_WS_FIELDS = ("capacity_margin", "tension_margin", "compliant_margin", "tower_deflection", "lower_tension",
              "sensitivity", "estimator_error", "cable_cable", "cable_platform")


def workspace(scenario, poses, compliant=False, estimator=False, interference=False, method="improved-closed-form",
              wrench=None, threads=0):
    """Evaluates target poses (N x 6) as `cdpr workspace` does (include/cdpr/workspace.h): the rigid class
    (wrench-feasible with rigid towers, capacity and tension margins) and optionally the compliant class
    (the open-loop rest lengths by the scenario's rule, the equilibrium with bending towers: error, tensions),
    the estimator's class and the interference class. dict of arrays, one entry per pose: feasible,
    compliant, estimator, clear (booleans; False where not evaluated), flags, capacity_margin, tension_margin,
    limiting_cable (1-based), error (N x 6), compliant_margin, tower_deflection, lower_tension, sensitivity,
    estimator_error, cable_cable, cable_platform, contacts, sag_settled, sag_iterations, sag_unsettled (the rigid
    class with sagging cables: whether its iteration on the linearised pulls settled; an unsettled pose is not
    feasible), sag_chords (the interference class: sagging cables taken along their chords for want of a shape)."""
    sc = load(scenario)
    P = np.ascontiguousarray(poses, dtype=np.float64).reshape(-1, 6)
    d = lib.cdpr_default_workspace_def()
    m = ffi.new("int *")
    if lib.cdpr_td_method_from_name(method.encode(), m) != 0:
        raise ValueError(f"cdpr: unknown tension distribution method {method!r}")
    d.distribution.method = m[0]
    if wrench is not None:
        for k in range(6):
            d.ext_wrench[k] = float(wrench[k])
    if compliant or estimator:
        d.rest_lengths = ffi.cast("cdpr_rest_length_fn", ffi.addressof(lib, "cdpr_ffi_rest_length_rule"))
        d.rest_user = ffi.cast("void *", sc._h)
    d.estimator = 1 if estimator else 0
    d.interference = 1 if interference else 0
    d.threads = int(threads)
    out = ffi.new("cdpr_workspace **")
    err = ffi.new("char[512]")
    if lib.cdpr_workspace_create(sc._model, ffi.new("cdpr_workspace_def *", d), out, err, 512) != 0:
        raise ValueError("cdpr: " + ffi.string(err).decode())
    ws = ffi.gc(out[0], lib.cdpr_workspace_destroy)
    n = len(P)
    targets = ffi.cast("cdpr_pose *", _buf(P))  # cdpr_pose is six doubles (checked at import)
    pts = ffi.new("cdpr_ws_point[]", n)
    lib.cdpr_workspace_eval(ws, targets, n, pts)
    res = {"note": ffi.string(lib.cdpr_workspace_estimator_note(ws)).decode(), "poses": P}
    flags = np.array([pts[i].flags for i in range(n)], dtype=np.uint32)
    res["flags"] = flags
    res["feasible"] = (flags & 1) != 0
    res["compliant"] = (flags & 2) != 0
    res["estimator"] = (flags & 4) != 0
    res["clear"] = (flags & 8) != 0
    for f in _WS_FIELDS:
        res[f] = np.array([getattr(pts[i], f) for i in range(n)])
    res["limiting_cable"] = np.array([pts[i].limiting_cable + 1 for i in range(n)])
    res["contacts"] = np.array([pts[i].contacts for i in range(n)])
    res["sag_unsettled"] = (flags & 16) != 0
    res["sag_settled"] = np.array([bool(pts[i].sag_settled) for i in range(n)])
    res["sag_iterations"] = np.array([pts[i].sag_iterations for i in range(n)])
    res["sag_chords"] = np.array([pts[i].sag_chords for i in range(n)])
    res["error"] = np.array([list(pts[i].error) for i in range(n)]).reshape(n, 6)
    return res
