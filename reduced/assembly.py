"""Assembly of the reduced model by the point-spring rule (docs/model.md §2).

Every spring or damper joins two material points; the relative displacement of its ends is
a row d over the coordinates q (and the wheelset inputs z); it adds k dᵀd to K, c dᵀd to C.
Coordinates: body basis, bar basis (new ABB model only), then zb1, zb2, θb1, θb2 — for one
bending mode each, the paper's q = [zc, θc, Tc, z, θ, T, zb1, zb2, θb1, θb2].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from carriage.limits import basis_eigenvalue, basis_inverse_mass, check_fastening, check_vehicle
from carriage.linear import LinearModel
from carriage.parameters import Variant, Vehicle

from .basis import Basis


@dataclass(frozen=True, eq=False)
class BasisRows:
    """A beam's output rows (:data:`carriage.linear.RowMap`) over the model's ``n`` coordinates,
    the basis's coordinates placed from ``start``: displacement [m], slope [rad] or curvature
    [1/m] at x [m] (order 0, 1, 2). Data, not a closure: a model holding it pickles."""

    basis: Basis
    start: int
    n: int

    def __call__(self, x, order: int = 0) -> np.ndarray:
        values = (self.basis.shape, self.basis.slope, self.basis.curvature)[order](x)
        out = np.zeros((values.shape[0], self.n))
        out[:, self.start : self.start + values.shape[1]] = values
        return out


class _Springs:
    """Accumulates k dᵀd into K and C, and the input terms into R and P."""

    def __init__(self, n: int):
        self.K, self.C = np.zeros((n, n)), np.zeros((n, n))
        self.R, self.P = np.zeros((n, 4)), np.zeros((n, 4))

    def add(self, d: np.ndarray, k: float, c: float = 0.0, axle: int | None = None):
        """Spring k, damper c on d·q (− z_axle when ``axle`` is given)."""
        self.K += k * np.outer(d, d)
        self.C += c * np.outer(d, d)
        if axle is not None:
            self.R[:, axle] += k * d
            self.P[:, axle] += c * d


def _model_name(variant: str, n: int, body_kinds, bar_kinds) -> str:
    """"reduced (abb, 1+1 bending)" when every flexible coordinate is a bending mode (the
    modal basis), else the DOF count and the coordinates per kind of each basis, e.g.
    "reduced (abb, 16 DOF: body 2 bending + 2 correction; bars 2 clamped + 2 correction)"."""
    def flexible(kinds):  # kind without its number ("bending 2" → "bending"), rigid ones left out
        return [k.rsplit(" ", 1)[0] if k.rsplit(" ", 1)[-1].isdigit() else k
                for k in kinds if k not in ("bounce", "pitch")]

    parts = {"body": flexible(body_kinds), **({"bars": flexible(bar_kinds)} if bar_kinds is not None else {})}
    if all(k == "bending" for p in parts.values() for k in p):
        return f"reduced ({variant}, {len(parts['body'])}+{len(parts.get('bars', []))} bending)"

    def count(kinds):
        order = list(dict.fromkeys(kinds))
        return " + ".join(f"{kinds.count(k)} {k}" for k in order) or "rigid"

    return f"reduced ({variant}, {n} DOF: " + "; ".join(f"{p} {count(k)}" for p, k in parts.items()) + ")"


@dataclass(frozen=True)
class Layout:
    """Where the coordinates are: the body basis's first (``nb``), the bar basis's (``nr``, none
    without bar coordinates), then zb1, zb2, θb1, θb2; and the rows of the points the springs join."""

    body: Basis
    bars: Basis | None

    @property
    def nb(self) -> int:
        return self.body.size

    @property
    def nr(self) -> int:
        return 0 if self.bars is None else self.bars.size

    @property
    def n(self) -> int:
        return self.nb + self.nr + 4

    def zb(self, i: int) -> int:
        return self.nb + self.nr + i

    def theta_b(self, i: int) -> int:
        return self.nb + self.nr + 2 + i

    def row(self, part, values) -> np.ndarray:
        r = np.zeros(self.n)
        r[part] = values
        return r

    def unit(self, i: int) -> np.ndarray:
        return self.row(i, 1.0)

    def body_disp(self, xc: float) -> np.ndarray:
        return self.row(slice(0, self.nb), self.body.shape([xc])[0])

    def body_rot(self, xc: float) -> np.ndarray:
        return self.row(slice(0, self.nb), self.body.slope([xc])[0])

    def bar_disp(self, x: float) -> np.ndarray:
        return self.row(slice(self.nb, self.nb + self.nr), self.bars.shape([x])[0])

    def bar_rot(self, x: float) -> np.ndarray:
        return self.row(slice(self.nb, self.nb + self.nr), self.bars.slope([x])[0])


def check_bases(vehicle: Vehicle, body: Basis, bars: Basis | None) -> None:
    """ValueError unless the bases fit the vehicle (and its fastening is within what they resolve)."""
    if not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle = {vehicle!r} must be a carriage.parameters.Vehicle")
    with_bars = vehicle.variant.has_bar_dofs
    for name, basis, length in (("body", body, vehicle.carriage.lc),
                                ("bars", bars, vehicle.bars.l if with_bars else None)):
        if length is None:
            if basis is not None:
                raise ValueError(f"bars basis given, but variant {vehicle.variant.value!r} has no bar coordinates")
            continue
        if not isinstance(basis, Basis):
            raise ValueError(f"{name} = {basis!r} must be a basis (reduced.basis.Basis)")
        if not abs(basis.length - length) <= 1e-9 * length:
            raise ValueError(f"{name} basis of length {basis.length!r} m does not fit the vehicle's {name}, "
                             f"{length!r} m long")
    check_vehicle(vehicle)  # every number within its range (carriage/limits.py), as Vehicle() checks
    if with_bars:  # before any matrix is assembled
        check_fastening(vehicle, basis_inverse_mass(vehicle, body, bars), basis_eigenvalue(body, bars))


def springs(v: Vehicle, L: Layout) -> _Springs:
    """Every spring and damper of the vehicle by the point-spring rule (docs/model.md §2.5)."""
    c, s = v.carriage, _Springs(L.n)
    # secondary vertical and traction rods, bogie i above xc = lc1 (i = 0), lc2 (i = 1)
    for i, xs in enumerate((c.lc1, c.lc2)):
        s.add(L.body_disp(xs) - L.unit(L.zb(i)), 2 * c.kzc, 2 * c.czc)
        s.add(c.hc * L.body_rot(xs) + c.hb * L.unit(L.theta_b(i)), 2 * c.kxc, 2 * c.cxc)
    # primary: axles 1, 2 under bogie 1 at +ab, −ab; 3, 4 under bogie 2
    for j in range(4):
        i, sign = divmod(j, 2)
        arm = c.ab if sign == 0 else -c.ab
        s.add(L.unit(L.zb(i)) + arm * L.unit(L.theta_b(i)), 2 * c.kzb, 2 * c.czb, axle=j)
    if v.variant is not Variant.NONE:
        b = v.bars
        # the two bars' longitudinal stiffness between the supports' lower ends, h below
        s.add(b.h * (L.body_rot(b.l1) - L.body_rot(b.l2)), 2 * v.ke)
    if L.bars is not None:
        b = v.bars
        for xs, xb in ((b.l1, b.l), (b.l2, 0.0)):
            s.add(L.body_disp(xs) - L.bar_disp(xb), 2 * v.kz)
            s.add(L.body_rot(xs) - L.bar_rot(xb), 2 * v.ktheta)
    return s


def matrices(v: Vehicle, L: Layout, s: _Springs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, C): the springs' K and C with the beams' own matrices and the bogies' inertia."""
    c = v.carriage
    ib, ir = slice(0, L.nb), slice(L.nb, L.nb + L.nr)
    M = np.zeros((L.n, L.n))
    M[ib, ib] = L.body.mass_matrix()
    K, C = s.K, s.C
    K[ib, ib] += L.body.stiffness_matrix()
    C[ib, ib] += L.body.damping_matrix()
    if L.bars is not None:
        M[ir, ir] = L.bars.mass_matrix()
        K[ir, ir] += L.bars.stiffness_matrix()
        C[ir, ir] += L.bars.damping_matrix()
    for i in range(2):
        M[L.zb(i), L.zb(i)] = c.mb
        M[L.theta_b(i), L.theta_b(i)] = c.Jb
    return M, K, C


