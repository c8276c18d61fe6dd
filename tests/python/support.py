"""What the Python tests share: the list of groups every generic test runs over, the Euler
sequences and special quaternions (conftest.py turns GROUPS into the `G` fixture), and a small
noisy pose graph."""

import numpy as np
from kinema import SE2, SE3, SE23, SO2, SO3, Sim2, Sim3

# Every group the generic tests run over (the `G` fixture; hypothesis tests sample from GROUPS).
# A new group is one more entry here (docs/adding-a-group.md).
GROUPS = [SO2, SE2, SO3, SE3, SE23, Sim2, Sim3]

ALL_SEQUENCES = [a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b and b != c]
ALL_SEQUENCES = ALL_SEQUENCES + [s.upper() for s in ALL_SEQUENCES]


def special_quaternions():
    """Identity, half turns, quarter turns, near-π and tiny rotations (x, y, z, w)."""
    s = np.sqrt(0.5)
    qs = [
        [0, 0, 0, 1],
        [0, 0, 0, -1],
        [1, 0, 0, 0],
        [0, 1, 0, 0],
        [0, 0, 1, 0],
        [-1, 0, 0, 0],
        [s, 0, 0, s],
        [0, s, 0, s],
        [0, 0, s, s],
        [-s, 0, 0, s],
        [s, s, 0, 0],
        [0.5, 0.5, 0.5, 0.5],
        [1e-9, 0, 0, 1],
        [0, 1e-13, 0, 1],
        [1, 1e-7, 0, 1e-7],
        [1, 0, 0, -1e-9],
        [0, -1, 1e-8, 0],
    ]
    return np.array(qs, dtype=float)


def sphere_measurements(rings=4, per_ring=6, sigma=(0.05, 0.01), seed=11, translation_weights=(1, 1, 1), rng=None):
    """A small 3-D graph like `kinema pgo`'s synthetic sphere: odometry and one loop closure per
    pose, measurements with noise of standard deviations sigma = (translation, rotation), and the
    information diag(w / σ_t², 1 / σ_r²) with per-axis translation weights w. Draws from rng (a
    generator the caller goes on using) or a new one seeded with seed. Returns the truth, the
    edges' ends i and j, the measurements and the information."""
    rng = np.random.default_rng(seed) if rng is None else rng
    n = rings * per_ring
    lat = -np.pi / 2 + np.pi * (np.arange(n) // per_ring + 1) / (rings + 1)
    lon = 2 * np.pi * (np.arange(n) % per_ring) / per_ring
    xyz = 5 * np.c_[np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)]
    truth = SE3.from_components(xyz, SO3.from_rotvec(np.c_[lon * 0, lat, lon]))
    i = np.r_[np.arange(n - 1), np.arange(n - per_ring)]
    j = np.r_[np.arange(1, n), np.arange(per_ring, n)]
    noise = np.c_[sigma[0] * rng.standard_normal((len(i), 3)), sigma[1] * rng.standard_normal((len(i), 3))]
    z = (truth[i].inv() * truth[j]) * SE3.exp(noise)
    info = np.diag([w / sigma[0] ** 2 for w in translation_weights] + [1 / sigma[1] ** 2] * 3)
    return truth, i, j, z, info
