"""Exudyn multibody system of the carriage: ANCF (or Timoshenko) beams, rigid bogies, wheelsets.

Plane x (forward, from the body's rear end) – y (up). Heights: wheelset centres at y = 0,
bogie centres at Y_BOGIE, the body's neutral axis at Y_BOGIE + hb + hc (the traction rods
then lie level), the bars' axis h below it. Only differences of height enter the model
(Cartesian springs act along global axes), so these choices do not change the dynamics.

Modelling choices (docs/model.md §3; their measured influence in §3.8 and models/__init__.py):

- body: ObjectANCFCable2D, line density mc/lc, EcIc, axial stiffness BODY_AXIAL_STIFFNESS
  (an "axially rigid" body); bending damping η EcIc with η = cmc/kmc (c_n = η k_n on every
  bending mode, the reduced model's convention); no axial damping (the reduced model has none).
- a shear-deformable body (``vehicle.carriage.shear_stiffness``): ObjectBeamGeometricallyExact2D
  (Reissner/Timoshenko, linear interpolation of position and section rotation ψ) on
  NodeRigidBody2D nodes [x, y, ψ], the same mesh nodes, ρI as the sections' rotary inertia,
  bendingDamping η EcIc and shearDamping η κGA (again c_n = η k_n on every mode). The element
  accepts markers on its axis only: a point off the axis (a support's lower end, a traction
  rod's end) is a massless ObjectRigidBody2D sharing the attachment node, which carries the
  point rigidly with ψ. Without rotary inertia the sections' rotations would be massless (a
  singular mass matrix): refused. Bars with shear likewise (2κGA, 2ρI, shear damping η 2κGA); the
  fastenings then act on the bar end node's own section.
- bar pair: ObjectANCFCable2D with 2ρ, 2EI, 2EA (the real bars' axial stiffness), bending
  damping η 2EI with η = cm/km. Unlike the paper's (reduced) bars, these have longitudinal
  inertia: in body pitch the bars move by h·θ, adding 2m h² to Jc (body pitch 1.5199 against
  the reduced model's 1.5209 Hz, −0.07 % = −½·2m h²/Jc), and body bending 2 is 0.3 % lower
  (21.831 against the reduced model's plateau 21.898 Hz, K = ∞).
- supports: rigid offsets h below the body axis at l1, l2 — markers on the body element at
  local y = −h, which follow the section rotation.
- fastening at each bar end (pair values): Cartesian spring 2kx (x), 2kz (y) between the
  support's lower end and the bar end; torsional spring 2kθ between the body section and the
  bar end section (for time integration optionally on their rotation coordinates, see
  ``rotation_spring``). K = ∞: the longitudinal spring is replaced by a linear constraint
  x_bar_end = x_body + h·y'_body at the support node (exact rigid limit, linearised at the
  straight reference: the coordinate y' of a node is the section rotation to first order).
- ABBs–spring: a spring 2k along the line between the two supports' lower ends.
- secondary: vertical 2kzc, 2czc between the body axis at lc1 / lc2 and the bogie centre;
  traction rods 2kxc, 2cxc (x only) from hc below the body axis to hb above the bogie centre.
- primary: 2kzb, 2czb (y only) from the bogie at ±ab to each wheelset.
- wheelsets: mass points whose y is prescribed (track input) and x held.
- longitudinal rigid motions held, as in the paper's model (which has none): the body's x at
  the centre node, each bogie's x, each wheelset's x. The body's axial deformation stays
  free. Without these, the traction rods and the bars would leave the body and bogies free
  to surge (a zero-frequency mode, and surge coupled with pitch that the paper does not have).
- every connector's offset is the reference vector between its markers: no prestress.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import exudyn as exu
import exudyn.itemInterface as ei

from carriage.limits import (MAX_BAR_ELEMENTS, MAX_BODY_ELEMENTS, MAX_TIMOSHENKO_BAR_ELEMENTS,
                             MAX_TIMOSHENKO_BODY_ELEMENTS, check_fastening, check_vehicle, mesh_inverse_mass)
from carriage.parameters import Variant, Vehicle
from carriage.validate import positive

from .console import quiet_stdout
from .mesh import bar_nodes, body_nodes

BODY_AXIAL_STIFFNESS = 1.0e13  # [N]; see models/__init__.py for its influence
Y_BOGIE = 0.5  # bogie centre height above the wheelset centres [m]
GRAVITY = 9.81  # [m/s²]
WHEELSET_MASS = 1.0  # [kg]; irrelevant: the wheelsets' motion is prescribed


@dataclass
class FullSystem:
    """An assembled Exudyn system and the bookkeeping to read it.

    Index arrays are global ODE2 coordinate indices. ``body_q[i]`` = [x, y, x', y'] of body
    node i at xc = body_x[i] ([x, y, ψ] on a Timoshenko body, ``timoshenko``); ``bar_q`` likewise for the bars at x = bar_x (x from the bar's
    rear end, at xc = l2); ``bogie_q[i]`` = [x, y, θ] of bogie i+1; ``wheelset_q[j]`` = [x, y].
    ``wheelset_nodes``: the wheelsets' node numbers (axle 1 first), ``wheelset_constraints``
    their prescribed-y CoordinateConstraints; with ``wheelsets="force"`` there are none (and
    ``wheelset_q`` is empty): ``wheelset_loads`` are the four global-y forces at the bogies' axle
    points (axle 1 first) that stand for the prescribed wheelsets, ``primary`` = (k [N/m], c [N s/m])
    of each axle's primary suspension; ``body_nodes``, ``bar_nodes`` the beams' node numbers; ``held``: coordinates held at zero (longitudinal rigid motions, wheelset x);
    ``slaves``: {coordinate: {master: factor}} for the K = ∞ constraint.
    """

    SC: object
    mbs: object
    vehicle: Vehicle
    body_x: np.ndarray
    bar_x: np.ndarray | None
    body_q: np.ndarray
    bar_q: np.ndarray | None
    bogie_q: np.ndarray
    wheelset_q: np.ndarray
    held: list[int]
    slaves: dict[int, dict[int, float]]
    wheelset_constraints: list
    wheelset_nodes: list
    body_elements: list
    bar_elements: list
    gravity: bool
    info: dict = field(default_factory=dict)
    body_nodes: list = field(default_factory=list)
    bar_nodes: list = field(default_factory=list)
    wheelset_loads: list = field(default_factory=list)
    primary: tuple = (0.0, 0.0)

    @property
    def timoshenko(self) -> bool:
        """True when the body is built from Timoshenko elements (``body_q`` rows [x, y, ψ])."""
        return self.body_q.shape[1] == 3

    @property
    def timoshenko_bars(self) -> bool:
        """True when the bar pair is built from Timoshenko elements (``bar_q`` rows [x, y, ψ])."""
        return self.bar_q is not None and self.bar_q.shape[1] == 3

    @property
    def n_ode2(self) -> int:
        return int(self.mbs.systemData.ODE2Size())

    @property
    def wheelset_y(self) -> np.ndarray:
        return self.wheelset_q[:, 1]


def _element_at(xn: np.ndarray, x: float):
    """(element index, local position) of the point x on a mesh with nodes xn (a point at a
    node belongs to the element on its left)."""
    i = int(np.searchsorted(xn, x, side="left")) - 1
    i = min(max(i, 0), xn.size - 2)
    return i, float(x - xn[i])


def axle_offsets(vehicle: Vehicle) -> np.ndarray:
    """Axles' positions ahead of the body centre [m], exactly as reduced/assembly.py."""
    c = vehicle.carriage
    return np.array(c.axle_offsets) + (c.centre - 0.5 * c.lc)


