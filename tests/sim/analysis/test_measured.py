"""Measured-force CSVs and the simulated-vs-measured comparison (the five-bar paper's 3.89 %)."""

import numpy as np
import pytest

from quadwbc.sim.analysis.measured import (
    MeasuredDataError,
    MeasuredForces,
    compare,
    comparison_table,
    cycle_peaks,
    load_measured,
    save_measured,
)

PERIOD = 1 / 1.5


def _trot_forces(t, peak=13.5, duty=0.6):
    """Half-sine stance pulses, diagonal pairs half a period apart, with a little ripple."""
    offsets = (0.0, 0.5, 0.5, 0.0)
    out = np.zeros((len(t), 4))
    for k, off in enumerate(offsets):
        phase = np.mod(t / PERIOD + off, 1.0)
        stance = phase < duty
        out[stance, k] = peak * np.sin(np.pi * phase[stance] / duty) * (1 + 0.05 * k)
        out[:, k] += 0.3 * stance * np.sin(40 * t)
    return np.clip(out, 0, None)


@pytest.fixture()
def sim_series():
    t = np.arange(0.0, 6.0, 0.002)
    return t, _trot_forces(t)


def test_scaled_copy_reports_plus_3_89_percent(sim_series, tmp_path):
    t, f = sim_series
    path = save_measured(tmp_path / "hard.csv", t, f / 1.0389)
    rows = compare(t, f, load_measured(path), period=PERIOD, t_start=1.0)
    for r in rows:
        assert r.peak_difference_pct == pytest.approx(3.89, abs=1e-9)
        assert r.phase_lag == pytest.approx(0.0, abs=1e-9)
    sel = t >= 1.0
    rms = np.sqrt(np.mean((f[sel] - f[sel] / 1.0389) ** 2, axis=0))
    np.testing.assert_allclose([r.rms_error for r in rows], rms, rtol=1e-12)
    table = comparison_table(rows, "hard")
    assert "+3.89" in table and "mean peak difference +3.89 %" in table
    # a 100 Hz logger samples the peaks a little lower: still ≈ +3.89 %
    sub = compare(t, f, MeasuredForces(t[::5], f[::5] / 1.0389), period=PERIOD, t_start=1.0)
    for r in sub:
        assert r.peak_difference_pct == pytest.approx(3.89, abs=0.1)


def test_delayed_copy_reports_its_lag(sim_series):
    t, f = sim_series
    lag = 0.023
    tm = np.arange(0.5, 5.5, 0.004)
    fm = np.column_stack([np.interp(tm - lag, t, f[:, k]) for k in range(4)])
    rows = compare(t, f, MeasuredForces(tm, fm), period=PERIOD, t_start=1.0)
    for r in rows:
        assert r.phase_lag == pytest.approx(lag, abs=1e-3)
        assert abs(r.peak_difference_pct) < 0.5


def test_cycle_peaks_one_per_cycle():
    t = np.arange(0.0, 3.0, 0.001)
    f = np.abs(np.sin(np.pi * t / PERIOD)) * (1 + np.floor(t / PERIOD))
    p = cycle_peaks(t, f, PERIOD, 0.0, 3.0)
    assert len(p) == 4
    np.testing.assert_allclose(p, [1, 2, 3, 4], atol=1e-3)
    assert cycle_peaks(t, f, 0.0, 0.0, 3.0).shape == (1,)


def _write(tmp_path, text, name="m.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_columns_any_order_case_and_extras(tmp_path):
    p = _write(tmp_path, "RH,Time,lf,RF,LH,temp\n4,0.0,1,2,3,20\n8,0.1,5,6,7,20\n1,0.2,1,1,1,0\n")
    m = load_measured(p)
    np.testing.assert_allclose(m.t, [0, 0.1, 0.2])
    np.testing.assert_allclose(m.force[1], [5, 6, 7, 8])


@pytest.mark.parametrize("text, message", [
    ("time,LF,RF,LH\n0,1,2,3\n1,1,2,3\n2,1,2,3\n", r"missing column\(s\) RH; need time, LF"),
    ("time,LF,RF,LH,RH\n0,1,2,3,4\n0.1,1,abc,3,4\n0.2,1,2,3,4\n",
     r"line 3: 'abc' in column RF is not a number"),
    ("time,LF,RF,LH,RH\n0,1,2,3,4\n0.2,1,2,3,4\n0.1,1,2,3,4\n",
     r"line 4: time 0.1 s is not after the previous 0.2 s; time must increase"),
    ("time,LF,RF,LH,RH\n0,1,2,3,4\n0,1,2,3,4\n0.1,1,2,3,4\n", r"line 3: time 0 s is not after"),
    ("time,LF,RF,LH,RH\n0,1,nan,3,4\n0.1,1,2,3,4\n0.2,1,2,3,4\n", r"RF = nan is not finite"),
    ("time,LF,RF,LH,RH\n0,1,2,3,4\n", r"1 data rows; need at least 3"),
    ("time,LF,RF,LH,RH\n0,1,2,3,4\n0.1,1,2\n0.2,1,2,3,4\n", r"line 3: 3 values, header has 5"),
    ("", r"empty file"),
])
def test_malformed_csv_one_clear_message(tmp_path, text, message):
    with pytest.raises(MeasuredDataError, match=message):
        load_measured(_write(tmp_path, text))


def test_missing_file_and_no_overlap(tmp_path, sim_series):
    with pytest.raises(MeasuredDataError, match="measured-force file not found"):
        load_measured(tmp_path / "nope.csv")
    t, f = sim_series
    late = MeasuredForces(np.array([100.0, 100.1, 100.2]), np.ones((3, 4)), "late.csv")
    with pytest.raises(MeasuredDataError, match="late.csv: time span .* does not overlap"):
        compare(t, f, late)


def test_save_load_round_trip_exact(tmp_path, sim_series):
    t, f = sim_series
    m = load_measured(save_measured(tmp_path / "x.csv", t, f))
    np.testing.assert_array_equal(m.t, t)
    np.testing.assert_array_equal(m.force, f)
