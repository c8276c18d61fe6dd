"""Benchmark of kinema's Python package against SciPy and numpy-quaternion, in one run.

    .venv/bin/python bench/python/bench_rotations.py            # print the tables
    .venv/bin/python bench/python/bench_rotations.py --write    # also update bench/README.md
    .venv/bin/python bench/python/bench_rotations.py --baseline OTHER/bin/python
                                    # also compare with another kinema installation (an older build)

Batch operations run at N = 10⁶ in float64. Each is compared with a memory-bandwidth floor measured
in the same run (the bytes the operation must read and write, divided by the copy bandwidth of this
machine: a NumPy copy of a 256 MB array, counted as read + write) and, for the conversions whose
cost is trigonometry, with a compute floor measured in the same run: the time of the sin/cos,
atan2 and hypot calls each element needs, run over arrays of the same count by kinema's vector
math (``kinema._kinema.vector_sincos`` etc.). The peers are SciPy's ``Rotation`` and, for
composition and application, numpy-quaternion. Single-element compose and apply are timed as
Python calls (the whole ``a * b``, ``r.apply(v)`` expression). Times are the best of several
repetitions. Not a test: nothing here asserts.

``--baseline`` compares this kinema with another installation (e.g. the package of an older
commit, in its own venv) by running the same kinema cases in worker processes, three per
installation, and alternating them call by call: both see the same load at the same moment, and
no installation's result hangs on where one process's address space put its arrays. The
ratio is taken on the process CPU time of each call (best of the repetitions), which on a shared
machine is far steadier than wall time; the wall-time ratio is printed beside it.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time
import timeit
from pathlib import Path

import kinema
import numpy as np
from kinema import SO3

try:
    import scipy
    from scipy.spatial.transform import Rotation as R
except ImportError:  # pragma: no cover
    R = None
try:
    import quaternion as npq  # numpy-quaternion
except ImportError:  # pragma: no cover
    npq = None

N = 1_000_000
MB = 1e6
D = 8  # bytes per float64


def best(f, repeat=7, number=1):
    f()  # warm-up (page faults of first allocations, caches)
    return min(timeit.repeat(f, repeat=repeat, number=number)) / number


def copy_bandwidth():
    """Bytes per second of a large NumPy copy, counting the bytes read and the bytes written."""
    src = np.random.default_rng(0).random(32 * 1024 * 1024)  # 256 MB
    dst = np.empty_like(src)
    t = best(lambda: np.copyto(dst, src), repeat=5)
    return 2 * src.nbytes / t


def data():
    rng = np.random.default_rng(1)
    qa, qb = rng.normal(size=(N, 4)), rng.normal(size=(N, 4))
    v = rng.normal(size=(N, 3))
    ang = rng.uniform(-3, 3, size=(N, 3))
    return qa, qb, v, ang


# name → (bytes moved, kinema call(a, b, v, ang, rotvec, mats))
def kinema_cases(qa, qb, v, ang):
    a, b = SO3.from_quat(qa), SO3.from_quat(qb)
    rotvec, mats = a.as_rotvec(), a.as_matrix()
    return {
        "compose `a * b`": (N * (4 + 4 + 4) * D, lambda: a * b),
        "apply `r.apply(v)`": (N * (4 + 3 + 3) * D, lambda: a.apply(v)),
        "inverse `r.inv()`": (N * (4 + 4) * D, lambda: a.inv()),
        "from_quat": (N * (4 + 4) * D, lambda: SO3.from_quat(qa)),
        "from_euler('xyz')": (N * (3 + 4) * D, lambda: SO3.from_euler("xyz", ang)),
        "as_euler('xyz')": (N * (4 + 3) * D, lambda: a.as_euler("xyz")),
        "from_rotvec": (N * (3 + 4) * D, lambda: SO3.from_rotvec(rotvec)),
        "as_rotvec": (N * (4 + 3) * D, lambda: a.as_rotvec()),
        "from_matrix": (N * (9 + 4) * D, lambda: SO3.from_matrix(mats)),
        "as_matrix": (N * (4 + 9) * D, lambda: a.as_matrix()),
    }


def scipy_cases(qa, qb, v, ang):
    ra, rb = R.from_quat(qa), R.from_quat(qb)
    rotvec, mats = ra.as_rotvec(), ra.as_matrix()
    return {
        "compose `a * b`": lambda: ra * rb,
        "apply `r.apply(v)`": lambda: ra.apply(v),
        "inverse `r.inv()`": lambda: ra.inv(),
        "from_quat": lambda: R.from_quat(qa),
        "from_euler('xyz')": lambda: R.from_euler("xyz", ang),
        "as_euler('xyz')": lambda: ra.as_euler("xyz"),
        "from_rotvec": lambda: R.from_rotvec(rotvec),
        "as_rotvec": lambda: ra.as_rotvec(),
        "from_matrix": lambda: R.from_matrix(mats),
        "as_matrix": lambda: ra.as_matrix(),
    }


def npq_cases(qa, qb, v, ang):
    def quats(q):  # unit quaternions in numpy-quaternion's (w, x, y, z) order
        return npq.as_quat_array(np.ascontiguousarray(np.roll(q / np.linalg.norm(q, axis=1)[:, None], 1, axis=1)))

    A, B = quats(qa), quats(qb)
    V = npq.from_vector_part(v)
    mats = npq.as_rotation_matrix(A)
    return {
        "compose `a * b`": lambda: A * B,
        # q v q* for each pair (numpy-quaternion's rotate_vectors rotates every vector by every q).
        "apply `r.apply(v)`": lambda: npq.as_vector_part(A * V * np.conjugate(A)),
        "inverse `r.inv()`": lambda: np.conjugate(A),
        "as_matrix": lambda: npq.as_rotation_matrix(A),
        "from_matrix": lambda: npq.from_rotation_matrix(mats),
        "from_rotvec": lambda: npq.from_rotation_vector(v),
        "as_rotvec": lambda: npq.as_rotation_vector(A),
    }


# The vector-math calls each element of a conversion needs (rotation/euler_batch.hpp,
# rotation/rotvec_batch.hpp): from_euler three half-angle sincos, as_euler two hypot and three
# atan2, from_rotvec one sincos, as_rotvec one atan2.
COMPUTE = {
    "from_euler('xyz')": {"sincos": 3},
    "as_euler('xyz')": {"hypot": 2, "atan2": 3},
    "from_rotvec": {"sincos": 1},
    "as_rotvec": {"atan2": 1},
}


def vector_math_times():
    """Seconds per N calls of each vector-math function (kinema's, over whole arrays)."""
    k = kinema._kinema
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-3, 3, size=N), rng.uniform(-3, 3, size=N)
    s, c, o = np.empty(N), np.empty(N), np.empty(N)
    return {
        "sincos": best(lambda: k.vector_sincos(x, s, c)),
        "atan2": best(lambda: k.vector_atan2(y, x, o)),
        "hypot": best(lambda: k.vector_hypot(x, y, o)),
    }