def damping_factors(vehicle: Vehicle) -> tuple[float, float]:
    """η [s] of the body and of the bars (None without bars): bendingDamping = η·EI, so that
    c_n = η k_n on every bending mode, as the reduced model's Vehicle.body_modal/bar_modal."""
    _, kb, cb = vehicle.body_modal(1)
    if vehicle.bars is None:
        return float(cb[0] / kb[0]), None
    _, kr, cr = vehicle.bar_modal(1)
    return float(cb[0] / kb[0]), float(cr[0] / kr[0])


def add_beam(mbs, x0: float, y: float, xn: np.ndarray, rho: float, EI: float, EA: float, eta: float,
             reduced_integration: bool = False):
    """ANCF cable elements along x = x0 + xn at height y; bending damping η·EI, no axial
    damping; ``reduced_integration``: Exudyn's lower Gauss orders (see :func:`build_system`).
    Returns (node indices, element indices)."""
    nodes = [mbs.AddNode(ei.NodePoint2DSlope1(referenceCoordinates=[x0 + x, y, 1.0, 0.0])) for x in xn]
    elems = []
    for i in range(xn.size - 1):
        elems.append(mbs.AddObject(ei.ObjectANCFCable2D(
            nodeNumbers=[nodes[i], nodes[i + 1]], length=float(xn[i + 1] - xn[i]),
            massPerLength=rho, bendingStiffness=EI, axialStiffness=EA,
            bendingDamping=eta * EI, axialDamping=0.0, useReducedOrderIntegration=bool(reduced_integration))))
    return nodes, elems


