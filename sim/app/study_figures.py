"""The study's figures: the five-bar paper's Figs. 5-8 and a true-vs-sensor GCF figure."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from quadwbc import models
from quadwbc.models import LEG_NAMES
from quadwbc.sim.analysis import plots
from quadwbc.sim.app.study_metrics import CaseResult


def write_figures(results: list[CaseResult], logs: list, out_dir: str | Path,
                  leg: str = "LF") -> list[Path]:
    """The five-bar paper's Figs. 5–8 (:mod:`sim.analysis.plots`) and a true-vs-sensor GCF plot."""
    out = Path(out_dir)
    files: list[Path] = []
    robot = models.load(results[0].case.robot)
    for r, log in zip(results, logs):
        s = r.case.surface
        for name, fig in ((f"fig5_joint_angles_{leg}_{s}", plots.joint_angles(log, robot, leg)),
                          (f"fig6_actuator_torques_{leg}_{s}",
                           plots.actuator_torques(log, robot, leg, ncm=True)),
                          (f"fig7_gcf_{s}", plots.contact_forces(log, robot)),
                          (f"gcf_true_vs_sensor_{s}", _sensor_figure(log, r))):
            files.extend(plots.save_figure(fig, out, name))
    by = {r.case.surface: (r, log) for r, log in zip(results, logs)}
    if "hard" in by and "soft" in by:
        fig = plots.surface_comparison(by["hard"][1], by["soft"][1], robot, ("hard", "soft"))
        files.extend(plots.save_figure(fig, out, "fig8_surface_comparison"))
    return files


def _sensor_figure(log, result: CaseResult):
    fig, axes = plt.subplots(2, 2, figsize=(9, 5.6), sharex=True, sharey=True,
                             constrained_layout=True)
    t = np.asarray(log.t)
    for k, leg in enumerate(LEG_NAMES):
        ax = axes.flat[k]
        ax.plot(t, np.asarray(log.f_contact)[:, k, 2], color="C3", lw=1.1, label="true $F_z$")
        ax.plot(t, np.asarray(log.foot_force_normal)[:, k], color="C0", lw=0.9, alpha=0.8,
                label="foot force sensor")
        ax.set_title(f"({chr(97 + k)}) {leg}", fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
        if k % 2 == 0:
            ax.set_ylabel("normal force [N]")
        if k >= 2:
            ax.set_xlabel("time t [s]")
    axes.flat[0].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"GCF true vs sensor — {result.case.robot}, {result.case.surface}",
                 fontsize=10)
    return fig
