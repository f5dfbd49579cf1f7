"""Assembly of the reduced model by the point-spring rule (docs/model.md §2).

Every spring or damper joins two material points; the relative displacement of its ends is
a row d over the coordinates q (and the wheelset inputs z); it adds k dᵀd to K, c dᵀd to C.
Coordinates: body basis, bar basis (new ABB model only), then zb1, zb2, θb1, θb2 — for one
bending mode each, the paper's q = [zc, θc, Tc, z, θ, T, zb1, zb2, θb1, θb2].
"""

from __future__ import annotations

import numpy as np

from carriage.limits import basis_eigenvalue, basis_inverse_mass, check_fastening, check_vehicle
from carriage.linear import LinearModel
from carriage.parameters import Variant, Vehicle

from .basis import Basis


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


def assemble(vehicle: Vehicle, body: Basis, bars: Basis | None = None) -> LinearModel:
    """The reduced model of ``vehicle`` on the given bases (docs/model.md §2).

    body: the body's basis; bars: the bar pair's, required exactly when the variant has bar
    coordinates (the new ABB model). Bases are made by :func:`reduced.bases.make_bases`, or
    are any object with the :class:`reduced.basis.Basis` interface.
    """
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
    v, c = vehicle, vehicle.carriage

    nb = body.size
    nr = bars.size if with_bars else 0
    n = nb + nr + 4
    ib = slice(0, nb)
    ir = slice(nb, nb + nr)
    izb = (nb + nr, nb + nr + 1)
    ith = (nb + nr + 2, nb + nr + 3)

    def row(part, values):
        r = np.zeros(n)
        r[part] = values
        return r

    def body_disp(xc):
        return row(ib, body.shape([xc])[0])

    def body_rot(xc):
        return row(ib, body.slope([xc])[0])

    def bar_disp(x):
        return row(ir, bars.shape([x])[0])

    def bar_rot(x):
        return row(ir, bars.slope([x])[0])

    def unit(i):
        return row(i, 1.0)

    s = _Springs(n)
    # secondary vertical and traction rods, bogie i above xc = lc1 (i = 0), lc2 (i = 1)
    for i, xs in enumerate((c.lc1, c.lc2)):
        s.add(body_disp(xs) - unit(izb[i]), 2 * c.kzc, 2 * c.czc)
        s.add(c.hc * body_rot(xs) + c.hb * unit(ith[i]), 2 * c.kxc, 2 * c.cxc)
    # primary: axles 1, 2 under bogie 1 at +ab, −ab; 3, 4 under bogie 2
    for j in range(4):
        i, sign = divmod(j, 2)
        arm = c.ab if sign == 0 else -c.ab
        s.add(unit(izb[i]) + arm * unit(ith[i]), 2 * c.kzb, 2 * c.czb, axle=j)
    if v.variant is not Variant.NONE:
        b = v.bars
        # the two bars' longitudinal stiffness between the supports' lower ends, h below
        s.add(b.h * (body_rot(b.l1) - body_rot(b.l2)), 2 * v.ke)
    if with_bars:
        b = v.bars
        for xs, xb in ((b.l1, b.l), (b.l2, 0.0)):
            s.add(body_disp(xs) - bar_disp(xb), 2 * v.kz)
            s.add(body_rot(xs) - bar_rot(xb), 2 * v.ktheta)

    M = np.zeros((n, n))
    M[ib, ib] = body.mass_matrix()
    K, C = s.K, s.C
    K[ib, ib] += body.stiffness_matrix()
    C[ib, ib] += body.damping_matrix()
    if with_bars:
        M[ir, ir] = bars.mass_matrix()
        K[ir, ir] += bars.stiffness_matrix()
        C[ir, ir] += bars.damping_matrix()
    for i in range(2):
        M[izb[i], izb[i]] = c.mb
        M[ith[i], ith[i]] = c.Jb

    labels = body.labels + (bars.labels if with_bars else ()) + ("zb1", "zb2", "θb1", "θb2")
    components = {"body": np.arange(nb), "bogie1": np.array([izb[0], ith[0]]), "bogie2": np.array([izb[1], ith[1]])}
    if with_bars:
        components["bars"] = np.arange(nb, nb + nr)
    bogie_rows = np.zeros((2, 2, n))
    for i in range(2):
        bogie_rows[i, 0, izb[i]] = 1.0
        bogie_rows[i, 1, ith[i]] = 1.0

    def body_rows(xc, order=0):  # displacement, slope, curvature (LinearModel.beam_rows)
        out = np.zeros((np.size(xc), n))
        out[:, ib] = (body.shape, body.slope, body.curvature)[order](xc)
        return out

    def bar_rows(x, order=0):
        out = np.zeros((np.size(x), n))
        out[:, ir] = (bars.shape, bars.slope, bars.curvature)[order](x)
        return out

    # axles relative to the body centre, which the body coordinates refer to
    shift = c.centre - 0.5 * c.lc
    return LinearModel(
        M=M, C=C, K=K, P=s.P, R=s.R,
        dof_labels=labels,
        axle_offsets=np.array(c.axle_offsets) + shift,
        body_rows=body_rows,
        bar_rows=bar_rows if with_bars else None,
        components=components,
        bogie_rows=bogie_rows,
        geometry=v.geometry,
        line_density={"body": c.rho_c, **({"bars": 2 * v.bars.rho} if with_bars else {})},
        name=_model_name(v.variant.value, n, body.kinds, bars.kinds if with_bars else None),
        info={"kinds": {"body": body.kinds, **({"bars": bars.kinds} if with_bars else {})}},
        row_order=2,
    )