def add_timoshenko_beam(mbs, x0: float, y: float, xn: np.ndarray, rho: float, rhoI: float, EI: float, EA: float,
                        kGA: float, eta: float):
    """ObjectBeamGeometricallyExact2D elements along x = x0 + xn at height y on NodeRigidBody2D
    nodes [x, y, ψ]; line density ρ [kg/m], rotary inertia ρI [kg m]; bending damping η·EI,
    shear damping η·κGA, no axial damping. Returns (node indices, element indices)."""
    nodes = [mbs.AddNode(ei.NodeRigidBody2D(referenceCoordinates=[x0 + x, y, 0.0])) for x in xn]
    elems = []
    for i in range(xn.size - 1):
        elems.append(mbs.AddObject(ei.ObjectBeamGeometricallyExact2D(
            nodeNumbers=[nodes[i], nodes[i + 1]], length=float(xn[i + 1] - xn[i]), massPerLength=rho,
            crossSectionInertia=rhoI, bendingStiffness=EI, axialStiffness=EA, shearStiffness=kGA,
            bendingDamping=eta * EI, axialDamping=0.0, shearDamping=eta * kGA)))
    return nodes, elems


def check_shear(vehicle) -> None:
    """ValueError for a shear-deformable beam without rotary inertia (body or bars): the full
    model's Timoshenko elements carry the sections' rotations, which would be massless (a
    singular mass matrix)."""
    c, b = vehicle.carriage, vehicle.bars
    for part, obj in (("body", c), ("bars", b)):
        if obj is not None and obj.shear_stiffness is not None and obj.rotary_inertia is None:
            raise ValueError(f"[{part}] rotary_inertia must be given (a positive ρI in kg m) with [{part}] "
                             f"shear_stiffness = {obj.shear_stiffness!r} N in the full model: its Timoshenko elements "
                             "carry the sections' rotations, which without rotary inertia would be massless (a "
                             "singular mass matrix)")


def is_timoshenko(vehicle) -> bool:
    """True when the full model builds the body from Timoshenko elements (the body has shear)."""
    return vehicle.carriage.shear_stiffness is not None


def timoshenko_bars(vehicle) -> bool:
    """True when the full model builds the bar pair from Timoshenko elements (the bars have shear)."""
    return vehicle.bars is not None and vehicle.bars.shear_stiffness is not None


def check_elements(body_elements=None, bar_elements=None, *, timoshenko: bool = False,
                   timoshenko_bars: bool = False) -> None:
    """ValueError for element counts above :data:`carriage.limits.MAX_BODY_ELEMENTS` /
    :data:`~carriage.limits.MAX_BAR_ELEMENTS` (Timoshenko elements: MAX_TIMOSHENKO_BODY_ELEMENTS /
    MAX_TIMOSHENKO_BAR_ELEMENTS; round-off, work and memory; the lower bounds are models.mesh's)."""
    body_limit = ("MAX_TIMOSHENKO_BODY_ELEMENTS", MAX_TIMOSHENKO_BODY_ELEMENTS) if timoshenko else \
        ("MAX_BODY_ELEMENTS", MAX_BODY_ELEMENTS)
    bar_limit = ("MAX_TIMOSHENKO_BAR_ELEMENTS", MAX_TIMOSHENKO_BAR_ELEMENTS) if timoshenko_bars else \
        ("MAX_BAR_ELEMENTS", MAX_BAR_ELEMENTS)
    for name, n, (const, high) in (("body_elements", body_elements, body_limit),
                                   ("bar_elements", bar_elements, bar_limit)):
        if isinstance(n, (int, float)) and not isinstance(n, bool) and n > high:
            raise ValueError(f"{name} = {n!r} must be an integer in [1, {high}] (the limit of round-off, work and "
                             f"memory, carriage.limits.{const})")


