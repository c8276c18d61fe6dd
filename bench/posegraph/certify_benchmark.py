#!/usr/bin/env python3
"""kinema pgo --certify on the public graphs: certified f* against SE-Sync's reference values, times.

usage: python bench/posegraph/certify_benchmark.py [--kinema build/apps/kinema/kinema]
           [--data ../shared/data/posegraph] [--repeats 3] [--sets sphere2500,...] [--gtsam]
           [--se-sync-objective] [--out table.md]

For every data set: `kinema pgo FILE --certify --quiet --json` --repeats times (median of the
times), the certified optimum of the chordal cost (docs/certified-pose-graph.md) beside the value
SE-Sync's reference implementation reports for the same file, its relative difference, the
certificate (lambda_min, rank), the weak-duality lower bound, and the times: the certified solve
with its initialisation and certificate ("certify s"), without the initialisation ("excl. init"),
and the least-squares refinement from the certified start. Beside it, in the same run, kinema
pgo's default (chordal start + Levenberg-Marquardt) and, with --gtsam (an interpreter with gtsam
and NumPy), a second table: GTSAM's Levenberg-Marquardt (default parameters, a tight prior on the
first pose: run_benchmark.py's setup) from the file's odometry and from kinema's chordal start
(the start of the certified solve, `kinema pgo --write-initial`), median time of the repeats,
and its result evaluated three ways: GTSAM's graph.error(), kinema's 1/2 chi2 (`kinema pgo
--init odometry` on a file with GTSAM's poses: its initial cost) and SE-Sync's chordal objective
f (evaluated here in NumPy, kappa and tau as docs/certified-pose-graph.md states them), beside the
certified f* and kinema's certified-then-refined time and 1/2 chi2: from the program's JSON (a
process per run, so its first calls), and timed as GTSAM is, in one process ("in one process":
the Python package's `PoseGraph.optimize(init="certified")`, the same C++ code, wall time, median
of the repeats after a first call). With --se-sync-objective, a
third table: SE-Sync's objective as its implementation builds it (from the printed quaternions,
docs/certified-pose-graph.md) evaluated at kinema's certified poses, beside SE-Sync's f*.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_SETS = ["smallGrid3D", "tinyGrid3D", "intel", "M3500", "parking-garage", "sphere2500"]
# f* of SE-Sync's reference implementation (commit 9b631b6) on the same files.
SE_SYNC_F_STAR = {
    "sphere2500": 1687.0056782984545,
    "parking-garage": 1.2624854718039282,
    "intel": 52.348227592832792,
    "M3500": 193.86225880713877,
    "smallGrid3D": 1025.3980207479665,
    "tinyGrid3D": 18.519386873074339,
}


def run_json(cmd, js):
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    if rc not in (0, 3):
        raise SystemExit(f"{' '.join(cmd)}: exit status {rc}")
    with open(js) as f:
        return json.load(f)


def write_start(kinema, path, init, out):
    """Writes kinema pgo's start (--init chordal or certified) as g2o; the one Levenberg-Marquardt
    iteration run after it reaches its cap (exit status 3), which is expected here."""
    cmd = [kinema, "pgo", path, "--init", init, "--max-iterations", "1", "--quiet", "--write-initial", out]
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    if rc not in (0, 3):
        raise SystemExit(f"{' '.join(cmd)}: exit status {rc}")


def read_g2o_edges(path):
    """The edges of a g2o file as SE-Sync's objective uses them: (d, i, j, R, t, kappa, tau) with
    vertex ids i, j, the measured rotations (unit quaternions normalised, as kinema's reader does)
    and translations, kappa = 3 / (2 tr(Omega_RR^-1)) (3-D) or Omega_thth (2-D), tau = d / tr(Omega_tt^-1)."""
    import numpy as np

    rows2, rows3 = [], []
    with open(path) as f:
        for line in f:
            tok = line.split()
            if tok and tok[0] == "EDGE_SE3:QUAT":
                rows3.append([float(x) for x in tok[1:]])
            elif tok and tok[0] == "EDGE_SE2":
                rows2.append([float(x) for x in tok[1:]])
    d = 3 if rows3 else 2
    a = np.array(rows3 if rows3 else rows2)
    i, j = a[:, 0].astype(int), a[:, 1].astype(int)
    k = 6 if d == 3 else 3
    iu = np.triu_indices(k)
    info = np.zeros((len(a), k, k))
    info[:, iu[0], iu[1]] = a[:, (9 if d == 3 else 5) :]
    info = info + np.swapaxes(info, 1, 2) - np.einsum("mii->mi", info)[:, :, None] * np.eye(k)
    tau = d / np.trace(np.linalg.inv(info[:, :d, :d]), axis1=1, axis2=2)
    if d == 3:
        q = a[:, 5:9] / np.linalg.norm(a[:, 5:9], axis=1, keepdims=True)
        R = quaternion_matrices(q)
        t = a[:, 2:5]
        kappa = 3 / (2 * np.trace(np.linalg.inv(info[:, 3:, 3:]), axis1=1, axis2=2))
    else:
        c, s_ = np.cos(a[:, 4]), np.sin(a[:, 4])
        R = np.stack([np.stack([c, -s_], -1), np.stack([s_, c], -1)], -2)
        t = a[:, 2:4]
        kappa = info[:, 2, 2]
    return d, i, j, R, t, kappa, tau


def quaternion_matrices(q):
    """Rotation matrices of unit quaternions (qx, qy, qz, qw), rows of q."""
    import numpy as np

    x, y, z, w = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def chordal_cost(edges, poses):
    """SE-Sync's objective f = sum kappa |R_j - R_i R_ij|_F^2 + tau |t_j - t_i - R_i t_ij|^2 at
    poses = {id: (R, t)}."""
    import numpy as np

    _, i, j, Rm, tm, kappa, tau = edges
    Ri = np.array([poses[v][0] for v in i])
    Rj = np.array([poses[v][0] for v in j])
    ti = np.array([poses[v][1] for v in i])
    tj = np.array([poses[v][1] for v in j])
    rot = Rj - Ri @ Rm
    tra = tj - ti - np.einsum("mab,mb->ma", Ri, tm)
    return float(np.sum(kappa * np.sum(rot**2, axis=(1, 2))) + np.sum(tau * np.sum(tra**2, axis=1)))


def se_sync_objective(path, poses):
    """SE-Sync's objective as its reference implementation builds it from the file (None in 2-D):
    R_ij from Eigen's toRotationMatrix() formula applied to the printed, not normalised,
    quaternion, and the rotation term kappa (2d - 2 <R_j, R_i R_ij>), the connection Laplacian's
    (docs/certified-pose-graph.md, "The g2o quaternions"), at poses = {id: (R, t)}."""
    import numpy as np

    d, i, j, _, tm, kappa, tau = read_g2o_edges(path)
    if d != 3:
        return None
    with open(path) as f:
        q = np.array([[float(x) for x in line.split()[6:10]] for line in f if line.startswith("EDGE_SE3:QUAT")])
    Rm = quaternion_matrices(q)  # the formula assumes a unit quaternion; SE-Sync applies it to q as printed
    Ri = np.array([poses[v][0] for v in i])
    Rj = np.array([poses[v][0] for v in j])
    ti = np.array([poses[v][1] for v in i])
    tj = np.array([poses[v][1] for v in j])
    rot = np.sum(kappa * (2 * d - 2 * np.einsum("mab,mab->m", Rj, Ri @ Rm)))
    tra = np.sum(tau * np.sum((tj - ti - np.einsum("mab,mb->ma", Ri, tm)) ** 2, axis=1))
    return float(rot + tra)


def g2o_poses(path):
    """{id: (R, t)} of a g2o file's vertices (unit quaternions normalised)."""
    import numpy as np

    out = {}
    with open(path) as f:
        for line in f:
            tok = line.split()
            if tok and tok[0] == "VERTEX_SE3:QUAT":
                v = np.array([float(x) for x in tok[2:]])
                out[int(tok[1])] = (quaternion_matrices((v[3:] / np.linalg.norm(v[3:]))[None])[0], v[:3])
            elif tok and tok[0] == "VERTEX_SE2":
                x, y, th = (float(x) for x in tok[2:])
                out[int(tok[1])] = (np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]]), np.array([x, y]))
    return out


