"""``fivebar12``: the five-bar paper's quadruped, built from a parameter table.

Each leg has a hip abduction servo (axis ``x``, in the torso corner) turning a
bracket that carries the two servos of a planar five-bar linkage (the five-bar paper,
Sec. 2.2 and Fig. 3): motor ``a`` (point 1) drives crank 1, motor ``e``
(point 4) drives crank 3; couplers 2 and 4 meet at the passive joint ``c``; a
curved foot extension on coupler 2 ends in the foot sphere (r = 2 cm). In the
tree the loop is cut at ``c``: the chains hip → a → b and hip → e → d are tree
joints (``b``, ``d`` passive), and one :class:`~models.robot.LoopClosure` per
leg makes the two copies of ``c`` coincide in the leg plane. 12 of the 20 tree
joints are actuated (hip, a, e per leg). All legs are identical (not mirrored
front/hind), as on the prototype of the five-bar paper's Fig. 2.

Geometry (``models.fivebar_leg`` for the planar frame and equations):

================  ============  ==============================================
quantity          value         source
================  ============  ==============================================
torso             450×250×150   the five-bar paper, Sec. 2.1
ground bar L5     28 mm         the five-bar paper (motor a behind motor e, along x)
crank 1 L1        100 mm        the five-bar paper: "first link"
coupler 2 L2      100 mm        the five-bar paper: "second link"
crank 3 L3        88 mm         the five-bar paper: "third link"
coupler 4 L4      100 mm        **our choice**: the paper gives no fourth length;
                                equal to L2 (the "mirror" link of the text)
foot chord        92.24 mm      the five-bar paper: "curved extension", on coupler 2
foot chord angle  30°           **our choice**: from coupler 2's direction
hip axes          (±0.19, ±0.105, 0) m   corner brackets inside the torso
leg planes        0.04 m outside the hip axes (y = ±0.145 m, clear of the torso)
standing          foot 0.26 m below the motors, midway between a and e (base 0.28 m):
                  trot torque ≈ 0.68 N·m at 13 N per foot, 63 % of stall
================  ============  ==============================================

Mass estimate (not tuned to the paper's forces). ABS at 1.04 g/cm³ and printed
solid at its printed volume (an upper bound: at 40 % infill the plastic would
be ~35 % lighter); servos are MG996R (55 g, 40.7 × 19.7 × 42.9 mm, 11 kg·cm =
1.08 N·m stall and 0.14 s/60° = 7.5 rad/s at 6 V — the torque and velocity
limits of the 12 motors):

* torso 1.60 kg — ABS shell 2 mm walls with 15 % openings (0.76 kg), internal
  plate 3 mm with 30 % cut-outs (0.23 kg), 4 hip servos (0.22 kg), 2S 3000 mAh
  LiPo (0.16 kg), Raspberry Pi 4 (46 g), Arduino Uno (25 g), PCA9685 + ADS1115 +
  buck converter (32 g), camera + 2 HC-SR04 (27 g), wiring and screws (0.10 kg);
* per leg 0.276 kg — bracket (59 × 52.3 × 33.56 mm, 8 mm walls, 25 % openings,
  40 g) with its 2 servos, pivot pin and bearings (162 g in all); links 10 mm
  thick tapering 22.4 → 12.25 mm wide with horns, 8×16 mm double bearings,
  bolts, FSR 406 and rubber tip: crank 1 26 g, coupler 2 + foot 38 g, crank 3
  24 g, coupler 4 27 g;
* **total 2.70 kg** (``models.load("fivebar12").mass``): weight 26.5 N, so
  ≈ 13 N per foot with two feet in stance during a trot — the paper's 12–14 N.

The standing pose ``q_nominal`` is solved with the analytic leg IK
(:func:`models.fivebar_leg.inverse_kinematics`) and satisfies the closures to
round-off with the four foot spheres on z = 0. Regenerate the URDF with
``python -m quadwbc.models.generate_urdfs``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from quadwbc.models.description import assemble_robot, build_model
from quadwbc.models.errors import ModelError
from quadwbc.models.fivebar_leg import FiveBarGeometry, inverse_kinematics, passive_angles
from quadwbc.models.legs import LEG_NAMES
from quadwbc.models.link_table import BodyParams, LinkParams, to_urdf, validate
from quadwbc.models.robot import LoopClosure, Robot
from quadwbc.models.spec import LimitOverride, RobotSpec

URDF_PATH = Path(__file__).parent / "urdf" / "fivebar12.urdf"

TORSO = (0.45, 0.25, 0.15)
HIP_X, HIP_Y = 0.19, 0.105
LEG_Y = 0.04
GEOMETRY = FiveBarGeometry(l1=0.100, l2=0.100, l3=0.088, l4=0.100, l5=0.028,
                           foot=0.09224, foot_angle=math.radians(30.0))
FOOT_RADIUS = 0.02
STANDING_FOOT = (0.5 * GEOMETRY.l5, 0.26)  # planar frame (x fwd, y down) from motor a [m]

ABS_DENSITY = 1040.0  # kg/m³
SERVO_MASS = 0.055  # MG996R [kg]
SERVO_SIZE = (0.0407, 0.0197, 0.0429)
SERVO_TORQUE = 1.08  # N·m, 11 kg·cm stall at 6 V
SERVO_SPEED = 7.5  # rad/s, 0.14 s/60° at 6 V
PASSIVE_SPEED = 30.0  # rad/s, passive joints: a kinematic bound only
LINK_THICKNESS = 0.010
LINK_WIDTH = 0.5 * (0.0224 + 0.01225)  # mean of the taper [m]
HIP_RANGE = 0.5  # rad either side of vertical

ROLES = ("hip", "motor_a", "passive_b", "motor_e", "passive_d")
ACTUATED_ROLES = ("hip", "motor_a", "motor_e")
CLOSURE_AXES = ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0))  # the leg plane, in coupler 2's frame


@dataclass(frozen=True)
class Part:
    """One item of the mass estimate: mass [kg], CoM [m] and inertia about it [kg·m²]."""

    name: str
    m: float
    c: tuple[float, float, float]
    I: np.ndarray


def box_inertia(m: float, lx: float, ly: float, lz: float) -> np.ndarray:
    """Inertia of a solid box about its centre: ``I_xx = m (ly² + lz²) / 12`` etc."""
    return np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2]) * m / 12.0


def _rot_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def composite(parts: list[Part]) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, CoM and inertia about the CoM (parallel-axis theorem).

    ``I = Σ (I_k + m_k (|r_k|² 1 − r_k r_kᵀ))`` with ``r_k = c_k − c``.
    """
    m = sum(p.m for p in parts)
    c = sum(p.m * np.asarray(p.c) for p in parts) / m
    I = np.zeros((3, 3))
    for p in parts:
        r = np.asarray(p.c) - c
        I += p.I + p.m * (r @ r * np.eye(3) - np.outer(r, r))
    return m, c, 0.5 * (I + I.T)


