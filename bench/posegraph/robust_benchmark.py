#!/usr/bin/env python3
"""Outlier-robust pose-graph optimisation: kinema pgo --robust gnc vs GTSAM's GncOptimizer (TLS).

usage: python bench/posegraph/robust_benchmark.py [--kinema build/apps/kinema/kinema]
           [--data ../shared/data/posegraph] [--sets sphere2500,parking-garage,intel,M3500]
           [--fractions 0.1,0.3,0.5,0.7] [--seed 2026] [--repeats 1] [--out table.md]
           [--time-limit SECONDS]

Run it with an interpreter that has `gtsam` and numpy (bench/README.md). For each data set:
  1. the outlier-free optimum: `kinema pgo SET.g2o --robust none --init chordal` (the reference);
  2. for each fraction F: corrupt_g2o.py adds false loop closures until F of the loop closures
     are false (fixed seed), then, in the same run and from the same start,
       kinema: `kinema pgo CORRUPT.g2o --robust gnc --write-initial START.g2o` (defaults: TLS, the
               chi-square 0.99 threshold, odometry edges known inliers, chordal start over them);
       GTSAM:  GncLMOptimizer(TLS, default GncLMParams: mu step 1.4, 100 steps, relative cost
               tolerance 1e-5, weight tolerance 1e-4), setInlierCostThresholdsAtProbability(0.99)
               (the same threshold), the odometry factors and the prior on the first pose as known
               inliers, starting from START.g2o;
  3. the pose errors of each result against the reference (translation: |t - t_ref|; rotation:
     the angle of R_ref^T R), max and RMS, the RMS translation error relative to the extent of the
     graph (largest side of the bounding box of the reference positions), the precision and recall
     of the edges reported as outliers (kinema: its summary; GTSAM: weight < 0.5), and the time:
     kinema's whole run (`total_seconds` of --json: reading the file, initialisation, the GNC
     steps and every test after them) and the CPU time of its process; GTSAM's optimizer
     construction + optimize() (its file reading excluded), wall and CPU.
The cases run fraction by fraction (every set at 10 %, then every set at 30 %, ...), so that a run
stopped early has the lower fractions of every set; the table lists them set by set.
--time-limit S stops a run of either tool that takes longer than S seconds of wall time (GTSAM runs
in a child process for this): its row then has no errors, "stopped" and "> S" as its time, and the
ratio is a lower bound when GTSAM was stopped (an upper bound when kinema was).
"""

import argparse
import json
import math
import multiprocessing
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import gtsam
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_SETS = ["sphere2500", "parking-garage", "intel", "M3500"]


def read_poses(path):
    """id -> (translation, rotation matrix) of the VERTEX records of a g2o file."""
    out = {}
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "VERTEX_SE3:QUAT":
                t = np.array([float(x) for x in p[2:5]])
                x, y, z, w = (float(v) for v in p[5:9])
                out[int(p[1])] = (t, gtsam.Rot3.Quaternion(w, x, y, z).matrix())
            elif p[0] == "VERTEX_SE2":
                t = np.array([float(x) for x in p[2:4]])
                c, s = math.cos(float(p[4])), math.sin(float(p[4]))
                out[int(p[1])] = (t, np.array([[c, -s], [s, c]]))
    return out


def values_poses(values, d3):
    out = {}
    keys = values.keys()  # a gtsam.Values is not iterable
    for k in keys:
        if d3:
            T = values.atPose3(k)
            out[k] = (np.array(T.translation()), T.rotation().matrix())
        else:
            T = values.atPose2(k)
            out[k] = (np.array([T.x(), T.y()]), T.rotation().matrix())
    return out


def pose_errors(est, ref):
    te, re = [], []
    for k, (t_ref, R_ref) in ref.items():
        t, R = est[k]
        te.append(float(np.linalg.norm(t - t_ref)))
        M = R_ref.T @ R
        if M.shape[0] == 3:
            c = (np.trace(M) - 1) / 2
            re.append(math.acos(max(-1.0, min(1.0, c))))
        else:
            re.append(abs(math.atan2(M[1, 0], M[0, 0])))
    te, re = np.array(te), np.array(re)
    return {
        "t_max": float(te.max()),
        "t_rms": float(np.sqrt(np.mean(te**2))),
        "r_max": float(re.max()),
        "r_rms": float(np.sqrt(np.mean(re**2))),
    }


def precision_recall(flagged, false):
    flagged, false = set(flagged), set(false)
    hit = len(flagged & false)
    return (hit / len(flagged) if flagged else 1.0), (hit / len(false) if false else 1.0)