def bookkeeping(L: Layout) -> tuple[tuple[str, ...], dict, np.ndarray]:
    """(DOF labels, components, bogie rows) of :class:`carriage.linear.LinearModel`."""
    labels = L.body.labels + (L.bars.labels if L.bars is not None else ()) + ("zb1", "zb2", "θb1", "θb2")
    components = {"body": np.arange(L.nb), "bogie1": np.array([L.zb(0), L.theta_b(0)]),
                  "bogie2": np.array([L.zb(1), L.theta_b(1)])}
    if L.bars is not None:
        components["bars"] = np.arange(L.nb, L.nb + L.nr)
    bogie_rows = np.zeros((2, 2, L.n))
    for i in range(2):
        bogie_rows[i, 0, L.zb(i)] = 1.0
        bogie_rows[i, 1, L.theta_b(i)] = 1.0
    return labels, components, bogie_rows


def assemble(vehicle: Vehicle, body: Basis, bars: Basis | None = None) -> LinearModel:
    """The reduced model of ``vehicle`` on the given bases (docs/model.md §2).

    body: the body's basis; bars: the bar pair's, required exactly when the variant has bar
    coordinates (the new ABB model). Bases are made by :func:`reduced.bases.make_bases`, or
    are any object with the :class:`reduced.basis.Basis` interface.
    """
    check_bases(vehicle, body, bars)
    v, c = vehicle, vehicle.carriage
    with_bars = v.variant.has_bar_dofs
    L = Layout(body, bars if with_bars else None)
    n, nb = L.n, L.nb
    s = springs(v, L)
    M, K, C = matrices(v, L, s)
    labels, components, bogie_rows = bookkeeping(L)
    # axles relative to the body centre, which the body coordinates refer to
    shift = c.centre - 0.5 * c.lc
    return LinearModel(
        M=M, C=C, K=K, P=s.P, R=s.R,
        dof_labels=labels,
        axle_offsets=np.array(c.axle_offsets) + shift,
        body_rows=BasisRows(body, 0, n),
        bar_rows=BasisRows(bars, nb, n) if with_bars else None,
        components=components,
        bogie_rows=bogie_rows,
        geometry=v.geometry,
        line_density={"body": c.rho_c, **({"bars": 2 * v.bars.rho} if with_bars else {})},
        name=_model_name(v.variant.value, n, body.kinds, bars.kinds if with_bars else None),
        info={"kinds": {"body": body.kinds, **({"bars": bars.kinds} if with_bars else {})}},
        row_order=2,
    )