def _point(name: str, m: float, c) -> Part:
    """A small item as a 1 cm cube (keeps every inertia positive definite)."""
    return Part(name, m, tuple(float(x) for x in c), box_inertia(m, 0.01, 0.01, 0.01))


def _bar(name: str, length: float, width: float, angle: float = 0.0, start=(0.0, 0.0, 0.0),
         holes: int = 2) -> Part:
    """A printed ABS bar in the leg plane from ``start`` along ``R_y(angle) x``.

    Volume ``length · width · thickness`` minus ``holes`` bores of 12 mm (the mean of
    the 8 mm bolt and 16 mm bearing seats).
    """
    vol = length * width * LINK_THICKNESS - holes * math.pi * 0.006**2 * LINK_THICKNESS
    m = ABS_DENSITY * vol
    R = _rot_y(angle)
    c = np.asarray(start) + R @ np.array([0.5 * length, 0.0, 0.0])
    return Part(name, m, tuple(c), R @ box_inertia(m, length, LINK_THICKNESS, width) @ R.T)


def torso_parts() -> list[Part]:
    """The mass estimate of the torso (see the module docstring)."""
    lx, ly, lz = TORSO
    t = 0.002
    inner = (lx - 2 * t, ly - 2 * t, lz - 2 * t)
    keep = 0.85  # ventilation and sensor openings
    m_out, m_in = ABS_DENSITY * lx * ly * lz, ABS_DENSITY * math.prod(inner)
    shell = Part("ABS shell, 2 mm walls", keep * (m_out - m_in), (0.0, 0.0, 0.0),
                 keep * (box_inertia(m_out, *TORSO) - box_inertia(m_in, *inner)))
    m_plate = 0.70 * ABS_DENSITY * 0.44 * 0.24 * 0.003
    parts = [
        shell,
        Part("internal plate 3 mm", m_plate, (0.0, 0.0, -0.035),
             box_inertia(m_plate, 0.44, 0.24, 0.003)),
        Part("battery 2S 3000 mAh LiPo", 0.160, (0.0, 0.0, -0.02),
             box_inertia(0.160, 0.138, 0.047, 0.025)),
        Part("Raspberry Pi 4", 0.046, (0.07, 0.0, -0.02), box_inertia(0.046, 0.085, 0.056, 0.017)),
        Part("Arduino Uno", 0.025, (-0.07, 0.0, -0.02), box_inertia(0.025, 0.069, 0.053, 0.015)),
        _point("PCA9685 + ADS1115 + buck converter", 0.032, (-0.02, 0.06, -0.02)),
        _point("camera + 2 HC-SR04", 0.027, (0.215, 0.0, 0.02)),
        Part("wiring and screws", 0.100, (0.0, 0.0, 0.0), box_inertia(0.100, *TORSO)),
    ]
    for leg, sx, sy in _leg_signs():
        parts.append(Part(f"{leg} hip servo", SERVO_MASS, (sx * (HIP_X - 0.03), sy * HIP_Y, 0.0),
                          box_inertia(SERVO_MASS, SERVO_SIZE[2], SERVO_SIZE[1], SERVO_SIZE[0])))
    return parts


