"""kinema.PoseGraph.certify() and optimize(init="certified") (python/kinema/pgo.py over
kinema::pgo::certify_pose_graph, docs/certified-pose-graph.md): the same certificate as
`kinema pgo --certify --json` on the same file, the global optimum of noise-free graphs, SE-Sync's
reference optimum on a shared graph, and bad input as ValueError with the C++ message."""

from __future__ import annotations

import json
import subprocess
import threading

import numpy as np
import pytest
from kinema import SE2, SE3, PoseGraph, _cli, pgo
from kinema.pgo import CertifyResult, StaircaseLevel
from support import sphere_measurements

try:
    PROGRAM = _cli.program()
except FileNotFoundError:  # a build without Ceres
    PROGRAM = None

HAS_CERTIFY = pgo.available and bool(getattr(pgo._kinema_pgo, "has_certify", False))
needs_certify = pytest.mark.skipif(not HAS_CERTIFY, reason="kinema was built without Ceres or Spectra")
needs_program = pytest.mark.skipif(PROGRAM is None, reason="kinema/bin/kinema was not built (no Ceres)")

# SE-Sync's reference implementation (commit 9b631b6), certified optimal values f* of its objective
# on the shared graphs (docs/certified-pose-graph.md).
SESYNC_OPTIMUM = {"smallGrid3D": 1025.3980207479665, "intel": 52.348227592832792}


def loop_2d():
    """A 2-D square with a diagonal, noise-free, and its truth."""
    truth = SE2.from_xytheta([[0, 0, 0], [1, 0, np.pi / 2], [1, 1, np.pi], [0, 1, -np.pi / 2]])
    i, j = np.array([0, 1, 2, 3, 0]), np.array([1, 2, 3, 0, 2])
    return truth, i, j, truth[i].inv() * truth[j]


def sphere_graph(seed=11):
    """A small noisy 3-D sphere (support.sphere_measurements) with anisotropic translation
    information, as a PoseGraph whose initial poses are the truth perturbed."""
    rng = np.random.default_rng(seed)
    truth, i, j, z, info = sphere_measurements(rng=rng, translation_weights=(1, 2, 1))
    g = PoseGraph()
    g.add_poses(np.arange(len(truth)), truth * SE3.exp(0.05 * rng.standard_normal((len(truth), 6))))
    g.add_between(i, j, z, info)
    return truth, g


def chordal_cost(g: PoseGraph, poses: SE3 | SE2) -> float:
    """SE-Sync's objective Σ κ‖R_j − R_i R̃‖²_F + τ‖t_j − t_i − R_i t̃‖² (κ, τ as SE-Sync derives
    them from the information blocks), written here in NumPy as an independent check."""
    d = g.dimension
    assert d is not None
    a = np.concatenate(g._from)
    b = np.concatenate(g._to)
    z = np.concatenate(g._z)
    info = np.concatenate(g._info)
    index = {v: k for k, v in enumerate(g.ids.tolist())}
    ia, ib = np.array([index[v] for v in a.tolist()]), np.array([index[v] for v in b.tolist()])
    Z = SE3.from_parameters(z) if d == 3 else SE2.from_xytheta(z)
    Rz, tz = Z.rotation.as_matrix(), Z.translation
    R, t = poses.rotation.as_matrix(), poses.translation
    cov_t = np.linalg.inv(info[:, :d, :d])
    tau = d / np.trace(cov_t, axis1=1, axis2=2)
    if d == 3:
        kappa = 3 / (2 * np.trace(np.linalg.inv(info[:, 3:, 3:]), axis1=1, axis2=2))
    else:
        kappa = info[:, 2, 2]
    rot = R[ib] - R[ia] @ Rz
    tra = t[ib] - t[ia] - np.einsum("kij,kj->ki", R[ia], tz)
    return float(np.sum(kappa * np.sum(rot**2, axis=(1, 2))) + np.sum(tau * np.sum(tra**2, axis=1)))