@quiet_stdout
def build_free_body(vehicle: Vehicle, body_elements=None, *, body_axial_stiffness: float = BODY_AXIAL_STIFFNESS):
    """The body alone, free-free, on the model's body mesh (Timoshenko elements if the body has
    shear): (SC, mbs, node x [m], nodes)."""
    check_shear(vehicle)
    check_elements(body_elements, timoshenko=is_timoshenko(vehicle))
    xb = body_nodes(vehicle, body_elements)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    nodes, _ = add_part(mbs, vehicle, "body", xb, 0.0, body_axial_stiffness, damping_factors(vehicle)[0])
    mbs.Assemble()
    return SC, mbs, xb, nodes


class _Assembly:
    """The Exudyn system being built and the helpers that add its items (one build's state)."""

    def __init__(self, mbs, gravity: bool, reduced_integration: bool = False):
        self.mbs, self.gravity, self.reduced = mbs, gravity, reduced_integration
        ground = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        self.m_ground = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
        self.xb = self.body_e = self.body_n = None
        self.timoshenko = self.timoshenko_bars = False
        self.offset_bodies = {}  # Timoshenko body: node -> massless rigid body carrying off-axis points

    def hold(self, node, coordinate, offset=0.0):
        """CoordinateConstraint of a node's coordinate to the ground (= offset)."""
        m = self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))
        return self.mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[self.m_ground, m], offset=offset))

    def weight(self, body):
        if self.gravity:
            mm = self.mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=body))
            self.mbs.AddLoad(ei.LoadMassProportional(markerNumber=mm, loadVector=[0.0, -GRAVITY, 0.0]))

    def part(self, v, part, xn, y, body_axial_stiffness, eta):
        """:func:`add_part` with this build's integration, every element weighed (gravity)."""
        nodes, elems = add_part(self.mbs, v, part, xn, y, body_axial_stiffness, eta, self.reduced)
        for e in elems:
            self.weight(e)
        return nodes, elems

    def body_point(self, xc, yoff):
        """Marker at xc on the body, yoff above its axis (follows the section rotation)."""
        if self.timoshenko:
            return self._timoshenko_marker(xc, yoff, ei.MarkerNodePosition, ei.MarkerBodyPosition)
        i, s = _element_at(self.xb, xc)
        return self.mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=self.body_e[i], localPosition=[s, yoff, 0.0]))

    def body_section(self, xc, yoff=0.0):
        """Rigid marker (position and section rotation) at xc on the body, yoff above its axis."""
        if self.timoshenko:
            return self._timoshenko_marker(xc, yoff, ei.MarkerNodeRigid, ei.MarkerBodyRigid)
        i, s = _element_at(self.xb, xc)
        return self.mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=self.body_e[i], localPosition=[s, yoff, 0.0]))

    def _timoshenko_marker(self, xc, yoff, on_node, on_body):
        """A Timoshenko body's marker at the node at xc: on the node itself on the axis; off it,
        on a massless rigid body sharing the node (the element takes markers on its axis only),
        which holds the point at yoff rigidly to the section rotation ψ."""
        node = self.node_at(self.xb, self.body_n, xc)
        if yoff == 0.0:
            return self.mbs.AddMarker(on_node(nodeNumber=node))
        if node not in self.offset_bodies:
            self.offset_bodies[node] = self.mbs.AddObject(ei.ObjectRigidBody2D(nodeNumber=node, mass=0.0, inertia=0.0))
        return self.mbs.AddMarker(on_body(bodyNumber=self.offset_bodies[node], localPosition=[0.0, yoff, 0.0]))

    @staticmethod
    def node_at(xn, nodes, x):
        k = int(np.argmin(np.abs(xn - x)))
        if abs(xn[k] - x) > 1e-9 * max(1.0, abs(x)):
            raise AssertionError(f"no mesh node at {x} m")  # mesh construction guarantees one
        return nodes[k]

    def spring(self, m0, m1, p0, p1, k, cdamp=(0.0, 0.0, 0.0)):
        """Cartesian spring-damper from marker m0 (at p0) to m1 (at p1), stress-free there."""
        off = [p1[0] - p0[0], p1[1] - p0[1], 0.0]
        return self.mbs.AddObject(ei.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[m0, m1], stiffness=list(k), damping=list(cdamp), offset=off))


