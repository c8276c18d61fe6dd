"""kinema.PoseGraph (python/kinema/pgo.py over python/src/bind_pgo.cpp): the same optimum as the
`kinema pgo` program on the same file, batches in and out, priors, fixed poses, robust runs,
covariances, g2o round trips, and bad input (ValueError naming the problem)."""

from __future__ import annotations

import doctest
import json
import subprocess

import kinema
import numpy as np
import pytest
from kinema import SE2, SE3, SO3, PoseGraph, _cli, pgo
from support import sphere_measurements

try:
    PROGRAM = _cli.program()
except FileNotFoundError:  # a build without Ceres
    PROGRAM = None

needs_ceres = pytest.mark.skipif(not pgo.available, reason="kinema was built without Ceres")
needs_program = pytest.mark.skipif(PROGRAM is None, reason="kinema/bin/kinema was not built (no Ceres)")


def square_2d(noise=0.0, seed=3):
    """A 2-D loop of 4 poses (and the truth), measurements with optional noise."""
    rng = np.random.default_rng(seed)
    truth = SE2.from_xytheta([[0, 0, 0], [1, 0, np.pi / 2], [1, 1, np.pi], [0, 1, -np.pi / 2]])
    i, j = np.array([0, 1, 2, 3, 0]), np.array([1, 2, 3, 0, 2])
    z = truth[i].inv() * truth[j]
    if noise:
        z = z * SE2.exp(noise * rng.standard_normal((len(i), 3)))
    return truth, i, j, z


def assert_poses_close(a, b, atol):
    """Poses equal within atol in the tangent of their difference (angles compared modulo 2π)."""
    assert np.abs((b.inv() * a).log()).max() <= atol


