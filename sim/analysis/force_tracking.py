"""Simulated ground forces against the reference's planned ones (``Reference.f_feet``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quadwbc.sim.errors import SimError


@dataclass(frozen=True)
class ForceTracking:
    """How far a run's ground forces were from its reference's force plan.

    Over the ticks of the window, with ``f_sim,i`` the mean ground force on foot ``i``
    over a control tick (``Log.f_contact``, world frame, on the robot) and ``f_ref,i``
    the reference's force sampled at the middle of that tick:

        ``rms_error = sqrt(mean_{t,i} ‖f_sim,i − f_ref,i‖²)``

    Attributes:
        t_start: Window start [s].
        t_end: Window end [s] (a whole number of gait cycles after ``t_start`` when the
            reference is periodic).
        rms_error: RMS force error per foot [N].
        rms_error_normal: RMS error of the vertical component [N].
        rms_error_per_leg: RMS error of each foot (LF, RF, LH, RH) [N].
        peak_error: Largest ``‖f_sim,i − f_ref,i‖`` [N].
        mean_total_normal_sim: Mean of ``Σ_i f_z`` in the run [N] (= m g over whole
            cycles of a steady gait: momentum balance).
        mean_total_normal_ref: The same for the reference [N].
        weight: ``m g`` [N].
    """

    t_start: float
    t_end: float
    rms_error: float
    rms_error_normal: float
    rms_error_per_leg: tuple[float, float, float, float]
    peak_error: float
    mean_total_normal_sim: float
    mean_total_normal_ref: float
    weight: float

    def format(self) -> str:
        """One line for the run summary."""
        w = self.weight
        return (f"RMS error {self.rms_error:.2f} N per foot ({100 * self.rms_error / w:.1f} % "
                f"of m g), vertical {self.rms_error_normal:.2f} N, peak {self.peak_error:.1f} N;"
                f" mean sum f_z {self.mean_total_normal_sim:.2f} / "
                f"{self.mean_total_normal_ref:.2f} N (run / reference, m g = {w:.2f} N, "
                f"{self.t_start:.2f}..{self.t_end:.2f} s)")


def force_tracking(t: np.ndarray, f_contact: np.ndarray, control_dt: float, reference,
                   weight: float, t_start: float | None = None) -> ForceTracking | None:
    """Compare the logged ground forces with ``reference.f_feet`` (module docstring).

    Args:
        t: Tick start times of the log [s], ``(n,)``.
        f_contact: Mean ground force per foot over each tick, world frame [N], ``(n, 4, 3)``.
        control_dt: Tick length [s].
        reference: A ``trajopt.Reference`` (sampled with its periodic extension).
        weight: ``m g`` [N].
        t_start: Window start [s] (default: the first tick).

    Returns:
        The comparison, or None when the window holds no tick.

    Raises:
        SimError: Mismatched array shapes or a non-positive ``control_dt``/``weight``.
    """
    t = np.asarray(t, dtype=float)
    f = np.asarray(f_contact, dtype=float)
    if t.ndim != 1 or f.shape != (len(t), 4, 3):
        raise SimError(f"force_tracking: expected t (n,) and f_contact (n, 4, 3), got "
                       f"{t.shape} and {f.shape}")
    if not (control_dt > 0 and weight > 0):
        raise SimError(f"force_tracking: control_dt and weight must be > 0, got "
                       f"{control_dt} and {weight}")
    if len(t) == 0:
        return None
    t0 = float(t[0]) if t_start is None else float(t_start)
    t1 = float(t[-1]) + control_dt
    if reference.periodic and reference.frequency > 0:
        cycle = 1.0 / reference.frequency
        n_cycles = math.floor((t1 - t0) / cycle + 1e-9)
        if n_cycles >= 1:
            t1 = t0 + n_cycles * cycle
    sel = (t >= t0 - 1e-12) & (t + control_dt <= t1 + 1e-9)
    if not np.any(sel):
        return None
    buf = reference.new_sample_buffer()
    f_ref = np.empty((int(sel.sum()), 4, 3))
    for j, tk in enumerate(t[sel]):
        f_ref[j] = reference.sample_into(float(tk) + 0.5 * control_dt, buf).f_feet
    err = f[sel] - f_ref
    norm2 = np.sum(err ** 2, axis=-1)
    return ForceTracking(
        t_start=t0, t_end=t1, rms_error=float(np.sqrt(norm2.mean())),
        rms_error_normal=float(np.sqrt(np.mean(err[..., 2] ** 2))),
        rms_error_per_leg=tuple(float(x) for x in np.sqrt(norm2.mean(axis=0))),
        peak_error=float(np.sqrt(norm2.max())),
        mean_total_normal_sim=float(f[sel][..., 2].sum(axis=1).mean()),
        mean_total_normal_ref=float(f_ref[..., 2].sum(axis=1).mean()),
        weight=float(weight))