def _add_running_gear(a: _Assembly, c, y_body, body_n, wheelsets: str = "constraint"):
    """Bogies, secondary and primary suspensions, wheelsets: (bogie nodes, wheelset nodes,
    wheelset constraints, held (node, coordinate) items, wheelset loads); see :func:`build_system`
    for ``wheelsets``."""
    mbs, xb = a.mbs, a.xb
    bogie_nodes, wheelset_nodes, ws_constraints, ws_loads = [], [], [], []
    held_items = [(a.node_at(xb, body_n, 0.5 * c.lc), 0)]  # (node, coordinate) held at zero
    for i, xs in enumerate((c.lc1, c.lc2)):
        nb = mbs.AddNode(ei.NodeRigidBody2D(referenceCoordinates=[xs, Y_BOGIE, 0.0]))
        ob = mbs.AddObject(ei.ObjectRigidBody2D(nodeNumber=nb, mass=c.mb, inertia=c.Jb))
        a.weight(ob)
        bogie_nodes.append(nb)
        held_items.append((nb, 0))
        # secondary vertical: body axis above the bogie centre
        m_body = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=a.node_at(xb, body_n, xs)))
        m_bog = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=ob, localPosition=[0.0, 0.0, 0.0]))
        a.spring(m_body, m_bog, (xs, y_body), (xs, Y_BOGIE), (0.0, 2 * c.kzc, 0.0), (0.0, 2 * c.czc, 0.0))
        # traction rod: hc below the body axis to hb above the bogie centre
        m_rod_c = a.body_point(xs, -c.hc)
        m_rod_b = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=ob, localPosition=[0.0, c.hb, 0.0]))
        a.spring(m_rod_c, m_rod_b, (xs, y_body - c.hc), (xs, Y_BOGIE + c.hb),
                 (2 * c.kxc, 0.0, 0.0), (2 * c.cxc, 0.0, 0.0))
        # primary: bogie at +ab (front axle) and −ab, to the wheelsets below
        for arm in (c.ab, -c.ab):
            if wheelsets == "force":  # the spring-damper ends at the wheelset's rest position
                nw = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[xs + arm, 0.0, 0.0]))
            else:
                nw = mbs.AddNode(ei.NodePoint2D(referenceCoordinates=[xs + arm, 0.0]))
                mbs.AddObject(ei.ObjectMassPoint2D(nodeNumber=nw, mass=WHEELSET_MASS))
                wheelset_nodes.append(nw)
            m_p = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=ob, localPosition=[arm, 0.0, 0.0]))
            m_w = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nw))
            a.spring(m_p, m_w, (xs + arm, Y_BOGIE), (xs + arm, 0.0), (0.0, 2 * c.kzb, 0.0), (0.0, 2 * c.czb, 0.0))
            if wheelsets == "force":  # k z + c ż of the prescribed wheelset, in global y at the bogie point
                ws_loads.append(mbs.AddLoad(ei.LoadForceVector(markerNumber=m_p, loadVector=[0.0, 0.0, 0.0])))
            else:
                held_items.append((nw, 0))
                ws_constraints.append(a.hold(nw, 1))
    return bogie_nodes, wheelset_nodes, ws_constraints, held_items, ws_loads


def _rigid_fastening(a: _Assembly, xs, h, body_node, bar_node, m_bar_section, joint: str):
    """K = ∞ at the support at xs: x of the bar end = x of the support's lower end, linearised
    x_body + h·y'_body (Timoshenko body: x_body + h·ψ_body; the exact rigid limit at the straight
    reference).

    joint "prismatic": ObjectJointPrismatic2D from the support's lower end (a rigid marker h
    below the body axis) to the bar end section, sliding along the support (y of the body
    section's frame), normal x in the bar section's frame, rotation free. "coordinate-vector":
    ObjectConnectorCoordinateVector x_body + h y'_body − x_bar = 0 (the earlier form: Exudyn
    allocates memory in it at every step, several µs a step). "x-joint": ObjectJointSpherical
    with only its global x axis constrained, from the support's lower end (h below the body
    axis, following the section) to the bar end node: literally x of the bar end = x of the
    support's lower end, the K → ∞ limit of the finite-K fastening's global-x spring kx; it
    differs from the prismatic joint (which slides along the turned support) by the product of
    the two points' vertical offset and the body's rotation, second order. Their
    linearisations agree (:func:`models.linearise.reduction` eliminates the bar end's x alike);
    the x-joint costs the time integration least (docs/model.md §3.10)."""
    mbs = a.mbs
    if joint == "x-joint":
        m_end = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=bar_node))
        mbs.AddObject(ei.ObjectJointSpherical(markerNumbers=[a.body_point(xs, -h), m_end], constrainedAxes=[1, 0, 0]))
        return
    if joint == "prismatic":
        mbs.AddObject(ei.ObjectJointPrismatic2D(
            markerNumbers=[a.body_section(xs, -h), m_bar_section], axisMarker0=[0.0, 1.0, 0.0],
            normalMarker1=[1.0, 0.0, 0.0], constrainRotation=False))
        return
    mc_ = mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=body_node))
    mr_ = mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=bar_node))
    # x_body + h y'_body − x_bar = 0 (Timoshenko body: x_body + h ψ_body): Exudyn's equation is
    # s0·q0 − s1·q1 = offset (so s1 = +1; tests check the constraint Jacobian against the reduction);
    # marker coordinates include the reference values, x_s + 0 − x_s = 0
    s0 = [1.0, 0.0, h] if a.timoshenko else [1.0, 0.0, 0.0, h]
    mbs.AddObject(ei.ObjectConnectorCoordinateVector(
        markerNumbers=[mc_, mr_], scalingMarker0=[s0],
        scalingMarker1=[[1.0, 0.0, 0.0, 0.0]], offset=[0.0]))