def test_public_names():
    assert {"CertifyResult", "StaircaseLevel"} <= set(pgo.__all__)


@needs_certify
def test_noise_free_graph_is_certified_at_zero_cost_and_is_the_truth():
    truth, i, j, z = loop_2d()
    g = PoseGraph()  # a graph of edges only: the staircase needs no start
    g.add_between(i, j, z, np.diag([100.0, 50.0, 400.0]))
    c = g.certify()
    assert isinstance(c, CertifyResult) and c.certified and c.rank == 2
    assert len(c.levels) == 1 and isinstance(c.levels[0], StaircaseLevel) and c.levels[0].certified
    assert abs(c.chordal_cost) < 1e-12 and abs(c.relaxation_cost) < 1e-12
    assert c.dual_lower_bound <= c.chordal_cost + 1e-12 and c.lambda_min >= -c.eigenvalue_tolerance
    np.testing.assert_array_equal(c.ids, np.arange(4))
    assert isinstance(c.poses, SE2)
    # The anchor (vertex 0) is at the identity, as in the truth.
    assert np.abs((truth.inv() * c.poses).log()).max() < 1e-9


@needs_certify
def test_certified_cost_is_the_chordal_objective_of_the_rounded_poses():
    truth, g = sphere_graph()
    c = g.certify()
    assert c.certified and c.rank == 3
    assert isinstance(c.poses, SE3) and c.poses.shape == (len(truth),)
    f = chordal_cost(g, c.poses)
    assert c.chordal_cost == pytest.approx(f, rel=1e-10)
    # F(Y) ≤ f* ≤ f(rounded); the relaxation is exact here, so the two agree to rounding.
    assert 0 <= c.chordal_cost - c.dual_lower_bound < 1e-6 * c.chordal_cost
    assert abs(c.suboptimality_bound) < 1e-9 * c.chordal_cost
    # The anchor (the first pose) keeps its given pose.
    given = g.poses
    assert isinstance(given, SE3)
    assert np.abs((given[0].inv() * c.poses[0]).log()).max() < 1e-12
    # Local perturbations of the certified poses only increase f.
    rng = np.random.default_rng(2)
    for _ in range(5):
        moved = c.poses * SE3.exp(1e-3 * rng.standard_normal((len(truth), 6)))
        assert chordal_cost(g, moved) > c.chordal_cost