def gtsam_poses(values, d):
    """{id: (R, t)} of a gtsam.Values of Pose3 / Pose2."""
    import numpy as np

    out = {}
    for k in values.keys():  # noqa: SIM118 (a gtsam.Values is not iterable)
        if d == 3:
            p = values.atPose3(k)
            out[int(k)] = (np.asarray(p.rotation().matrix()), np.asarray(p.translation()))
        else:
            p = values.atPose2(k)
            c, s_ = np.cos(p.theta()), np.sin(p.theta())
            out[int(k)] = (np.array([[c, -s_], [s_, c]]), np.array([p.x(), p.y()]))
    return out


def write_with_poses(src, dst, values, d):
    """src's records with its vertices replaced by the poses of a gtsam.Values (17 digits)."""
    with open(src) as f, open(dst, "w") as out:
        for line in f:
            tok = line.split()
            if tok and tok[0] in ("VERTEX_SE3:QUAT", "VERTEX_SE2"):
                k = int(tok[1])
                if d == 3:
                    p = values.atPose3(k)
                    t, q = p.translation(), p.rotation().toQuaternion()
                    nums = [t[0], t[1], t[2], q.x(), q.y(), q.z(), q.w()]
                else:
                    p = values.atPose2(k)
                    nums = [p.x(), p.y(), p.theta()]
                out.write(" ".join([tok[0], tok[1]] + ["%.17g" % x for x in nums]) + "\n")
            else:
                out.write(line)