def bracket_parts(sy: float) -> list[Part]:
    """Hip link: ABS bracket with the two five-bar servos, pivot pin and bearings."""
    ox, oy, oz = 0.059, 0.0523, 0.03356
    wall = 0.008
    vol = (ox * oy - (ox - 2 * wall) * (oy - 2 * wall)) * oz * 0.75  # 25 % openings
    y_mid = sy * (LEG_Y - 0.5 * oy)
    m_b = ABS_DENSITY * vol
    return [
        Part("bracket", m_b, (0.0, y_mid, 0.0), box_inertia(m_b, ox, oy, oz)),
        Part("servo a", SERVO_MASS, (-0.5 * GEOMETRY.l5, y_mid, 0.0),
             box_inertia(SERVO_MASS, SERVO_SIZE[1], SERVO_SIZE[2], SERVO_SIZE[0])),
        Part("servo e", SERVO_MASS, (0.5 * GEOMETRY.l5, y_mid, 0.0),
             box_inertia(SERVO_MASS, SERVO_SIZE[1], SERVO_SIZE[2], SERVO_SIZE[0])),
        _point("pivot pin + 2 bearings", 0.012, (0.0, y_mid, 0.0)),
    ]


def _foot_offset() -> np.ndarray:
    """Foot-sphere centre in coupler 2's frame: ``(L2 + l cos δ, 0, −l sin δ)``."""
    g = GEOMETRY
    return np.array([g.l2 + g.foot * math.cos(g.foot_angle), 0.0,
                     -g.foot * math.sin(g.foot_angle)])