@needs_certify
@needs_program
def test_same_certificate_as_the_program(tmp_path):
    _, g = sphere_graph(seed=4)
    path, out, summary = tmp_path / "g.g2o", tmp_path / "out.g2o", tmp_path / "s.json"
    g.write_g2o(path)
    cp = subprocess.run(
        [str(PROGRAM), "pgo", str(path), "--quiet", "--certify", "--output", str(out), "--json", str(summary)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert cp.returncode == 0, cp.stderr
    s = json.loads(summary.read_text())
    cert = s["certificate"]
    c = PoseGraph.read_g2o(path).certify()
    # The same C++ code on the same file: the same numbers.
    assert c.certified == cert["certified"] and c.rank == cert["rank"]
    for key in ("relaxation_cost", "chordal_cost", "dual_lower_bound"):
        assert getattr(c, key) == pytest.approx(cert[key], rel=1e-12), key
    assert c.lambda_min == pytest.approx(cert["lambda_min"], rel=1e-6, abs=1e-12)
    assert [lv.rank for lv in c.levels] == [lv["rank"] for lv in cert["levels"]]
    assert [lv.iterations for lv in c.levels] == [lv["iterations"] for lv in cert["levels"]]
    assert [lv.newton_steps for lv in c.levels] == [lv["newton_steps"] for lv in cert["levels"]]
    # optimize(init="certified") is the program's refinement from the certified start.
    r = PoseGraph.read_g2o(path).optimize(init="certified")
    assert r.summary.init == "certified" == s["init"]
    assert r.summary.final_cost == pytest.approx(s["final_cost"], rel=1e-12)
    refined = PoseGraph.read_g2o(out).poses
    assert isinstance(refined, SE3) and isinstance(r.poses, SE3)
    np.testing.assert_allclose(r.poses.parameters(), refined.parameters(), rtol=0, atol=1e-12)
    # ... and reaches the ½χ² optimum of the chordal start (or lower: that run stops on the flat tail).
    plain = g.optimize().summary.final_cost
    assert plain * (1 - 1e-5) < r.summary.final_cost <= plain * (1 + 1e-12)


@needs_certify
@needs_program
@pytest.mark.parametrize("name", ["smallGrid3D", "intel"])
def test_shared_graph_matches_the_program_and_se_syncs_optimum(shared_data, tmp_path, name):
    path = shared_data(f"posegraph/{name}.g2o")
    summary = tmp_path / "s.json"
    cp = subprocess.run(
        [str(PROGRAM), "pgo", str(path), "--quiet", "--certify", "--json", str(summary)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert cp.returncode == 0, cp.stderr
    cert = json.loads(summary.read_text())["certificate"]
    g = PoseGraph.read_g2o(path)
    c = g.certify()
    assert c.certified and cert["certified"] and c.rank == cert["rank"] == g.dimension
    assert c.chordal_cost == pytest.approx(cert["chordal_cost"], rel=1e-12)
    assert c.relaxation_cost == pytest.approx(cert["relaxation_cost"], rel=1e-12)
    assert c.chordal_cost == pytest.approx(SESYNC_OPTIMUM[name], rel=1e-6)
    assert c.dual_lower_bound <= c.chordal_cost
    assert c.chordal_cost == pytest.approx(chordal_cost(g, c.poses), rel=1e-9)


@needs_certify
def test_bad_input_is_a_value_error_with_the_libraries_message(tmp_path):
    _, i, j, z = loop_2d()
    two = PoseGraph()  # two components: 0-1 and 2-3
    two.add_between([0, 2], [1, 3], z[:2], np.eye(3))
    with pytest.raises(ValueError, match="the graph has 2 connected components"):
        two.certify()
    zero = tmp_path / "zero.g2o"  # the reader accepts it; the weights κ, τ do not
    zero.write_text(
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 1 1 0\n"
        "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 0 1 0 0 0 0 0 0 1\n"
    )
    with pytest.raises(ValueError, match=r"certify: edge 1 \(1->2\): the translation block .* not positive definite"):
        PoseGraph.read_g2o(zero).certify()
    # A NaN never reaches the solver: the batches and information matrices reject it.
    with pytest.raises(ValueError, match="non-finite"):
        SE2.from_xytheta(np.where(np.arange(15).reshape(5, 3) == 4, np.nan, z.as_xytheta()))
    with pytest.raises(ValueError, match="NaN"):
        PoseGraph().add_between(i, j, z, np.full((3, 3), np.nan))
    ok = PoseGraph()
    ok.add_between(i, j, z, np.eye(3))
    with pytest.raises(ValueError, match="tolerance must be positive"):
        ok.certify(tolerance=0.0)
    with pytest.raises(ValueError, match="at least the dimension"):
        ok.certify(max_rank=1)
    with pytest.raises(ValueError, match="threads"):
        ok.certify(threads=0)
    with pytest.raises(ValueError, match="the pose graph is empty"):
        PoseGraph().certify()
    with pytest.raises(ValueError, match="unknown initialisation"):
        ok.optimize(init="certify")


@needs_certify
def test_certify_from_several_threads_gives_the_same_result():
    _, g = sphere_graph(seed=9)
    expected = g.certify().chordal_cost
    results: list[float] = []

    def run() -> None:
        results.append(g.certify().chordal_cost)

    threads = [threading.Thread(target=run) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [expected] * 3