def _rotation_spring(a: _Assembly, xs, bar_node, m_sec, m_bsec, k, kind: str):
    """The fastening's rotational spring k [N m/rad] between the body section at the support xs
    and the bar end section at ``bar_node`` (their rigid markers m_sec, m_bsec: "torsional" only).

    "torsional": ObjectConnectorTorsionalSpringDamper on the two sections' rotation angles.
    "coordinate": CoordinateSpringDamper between the sections' rotation coordinates at the two
    nodes: a Timoshenko node's ψ (the same spring) or an ANCF node's slope y' = |r'| sin θ
    (exact to first order about the straight reference, so the same linearisation; it differs
    by products of the axial strain and the rotation, and by θ³/6, ~1e-9 rad on a track). It
    needs no rigid marker on an ANCF element, the torsional spring's costly part."""
    mbs = a.mbs
    if kind == "coordinate":
        body_node = a.node_at(a.xb, a.body_n, xs)
        m0 = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=body_node, coordinate=2 if a.timoshenko else 3))
        m1 = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=bar_node, coordinate=2 if a.timoshenko_bars else 3))
        return mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m0, m1], stiffness=k, damping=0.0))
    return mbs.AddObject(ei.ObjectConnectorTorsionalSpringDamper(
        markerNumbers=[m_sec, m_bsec], stiffness=k, damping=0.0))


def _add_underframe(a: _Assembly, v: Vehicle, xr, y_bar, body_n, bar_n, bar_e, k_infinity_joint: str,
                    rotation_spring: str = "torsional"):
    """The ABBs–spring or the bars' fastenings; returns the K = ∞ (body node, bar node) pairs."""
    mbs, b, kinf_pairs = a.mbs, v.bars, []
    if v.variant is Variant.SPRING:
        # a distance spring along the line between the supports' lower ends (as the bars
        # act): under a preload it stays an internal force pair in rigid pitch, which a
        # global-x Cartesian spring would not be
        m2 = a.body_point(b.l2, -b.h)
        m1 = a.body_point(b.l1, -b.h)
        mbs.AddObject(ei.ObjectConnectorSpringDamper(
            markerNumbers=[m2, m1], referenceLength=b.l1 - b.l2, stiffness=2 * b.k, damping=0.0))
    elif v.variant is Variant.ABB:
        rigid_x = math.isinf(v.fastening.K)
        kx = 0.0 if rigid_x else 2 * v.kx
        for xs, bar_node, bar_elem, sloc in (  # front end (x = l) at l1, rear end (x = 0) at l2
            (b.l1, bar_n[-1], bar_e[-1], float(xr[-1] - xr[-2])),
            (b.l2, bar_n[0], bar_e[0], 0.0),
        ):
            m_sup = a.body_point(xs, -b.h)
            m_end = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=bar_node))
            a.spring(m_sup, m_end, (xs, y_bar), (xs, y_bar), (kx, 2 * v.kz, 0.0))
            torsional = rotation_spring == "torsional"
            m_sec = a.body_section(xs) if torsional else None
            m_bsec = None  # the bar end section's rigid marker, where a connector takes one
            if torsional or (rigid_x and k_infinity_joint == "prismatic"):
                m_bsec = mbs.AddMarker(  # a Timoshenko element takes none: the end node's own
                    ei.MarkerNodeRigid(nodeNumber=bar_node) if a.timoshenko_bars
                    else ei.MarkerBodyRigid(bodyNumber=bar_elem, localPosition=[sloc, 0.0, 0.0]))
            _rotation_spring(a, xs, bar_node, m_sec, m_bsec, 2 * v.ktheta, rotation_spring)
            if rigid_x:
                body_node = a.node_at(a.xb, body_n, xs)
                _rigid_fastening(a, xs, b.h, body_node, bar_node, m_bsec, k_infinity_joint)
                kinf_pairs.append((body_node, bar_node))
    return kinf_pairs