def link_parts() -> dict[str, list[Part]]:
    """The four five-bar links, each in its own frame (joint at the origin, along +x)."""
    g = GEOMETRY
    return {
        "crank1": [_bar("crank 1", g.l1, LINK_WIDTH), _point("servo horn", 0.003, (0, 0, 0)),
                   _point("double bearing 8×16 at b", 0.007, (g.l1, 0, 0))],
        "coupler2": [_bar("coupler 2", g.l2, LINK_WIDTH),
                     _bar("curved foot", g.foot, 0.015, g.foot_angle, (g.l2, 0, 0), holes=0),
                     _point("bolts and hex nuts", 0.004, (0.5 * g.l2, 0, 0)),
                     _point("FSR 406 + rubber tip", 0.004, _foot_offset())],
        "crank3": [_bar("crank 3", g.l3, LINK_WIDTH), _point("servo horn", 0.003, (0, 0, 0)),
                   _point("double bearing 8×16 at d", 0.007, (g.l3, 0, 0))],
        "coupler4": [_bar("coupler 4", g.l4, LINK_WIDTH),
                     _point("double bearing 8×16 at c", 0.007, (g.l4, 0, 0)),
                     _point("bolts and hex nuts", 0.004, (0.5 * g.l4, 0, 0))],
    }


def _leg_signs():
    return (("LF", 1, 1), ("RF", 1, -1), ("LH", -1, 1), ("RH", -1, -1))


def _t(I) -> tuple[tuple[float, float, float], ...]:
    return tuple(tuple(float(x) for x in row) for row in np.asarray(I))


def _c(c) -> tuple[float, float, float]:
    return tuple(float(x) for x in c)  # type: ignore[return-value]


def standing_leg_angles() -> tuple[float, float, float, float, float]:
    """Standing joint angles of one leg (hip, a, b, e, d) [rad] from the analytic IK."""
    theta1, theta3 = inverse_kinematics(GEOMETRY, np.array(STANDING_FOOT))
    theta2, theta4 = passive_angles(GEOMETRY, theta1, theta3)
    return (0.0, theta1, theta2 - theta1, theta3, theta4 - theta3)


def table() -> tuple[BodyParams, list[LinkParams]]:
    """The fivebar12 parameter table: torso + 5 links per leg, LF, RF, LH, RH.

    Joint names ``qNN_<leg>_<role>`` fix Pinocchio's order (it orders sibling
    subtrees by joint name): per leg hip, motor a, passive b, motor e, passive d.
    Passive joints have ``tau_max = 0``.
    """
    m, c, I = composite(torso_parts())
    body = BodyParams("base", m, _c(c), _t(I))
    g = GEOMETRY
    stand = standing_leg_angles()
    parts = link_parts()
    links = []
    for n, (leg, sx, sy) in enumerate(_leg_signs()):
        mb, cb, Ib = composite(bracket_parts(sy))
        rows = [
            (f"{leg}_bracket", "base", (1, 0, 0), (sx * HIP_X, sy * HIP_Y, 0.0), (mb, cb, Ib),
             -HIP_RANGE, HIP_RANGE, SERVO_SPEED, SERVO_TORQUE),
            (f"{leg}_crank1", f"{leg}_bracket", (0, 1, 0), (-0.5 * g.l5, sy * LEG_Y, 0.0),
             composite(parts["crank1"]), stand[1] - 0.5 * math.pi, stand[1] + 0.5 * math.pi,
             SERVO_SPEED, SERVO_TORQUE),
            (f"{leg}_coupler2", f"{leg}_crank1", (0, 1, 0), (g.l1, 0.0, 0.0),
             composite(parts["coupler2"]), -math.pi, math.pi, PASSIVE_SPEED, 0.0),
            (f"{leg}_crank3", f"{leg}_bracket", (0, 1, 0), (0.5 * g.l5, sy * LEG_Y, 0.0),
             composite(parts["crank3"]), stand[3] - 0.5 * math.pi, stand[3] + 0.5 * math.pi,
             SERVO_SPEED, SERVO_TORQUE),
            (f"{leg}_coupler4", f"{leg}_crank3", (0, 1, 0), (g.l3, 0.0, 0.0),
             composite(parts["coupler4"]), -math.pi, math.pi, PASSIVE_SPEED, 0.0),
        ]
        for k, (name, parent, a, b, (mk, ck, Ik), lo, hi, vmax, tmax) in enumerate(rows):
            links.append(LinkParams(name, parent, a, b, mk, _c(ck), _t(Ik), lo, hi, vmax, tmax,
                                    joint=f"q{5 * n + k + 1:02d}_{leg}_{ROLES[k]}"))
    return body, links


