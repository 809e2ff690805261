"""Cost of the virtual depth sensor: µs per scan by resolution and terrain, vs MuJoCo's rays.

solo12's default mounting (front of the base, 45° down, 60° x 50° field of view) at its
standing pose, on flat ground, the stepping stones (``stones``) and a rough heightfield
(±3 cm, 10 cm cells, rough under the robot too). For each resolution:
``HeightScanner.measure`` (ray cast, noise, the scan's arrays) per scan, and the same rays
cast by MuJoCo's ``mj_multiRay`` on the equivalent scene (a plane; boxes for the
platforms, stones and pit floors; an ``hfield`` of the same grid) — the peer, whose ranges
must agree with ours: to rounding on the plane and the boxes; on the heightfield MuJoCo's
two triangles per cell are another surface than our bilinear cell (the same at the grid
nodes), so a grazing ray may end centimetres away. Interleaved rounds; the table gives
the median and p99 over rounds, the ratio of our median to MuJoCo's, the share of a
real-time 1 kHz control loop the sensor costs at 20 Hz (``20 t_scan / 1 s``) and the
median / largest range difference to MuJoCo.

Usage: ``.venv/bin/python benchmarks/height_scan.py [--scans 200] [--rounds 7]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from quadwbc import models, sim
from quadwbc.sim.sensors import HeightScanModel, HeightScanner
from quadwbc.sim.sensors.height_scan import rotation_from_xyzw

RESOLUTIONS_DEG = (5.0, 2.5, 1.0, 0.5)
RATE_HZ = 20.0


def _mujoco_scene(terrain):
    """A MuJoCo model of ``terrain`` (flat or stones) with nothing else, or None."""
    try:
        import mujoco  # noqa: PLC0415 - the optional peer, a dev extra
    except ImportError:
        return None
    asset = ""
    if isinstance(terrain, sim.Flat):
        geoms = '<geom type="plane" size="50 50 0.1"/>'
    elif isinstance(terrain, sim.Heightfield):
        H = terrain.heights
        lo, span = float(H.min()), float(np.ptp(H))
        rx, ry = 0.5 * (terrain.nx - 1) * terrain.resolution, 0.5 * (terrain.ny - 1) * \
            terrain.resolution
        # MuJoCo's rows run along y from +y down (checked: its nodes match ours to the
        # float32 it stores), scaled to [0, 1]
        elevation = " ".join(f"{v:.17g}" for v in ((H.T[::-1] - lo) / span).ravel())
        asset = (f'<asset><hfield name="g" nrow="{terrain.ny}" ncol="{terrain.nx}" '
                 f'size="{rx} {ry} {span} 0.1" elevation="{elevation}"/></asset>')
        geoms = f'<geom type="hfield" hfield="g" pos="0 0 {lo}"/>'
    else:
        big, parts = 50.0, []
        cols = [(-big, terrain.x_start, 0.0)]
        x = terrain.x_start
        for a, b in terrain.stone_bounds():
            cols += [(x, a, -terrain.depth), (a, b, 0.0)]
            x = b
        cols += [(x, terrain.x_end, -terrain.depth), (terrain.x_end, big, 0.0)]
        for a, b, h in cols:  # a box per column, its top at h
            parts.append(f'<geom type="box" pos="{0.5 * (a + b)} 0 {h - 0.5}" '
                         f'size="{0.5 * (b - a)} {big} 0.5"/>')
        geoms = "".join(parts)
    m = mujoco.MjModel.from_xml_string(
        f"<mujoco>{asset}<worldbody>{geoms}</worldbody></mujoco>")
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)  # the geoms' world poses
    return mujoco, m, data


def _mujoco_ranges(scene, o, d, t_max):
    mujoco, m, data = scene
    n = len(d)
    geomid = np.empty(n, dtype=np.int32)
    dist = np.empty(n)
    mujoco.mj_multiRay(m, data, o, d.ravel(), None, 1, -1, geomid, dist, None, n, t_max)
    return np.where((geomid >= 0) & (dist <= t_max), dist, np.inf)


def main() -> None:
    """Print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scans", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    robot = models.load("solo12")
    q = np.array(sim.Simulator(robot).q)
    terrains = {"flat": sim.Flat(), "stones": sim.Stones(x_start=0.3),
                "heightfield": sim.Heightfield(amplitude=0.03, seed=0, flat_radius=0.0)}
    print(f"solo12 standing, default mounting; {args.scans} scans x {args.rounds} rounds; "
          f"us per scan; 1 kHz share: the sensor at {RATE_HZ:g} Hz in a real-time 1 kHz loop")
    print(f"{'terrain':<13}{'res deg':>8}{'rays':>7}{'median':>10}{'p99':>10}"
          f"{'mujoco':>10}{'ratio':>8}{'1 kHz %':>9}{'|dr| median/max m':>20}")
    rng = np.random.default_rng(0)
    for res in RESOLUTIONS_DEG:
        scanner = HeightScanner(HeightScanModel(resolution_deg=res), robot)
        R = rotation_from_xyzw(q[3:7])
        o = q[:3] + R @ scanner.p_sensor_in_base
        d = scanner.d_sensor @ (R @ scanner.R_base_sensor).T
        t_max = scanner.model.max_range_m
        for name, terrain in terrains.items():
            scene = _mujoco_scene(terrain)
            ours, peer = [], []
            scanner.measure(0.0, q, terrain, rng)  # compiled and warm
            for _ in range(args.rounds):
                t0 = time.perf_counter()
                for _ in range(args.scans):
                    scanner.measure(0.0, q, terrain, rng)
                ours.append((time.perf_counter() - t0) / args.scans * 1e6)
                if scene is not None:
                    t0 = time.perf_counter()
                    for _ in range(args.scans):
                        _mujoco_ranges(scene, o, d, t_max)
                    peer.append((time.perf_counter() - t0) / args.scans * 1e6)
            med = float(np.median(ours))
            share = RATE_HZ * med * 1e-6 * 100.0
            if scene is not None:
                mj = float(np.median(peer))
                a, b = scanner.true_ranges(q, terrain), _mujoco_ranges(scene, o, d, t_max)
                both = np.isfinite(a) & np.isfinite(b)
                same = np.array_equal(np.isfinite(a), np.isfinite(b))
                dr = np.abs(a[both] - b[both]) if both.any() else np.zeros(1)
                peer_cols = f"{mj:>10.1f}{med / mj:>8.2f}"
                err = f"{np.median(dr):>10.1e}/{dr.max():.1e}" + (
                    "" if same else f" ({np.sum(np.isfinite(a) != np.isfinite(b))} hits differ)")
            else:
                peer_cols, err = f"{'-':>10}{'-':>8}", f"{'-':>12}"  # no MuJoCo
            print(f"{name:<13}{res:>8g}{scanner.model.n_rays:>7}{med:>10.1f}"
                  f"{float(np.percentile(ours, 99)):>10.1f}{peer_cols}{share:>9.3f}{err}")


if __name__ == "__main__":
    main()