def test_module_docstring_example_runs():
    if not pgo.available:
        pytest.skip("kinema was built without Ceres")
    result = doctest.testmod(pgo, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0


def test_public_names():
    assert kinema.PoseGraph is PoseGraph
    assert {"PoseGraph", "PoseGraphResult", "PoseGraphSummary"} <= set(pgo.__all__)


@needs_ceres
def test_noise_free_2d_graph_reaches_the_truth_and_keeps_the_anchor():
    truth, i, j, z = square_2d()
    g = PoseGraph()
    g.add_poses(np.arange(4), SE2.identity(4))
    g.add_between(i, j, z, np.diag([10.0, 10.0, 50.0]))
    r = g.optimize()
    assert g.dimension == 2 and g.num_poses == 4 and g.num_edges == 5
    assert isinstance(r.poses, SE2) and r.poses.shape == (4,)
    np.testing.assert_array_equal(r.ids, np.arange(4))
    assert r.summary.converged and not r.summary.iteration_cap_reached
    assert r.summary.final_cost < 1e-20 and r.summary.init == "chordal"
    assert_poses_close(r.poses, truth, 1e-9)
    assert r.covariances is None


@needs_ceres
@needs_program
@pytest.mark.parametrize("robust", ["none", "gnc"])
def test_same_optimum_as_the_program(tmp_path, robust):
    truth, i, j, z, info = sphere_measurements()
    g = PoseGraph()
    g.add_poses(
        np.arange(len(truth)), truth * SE3.exp(0.02 * np.random.default_rng(5).standard_normal((len(truth), 6)))
    )
    g.add_between(i, j, z, info)
    path, out, summary = tmp_path / "g.g2o", tmp_path / "out.g2o", tmp_path / "s.json"
    g.write_g2o(path)
    cp = subprocess.run(
        [str(PROGRAM), "pgo", str(path), "--quiet", "--robust", robust, "--output", str(out), "--json", str(summary)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert cp.returncode == 0, cp.stderr
    program = PoseGraph.read_g2o(out)
    s = json.loads(summary.read_text())
    r = PoseGraph.read_g2o(path).optimize(robust=robust)
    # The same C++ code from the same file: the same numbers (the program's output file has 17 digits).
    assert r.summary.final_cost == pytest.approx(s["final_cost"], rel=1e-12)
    # Every field the two summaries share (all but the times) is the program's.
    for name in ("initial_cost", "robust_cost", "inlier_cost", "threshold_squared", "gnc_final_mu"):
        assert getattr(r.summary, name) == pytest.approx(s[name], rel=1e-12), name
    for name in (
        "init",
        "iterations",
        "solves",
        "gnc_iterations",
        "polish_rounds",
        "polish_changes",
        "deletions",
        "studentised_deletions",
        "insertions",
        "chordal_restart",
        "known_inliers",
        "converged",
        "iteration_cap_reached",
    ):
        assert getattr(r.summary, name) == s[name], name
    assert r.summary.outliers.tolist() == [o["edge"] for o in s["outliers"]]
    program_poses = program.poses
    assert isinstance(program_poses, SE3)
    np.testing.assert_allclose(r.poses.parameters(), program_poses.parameters(), rtol=0, atol=1e-12)
    # ... and from the batches directly.
    r2 = g.optimize(robust=robust)
    assert r2.summary.final_cost == pytest.approx(s["final_cost"], rel=1e-12)


@needs_ceres
@needs_program
def test_covariances_are_the_programs(tmp_path):
    truth, i, j, z, info = sphere_measurements()
    g = PoseGraph()
    g.add_poses(np.arange(len(truth)), truth)
    g.add_between(i, j, z, info)
    path, cov = tmp_path / "g.g2o", tmp_path / "cov.txt"
    g.write_g2o(path)
    cp = subprocess.run([str(PROGRAM), "pgo", str(path), "--quiet", "--covariance", str(cov)], capture_output=True)
    assert cp.returncode == 0, cp.stderr
    rows = np.loadtxt(cov, comments="#")
    r = g.optimize(covariance=True)
    assert r.covariances is not None and r.covariances.shape == (len(truth), 6, 6)
    np.testing.assert_array_equal(rows[:, 0], r.ids)
    np.testing.assert_allclose(rows[:, 1:].reshape(-1, 6, 6), r.covariances, rtol=1e-9, atol=0)
    assert np.all(r.covariances[0] == 0)  # the anchor
    assert np.all(np.linalg.eigvalsh(r.covariances[1:]) > 0)


@needs_ceres
def test_priors_fix_the_gauge_and_fixed_poses_hold():
    _, i, j, z = square_2d(noise=0.01)
    info = np.diag([100.0, 100.0, 400.0])
    g = PoseGraph()
    g.add_poses(np.arange(4), SE2.identity(4))
    g.add_between(i, j, z, info)
    moved = SE2.from_xytheta([5.0, -2.0, 0.3])
    g.add_prior(0, moved, np.eye(3) * 1e6)
    r = g.optimize(covariance=True)
    # With a prior and no fixed pose nothing is held: pose 0 sits at its (strong) prior, and its
    # covariance is no longer zero.
    assert_poses_close(r.poses[0], moved, 1e-5)
    assert r.covariances is not None and np.all(np.linalg.eigvalsh(r.covariances[0]) > 0)
    # The whole square moved with it (its shape is the measurements').
    rel = r.poses[0].inv() * r.poses
    free = PoseGraph()
    free.add_poses(np.arange(4), SE2.identity(4))
    free.add_between(i, j, z, info)
    r0 = free.optimize()
    assert_poses_close(rel, r0.poses[0].inv() * r0.poses, 1e-5)
    # A fixed pose stays where it was put, and has zero covariance.
    g.fix([2])
    r2 = g.optimize(covariance=True)
    assert r2.covariances is not None and np.all(r2.covariances[2] == 0)
    assert_poses_close(r2.poses[2], SE2.identity(), 1e-15)


@needs_ceres
def test_edges_only_graph_and_ids_not_contiguous():
    truth, i, j, z = square_2d()
    g = PoseGraph()
    g.add_between(10 * i + 7, 10 * j + 7, z, np.eye(3))
    assert g.num_poses == 0
    for init in ("chordal", "odometry"):
        r = g.optimize(init=init)
        np.testing.assert_array_equal(r.ids, [7, 17, 27, 37])
        # The anchor (the smallest id) at the identity: the result is the truth relative to pose 0.
        assert_poses_close(r.poses, truth, 1e-9)


@needs_ceres
def test_gnc_rejects_a_false_loop_closure_and_reports_it():
    truth, i, j, z, info = sphere_measurements()
    g = PoseGraph()
    g.add_poses(np.arange(len(truth)), truth)
    g.add_between(i, j, z, info)
    g.add_between([3], [20], SE3.from_translation([4.0, -3.0, 2.0]), info)  # a wrong loop closure
    r = g.optimize(robust="gnc", covariance=True)
    np.testing.assert_array_equal(r.summary.outliers, [len(i)])
    assert r.summary.robust_cost < r.summary.final_cost
    assert r.summary.gnc_iterations > 0 and r.summary.gnc_final_mu > 0 and r.summary.deletions == 0
    assert r.summary.insertions == 0
    clean = PoseGraph()
    clean.add_poses(np.arange(len(truth)), truth)
    clean.add_between(i, j, z, info)
    r0 = clean.optimize(covariance=True)
    # The outlier-free optimum, reached from another start (GNC's chordal start uses the known
    # inliers only), so equal within the stopping rule's flat tail (relative cost decrease 1e-5).
    assert r.summary.inlier_cost == pytest.approx(r0.summary.final_cost, rel=1e-5)
    np.testing.assert_allclose(r.poses.parameters(), r0.poses.parameters(), atol=1e-3)
    assert r.covariances is not None and r0.covariances is not None
    diff = np.linalg.norm(r.covariances - r0.covariances, axis=(1, 2))
    assert np.all(diff <= 1e-3 * np.linalg.norm(r0.covariances, axis=(1, 2)))


@needs_ceres
def test_g2o_round_trip(tmp_path):
    truth, i, j, z, info = sphere_measurements()
    g = PoseGraph()
    g.add_poses(np.arange(len(truth)), truth)
    g.add_between(i, j, z, info)
    g.fix([0, 5])
    g.write_g2o(tmp_path / "a.g2o")
    h = PoseGraph.read_g2o(tmp_path / "a.g2o")
    assert h.dimension == 3 and h.num_poses == len(truth) and h.num_edges == len(i)
    ra, rb = g.optimize(), h.optimize()
    np.testing.assert_allclose(ra.poses.parameters(), rb.poses.parameters(), atol=1e-12)
    assert "FIX 0 5" in (tmp_path / "a.g2o").read_text()


@needs_ceres
def test_bad_input_names_the_problem(tmp_path):
    g = PoseGraph()
    with pytest.raises(ValueError, match="3 ids but 2 poses"):
        g.add_poses([0, 1, 2], SE2.identity(2))
    with pytest.raises(ValueError, match=r"kinema\.SE3 or kinema\.SE2"):
        g.add_poses([0], SO3.identity())  # type: ignore[arg-type]
    g.add_poses([0, 1], SE2.identity(2))
    with pytest.raises(ValueError, match="vertex id 1 added twice"):
        g.add_poses([1], SE2.identity())
    with pytest.raises(ValueError, match="a 3-D pose in a 2-D graph"):
        g.add_poses([5], SE3.identity())
    with pytest.raises(ValueError, match="ids must be integers"):
        g.add_poses([0.5], SE2.identity(1))
    with pytest.raises(ValueError, match="2 edges but 1 measurements"):
        g.add_between([0, 1], [1, 0], SE2.identity(1), np.eye(3))
    with pytest.raises(ValueError, match=r"expected a \(3, 3\) matrix"):
        g.add_between([0], [1], SE2.identity(1), np.eye(6))
    with pytest.raises(ValueError, match=r"information\[0\] is not positive definite \(smallest eigenvalue -1"):
        g.add_between([0], [1], SE2.identity(1), np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match=r"information\[1\] is not symmetric"):
        g.add_between([0, 1], [1, 0], SE2.identity(2), [np.eye(3), [[1, 2, 0], [0, 1, 0], [0, 0, 1]]])
    with pytest.raises(ValueError, match="NaN"):
        g.add_between([0], [1], SE2.identity(1), np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match="joins vertex 1 to itself"):
        g.add_between([1], [1], SE2.identity(1), np.eye(3))
    g.add_between([0], [7], SE2.identity(1), np.eye(3))
    with pytest.raises(ValueError, match=r"edge 0 \(0 -> 7\): vertex id 7 has no pose"):
        g.optimize()
    with pytest.raises(ValueError, match=r"edge 0 \(0 -> 7\): vertex id 7 has no pose"):
        g.write_g2o(tmp_path / "x.g2o")
    h = PoseGraph()
    h.add_poses([0, 1], SE2.identity(2))
    h.add_between([0], [1], SE2.identity(1), np.eye(3))
    h.fix([9])
    with pytest.raises(ValueError, match="fix: vertex id 9 is not in the graph"):
        h.optimize()
    with pytest.raises(ValueError, match="the pose graph is empty"):
        PoseGraph().optimize()
    bad = tmp_path / "bad.g2o"
    bad.write_text("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n")
    with pytest.raises(ValueError, match=r"bad.g2o:2"):
        PoseGraph.read_g2o(bad)
    with pytest.raises(FileNotFoundError):
        PoseGraph.read_g2o(tmp_path / "missing.g2o")


@needs_ceres
def test_bad_options_name_the_problem():
    _, i, j, z = square_2d()
    g = PoseGraph()
    g.add_poses(np.arange(4), SE2.identity(4))
    g.add_between(i, j, z, np.eye(3))
    with pytest.raises(ValueError, match="unknown initialisation 'dead'"):
        g.optimize(init="dead")
    with pytest.raises(ValueError, match="robust"):
        g.optimize(robust="tukey")
    with pytest.raises(ValueError, match="max_iterations must be >= 1"):
        g.optimize(max_iterations=0)
    with pytest.raises(ValueError, match="inlier_probability"):
        g.optimize(inlier_probability=1.5)
    with pytest.raises(ValueError, match="robust_threshold must be positive"):
        g.optimize(robust="huber", robust_threshold=-1.0)


@needs_ceres
def test_iteration_cap_is_reported():
    truth, i, j, z, info = sphere_measurements()
    g = PoseGraph()
    g.add_poses(np.arange(len(truth)), SE3.identity(len(truth)))
    g.add_between(i, j, z, info)
    r = g.optimize(init="odometry", max_iterations=1)
    assert r.summary.iteration_cap_reached and not r.summary.converged
    assert "iteration cap" in r.summary.termination


@needs_ceres
def test_optimize_from_several_threads_gives_the_same_result():
    # optimize() releases the GIL; the runs share nothing, so threads give the single-thread result.
    from concurrent.futures import ThreadPoolExecutor

    truth, i, j, z, info = sphere_measurements()
    g = PoseGraph()
    g.add_poses(np.arange(len(truth)), truth)
    g.add_between(i, j, z, info)
    want = g.optimize(covariance=True)
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda _: g.optimize(covariance=True), range(8)))
    for r in results:
        np.testing.assert_array_equal(r.poses.parameters(), want.poses.parameters())
        assert r.covariances is not None and want.covariances is not None
        np.testing.assert_array_equal(r.covariances, want.covariances)