def add_part(mbs, v: Vehicle, part: str, xn, y, body_axial_stiffness, eta, reduced_integration: bool = False):
    """The body (axial stiffness ``body_axial_stiffness``, from xc = 0) or the bar pair (2ρ, 2EI, 2EA
    and, with shear, 2κGA, 2ρI, from xc = l2) at height y on the mesh xn: ANCF elements
    (``reduced_integration``: :func:`add_beam`'s) or, where the part has shear, Timoshenko ones.
    Returns (nodes, elements)."""
    if part == "body":
        c = v.carriage
        x0, rho, EI, EA, kga, rho_i = 0.0, c.rho_c, c.EcIc, body_axial_stiffness, c.shear_stiffness, c.rotary_inertia
    else:
        b = v.bars
        x0, rho, EI, EA = b.l2, 2 * b.rho, 2 * b.EI, 2 * b.EA
        kga, rho_i = (None, None) if b.shear_stiffness is None else (2 * b.shear_stiffness, 2 * b.rotary_inertia)
    if kga is None:
        return add_beam(mbs, x0, y, xn, rho, EI, EA, eta, reduced_integration)
    return add_timoshenko_beam(mbs, x0, y, xn, rho, rho_i, EI, EA, kga, eta)


def _check_build(vehicle, body_elements, bar_elements, body_axial_stiffness):
    """build_system's arguments, before any Exudyn item; returns (body mesh, bar mesh or None)."""
    if not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle = {vehicle!r} must be a carriage.parameters.Vehicle")
    check_shear(vehicle)
    positive("body_axial_stiffness", body_axial_stiffness, "N")
    check_elements(body_elements, bar_elements, timoshenko=is_timoshenko(vehicle),
                   timoshenko_bars=timoshenko_bars(vehicle))
    check_vehicle(vehicle)  # every number within its range (carriage/limits.py), as Vehicle() checks
    xb = body_nodes(vehicle, body_elements)
    xr = bar_nodes(vehicle, bar_elements) if vehicle.variant is Variant.ABB else None
    if xr is not None:  # the conditioning of the fastening on these meshes, before any Exudyn item
        check_fastening(vehicle, mesh_inverse_mass(vehicle, xb.size - 1, xr.size - 1))
    return xb, xr


K_INFINITY_JOINTS = ("prismatic", "coordinate-vector", "x-joint")
WHEELSET_INPUTS = ("constraint", "force")
ROTATION_SPRINGS = ("torsional", "coordinate")