def is_3d(path):
    with open(path) as f:
        for line in f:
            tag = line.split(maxsplit=1)[0] if line.strip() else ""
            if tag.startswith(("VERTEX_SE3", "EDGE_SE3")):
                return True
            if tag.startswith(("VERTEX_SE2", "EDGE_SE2")):
                return False
    raise ValueError(path + ": no SE2/SE3 records")


def gtsam_gnc(graph_path, start_path, d3):
    graph, _ = gtsam.readG2o(graph_path, d3)
    _, initial = gtsam.readG2o(start_path, d3)
    known = []
    for k in range(graph.size()):
        keys = graph.at(k).keys()
        if abs(int(keys[1]) - int(keys[0])) == 1:
            known.append(k)
    first = min(initial.keys())
    if d3:
        graph.add(gtsam.PriorFactorPose3(first, initial.atPose3(first), gtsam.noiseModel.Isotropic.Sigma(6, 1e-6)))
    else:
        graph.add(gtsam.PriorFactorPose2(first, initial.atPose2(first), gtsam.noiseModel.Isotropic.Sigma(3, 1e-6)))
    known.append(graph.size() - 1)
    n_edges = graph.size() - 1
    t, c = time.perf_counter(), time.process_time()
    params = gtsam.GncLMParams(gtsam.LevenbergMarquardtParams())
    params.setLossType(gtsam.GncLossType.TLS)
    params.setKnownInliers(known)
    opt = gtsam.GncLMOptimizer(graph, initial, params)
    opt.setInlierCostThresholdsAtProbability(0.99)
    result = opt.optimize()
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    weights = np.array(opt.getWeights())
    flagged = [k for k in range(n_edges) if weights[k] < 0.5]
    return values_poses(result, d3), flagged, wall, cpu


def _gtsam_child(conn, graph_path, start_path, d3):
    conn.send(gtsam_gnc(graph_path, start_path, d3))
    conn.close()


def gtsam_gnc_limited(graph_path, start_path, d3, limit):
    """gtsam_gnc, in a child process stopped after `limit` seconds (None when it was)."""
    if not limit:
        return gtsam_gnc(graph_path, start_path, d3)
    parent, child = multiprocessing.Pipe(duplex=False)
    proc = multiprocessing.get_context("fork").Process(target=_gtsam_child, args=(child, graph_path, start_path, d3))
    proc.start()
    child.close()
    result = parent.recv() if parent.poll(limit) else None
    if result is None:
        proc.kill()
    proc.join()
    return result


