"""Base height over uneven terrain: the smoothed mean ground height under the feet."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.footholds import BasePath


def ground_profile(terrain, path: BasePath, neutral: np.ndarray, t: np.ndarray, P: float):
    """Base height offset over the terrain at the knots ``t``: value, rate, acceleration.

    Mean ground height under the four neutral foot points, averaged twice over a
    window of one gait period (a triangle filter), on a 1 ms grid.
    """
    n = len(t)
    if terrain is None:
        return np.zeros(n), np.zeros(n), np.zeros(n)
    h = 1e-3
    tg = np.arange(t[0] - P - 2 * h, t[-1] + P + 2 * h, h)
    g = np.zeros(len(tg))
    for k, tk in enumerate(tg):
        x, y, yaw = path.pose(tk)
        c, s = math.cos(yaw), math.sin(yaw)
        g[k] = np.mean([terrain.height(x + c * p[0] - s * p[1], y + s * p[0] + c * p[1])
                        for p in neutral])
    w = max(int(round(P / h)), 1)
    box = np.ones(w) / w
    gs = np.convolve(np.convolve(np.pad(g, w, mode="edge"), box, "same"), box, "same")[w:-w]
    dg = np.gradient(gs, h)
    ddg = np.gradient(dg, h)
    return np.interp(t, tg, gs), np.interp(t, tg, dg), np.interp(t, tg, ddg)
