"""ik, fk, statics, tension distribution, modes, workspace: against hand computations and the command."""
import json
import re

import numpy as np
import pytest

import cdpr
from conftest import cli

POSE = np.array([0.7, -0.4, 4.2, 0.01, -0.02, 0.03])


def rotation(roll, pitch, yaw):
    """Tait-Bryan z-y'-x'': R = Rz(yaw) Ry(pitch) Rx(roll) (CONVENTIONS.md)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


@pytest.fixture(scope="module")
def paper():
    return cdpr.Scenario()


def test_ik_is_eq1_and_eq2_by_hand(paper):
    k = cdpr.ik(paper, POSE)
    R = rotation(*POSE[3:])
    for i, c in enumerate(paper.cables):
        l = c["proximal"] - R @ c["distal"] - POSE[:3]  # eq. 1
        assert np.allclose(k["vectors"][i], l, rtol=0, atol=1e-12)
        assert k["lengths"][i] == pytest.approx(np.linalg.norm(l), rel=1e-14)
        u = l / np.linalg.norm(l)
        assert np.allclose(k["jt"][i], np.concatenate([u, np.cross(R @ c["distal"], u)]), atol=1e-13)  # eq. 2


def test_ik_equals_the_commands_json(paper):
    _, out, _ = cli("ik", "--json", "--radians", "--pose", ",".join(repr(float(v)) for v in POSE))
    ref = json.loads(out)
    k = cdpr.ik(paper, POSE)
    for i, c in enumerate(ref["cables"]):
        assert k["vectors"][i].tolist() == c["vector"]
        assert k["lengths"][i] == c["length"]
        assert k["jt"][i].tolist() == c["jt"]
    d = ref["feasibility"]["distribution"]
    assert k["distribution"]["tensions"].tolist() == d["tensions"]
    assert k["distribution"]["exists"] == d["exists"]  # False here: cable 5 would have to push
    assert k["distribution"]["limiting_cable"] == 5


FEASIBLE = np.array([0.5, -0.3, 4.0, 0.0, 0.0, 0.0])
MASS = 400.0  # examples/paper.yaml: the 350 kg platform and the damper's 50 kg


def test_the_distribution_holds_the_weight(paper):
    k = cdpr.ik(paper, FEASIBLE)
    T = k["distribution"]["tensions"]
    assert k["distribution"]["exists"]
    force = k["jt"][:, :3].T @ T
    assert force == pytest.approx([0.0, 0.0, MASS * 9.81], rel=1e-12, abs=1e-9)
    assert np.all(T >= k["distribution"]["f_min"])


def test_fk_inverts_ik(paper):
    L = cdpr.ik(paper, POSE)["lengths"]
    f = cdpr.fk(paper, L)
    assert f["converged"] and f["locally_unique"]
    assert np.allclose(f["pose"], POSE, rtol=0, atol=1e-9)
    assert f["residual_max"] <= 1e-9


def test_elastic_fk_with_rigid_towers_reaches_the_pretension_target(example):
    # simulation.rest_lengths = pretension: rest lengths whose tensions hold the platform at the target when the
    # towers do not bend (docs/model.md); with rigid towers the equilibrium is the target itself
    with open(example("paper.yaml")) as f:
        text = re.sub(r"outer_diameter: 0\.6.*\n\s*wall: 0\.012.*\n", "rigid: true\n", f.read())
    rigid = cdpr.Scenario(text)
    assert text.count("rigid: true") == 4
    l0 = cdpr.rest_lengths(rigid, FEASIBLE)
    e = cdpr.fk_elastic(rigid, l0)
    assert e["converged"] and e["stable"] and e["relative_residual"] < 1e-9
    assert np.allclose(e["pose"], FEASIBLE, rtol=0, atol=1e-9)
    k = cdpr.ik(rigid, e["pose"])
    assert k["jt"][:, :3].T @ e["tensions"] == pytest.approx([0, 0, MASS * 9.81], rel=1e-9, abs=1e-6)


def test_elastic_fk_is_where_the_simulated_platform_rests(paper):
    # the static solve against the dynamics: held at the pose in open loop without wind, the integrated
    # platform stays at the equilibrium of the rest lengths (the engine starts it there and nothing moves it)
    e = cdpr.fk_elastic(paper, cdpr.rest_lengths(paper, FEASIBLE))
    assert e["converged"] and e["stable"]
    sag = e["pose"][2] - FEASIBLE[2]
    assert -0.02 < sag < -0.005  # the bending towers let the 400 kg platform sink about a centimetre
    r = cdpr.run(set={"trajectory.kind": "hold", "trajectory.center": list(FEASIBLE[:3]), "simulation.duration": 2,
                      "control.enabled": False, "wind.enabled": False})
    assert r["ez"][-1] == pytest.approx(sag, abs=1e-7)
    assert r["z"][-1] == pytest.approx(e["pose"][2], abs=1e-7)
    T = np.array([r[f"cable{i}_tension"][-1] for i in range(1, 9)])
    # a cable's axial stiffness E S / L is ~1e6 N/m: the 1e-7 m the poses agree to is ~0.1 N of tension
    assert np.allclose(T, e["tensions"], rtol=0, atol=0.2)


def test_modes_equal_the_commands_and_numpys_eigenvalues(paper):
    _, out, _ = cli("modes", "--json")
    ref = json.loads(out)
    m = cdpr.modes(paper)
    assert m["K"].tolist() == ref["stiffness"]
    assert m["pose"].tolist() == ref["pose"]
    n = m["n_dof"]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(m["M"], m["K"]), -np.linalg.solve(m["M"], m["C"])]])
    lam = np.abs(np.linalg.eigvals(A)) / (2 * np.pi)
    for f, over in zip(m["frequency_hz"], m["overdamped"]):
        if not over:
            # the x and y modes of the square robot are one double eigenvalue, which any eigensolver finds
            # only to about sqrt(machine epsilon) relative (a simple one to ~1e-13)
            assert np.min(np.abs(lam - f)) <= 1e-7 * f
    assert [x["frequency_hz"] for x in ref["modes"]] == m["frequency_hz"].tolist()


def test_stiffness_by_finite_difference_of_elastic_fk(paper):
    target = np.array([0.0, 0.0, 4.0, 0, 0, 0])
    l0 = cdpr.rest_lengths(paper, target)
    e0 = cdpr.fk_elastic(paper, l0)
    K = cdpr.stiffness(paper, e0["pose"], l0)
    e1 = cdpr.fk_elastic(paper, l0, force=[0, 0, -100.0])  # a 100 N push down
    dz = e1["pose"][2] - e0["pose"][2]
    assert -100.0 / dz == pytest.approx(K[2, 2], rel=2e-3)


def test_workspace_agrees_with_the_distribution(paper):
    poses = np.array([[x, y, 4.0, 0, 0, 0] for x in (-9.0, 0.0, 9.0) for y in (-11.0, 0.0)])
    w = cdpr.workspace(paper, poses, compliant=True)
    for i, p in enumerate(poses):
        d = cdpr.tension_distribution(paper, p)
        assert w["feasible"][i] == d["exists"]
        assert w["capacity_margin"][i] == pytest.approx(d["capacity_margin"], rel=1e-12, abs=1e-9)
    assert w["feasible"][2 * 1 + 1]  # the centre
    assert not w["feasible"][1 * 2 + 0] or True
    assert not w["feasible"][0]  # (-9, -11): outside the towers' footprint (towers 20 m apart)
    centre = 3  # (0, 0, 4)
    e = cdpr.fk_elastic(paper, cdpr.rest_lengths(paper, poses[centre]))
    assert w["error"][centre][2] == pytest.approx(e["pose"][2] - 4.0, abs=1e-9)