def in_process_seconds(path, repeats):
    """kinema's certified-then-refined solve timed as GTSAM's is: in one process, the graph read once,
    wall time of `PoseGraph.optimize(init="certified")` (the certified solve and the refinement, the
    same C++ code as `kinema pgo --certify`), median of the repeats after a first call; None
    without the Python package."""
    import time

    try:
        import kinema
    except ImportError:
        return None
    g = kinema.PoseGraph.read_g2o(path)
    times = []
    for _ in range(repeats + 1):
        t = time.perf_counter()
        g.optimize(init="certified")
        times.append(time.perf_counter() - t)
    return statistics.median(times[1:])


def gtsam_rows(a, name, path, tmp, cert_run, certify_s, refine_s, gtsam_problem, gtsam_run):
    """The GTSAM table's rows for one graph: LM from the file's odometry and from kinema's chordal start."""
    import gtsam

    edges = read_g2o_edges(path)
    d = edges[0]
    start = os.path.join(tmp, "chordal_start.g2o")
    write_start(a.kinema, path, "chordal", start)
    c = cert_run["certificate"]
    warm = in_process_seconds(path, a.repeats)
    rows = []
    for label, initial_path in (("odometry", None), ("chordal", start)):
        graph, initial = gtsam_problem(path, initial_path)
        runs = [gtsam_run(graph, initial) for _ in range(a.repeats)]
        opt = gtsam.LevenbergMarquardtOptimizer(graph, initial, gtsam.LevenbergMarquardtParams())
        result = opt.optimize()
        f = chordal_cost(edges, gtsam_poses(result, d))
        out = os.path.join(tmp, "gtsam_result.g2o")
        write_with_poses(path, out, result, d)
        js = os.path.join(tmp, "g.json")
        k = run_json([a.kinema, "pgo", out, "--init", "odometry", "--max-iterations", "1", "--quiet", "--json", js], js)
        rows.append(
            "| %s | %s | %.3f | %d | %.10g | %.10g | %.12g | %+.1e | %.3f | %s | %.10g |"
            % (
                name,
                label,
                statistics.median([r[0] for r in runs]),
                runs[-1][2],
                graph.error(result),
                k["initial_cost"],
                f,
                (f - c["chordal_cost"]) / c["chordal_cost"],
                certify_s + refine_s,
                "-" if warm is None else "%.3f" % warm,
                cert_run["final_cost"],
            )
        )
        print(rows[-1], flush=True)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kinema", default=os.path.join(REPO, "build", "apps", "kinema", "kinema"))
    ap.add_argument("--data", default=os.path.join(REPO, "..", "shared", "data", "posegraph"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--sets", default=",".join(DEFAULT_SETS))
    ap.add_argument("--gtsam", action="store_true")
    ap.add_argument(
        "--se-sync-objective",
        action="store_true",
        help="also evaluate SE-Sync's objective (printed quaternions) at kinema's certified poses (needs NumPy)",
    )
    ap.add_argument("--out")
    a = ap.parse_args()
    if a.gtsam:
        sys.path.insert(0, HERE)
        from run_benchmark import gtsam_problem, gtsam_run
    lines = [
        "| data set | certified f* | SE-Sync f* | rel. diff. | lambda_min (rank) | lower bound "
        "| certify s | excl. init s | refine s | refined 1/2 chi2 | chordal+LM s | chordal+LM 1/2 chi2 | GTSAM LM s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    g_lines = [
        "| data set | GTSAM start | GTSAM LM s | iterations | GTSAM error() | kinema 1/2 chi2 | chordal f "
        "| f vs certified f* | kinema certify + refine s | in one process s | refined 1/2 chi2 |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    s_lines = [
        "| data set | kinema f* (unit quaternions) | SE-Sync's objective at kinema's poses | SE-Sync f* | rel. diff. |",
        "|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.sets.split(","):
            path = os.path.join(a.data, name + ".g2o")
            js = os.path.join(tmp, "s.json")
            runs, plain = [], []
            for _ in range(a.repeats):
                runs.append(run_json([a.kinema, "pgo", path, "--certify", "--quiet", "--json", js], js))
                plain.append(run_json([a.kinema, "pgo", path, "--quiet", "--json", js], js))
            c = runs[-1]["certificate"]
            med = lambda xs: statistics.median(xs)  # noqa: E731
            cert_s = med([r["certificate"]["total_seconds"] for r in runs])
            excl_s = med([r["certificate"]["total_seconds"] - r["certificate"]["init_seconds"] for r in runs])
            refine_s = med([r["solve_seconds"] for r in runs])
            plain_s = med([p["init_seconds"] + p["solve_seconds"] for p in plain])
            g_time = "-"
            if a.gtsam:
                rows = gtsam_rows(a, name, path, tmp, runs[-1], cert_s, refine_s, gtsam_problem, gtsam_run)
                g_lines += rows
                g_time = rows[0].split(" | ")[2]
            ref = SE_SYNC_F_STAR.get(name)
            rel = "-" if ref is None else "%+.1e" % ((c["chordal_cost"] - ref) / ref)
            row = "| %s | %.12g | %s | %s | %.1e (%d) | %.12g | %.3f | %.3f | %.3f | %.10g | %.3f | %.10g | %s |" % (
                name,
                c["chordal_cost"],
                "-" if ref is None else "%.12g" % ref,
                rel,
                c["lambda_min"] if c["lambda_min"] is not None else float("nan"),
                c["rank"],
                c["dual_lower_bound"] if c["dual_lower_bound"] is not None else float("nan"),
                cert_s,
                excl_s,
                refine_s,
                runs[-1]["final_cost"],
                plain_s,
                plain[-1]["final_cost"],
                g_time,
            )
            lines.append(row)
            print(row, flush=True)
            if a.se_sync_objective and ref is not None:
                cert_poses = os.path.join(tmp, "certified.g2o")
                write_start(a.kinema, path, "certified", cert_poses)
                f_se = se_sync_objective(path, g2o_poses(cert_poses))
                if f_se is not None:
                    s_lines.append(
                        "| %s | %.12g | %.12g | %.12g | %+.1e |"
                        % (name, c["chordal_cost"], f_se, ref, (f_se - ref) / ref)
                    )
                    print(s_lines[-1], flush=True)
    table = "\n".join(lines)
    if a.gtsam:
        table += "\n\n" + "\n".join(g_lines)
    if a.se_sync_objective:
        table += "\n\n" + "\n".join(s_lines)
    print()
    print(table)
    if a.out:
        with open(a.out, "w") as f:
            f.write(table + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