def build_system(vehicle: Vehicle, body_elements=None, bar_elements=None, *, gravity: bool = False,
                 body_axial_stiffness: float = BODY_AXIAL_STIFFNESS, reduced_integration: bool = False,
                 k_infinity_joint: str = "prismatic", wheelsets: str = "constraint",
                 rotation_spring: str = "torsional") -> FullSystem:
    """Build and assemble the Exudyn system of ``vehicle`` (reference state = undeformed).

    With ``gravity`` the weight of every part is applied as a load; the reference state is
    then not in equilibrium (see :func:`models.linearise.static_equilibrium`).
    ``reduced_integration``: the ANCF elements' lower Gauss orders (5 axial, 3 bending instead
    of 9 and 5): exact for the quadratic strain energy of small motion about the straight
    reference (the linearised M, C, K agree to 2e-15), ~15 % less work a step; only the
    higher-order (large-motion) terms are integrated approximately.
    ``k_infinity_joint``: how K = ∞ is imposed, one of K_INFINITY_JOINTS (see :func:`_rigid_fastening`).
    ``wheelsets`` (WHEELSET_INPUTS): "constraint", each wheelset a point mass whose y is prescribed
    by a CoordinateConstraint (x held); "force", for time integration only: no wheelset
    coordinates, each primary spring-damper ends at the wheelset's rest position and a global-y
    load at its bogie point (``wheelset_loads``) carries k z + c ż of the prescribed motion: the
    same forces on the bogie (the spring acts in global y, the wheelset x is held), so the same
    equations for every other coordinate (models.timedomain; not linearisable: no inputs).
    ``rotation_spring`` (ROTATION_SPRINGS): the fastenings' rotational springs on the sections'
    rotation angles ("torsional") or on the nodes' rotation coordinates ("coordinate", the same
    linearisation, cheaper to integrate; see :func:`_rotation_spring`).
    """
    if k_infinity_joint not in K_INFINITY_JOINTS:
        raise ValueError(f"k_infinity_joint = {k_infinity_joint!r} must be one of {K_INFINITY_JOINTS}")
    if wheelsets not in WHEELSET_INPUTS:
        raise ValueError(f"wheelsets = {wheelsets!r} must be one of {WHEELSET_INPUTS}")
    if rotation_spring not in ROTATION_SPRINGS:
        raise ValueError(f"rotation_spring = {rotation_spring!r} must be one of {ROTATION_SPRINGS}")
    xb, xr = _check_build(vehicle, body_elements, bar_elements, body_axial_stiffness)
    v, c, b = vehicle, vehicle.carriage, vehicle.bars
    timo = is_timoshenko(v)
    with_bars = xr is not None
    y_body = Y_BOGIE + c.hb + c.hc
    y_bar = None if b is None else y_body - b.h

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    a = _Assembly(mbs, gravity, reduced_integration)
    eta_body, eta_bar = damping_factors(v)
    body_n, body_e = a.part(v, "body", xb, y_body, body_axial_stiffness, eta_body)
    a.xb, a.body_e, a.body_n, a.timoshenko = xb, body_e, body_n, timo
    a.timoshenko_bars = with_bars and timoshenko_bars(v)
    bar_n, bar_e = a.part(v, "bars", xr, y_bar, None, eta_bar) if with_bars else ([], [])
    bogie_nodes, wheelset_nodes, ws_constraints, held_items, ws_loads = _add_running_gear(a, c, y_body, body_n, wheelsets)
    kinf_pairs = _add_underframe(a, v, xr, y_bar, body_n, bar_n, bar_e, k_infinity_joint, rotation_spring)
    for node, coord in held_items:
        a.hold(node, coord)
    mbs.Assemble()

    def q_of(node, n):
        i0 = mbs.GetNodeODE2Index(node)
        return np.arange(i0, i0 + n)

    held = sorted(int(mbs.GetNodeODE2Index(n)) + k for n, k in held_items)
    slaves = {}
    per_node, rotation = (3, 2) if timo else (4, 3)  # [x, y, ψ] or [x, y, x', y']; the section rotation's index
    for body_node, bar_node in kinf_pairs:
        ib, ir = mbs.GetNodeODE2Index(body_node), mbs.GetNodeODE2Index(bar_node)
        slaves[int(ir)] = {int(ib): 1.0, int(ib) + rotation: float(b.h)}
    return FullSystem(
        SC=SC, mbs=mbs, vehicle=v, body_x=xb, bar_x=xr, body_q=np.array([q_of(n, per_node) for n in body_n]),
        bar_q=np.array([q_of(n, 3 if a.timoshenko_bars else 4) for n in bar_n]) if with_bars else None,
        bogie_q=np.array([q_of(n, 3) for n in bogie_nodes]),
        wheelset_q=np.array([q_of(n, 2) for n in wheelset_nodes], dtype=int).reshape(-1, 2), held=held, slaves=slaves,
        wheelset_constraints=ws_constraints, wheelset_nodes=wheelset_nodes, body_elements=body_e, bar_elements=bar_e,
        gravity=gravity, body_nodes=list(body_n), bar_nodes=list(bar_n), wheelset_loads=ws_loads,
        primary=(2 * c.kzb, 2 * c.czb),
        info={"body_axial_stiffness": body_axial_stiffness, "y_body": y_body, "eta_body": eta_body,
              "eta_bars": eta_bar if with_bars else None,
              "body_beam": "timoshenko" if timo else "euler-bernoulli",
              "bar_beam": None if not with_bars else "timoshenko" if a.timoshenko_bars else "euler-bernoulli"},
    )