def frames() -> dict[str, tuple[str, tuple[float, float, float]]]:
    """Foot frames (sphere centres) and the two closure frames at ``c`` per leg."""
    out = {}
    for leg in LEG_NAMES:
        out[f"{leg}_FOOT"] = (f"{leg}_coupler2", _c(_foot_offset()))
    for leg in LEG_NAMES:
        out[f"{leg}_C2"] = (f"{leg}_coupler2", (GEOMETRY.l2, 0.0, 0.0))
        out[f"{leg}_C4"] = (f"{leg}_coupler4", (GEOMETRY.l4, 0.0, 0.0))
    return out


def _validate(body: BodyParams, links: list[LinkParams]) -> None:
    # passive joints carry no torque (tau_max = 0); the shared check wants > 0
    validate(body, [replace(L, tau_max=1.0) if L.tau_max == 0.0 else L for L in links])


def urdf_text() -> str:
    """Validate the table and generate the URDF text."""
    body, links = table()
    _validate(body, links)
    vis = {"base": f'<box size="{TORSO[0]} {TORSO[1]} {TORSO[2]}"/>'}
    for leg in LEG_NAMES:
        vis[f"{leg}_bracket"] = '<box size="0.059 0.0523 0.03356"/>'
    text = to_urdf("fivebar12", body, links, frames(), vis)
    return text.replace("generated by models/bionic16.py", "generated by models/fivebar12.py")


def write_urdf(path: Path = URDF_PATH) -> Path:
    """Regenerate the committed URDF from the table."""
    path.write_text(urdf_text())
    return path


def fivebar12_spec() -> RobotSpec:
    """Registry entry; validates the table (raises ``ParameterTableError``)."""
    body, links = table()
    _validate(body, links)
    src = "fivebar12 parameter table (models/fivebar12.py)"
    servo = "MG996R servo at 6 V (11 kg·cm stall, 0.14 s/60°); passive joints: none"
    return RobotSpec(
        name="fivebar12",
        urdf=str(URDF_PATH),
        srdf=None,
        srdf_state=None,
        foot_frames=("LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"),
        foot_radius=FOOT_RADIUS,
        foot_radius_source="the five-bar paper: sphere of r = 2 cm at the foot",
        position_limits=None,
        position_source=src + "; servo range ±90° about standing",
        velocity=LimitOverride(None, servo),
        torque=LimitOverride(None, servo),
        origin="the five-bar paper's quadruped (generated URDF)",
        q_joints_standing=tuple(standing_leg_angles() for _ in LEG_NAMES),
        builder=build_robot,
    )


def loop_closures() -> tuple[LoopClosure, ...]:
    """One planar point-on-point closure per leg: ``C2`` (coupler 2) = ``C4`` (coupler 4)."""
    out = []
    for leg in LEG_NAMES:
        axes = np.array(CLOSURE_AXES)
        axes.setflags(write=False)
        out.append(LoopClosure(f"{leg}_C2", f"{leg}_C4", axes))
    return tuple(out)