def single_times():
    a1, b1 = SO3.random(rng=0), SO3.random(rng=1)
    v1 = np.array([0.1, 0.2, 0.3])
    n = 200_000
    return {
        "single compose `a * b`": best(lambda: a1 * b1, repeat=5, number=n),
        "single apply `r.apply(v)`": best(lambda: a1.apply(v1), repeat=5, number=n),
    }


def kinema_times(threads):
    qa, qb, v, ang = data()
    cases = kinema_cases(qa, qb, v, ang)
    out = {"batch": {}, "threads": {}, "bytes": {}}
    for name, (nbytes, f) in cases.items():
        out["bytes"][name] = nbytes
        out["batch"][name] = best(f)
        kinema.set_num_threads(threads)
        out["threads"][name] = best(f)
        kinema.set_num_threads(1)
    out["single"] = single_times()
    return out


def scalar_conversion_times():
    """The conversions with KINEMA_VECTOR_MATH=scalar (std:: sin/cos/atan2/hypot), in a subprocess."""
    env = dict(os.environ, KINEMA_VECTOR_MATH="scalar")
    out = subprocess.run(
        [sys.executable, __file__, "--conversions-only"], env=env, capture_output=True, text=True, check=True
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def conversion_times():
    qa, qb, v, ang = data()
    cases = kinema_cases(qa, qb, v, ang)
    return {name: best(cases[name][1]) for name in COMPUTE}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--write", action="store_true", help="update the table in bench/README.md")
    ap.add_argument("--threads", type=int, default=2, help="also time kinema with this many threads")
    ap.add_argument("--baseline", help="the python of another kinema installation to time in the same run")
    ap.add_argument("--conversions-only", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker()
        return
    if args.conversions_only:
        print(json.dumps(conversion_times()))
        return

    bw = copy_bandwidth()
    ours = kinema_times(args.threads)
    base = compare_with(args.baseline) if args.baseline else None
    qa, qb, v, ang = data()
    peers = {}
    if R is not None:
        peers["SciPy"] = {name: best(f, repeat=3) for name, f in scipy_cases(qa, qb, v, ang).items()}
        ra, rb = R.from_quat(qa[:1])[0], R.from_quat(qb[:1])[0]
        v1 = np.array([0.1, 0.2, 0.3])
        peers["SciPy"]["single compose `a * b`"] = best(lambda: ra * rb, repeat=3, number=20_000)
        peers["SciPy"]["single apply `r.apply(v)`"] = best(lambda: ra.apply(v1), repeat=3, number=20_000)
    if npq is not None:
        peers["numpy-quaternion"] = {name: best(f) for name, f in npq_cases(qa, qb, v, ang).items()}
        a1, b1 = npq.quaternion(1, 0, 0, 0), npq.quaternion(0.5, 0.5, 0.5, 0.5)
        peers["numpy-quaternion"]["single compose `a * b`"] = best(lambda: a1 * b1, repeat=5, number=200_000)
    vm = vector_math_times()
    scalar = scalar_conversion_times() if kinema._kinema.vector_math != "scalar" else {}
    lines = report(bw, ours, base, args.baseline, peers, vm, scalar, args.threads)
    table = "\n".join(lines)
    print(table)
    if args.write:
        write_readme(table)


# ---- --baseline: two installations, alternated call by call ------------------------------------
BASELINE_WORKERS = 3  # processes per installation (compare_with says why more than one)
BASELINE_REPEATS = 5  # calls per case and process
SINGLE_CALLS = 100_000  # single-element calls per timed repetition


def worker_cases():
    """What both workers time: the batch cases (by their names in kinema_cases) and single elements."""
    qa, qb, v, ang = data()
    cases = {name: f for name, (_, f) in kinema_cases(qa, qb, v, ang).items()}
    a1, b1 = SO3.random(rng=0), SO3.random(rng=1)
    v1 = np.array([0.1, 0.2, 0.3])

    def calls(f):
        def run():
            for _ in range(SINGLE_CALLS):
                f()

        return run

    cases["single compose `a * b`"] = calls(lambda: a1 * b1)
    cases["single apply `r.apply(v)`"] = calls(lambda: a1.apply(v1))
    return cases


def worker():
    """Serves timing requests on stdin (one case name per line): wall and CPU seconds of one call."""
    cases = worker_cases()
    for f in cases.values():
        f()  # warm-up
    print(json.dumps(list(cases)), flush=True)
    for line in sys.stdin:
        f = cases[line.rstrip("\n")]
        t0, c0 = time.perf_counter(), time.process_time()
        f()
        t1, c1 = time.perf_counter(), time.process_time()
        print(json.dumps([t1 - t0, c1 - c0]), flush=True)


def compare_with(baseline):
    """Per case: (this kinema's CPU time, the baseline's, CPU ratio, wall ratio), alternated calls.

    The baseline runs this same file (``--worker``), so it times the same cases through whatever
    of kinema's API it has; a case its kinema lacks makes it fail at start-up. Each installation
    runs in BASELINE_WORKERS processes and a case's time is the best over all of them: the
    memory-bound cases (as_matrix, apply) differ by up to 1.35x from one process to the next of
    the same installation (how many of a fresh 72 MB output's pages the kernel maps as huge pages
    is fixed per process: 205 page faults per as_matrix call in some, 716 in others, with
    11.1-11.8 ms against 12.1-15.1 ms), so one process per side compared a draw of that, not the
    code.
    """
    cmd = [__file__, "--worker"]
    env = dict(os.environ, PYTHONPATH="")  # each interpreter imports its own kinema
    sides = [
        [
            subprocess.Popen([exe, *cmd], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env, cwd="/")
            for _ in range(BASELINE_WORKERS)
        ]
        for exe in (sys.executable, baseline)
    ]
    names = [[json.loads(p.stdout.readline()) for p in procs] for procs in sides]
    first = names[0][0]
    if any(n != first for ns in names for n in ns):
        raise RuntimeError(f"the workers time different cases: {names}")
    out = {}
    for name in first:
        times = [[], []]
        for i in range(BASELINE_REPEATS):
            for j in range(BASELINE_WORKERS):
                for w in (0, 1) if (i + j) % 2 == 0 else (1, 0):  # alternate who goes first
                    p = sides[w][j]
                    p.stdin.write(name + "\n")
                    p.stdin.flush()
                    times[w].append(json.loads(p.stdout.readline()))
        wall = [min(t[0] for t in ts) for ts in times]
        cpu = [min(t[1] for t in ts) for ts in times]
        per = SINGLE_CALLS if name.startswith("single") else 1
        out[name] = (cpu[0] / per, cpu[1] / per, cpu[0] / cpu[1], wall[0] / wall[1])
    for procs in sides:
        for p in procs:
            p.stdin.close()
            p.wait()
    return out


def report(bw, ours, base, base_label, peers, vm, scalar, threads):
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"model name\s*:\s*(.*)", f.read())
            cpu = m.group(1) if m else cpu
    except OSError:
        pass
    try:
        load = "load average %.1f at the start" % os.getloadavg()[0]
    except OSError:
        load = "load average unknown"
    lines = [
        f"Machine: {cpu}, {os.cpu_count()} logical CPUs, {load}; Python {platform.python_version()}, "
        f"NumPy {np.__version__}"
        + (f", SciPy {scipy.__version__}" if R is not None else "")
        + (f", numpy-quaternion {npq.__version__}" if npq is not None else "")
        + f"; kinema vector math: {kinema._kinema.vector_math}.",
        f"Measured copy bandwidth (read + write): {bw / 1e9:.1f} GB/s. N = {N:,} float64; best of several "
        "runs; kinema single-threaded unless noted.",
        "",
    ]
    head = "| operation (N = 10⁶) | bandwidth floor | compute floor | kinema | kinema / max floor |"
    sep = "|---|---:|---:|---:|---:|"
    head += f" kinema, {threads} threads | fastest peer | kinema / fastest peer |"
    sep += "---:|---:|---:|"
    lines += [head, sep]
    for name, tk in ours["batch"].items():
        floor = ours["bytes"][name] / bw
        compute = sum(count * vm[fn] for fn, count in COMPUTE.get(name, {}).items())
        row = f"| {name} | {floor * 1e3:.2f} ms | " + (f"{compute * 1e3:.2f} ms" if compute else "—")
        row += f" | {tk * 1e3:.2f} ms | {tk / max(floor, compute):.1f}× |"
        peer = min(((p[name], n) for n, p in peers.items() if name in p), default=None)
        row += f" {ours['threads'][name] * 1e3:.2f} ms |"
        row += f" {peer[0] * 1e3:.2f} ms ({peer[1]}) | {tk / peer[0]:.3f} |" if peer else " — | — |"
        lines.append(row)
    lines += ["", "| single element (Python call) | kinema | fastest peer | kinema / fastest peer |"]
    lines.append("|---|---:|---:|---:|")
    for name, tk in ours["single"].items():
        row = f"| {name} | {tk * 1e9:.0f} ns |"
        peer = min(((p[name], n) for n, p in peers.items() if name in p), default=None)
        row += f" {peer[0] * 1e9:.0f} ns ({peer[1]}) | {tk / peer[0]:.3f} |" if peer else " — | — |"
        lines.append(row)
    lines += [
        "",
        "Compute floor: kinema's vector math over arrays of N elements, per call: "
        + ", ".join(f"{fn} {t * 1e3:.2f} ms" for fn, t in vm.items())
        + "; a conversion's floor is the sum over the calls each element needs (from_euler 3 sincos, "
        "as_euler 2 hypot + 3 atan2, from_rotvec 1 sincos, as_rotvec 1 atan2).",
    ]
    if base is not None:
        lines += [
            "",
            f"This kinema against `{base_label}` (`--baseline`), the same cases alternated call by call "
            f"in {BASELINE_WORKERS} processes per installation, best of {BASELINE_WORKERS * BASELINE_REPEATS} "
            "calls each; CPU time per call (per element call for single elements):",
            "",
            "| operation | now (CPU) | before (CPU) | now / before (CPU) | now / before (wall) |",
            "|---|---:|---:|---:|---:|",
        ]
        for name, (now, before, cpu_ratio, wall_ratio) in base.items():
            unit, scale = ("ns", 1e9) if name.startswith("single") else ("ms", 1e3)
            now_s, before_s = f"{now * scale:.2f} {unit}", f"{before * scale:.2f} {unit}"
            lines.append(f"| {name} | {now_s} | {before_s} | {cpu_ratio:.2f} | {wall_ratio:.2f} |")
    if scalar:
        lines += [
            "",
            "The same conversions with `KINEMA_VECTOR_MATH=scalar` (std:: sin/cos/atan2/hypot), same run:",
            "",
            "| conversion (N = 10⁶) | scalar | vector math | speed-up |",
            "|---|---:|---:|---:|",
        ]
        for name, ts in scalar.items():
            tk = ours["batch"][name]
            lines.append(f"| {name} | {ts * 1e3:.2f} ms | {tk * 1e3:.2f} ms | {ts / tk:.1f}× |")
    return lines


def write_readme(table):
    path = Path(__file__).resolve().parents[1] / "README.md"
    start, end = "<!-- python-bench:start -->", "<!-- python-bench:end -->"
    section = (
        f"{start}\n## Python package vs SciPy and numpy-quaternion\n\n"
        f"Command: `.venv/bin/python bench/python/bench_rotations.py {' '.join(sys.argv[1:])}` "
        f"(run on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}).\n\n{table}\n{end}"
    )
    text = path.read_text() if path.exists() else "# Benchmarks\n"
    if start in text and end in text:
        text = text[: text.index(start)] + section + text[text.index(end) + len(end) :]
    else:
        text = text.rstrip("\n") + "\n\n" + section + "\n"
    path.write_text(text)
    print(f"\nwrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