def kinema_run(exe, path, tmp, extra, tag, limit=None):
    """kinema pgo's JSON summary and output file, or None when it ran past `limit` seconds."""
    js = os.path.join(tmp, tag + ".json")
    out = os.path.join(tmp, tag + ".g2o")
    cmd = [exe, "pgo", path, "--quiet", "--json", js, "--output", out] + extra
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    try:
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=limit or None)
    except subprocess.TimeoutExpired:
        return None
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr}")
    with open(js) as f:
        summary = json.load(f)
    summary["process_cpu_seconds"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return summary, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kinema", default=os.path.join(REPO, "build", "apps", "kinema", "kinema"))
    ap.add_argument("--data", default=os.path.join(REPO, "..", "shared", "data", "posegraph"))
    ap.add_argument("--sets", default=",".join(DEFAULT_SETS))
    ap.add_argument("--fractions", default="0.1,0.3,0.5,0.7")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--repeats", type=int, default=1, help="timed runs of each optimiser (median)")
    ap.add_argument("--time-limit", type=float, default=0, help="seconds per run of either tool (0: none)")
    ap.add_argument("--out")
    a = ap.parse_args()
    if not os.path.isdir(a.data):
        print(f"no data folder at {a.data}: nothing to benchmark")
        return 0
    limit = a.time_limit or None
    rows = []
    load_before = os.getloadavg()
    sets = a.sets.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        refs = {}
        for name in sets:
            path = os.path.join(a.data, name + ".g2o")
            if not os.path.exists(path):
                print(f"skipping {name}: {path} not found")
                continue
            _, ref_path = kinema_run(a.kinema, path, tmp, ["--robust", "none", "--init", "chordal"], "ref-" + name)
            ref = read_poses(ref_path)
            pos = np.array([t for t, _ in ref.values()])
            refs[name] = (path, is_3d(path), ref, float((pos.max(axis=0) - pos.min(axis=0)).max()))
        for fraction in (float(x) for x in a.fractions.split(",")):
            for name in sets:
                if name not in refs:
                    continue
                path, d3, ref, extent = refs[name]
                bad = os.path.join(tmp, "corrupt.g2o")
                truth_path = os.path.join(tmp, "truth.json")
                subprocess.run(
                    [sys.executable, os.path.join(HERE, "corrupt_g2o.py"), path, bad, "--fraction", str(fraction)]
                    + ["--seed", str(a.seed), "--truth", truth_path],
                    check=True,
                    stdout=subprocess.DEVNULL,
                )
                with open(truth_path) as f:
                    false = json.load(f)["false_edges"]
                start = os.path.join(tmp, "start.g2o")
                k_runs, g_runs = [], []
                for r in range(a.repeats):
                    extra = ["--robust", "gnc"] + (["--write-initial", start] if r == 0 else [])
                    k_runs.append(kinema_run(a.kinema, bad, tmp, extra, "gnc", limit))
                    g_runs.append(gtsam_gnc_limited(bad, start, d3, limit))
                base = {"set": name, "false_fraction": fraction, "false_edges": len(false)}
                if all(k_runs):
                    k, k_out = k_runs[0]
                    k_p, k_r = precision_recall([o["edge"] for o in k["outliers"]], false)
                    k_row = {
                        **pose_errors(read_poses(k_out), ref),
                        "precision": k_p,
                        "recall": k_r,
                        "seconds": statistics.median(x[0]["total_seconds"] for x in k_runs),
                        "cpu_seconds": statistics.median(x[0]["process_cpu_seconds"] for x in k_runs),
                        "gnc_steps": k["gnc_iterations"],
                        "converged": k["converged"],
                    }
                else:
                    k_row = {"stopped": limit}
                if all(g_runs):
                    g_poses, g_flagged = g_runs[0][0], g_runs[0][1]
                    g_p, g_r = precision_recall(g_flagged, false)
                    g_row = {
                        **pose_errors(g_poses, ref),
                        "precision": g_p,
                        "recall": g_r,
                        "seconds": statistics.median(x[2] for x in g_runs),
                        "cpu_seconds": statistics.median(x[3] for x in g_runs),
                    }
                else:
                    g_row = {"stopped": limit}
                for tool, row in (("kinema", k_row), ("GTSAM", g_row)):
                    row = {**base, "tool": tool, **row}
                    if "t_rms" in row:
                        row["t_rms_rel"] = row["t_rms"] / extent
                    rows.append(row)
                    print(json.dumps(row), flush=True)
                write_table(rows, a.out, load_before, sets)
    write_table(rows, a.out, load_before, sets, final=True)
    return 0


def write_table(rows, out, load_before, sets, final=False):
    """The table of the rows so far (kinema and GTSAM rows in pairs, set by set), printed at the
    end and written to `out` after every case, so that a long run leaves its partial results."""
    lines = [
        "| data set | false | tool | t err max | t err RMS | RMS / extent | rot err max [rad] | rot err RMS "
        "| precision | recall | time s | CPU s | GTSAM / kinema (wall, CPU) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    pairs = sorted(zip(rows[::2], rows[1::2]), key=lambda p: (sets.index(p[0]["set"]), p[0]["false_fraction"]))
    for k, g in pairs:
        if "stopped" in k or "stopped" in g:
            bound = ">" if "stopped" in g else "<"
            ratio = (
                "-"
                if "stopped" in k and "stopped" in g
                else bound + " %.1fx (wall)" % ((g.get("seconds") or g["stopped"]) / (k.get("seconds") or k["stopped"]))
            )
        else:
            ratio = "%.1fx, %.1fx" % (g["seconds"] / k["seconds"], g["cpu_seconds"] / k["cpu_seconds"])
        for r in (k, g):
            head = "| %s | %d%% (%d) | %s |" % (r["set"], round(100 * r["false_fraction"]), r["false_edges"], r["tool"])
            if "stopped" in r:
                body = " stopped | | | | | | | > %.0f | | %s |" % (r["stopped"], ratio if r is k else "")
            else:
                body = " %.2e | %.2e | %.1e | %.2e | %.2e | %.3f | %.3f | %.2f | %.2f | %s |" % (
                    r["t_max"],
                    r["t_rms"],
                    r["t_rms_rel"],
                    r["r_max"],
                    r["r_rms"],
                    r["precision"],
                    r["recall"],
                    r["seconds"],
                    r["cpu_seconds"],
                    ratio if r is k else "",
                )
            lines.append(head + body)
    load = os.getloadavg()[0]
    table = "\n".join(lines) + f"\n\nload average (1 min) at the start {load_before[0]:.1f}, now {load:.1f}\n"
    if final:
        print()
        print(table)
    if out:
        with open(out, "w") as f:
            f.write(table)


if __name__ == "__main__":
    sys.exit(main())