def build_robot(spec: RobotSpec | None = None) -> Robot:
    """Build the ``Robot``: tree model, closures, actuated mask and a closed standing pose.

    Raises:
        DescriptionFileError: The URDF is missing or malformed.
        ModelError: The standing pose violates a closure or the joint limits.
    """
    spec = spec or fivebar12_spec()
    model = build_model(Path(spec.urdf))
    foot_ids = tuple(int(model.getFrameId(f)) for f in spec.foot_frames)
    legs = []
    for leg in LEG_NAMES:
        legs.append([model.getJointId(n) for n in model.names
                     if n[4:6] == leg and n[0] == "q"])
    if sorted(j for leg in legs for j in leg) != list(range(2, model.njoints)):
        raise ModelError("fivebar12: the legs do not cover the model's joints")
    q = pin.neutral(model)
    for chain, pattern in zip(legs, spec.q_joints_standing or ()):
        for jid, value in zip(chain, pattern):
            q[model.joints[jid].idx_q] = value
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    q[2] = FOOT_RADIUS - min(data.oMf[f].translation[2] for f in foot_ids)
    pin.framesForwardKinematics(model, data, q)
    closures = loop_closures()
    for lc in closures:
        gap = np.linalg.norm(data.oMf[model.getFrameId(lc.frame_a)].translation
                             - data.oMf[model.getFrameId(lc.frame_b)].translation)
        if gap > 1e-12:
            raise ModelError(f"fivebar12: standing pose opens closure {lc.frame_a}: {gap:.3g} m")
    z = np.array([data.oMf[f].translation[2] for f in foot_ids]) - FOOT_RADIUS
    if np.max(np.abs(z)) > 1e-12:
        raise ModelError(f"fivebar12: standing feet not on z = 0 (heights {z})")
    roles = [n.split("_", 2)[2] for n in model.names[2:]]
    actuated = np.array([r in ACTUATED_ROLES for r in roles])
    tau_max = np.where(actuated, model.effortLimit[6:], 0.0)
    lo, hi = model.lowerPositionLimit[7:].copy(), model.upperPositionLimit[7:].copy()
    if np.any(q[7:] < lo) or np.any(q[7:] > hi):
        raise ModelError("fivebar12: standing pose violates the joint position limits")
    return assemble_robot(spec, Path(spec.urdf), model, foot_ids, legs, q, lo, hi,
                          model.velocityLimit[6:].copy(), tau_max, actuated, closures)



def leg_geometry(robot: Robot, leg: int = 0) -> tuple[FiveBarGeometry, np.ndarray]:
    """The five-bar geometry and standing foot point of a leg, read from the model.

    Lengths are the joint and frame offsets of the tree (so they are what Pinocchio
    simulates); the standing foot is ``q_nominal``'s foot in the leg plane
    (``x`` forward, ``y`` down from motor ``a``).

    Args:
        robot: A robot with the leg layout of :func:`table` (hip, a, b, e, d) and
            closure frames ``<leg>_C2``, ``<leg>_C4``.
        leg: Leg index (0 = LF).

    Returns:
        ``(geometry, standing_foot (2,))``.

    Raises:
        ModelError: The robot does not have this layout.
    """
    m = robot.model
    names = robot.leg_joint_names[leg]
    if len(names) != 5 or [n.split("_", 2)[-1] for n in names] != list(ROLES):
        raise ModelError(f"{robot.name}: leg {leg} is not a five-bar leg "
                         f"(joints {', '.join(names)}; need roles {', '.join(ROLES)})")
    ja, jb, je, jd = (m.getJointId(names[k]) for k in (1, 2, 3, 4))
    pa, pe = m.jointPlacements[ja].translation, m.jointPlacements[je].translation
    tag = robot.leg_names[leg]
    c2 = m.frames[m.getFrameId(f"{tag}_C2")].placement.translation
    c4 = m.frames[m.getFrameId(f"{tag}_C4")].placement.translation
    foot = m.frames[robot.foot_frame_ids[leg]].placement.translation - c2
    g = FiveBarGeometry(
        l1=float(m.jointPlacements[jb].translation[0]), l2=float(c2[0]),
        l3=float(m.jointPlacements[jd].translation[0]), l4=float(c4[0]),
        l5=float(pe[0] - pa[0]), foot=float(np.hypot(foot[0], foot[2])),
        foot_angle=float(math.atan2(-foot[2], foot[0])),
    )
    d = robot.new_data()
    pin.framesForwardKinematics(m, d, robot.q_nominal)
    motor_a = d.oMi[m.parents[ja]] * m.jointPlacements[ja]  # motor a's frame at angle 0
    rel = motor_a.actInv(d.oMf[robot.foot_frame_ids[leg]].translation)
    return g, np.array([rel[0], -rel[2]])
