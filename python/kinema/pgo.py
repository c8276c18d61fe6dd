"""Pose-graph optimisation: :class:`PoseGraph`, the C++ optimiser of ``kinema pgo`` for NumPy users.

A graph has poses (a :class:`kinema.SE3` or :class:`kinema.SE2` batch with integer ids) and edges
``i -> j``, each a measurement ``Z`` of ``T_i⁻¹ T_j`` with an information matrix in kinema's
tangent order (ρ, θ) (g2o's). :meth:`PoseGraph.optimize` runs
``kinema::pgo::optimize_pose_graph`` (``include/kinema/pgo/pose_graph.hpp``: chordal or odometry
start, robust costs, Levenberg-Marquardt with Ceres) with the GIL released, and on request the
marginal covariances (``include/kinema/pgo/covariance.hpp``), in the right-perturbation tangent
``T = T_opt · Exp(δ)``. docs/pose-graph.md describes every step.

>>> import numpy as np
>>> from kinema import SE2, PoseGraph
>>> truth = SE2.from_xytheta([[0, 0, 0], [1, 0, np.pi / 2], [1, 1, np.pi], [0, 1, -np.pi / 2]])
>>> g = PoseGraph()
>>> g.add_poses([0, 1, 2, 3], SE2.identity(4))  # a poor start; the chordal one does not need it
>>> i, j = np.array([0, 1, 2, 3]), np.array([1, 2, 3, 0])
>>> g.add_between(i, j, truth[i].inv() * truth[j], np.diag([100.0, 100.0, 400.0]))
>>> r = g.optimize(covariance=True)
>>> r.summary.converged, float(np.abs((truth.inv() * r.poses).log()).max()) < 1e-9  # the truth
(True, True)
>>> r.covariances.shape, float(np.abs(r.covariances[0]).max())  # pose 0 is the anchor
((4, 3, 3), 0.0)
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from ._planar import SE2
from ._se3 import SE3

try:  # built only with Ceres (python/CMakeLists.txt)
    from . import _kinema_pgo
except ImportError:  # pragma: no cover - a package built without Ceres
    _kinema_pgo = None  # type: ignore[assignment]

available = _kinema_pgo is not None
"""False for a package built without Ceres: :class:`PoseGraph` then raises ``RuntimeError``."""

__all__ = ["CertifyResult", "PoseGraph", "PoseGraphResult", "PoseGraphSummary", "StaircaseLevel", "available"]

Pose = Union[SE3, SE2]
_IntArray = npt.NDArray[np.int64]
_FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class PoseGraphSummary:
    """What :meth:`PoseGraph.optimize` did (the fields of ``kinema pgo``'s summary).

    Costs are ½ Σ rᵀΩr over the edges (``robust_cost``: the cost minimised, ½ Σ ρ(s);
    ``inlier_cost``: over the edges not reported as outliers). ``outliers`` are indices into the
    edges in the order they were added. ``converged`` is false when an iteration cap was reached
    (``iteration_cap_reached``; ``kinema pgo`` exits with status 3 then). The GNC fields (zero or
    false for the other robust kinds) count its steps as ``docs/pose-graph.md`` numbers them:
    ``gnc_iterations`` weighted steps ending at ``gnc_final_mu``, ``polish_rounds`` rounds of the
    TLS descent that moved ``polish_changes`` edges, ``deletions`` inliers left out by the
    deletion test (``studentised_deletions`` of them by its studentised form), ``insertions``
    outliers put back by the insertion test, and ``chordal_restart``: the inliers' solve from
    their own chordal start was kept.
    """

    init: str
    initial_cost: float
    final_cost: float
    robust_cost: float
    inlier_cost: float
    threshold_squared: float
    iterations: int
    successful_steps: int
    solves: int
    gnc_iterations: int
    gnc_final_mu: float
    polish_rounds: int
    polish_changes: int
    deletions: int
    studentised_deletions: int
    insertions: int
    chordal_restart: bool
    known_inliers: int
    converged: bool
    iteration_cap_reached: bool
    termination: str
    init_seconds: float
    solve_seconds: float
    repaired_information: int
    outliers: _IntArray


@dataclass(frozen=True)
class PoseGraphResult:
    """The optimised poses (``ids[k]``'s pose is ``poses[k]``, in the order the poses were added,
    or ascending for a graph of edges only), the summary, and the marginal covariances
    ``(n, d, d)`` (d = 6 in 3-D, 3 in 2-D; ``None`` unless asked for; zero for the anchors)."""

    ids: _IntArray
    poses: Pose
    summary: PoseGraphSummary
    covariances: _FloatArray | None


@dataclass(frozen=True)
class StaircaseLevel:
    """One level of the Riemannian staircase of :meth:`PoseGraph.certify` (a line of ``kinema pgo
    --certify``): the rank r, F(Y) = tr(Q YᵀY) at the end of its solve, λ_min(Q − Λ(Y)) (NaN
    when the eigensolver did not converge), whether the certificate held, the Levenberg-Marquardt
    iterations and Riemannian Newton steps, and the seconds of the solve and the certificate."""

    rank: int
    cost: float
    lambda_min: float
    certified: bool
    iterations: int
    newton_steps: int
    seconds: float


@dataclass(frozen=True)
class CertifyResult:
    """What :meth:`PoseGraph.certify` found (the ``"certificate"`` object of ``kinema pgo --certify
    --json``; docs/certified-pose-graph.md defines every quantity).

    Costs are SE-Sync's chordal cost f = Σ κ‖R_j − R_i R̃_ij‖²_F + τ‖t_j − t_i − R_i t̃_ij‖² (no ½,
    isotropic weights κ, τ from the information matrices), not the ½χ² of :meth:`PoseGraph.optimize`.
    ``relaxation_cost``: F(Y) of the last level, a lower bound on the optimum f* when
    ``certified``; ``chordal_cost``: f of the rounded poses; ``suboptimality_bound``: their
    difference; ``dual_lower_bound``: the weak-duality lower bound on f* (−inf when not
    certified), so ``chordal_cost − dual_lower_bound`` bounds how far the rounded poses are from
    the global optimum. ``poses`` (of ``ids``, as in :class:`PoseGraphResult`) are the rounded
    solution, moved rigidly so that the anchor keeps its given pose.
    """

    certified: bool
    rank: int
    lambda_min: float
    eigenvalue_tolerance: float
    relaxation_cost: float
    chordal_cost: float
    suboptimality_bound: float
    dual_lower_bound: float
    init_seconds: float
    solve_seconds: float
    certificate_seconds: float
    total_seconds: float
    levels: tuple[StaircaseLevel, ...]
    ids: _IntArray
    poses: Pose


def _require_core() -> None:
    if not available:
        raise RuntimeError("kinema was built without Ceres: kinema.PoseGraph is not available (install libceres-dev)")


def _ids(values: npt.ArrayLike, what: str) -> _IntArray:
    a = np.asarray(values)
    if a.ndim == 0:
        a = a.reshape(1)
    if a.ndim != 1:
        raise ValueError(f"{what}: expected a 1-D array of integer ids, got shape {a.shape}")
    if a.size and a.dtype.kind not in "iu":
        if a.dtype.kind == "f" and np.all(np.isfinite(a)) and np.all(a == np.round(a)):
            a = a.astype(np.int64)
        else:
            raise ValueError(f"{what}: ids must be integers, got dtype {a.dtype}")
    a = a.astype(np.int64)
    if a.size and (a.min() < -(2**31) + 2 or a.max() > 2**31 - 1):
        raise ValueError(f"{what}: ids must fit 32-bit integers (g2o's), got {a.min()}..{a.max()}")
    return np.ascontiguousarray(a)


def _information(info: npt.ArrayLike, m: int, d: int, what: str) -> _FloatArray:
    a = np.asarray(info, dtype=np.float64)
    if a.shape == (d, d):
        a = np.broadcast_to(a, (m, d, d))
    if a.shape != (m, d, d):
        raise ValueError(f"{what}: expected a ({d}, {d}) matrix or {m} of them ({m}, {d}, {d}), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = int(np.argwhere(~np.isfinite(a).all(axis=(1, 2)))[0, 0])
        raise ValueError(f"{what}[{bad}] has a NaN or infinite entry")
    asym = np.abs(a - np.swapaxes(a, 1, 2)).max(axis=(1, 2))
    scale = np.abs(a).max(axis=(1, 2))
    if np.any(asym > 1e-9 * np.maximum(scale, 1e-300)):
        bad = int(np.argmax(asym > 1e-9 * np.maximum(scale, 1e-300)))
        raise ValueError(f"{what}[{bad}] is not symmetric (largest |A - Aᵀ| = {asym[bad]:.3g})")
    if m:
        smallest = np.linalg.eigvalsh(a).min(axis=1)
        if np.any(smallest <= 0):
            bad = int(np.argmax(smallest <= 0))
            raise ValueError(
                f"{what}[{bad}] is not positive definite (smallest eigenvalue {smallest[bad]:.3g}): an information "
                "matrix must be symmetric positive definite"
            )
    return np.ascontiguousarray(a)


class PoseGraph:
    """A pose graph in 3-D (SE(3)) or 2-D (SE(2)), built from batches; the dimension is set by the
    first poses or measurements added.

    - :meth:`add_poses` (ids, batch): initial values. A graph with no poses at all is a graph of
      edges only: its vertices are the ids of its edges, its start the chordal relaxation (or, with
      ``init="odometry"``, the edges composed along a spanning tree).
    - :meth:`add_between` (i, j, Z, information), batched: Z measures ``T_i⁻¹ T_j``.
    - :meth:`add_prior` (id, Z, information): a measurement of ``T_id`` itself. With priors and no
      :meth:`fix`, the priors fix the gauge and no pose is held.
    - :meth:`fix` (ids): poses held constant (the gauge). With neither priors nor fixed poses, the
      first pose added is held (as ``kinema pgo`` holds the first vertex).

    Bad input raises ``ValueError`` naming the problem (wrong shapes, an unknown or repeated id,
    an information matrix that is not symmetric positive definite, mixing 2-D and 3-D).
    """

    def __init__(self) -> None:
        self._dimension: int | None = None
        self._ids: list[_IntArray] = []
        self._poses: list[_FloatArray] = []
        self._from: list[_IntArray] = []
        self._to: list[_IntArray] = []
        self._z: list[_FloatArray] = []
        self._info: list[_FloatArray] = []
        self._prior_ids: list[_IntArray] = []
        self._prior_z: list[_FloatArray] = []
        self._prior_info: list[_FloatArray] = []
        self._fixed: set[int] = set()
        self._id_set: set[int] = set()

    # ---- building ----
    @property
    def dimension(self) -> int | None:
        """3 (SE(3)), 2 (SE(2)), or ``None`` while the graph is empty."""
        return self._dimension

    @property
    def num_poses(self) -> int:
        """The poses added (0 for a graph of edges only)."""
        return len(self._id_set)

    @property
    def num_edges(self) -> int:
        """The edges added (priors not counted)."""
        return sum(len(f) for f in self._from)

    @property
    def ids(self) -> _IntArray:
        """The ids of the poses added, in the order they were added."""
        return self._cat(self._ids, (0,), np.int64)  # type: ignore[no-any-return]

    @property
    def poses(self) -> Pose | None:
        """The poses added (the initial values), a batch in the order of :attr:`ids`; ``None`` for
        a graph of edges only."""
        if not self._ids:
            return None
        p = self._cat(self._poses, (0, 7), np.float64)
        return SE3.from_parameters(p) if self._dimension == 3 else SE2.from_xytheta(p)

    def _parameters(self, poses: Pose, what: str) -> tuple[int, _FloatArray]:
        if isinstance(poses, SE3):
            d = 3
        elif isinstance(poses, SE2):
            d = 2
        else:
            raise ValueError(f"{what}: expected a kinema.SE3 or kinema.SE2 batch, got {type(poses).__name__}")
        if self._dimension is not None and d != self._dimension:
            raise ValueError(f"{what}: a {d}-D pose in a {self._dimension}-D graph")
        if poses.ndim > 1:
            raise ValueError(f"{what}: expected a 1-D batch of poses, got shape {poses.shape}")
        p = poses.parameters() if isinstance(poses, SE3) else poses.as_xytheta()
        return d, np.ascontiguousarray(np.asarray(p, dtype=np.float64).reshape(-1, 7 if d == 3 else 3))

    def add_poses(self, ids: npt.ArrayLike, poses: Pose) -> None:
        """Adds poses (initial values) with their ids: ``ids`` a 1-D integer array, ``poses`` a 1-D
        SE3 or SE2 batch of the same length (or one id and one pose)."""
        k = _ids(ids, "add_poses: ids")
        d, p = self._parameters(poses, "add_poses: poses")
        if len(k) != len(p):
            raise ValueError(f"add_poses: {len(k)} ids but {len(p)} poses")
        seen: set[int] = set()
        for v in k.tolist():
            if v in self._id_set or v in seen:
                raise ValueError(f"add_poses: vertex id {v} added twice")
            seen.add(v)
        self._dimension = d
        self._id_set |= seen
        self._ids.append(k)
        self._poses.append(p)

    def add_between(self, i: npt.ArrayLike, j: npt.ArrayLike, measurements: Pose, information: npt.ArrayLike) -> None:
        """Adds edges ``i[k] -> j[k]`` measuring ``T_i⁻¹ T_j`` (batched): ``measurements`` a batch of
        as many poses, ``information`` one ``(d, d)`` matrix for all or ``(m, d, d)``, symmetric
        positive definite, in the tangent order (ρ, θ)."""
        a, b = _ids(i, "add_between: i"), _ids(j, "add_between: j")
        if len(a) != len(b):
            raise ValueError(f"add_between: {len(a)} 'i' ids but {len(b)} 'j' ids")
        d, z = self._parameters(measurements, "add_between: measurements")
        if len(z) != len(a):
            raise ValueError(f"add_between: {len(a)} edges but {len(z)} measurements")
        same = np.nonzero(a == b)[0]
        if len(same):
            raise ValueError(f"add_between: edge {int(same[0])} joins vertex {int(a[same[0]])} to itself")
        info = _information(information, len(a), 6 if d == 3 else 3, "add_between: information")
        self._dimension = d
        self._from.append(a)
        self._to.append(b)
        self._z.append(z)
        self._info.append(info)

    def add_prior(self, ids: npt.ArrayLike, poses: Pose, information: npt.ArrayLike) -> None:
        """Adds priors: measurements of the poses ``ids`` themselves (residual Log(Z⁻¹ T)), with
        information matrices as in :meth:`add_between`. Priors are never outliers."""
        k = _ids(ids, "add_prior: ids")
        d, z = self._parameters(poses, "add_prior: poses")
        if len(z) != len(k):
            raise ValueError(f"add_prior: {len(k)} ids but {len(z)} poses")
        info = _information(information, len(k), 6 if d == 3 else 3, "add_prior: information")
        self._dimension = d
        self._prior_ids.append(k)
        self._prior_z.append(z)
        self._prior_info.append(info)

    def fix(self, ids: npt.ArrayLike) -> None:
        """Holds the poses ``ids`` constant during the optimisation (zero covariance)."""
        self._fixed |= set(_ids(ids, "fix: ids").tolist())

    # ---- arrays of the whole graph ----
    def _cat(self, parts: list[Any], shape: tuple[int, ...], dtype: Any) -> Any:
        return np.ascontiguousarray(np.concatenate(parts) if parts else np.zeros(shape, dtype=dtype))

    def _arrays(self) -> tuple[int, _IntArray, _FloatArray, bool, _IntArray, _IntArray, _FloatArray, _FloatArray]:
        if self._dimension is None:
            raise ValueError("the pose graph is empty: add poses or edges first")
        d = self._dimension
        P, k = (7, 6) if d == 3 else (3, 3)
        ids = self._cat(self._ids, (0,), np.int64)
        poses = self._cat(self._poses, (0, P), np.float64)
        a, b = self._cat(self._from, (0,), np.int64), self._cat(self._to, (0,), np.int64)
        z, info = self._cat(self._z, (0, P), np.float64), self._cat(self._info, (0, k, k), np.float64)
        values_given = len(ids) > 0
        known = self._id_set if values_given else set(a.tolist()) | set(b.tolist())
        for e, (u, v) in enumerate(zip(a.tolist(), b.tolist())):
            for w in (u, v):
                if w not in known:
                    raise ValueError(f"edge {e} ({u} -> {v}): vertex id {w} has no pose (add_poses)")
        for w in sorted(self._fixed):
            if w not in known:
                raise ValueError(f"fix: vertex id {w} is not in the graph")
        for w in self._cat(self._prior_ids, (0,), np.int64).tolist():
            if w not in known:
                raise ValueError(f"add_prior: vertex id {w} is not in the graph")
        if not values_given and len(a) == 0:
            raise ValueError("the pose graph has no poses")
        return d, ids, poses, values_given, a, b, z, info

    # ---- files ----
    @classmethod
    def read_g2o(cls, path: str | os.PathLike[str]) -> PoseGraph:
        """Reads a g2o file (``VERTEX_SE3:QUAT``/``EDGE_SE3:QUAT`` or ``VERTEX_SE2``/``EDGE_SE2``,
        ``FIX``; files of edges only too) with kinema's reader: a malformed file raises
        ``ValueError`` naming the file, line and field."""
        _require_core()
        p = os.fspath(path)
        if not os.path.exists(p):
            raise FileNotFoundError(p)
        d, ids, poses, values_given, a, b, z, info, fixed = _kinema_pgo.read_g2o(p)
        g = cls()
        g._dimension = int(d)
        if values_given:
            g._ids.append(np.asarray(ids, dtype=np.int64))
            g._poses.append(np.asarray(poses, dtype=np.float64))
            g._id_set = set(np.asarray(ids).tolist())
        g._from.append(np.asarray(a, dtype=np.int64))
        g._to.append(np.asarray(b, dtype=np.int64))
        g._z.append(np.asarray(z, dtype=np.float64))
        g._info.append(np.asarray(info, dtype=np.float64))
        g._fixed = set(np.asarray(fixed).tolist())
        return g

    def write_g2o(self, path: str | os.PathLike[str]) -> None:
        """Writes the graph as g2o (17 significant digits; FIX for the fixed poses). Priors have no
        g2o record here: a graph with priors raises ``ValueError``; a graph of edges only is
        written with its vertices at the identity."""
        if self._prior_ids:
            raise ValueError("write_g2o: the graph has priors, which g2o files (as kinema reads them) cannot hold")
        d, ids, poses, values_given, a, b, z, info = self._arrays()
        if not values_given:
            ids = np.array(sorted(set(a.tolist()) | set(b.tolist())), dtype=np.int64)
            ident = SE3.identity(len(ids)).parameters() if d == 3 else np.zeros((len(ids), 3))
            poses = np.ascontiguousarray(ident, dtype=np.float64)
        fixed = np.array(sorted(self._fixed), dtype=np.int64)
        _require_core()
        _kinema_pgo.write_g2o(os.fspath(path), d, ids, poses, a, b, z, info, fixed)

    # ---- optimisation ----
    def _priors(self, d: int) -> tuple[_IntArray, _FloatArray, _FloatArray]:
        P, k = (7, 6) if d == 3 else (3, 3)
        prior_ids = self._cat(self._prior_ids, (0,), np.int64)
        prior_z = self._cat(self._prior_z, (0, P), np.float64)
        prior_info = self._cat(self._prior_info, (0, k, k), np.float64)
        return prior_ids, prior_z, prior_info

    def _result_ids(self, ids: _IntArray, values_given: bool, a: _IntArray, b: _IntArray) -> _IntArray:
        if values_given:
            return ids
        return np.array(sorted(set(a.tolist()) | set(b.tolist())), dtype=np.int64)

    def certify(self, tolerance: float = 1e-4, max_rank: int = 10, threads: int = 1) -> CertifyResult:
        """Solves SE-Sync's semidefinite relaxation of the graph's chordal cost by the Riemannian
        staircase and certifies global optimality by the eigenvalue test λ_min(Q − Λ) ≥
        −``tolerance`` (``kinema::pgo::certify_pose_graph``, the C++ code of ``kinema pgo
        --certify``; docs/certified-pose-graph.md). ``max_rank``: the staircase's largest rank.
        Priors count as edges from a fixed pose at the identity; the graph itself is unchanged.
        Runs with the GIL released.

        Raises ``ValueError`` for a graph it cannot certify, with the C++ message: several
        connected components, an edge with a non-finite value or with an information block that
        is not positive definite, a non-positive ``tolerance``, ``max_rank`` below the dimension.
        ``RuntimeError`` for a package built without Ceres or Spectra.

        >>> import numpy as np
        >>> from kinema import SE2, PoseGraph
        >>> truth = SE2.from_xytheta([[0, 0, 0], [1, 0, np.pi / 2], [1, 1, np.pi], [0, 1, -np.pi / 2]])
        >>> g = PoseGraph()
        >>> i, j = np.array([0, 1, 2, 3]), np.array([1, 2, 3, 0])
        >>> g.add_between(i, j, truth[i].inv() * truth[j], np.diag([100.0, 100.0, 400.0]))
        >>> c = g.certify()  # a graph of edges only: no start needed
        >>> c.certified, c.rank, abs(c.chordal_cost) < 1e-12  # noise-free: f* = 0
        (True, 2, True)
        """
        if not (np.isfinite(tolerance) and tolerance > 0):
            raise ValueError(f"certify: tolerance must be positive, got {tolerance}")
        _require_core()
        if not getattr(_kinema_pgo, "has_certify", False):
            raise RuntimeError(
                "kinema was built without Spectra: PoseGraph.certify is not available (install libspectra-dev)"
            )
        d, ids, poses, values_given, a, b, z, info = self._arrays()
        prior_ids, prior_z, prior_info = self._priors(d)
        fixed = np.array(sorted(self._fixed), dtype=np.int64)
        out_poses, c = _kinema_pgo.certify(
            d,
            ids,
            poses,
            values_given,
            a,
            b,
            z,
            info,
            fixed,
            prior_ids,
            prior_z,
            prior_info,
            float(tolerance),
            int(max_rank),
            int(threads),
        )
        out = np.asarray(out_poses, dtype=np.float64)
        batch: Pose = SE3.from_parameters(out) if d == 3 else SE2.from_xytheta(out)
        levels = tuple(
            StaircaseLevel(
                rank=int(lv["rank"]),
                cost=float(lv["cost"]),
                lambda_min=float(lv["lambda_min"]),
                certified=bool(lv["certified"]),
                iterations=int(lv["iterations"]),
                newton_steps=int(lv["newton_steps"]),
                seconds=float(lv["seconds"]),
            )
            for lv in c["levels"]
        )
        return CertifyResult(
            certified=bool(c["certified"]),
            rank=int(c["rank"]),
            lambda_min=float(c["lambda_min"]),
            eigenvalue_tolerance=float(c["eigenvalue_tolerance"]),
            relaxation_cost=float(c["relaxation_cost"]),
            chordal_cost=float(c["chordal_cost"]),
            suboptimality_bound=float(c["suboptimality_bound"]),
            dual_lower_bound=float(c["dual_lower_bound"]),
            init_seconds=float(c["init_seconds"]),
            solve_seconds=float(c["solve_seconds"]),
            certificate_seconds=float(c["certificate_seconds"]),
            total_seconds=float(c["total_seconds"]),
            levels=levels,
            ids=self._result_ids(ids, values_given, a, b),
            poses=batch,
        )

    def optimize(
        self,
        init: str = "chordal",
        robust: str = "none",
        max_iterations: int = 100,
        threads: int = 1,
        *,
        robust_threshold: float | None = None,
        inlier_probability: float = 0.99,
        known_inliers: str = "odometry",
        covariance: bool = False,
    ) -> PoseGraphResult:
        """Optimises the graph (the same C++ code as ``kinema pgo``; the graph itself is unchanged).

        ``init``: ``"chordal"``, ``"odometry"`` (the poses added; for a graph of edges only, the
        edges composed along a spanning tree) or ``"certified"`` (the rounded solution of
        :meth:`certify`, certified or not: ``summary.init`` says which). ``robust``: ``"none"``,
        ``"huber"``, ``"cauchy"`` or ``"gnc"``, with the threshold ``robust_threshold`` on √(rᵀΩr) (default √χ²_d of
        ``inlier_probability``) and the known inliers ``"odometry"`` (edges between consecutive
        ids) or ``"none"``. ``max_iterations``: Levenberg-Marquardt iterations per solve.
        ``covariance``: also the marginal covariances at the optimum (of the edges kept: a robust
        run leaves its outliers out). Runs with the GIL released.
        """
        if robust_threshold is not None and not (np.isfinite(robust_threshold) and robust_threshold > 0):
            raise ValueError(f"robust_threshold must be positive, got {robust_threshold}")
        if not 0 < inlier_probability < 1:
            raise ValueError(f"inlier_probability must be in (0, 1), got {inlier_probability}")
        _require_core()
        d, ids, poses, values_given, a, b, z, info = self._arrays()
        if init == "certified" and not getattr(_kinema_pgo, "has_certify", False):
            raise RuntimeError(
                'kinema was built without Spectra: init="certified" is not available (install libspectra-dev)'
            )
        prior_ids, prior_z, prior_info = self._priors(d)
        fixed = np.array(sorted(self._fixed), dtype=np.int64)
        out_poses, s, cov = _kinema_pgo.optimize(
            d,
            ids,
            poses,
            values_given,
            a,
            b,
            z,
            info,
            fixed,
            prior_ids,
            prior_z,
            prior_info,
            str(init),
            str(robust),
            0.0 if robust_threshold is None else float(robust_threshold),
            float(inlier_probability),
            str(known_inliers),
            int(max_iterations),
            int(threads),
            bool(covariance),
        )
        ids = self._result_ids(ids, values_given, a, b)
        out = np.asarray(out_poses, dtype=np.float64)
        batch: Pose = SE3.from_parameters(out) if d == 3 else SE2.from_xytheta(out)
        summary = PoseGraphSummary(
            init=str(s["init"]),
            initial_cost=float(s["initial_cost"]),
            final_cost=float(s["final_cost"]),
            robust_cost=float(s["robust_cost"]),
            inlier_cost=float(s["inlier_cost"]),
            threshold_squared=float(s["threshold_squared"]),
            iterations=int(s["iterations"]),
            successful_steps=int(s["successful_steps"]),
            solves=int(s["solves"]),
            gnc_iterations=int(s["gnc_iterations"]),
            gnc_final_mu=float(s["gnc_final_mu"]),
            polish_rounds=int(s["polish_rounds"]),
            polish_changes=int(s["polish_changes"]),
            deletions=int(s["deletions"]),
            studentised_deletions=int(s["studentised_deletions"]),
            insertions=int(s["insertions"]),
            chordal_restart=bool(s["chordal_restart"]),
            known_inliers=int(s["known_inliers"]),
            converged=bool(s["converged"]),
            iteration_cap_reached=bool(s["iteration_cap_reached"]),
            termination=str(s["termination"]),
            init_seconds=float(s["init_seconds"]),
            solve_seconds=float(s["solve_seconds"]),
            repaired_information=int(s["repaired_information"]),
            outliers=np.asarray(s["outliers"], dtype=np.int64),
        )
        return PoseGraphResult(
            ids=ids,
            poses=batch,
            summary=summary,
            covariances=None if cov is None else np.asarray(cov, dtype=np.float64),
        )
