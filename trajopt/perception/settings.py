"""Settings of the elevation map and of the foothold score, validated on construction.

Defaults are for a robot of leg length ``L`` ≈ 0.3 m (solo12); :func:`settings_for_leg`
scales the lengths with the leg (a 2 cm grid for solo12, 3 cm for go1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter


def _check(name: str, value, ok: bool, allowed: str) -> None:
    if not ok:
        raise InvalidPerceptionParameter(name, f"{value!r}; expected {allowed}")


def _positive(obj, names) -> None:
    for n in names:
        v = getattr(obj, n)
        _check(n, v, isinstance(v, (int, float)) and math.isfinite(v) and v > 0, "a finite "
               "value > 0")


def _non_negative(obj, names) -> None:
    for n in names:
        v = getattr(obj, n)
        _check(n, v, isinstance(v, (int, float)) and math.isfinite(v) and v >= 0, "a finite "
               "value >= 0")


@dataclass(frozen=True)
class ElevationMapSettings:
    """The robot-centric grid and its per-cell Kalman fusion (Fankhauser et al. 2014).

    Attributes:
        resolution_m: Cell side [m].
        size_m: Side of the square window that moves with the robot [m] (rounded to an
            even number of cells).
        mahalanobis_gate: A measurement farther than this many σ from the cell's height
            is not fused (the same scan's higher point replaces, a lower one is ignored;
            a later scan's adds ``multi_height_var``).
        multi_height_var: Variance added to a cell that rejected a measurement [m²].
        process_var_per_s: Variance every known cell gains per second [m²/s] (the
            odometry's drift; 0: heights never forget).
        min_var: Floor of a cell's variance [m²] (0: none).
        max_range_m: Scan points farther than this from the sensor are dropped [m].
        trace_rise_m: How far above its end point a ray bounds the ground it passed
            over [m].
    """

    resolution_m: float = 0.02
    size_m: float = 1.6
    mahalanobis_gate: float = 3.0
    multi_height_var: float = 1e-4
    process_var_per_s: float = 1e-6
    min_var: float = 1e-8
    max_range_m: float = 3.0
    trace_rise_m: float = 0.1

    def __post_init__(self):
        _positive(self, ("resolution_m", "size_m", "mahalanobis_gate", "max_range_m",
                         "trace_rise_m"))
        _non_negative(self, ("multi_height_var", "process_var_per_s", "min_var"))
        _check("size_m", self.size_m, self.size_m >= 4 * self.resolution_m,
               f">= 4 cells of {self.resolution_m} m")
        _check("size_m", self.size_m, self.size_m / self.resolution_m <= 1024,
               "at most 1024 cells per side")

    @property
    def cells(self) -> int:
        """Cells per side (even)."""
        n = int(round(self.size_m / self.resolution_m))
        return n + (n % 2)


@dataclass(frozen=True)
class FootholdScoreSettings:
    """How a cell is scored as a foothold and how the choice trades score for distance.

    The cost of a safe cell is ``w_slope θ/θ_max + w_rough ρ/ρ_max + w_edge (1 −
    d_edge/safe_edge_m)⁺`` (Wermelinger et al. 2016's traversability terms: slope ``θ``
    and roughness ``ρ`` of the plane fitted over ``plane_radius_m``, and the distance
    ``d_edge`` to the nearest height discontinuity); a cell is unsafe (rejected) if it
    or too much of its window is unknown, ``θ > θ_max``, ``ρ > ρ_max`` or
    ``d_edge < min_edge_m``. The choice minimizes ``cost + w_distance (d/r)²`` over the
    safe cells within ``search_radius_m = r`` of the nominal foothold; the cell chosen
    last for a nominal foothold within ``keep_radius_m`` is kept while its objective is
    within ``keep_margin`` of the best (hysteresis: a swinging foot is not re-targeted to
    the other side of a gap as the nominal foothold crosses the middle).

    Attributes:
        plane_radius_m: Half side of the plane-fit window [m].
        max_slope_deg: ``θ_max`` [deg].
        max_roughness_m: ``ρ_max`` [m] (RMS residual of the plane).
        edge_height_m: A neighbour this much higher or lower makes a cell an edge [m].
        min_edge_m: Closest allowed distance to an edge [m] (the foot's radius and the
            swing's tracking error).
        safe_edge_m: Distance beyond which an edge costs nothing [m].
        min_known_fraction: Known share of the plane window a cell needs.
        search_radius_m: Radius of the search about the nominal foothold [m].
        w_slope: Weight of the slope term.
        w_rough: Weight of the roughness term.
        w_edge: Weight of the edge term.
        w_distance: Weight of the distance from the nominal foothold.
        keep_radius_m: A nominal foothold this close to the last one asked for is the
            same foothold asked again [m] (less than a stride and than the feet's spacing).
        keep_margin: How much better the best objective must be than the kept cell's
            for the choice to change (0: no hysteresis beyond ties).
    """

    plane_radius_m: float = 0.03
    max_slope_deg: float = 30.0
    max_roughness_m: float = 0.01
    edge_height_m: float = 0.02
    min_edge_m: float = 0.03
    safe_edge_m: float = 0.06
    min_known_fraction: float = 0.6
    search_radius_m: float = 0.12
    w_slope: float = 0.1
    w_rough: float = 0.1
    w_edge: float = 1.0
    w_distance: float = 1.0
    keep_radius_m: float = 0.03
    keep_margin: float = 0.5

    def __post_init__(self):
        _positive(self, ("plane_radius_m", "max_slope_deg", "max_roughness_m",
                         "edge_height_m", "safe_edge_m", "min_known_fraction",
                         "search_radius_m"))
        _non_negative(self, ("min_edge_m", "w_slope", "w_rough", "w_edge", "w_distance",
                             "keep_radius_m", "keep_margin"))
        _check("max_slope_deg", self.max_slope_deg, self.max_slope_deg < 90, "< 90")
        _check("min_known_fraction", self.min_known_fraction, self.min_known_fraction <= 1,
               "a fraction in (0, 1]")
        _check("safe_edge_m", self.safe_edge_m, self.safe_edge_m > self.min_edge_m,
               f"> min_edge_m = {self.min_edge_m}")


#: Leg length the defaults are for [m].
REFERENCE_LEG_M = 0.32
_MAP_LENGTHS = ("resolution_m", "size_m", "max_range_m", "trace_rise_m")
_SCORE_LENGTHS = ("plane_radius_m", "min_edge_m", "safe_edge_m", "search_radius_m",
                  "keep_radius_m")


def settings_for_leg(leg_length_m: float) -> tuple[ElevationMapSettings, FootholdScoreSettings]:
    """The default settings with every length scaled by ``leg_length_m / REFERENCE_LEG_M``.

    The resolution is rounded to a whole centimetre (at least 1 cm).

    Raises:
        InvalidPerceptionParameter: A leg length that is not a finite value > 0.
    """
    _check("leg_length_m", leg_length_m, math.isfinite(leg_length_m) and leg_length_m > 0,
           "a finite length > 0 [m]")
    s = leg_length_m / REFERENCE_LEG_M
    m, f = ElevationMapSettings(), FootholdScoreSettings()
    mk = {n: getattr(m, n) * s for n in _MAP_LENGTHS}
    mk["resolution_m"] = max(0.01, round(mk["resolution_m"] * 100) / 100)
    fk = {n: getattr(f, n) * s for n in _SCORE_LENGTHS}
    keep_m = {fl.name: getattr(m, fl.name) for fl in fields(m) if fl.name not in mk}
    keep_f = {fl.name: getattr(f, fl.name) for fl in fields(f) if fl.name not in fk}
    return ElevationMapSettings(**mk, **keep_m), FootholdScoreSettings(**fk, **keep_f)
