"""Mode shapes along the beams (carriage.shapes, LinearModel.beam_rows): displacement, slope
and curvature against the closed-form free-free beam (hand-typed Y(x)), the full model's
derivative rows against finite differences of its displacement rows, and the curvature jump
the bars' concentrated moments put into the full model's body at the supports (which the
one-mode reduced model, smooth, has not)."""

from __future__ import annotations

from contextlib import ExitStack
from dataclasses import replace
from functools import lru_cache
from unittest import mock

import numpy as np
import pytest

import models
import reduced
from carriage.linear import LinearModel
from carriage.modes import damped_modes, undamped_modes
from carriage.parameters import paper_vehicle
from carriage.shapes import SIDE, beam_grid, mode_shape, normalise, one_sided, support_curvature


# --- the free-free beam, typed by hand --------------------------------------------------------
BETA_L = {"carriage body bending 1": 4.730040744862704, "carriage body bending 2": 7.853204624095838}


def _Y(bl: float, L: float, x, order: int):
    """Y = sin βx + sinh βx + D (cos βx + cosh βx), D = (sin βl − sinh βl)/(cosh βl − cos βl),
    and its first two x-derivatives, typed here (not carriage.beam)."""
    b = bl / L
    D = (np.sin(bl) - np.sinh(bl)) / (np.cosh(bl) - np.cos(bl))
    bx = b * np.asarray(x, dtype=float)
    s, c, sh, ch = np.sin(bx), np.cos(bx), np.sinh(bx), np.cosh(bx)
    return (s + sh + D * (c + ch), b * (c + ch + D * (sh - s)), b * b * (sh - s + D * (ch - c)))[order]


def _unranged():
    """The free body's rigid modes (~5e-5 Hz on 1e-3 N/m springs) are beyond what the
    eigen-solutions resolve against its stiff elements, so it is outside the numerical ranges
    (docs/model.md §3.13) and every constructor refuses it; its bending modes, all these tests
    use, are resolved. Within this context the ranges' check is skipped."""
    stack = ExitStack()
    for module in ("carriage.parameters", "reduced.assembly", "models.builder"):
        stack.enter_context(mock.patch(f"{module}.check_vehicle", lambda *a, **k: None))
    return stack


def _free_body():
    """Without ABBs, secondary suspension 1e-3 N/m (and N s/m): the body is a free-free beam
    (the springs move body bending 1 by ~1e-11, ten orders below the tolerances)."""
    v = paper_vehicle("none").like_for_like()
    with _unranged():
        return replace(v, carriage=replace(v.carriage, kzc=1e-3, kxc=1e-3, czc=1e-3, cxc=1e-3))


# Max relative error of displacement, slope, curvature against Y (per mode), ~2.5× the
# measured: full model (24 cubic elements; the curvature, linear per element, is the roughest:
# 4.7e-3 and 1.3e-2 measured, ~(βh)²/12); FE basis (0.5 m elements: 7e-4, 2e-3); the modal
# (3 modes) and enriched bases hold Y exactly (2.7e-11: the 1e-3 N/m springs).
FREE_TOL = {
    "full": {"carriage body bending 1": (1.5e-5, 2e-4, 1.2e-2), "carriage body bending 2": (1e-4, 8e-4, 3e-2)},
    "fe": {"carriage body bending 1": (4e-7, 1e-5, 2e-3), "carriage body bending 2": (2e-6, 5e-5, 5e-3)},
    "modal": {"carriage body bending 1": (1e-9,) * 3, "carriage body bending 2": (1e-9,) * 3},
    "enriched": {"carriage body bending 1": (1e-9,) * 3, "carriage body bending 2": (1e-9,) * 3},
}


@lru_cache(maxsize=None)
def _free_model(kind: str):
    v = _free_body()
    with _unranged():
        return {"full": lambda: models.build_linear(v), "fe": lambda: reduced.build(v, basis="fe"),
                "modal": lambda: reduced.build(v, 3, 1), "enriched": lambda: reduced.build(v, basis="enriched")}[kind]()


@pytest.mark.parametrize("kind", list(FREE_TOL))
@pytest.mark.parametrize("label", list(BETA_L))
def test_free_free_shapes_slopes_curvatures_against_closed_form(kind, label):
    m = _free_model(kind)
    md = undamped_modes(m, below_hz=40.0)
    s = mode_shape(m, md, md.find(label))
    L, bl, x = m.geometry["lc"], BETA_L[label], s.body.x
    # the module's scaling, by hand: free-free modes are largest at the ends (|Y(0)| = 2|D|);
    # bending 1 moves the centre up, bending 2 has a node there: its front end (x = L) up
    ref = [_Y(bl, L, x, k) / abs(_Y(bl, L, 0.0, 0)) for k in range(3)]
    sign = np.sign(_Y(bl, L, 0.5 * L if label.endswith("1") else L, 0))
    for k, q in enumerate((s.body.displacement, s.body.slope, s.body.curvature)):
        err = np.max(np.abs(q - sign * ref[k])) / np.max(np.abs(ref[k]))
        assert err < FREE_TOL[kind][label][k], (kind, label, ("displacement", "slope", "curvature")[k], err)


def test_free_free_scaling_unit_max_and_sign():
    m = _free_model("full")
    md = undamped_modes(m, below_hz=40.0)
    for label in BETA_L:
        s = mode_shape(m, md, md.find(label))
        assert np.max(np.abs(s.body.displacement)) == pytest.approx(1.0, abs=1e-12)
        i_centre = np.argmin(np.abs(s.body.x - 0.5 * m.geometry["lc"]))
        if label.endswith("1"):
            assert s.body.displacement[i_centre] > 0.4  # centre up (Y1(L/2)/|Y1(0)| = 0.61)
        else:
            assert abs(s.body.displacement[i_centre]) < 1e-3 and s.body.displacement[-1] > 0.99  # front end up


# --- scaling is a property of the mode, not of its coordinates or of damping ------------------
@lru_cache(maxsize=None)
def _abb_full():
    return models.build_linear(paper_vehicle("abb", kz=1e9).like_for_like())


def test_normalise_is_invariant_to_complex_scaling_of_the_mode():
    m = _abb_full()
    md = undamped_modes(m, below_hz=30.0)
    k = md.find("carriage body bending 1")
    a = mode_shape(m, md, k)
    for f in (-2.0 + 3.0j, 2.5j):  # complex multiples (one purely imaginary): the same mode
        b = mode_shape(m, replace(md, shapes=md.shapes * f), k)
        for q in ("displacement", "slope", "curvature"):
            np.testing.assert_allclose(getattr(b.body, q), getattr(a.body, q), rtol=0, atol=1e-12)
            np.testing.assert_allclose(getattr(b.bars, q), getattr(a.bars, q), rtol=0, atol=1e-12)


def test_damped_shape_rotated_to_real_matches_the_undamped_one():
    """Light structural damping (ζ = 0.015) leaves the body-bending shape nearly real: the
    damped shape, rotated by its largest entry, differs from the undamped one by 0.6 % (measured
    0.0059 in displacement); the sign rule puts both the same way up."""
    m = _abb_full()
    und, dam = undamped_modes(m, below_hz=30.0), damped_modes(m)
    a = mode_shape(m, und, und.find("carriage body bending 1"))
    b = mode_shape(m, dam, dam.find("carriage body bending 1"))
    assert np.max(np.abs(b.body.displacement - a.body.displacement)) < 0.012
    assert b.body.displacement[np.argmin(np.abs(b.body.x - 13.2))] > 0


def test_normalise_rejects_a_shape_of_the_wrong_size():
    m = _abb_full()
    with pytest.raises(ValueError, match="one value per coordinate"):
        normalise(m, np.ones(m.n + 1))


# --- the full model's derivative rows against finite differences -------------------------------
@pytest.mark.parametrize("part", ["body", "bars"])
def test_full_model_slope_and_curvature_rows_are_derivatives_of_its_displacement_rows(part):
    """Within an element the rows are cubic in x: the central difference of the displacement
    rows (step h = 1e-3 m) has error h²/6 × (third derivative) ≈ 2e-6 relative of the slope;
    the central difference of the (quadratic) slope rows is the curvature to round-off."""
    m = _abb_full()
    nodes = np.asarray(m.info["body_nodes" if part == "body" else "bar_nodes"])
    rng = np.random.default_rng(3)
    e = rng.integers(0, nodes.size - 1, 12)
    x = nodes[e] + rng.uniform(0.2, 0.8, e.size) * np.diff(nodes)[e]  # inside elements
    h = 1e-3
    w = lambda y, k=0: m.beam_rows(part, y, k)  # noqa: E731
    slope_fd = (w(x + h) - w(x - h)) / (2 * h)
    curv_fd = (w(x + h, 1) - w(x - h, 1)) / (2 * h)
    curv_fd2 = (w(x + h) - 2 * w(x) + w(x - h)) / h**2
    s, c = w(x, 1), w(x, 2)
    assert np.max(np.abs(slope_fd - s)) < 1e-5 * np.max(np.abs(s))
    assert np.max(np.abs(curv_fd - c)) < 1e-9 * np.max(np.abs(c))
    assert np.max(np.abs(curv_fd2 - c)) < 1e-5 * np.max(np.abs(c))  # round-off ε/h² ≈ 2e-10 × |w|


def test_full_model_slope_is_continuous_at_the_nodes_and_curvature_is_not():
    """Cubic Hermite elements are C¹: slope rows agree on both sides of every interior node;
    the curvature rows do not (each element's own linear curvature)."""
    m = _abb_full()
    nodes = np.asarray(m.info["body_nodes"])[1:-1]
    d = SIDE * m.geometry["lc"]
    before_s, after_s = (m.beam_rows("body", nodes + e, 1) for e in (-d, d))
    before_c, after_c = (m.beam_rows("body", nodes + e, 2) for e in (-d, d))
    # the two samples lie 2d apart: a continuous slope differs by at most 2d·|κ| there
    assert np.max(np.abs(after_s - before_s)) <= 2 * d * np.max(np.abs(before_c)) * (1 + 1e-6)
    assert np.max(np.abs(after_c - before_c)) > 0.1 * np.max(np.abs(before_c))


# --- the curvature jump at the supports, ABBs–spring model --------------------------------------
@lru_cache(maxsize=None)
def _spring():
    v = paper_vehicle("spring")
    return v, models.build_linear(v.like_for_like()), reduced.build(v)


def test_full_model_curvature_jumps_at_the_supports_by_the_bars_concentrated_moment():
    """The spring 2k between the supports' lower ends (h below the axis) stretches by
    h (θ(l1) − θ(l2)); its force acts on the body as a moment ±2k h² (θ(l1) − θ(l2)) at each
    support, so EI κ jumps by that much there (beam statics, independent of the mesh).
    Measured: jump within 1.1e-4 of it; curvature outside the span 6.93 × that inside."""
    v, full, _ = _spring()
    md = undamped_modes(full, below_hz=30.0)
    k = md.find("carriage body bending 1")
    s = mode_shape(full, md, k)
    sc = support_curvature(full, md.shapes[:, k], s.factor)
    theta = np.real(s.factor * (full.beam_rows("body", [v.bars.l1, v.bars.l2], 1) @ md.shapes[:, k]))
    b = v.bars
    moment_jump = 2 * b.k * b.h**2 * (theta[0] - theta[1]) / v.carriage.EcIc  # [1/m²]
    for i in range(2):
        jump = sc["outside"][i] - sc["inside"][i]
        assert jump == pytest.approx(moment_jump, rel=5e-4)  # 1.1e-4 measured (mesh)
    ratio = np.array(sc["ratio_outside_inside"])
    assert np.all((ratio > 6.5) & (ratio < 7.4)), ratio  # 6.93 measured at both supports


def test_one_mode_reduced_model_has_no_curvature_jump():
    """The paper's model draws the body with one smooth free-free mode: its curvature is the
    same on both sides of the supports (to round-off), although the moment the spring puts
    there would need a jump of 2k h² Δθ / EI (a quarter of its curvature there)."""
    v, _, red = _spring()
    md = undamped_modes(red, below_hz=30.0)
    k = md.find("carriage body bending 1")
    s = mode_shape(red, md, k)
    sc = support_curvature(red, md.shapes[:, k], s.factor)
    for i in range(2):
        assert abs(sc["outside"][i] - sc["inside"][i]) < 1e-7 * abs(sc["inside"][i])
    theta = np.real(s.factor * (red.beam_rows("body", [v.bars.l1, v.bars.l2], 1) @ md.shapes[:, k]))
    needed = 2 * v.bars.k * v.bars.h**2 * (theta[0] - theta[1]) / v.carriage.EcIc
    assert abs(needed) > 0.1 * abs(sc["inside"][0])  # what it cannot draw is not small


def test_one_sided_values_equal_where_continuous():
    _, _, red = _spring()
    before, after = one_sided(red, np.ones(red.n), "body", [5.0, 13.2])
    np.testing.assert_allclose(before, after, rtol=1e-7)


# --- the interface: orders, parts, and models without derivative rows --------------------------
def _synthetic(order: int) -> LinearModel:
    one = np.eye(1)
    return LinearModel(M=one, C=0 * one, K=one, P=np.zeros((1, 4)), R=np.ones((1, 4)), dof_labels=("x",),
                       axle_offsets=np.zeros(4), body_rows=lambda x, k=0: np.ones((len(x), 1)) * (k == 0),
                       bar_rows=None, components={"body": np.array([0])}, bogie_rows=np.zeros((2, 2, 1)),
                       geometry={"lc": 10.0, "lc1": 8.0, "lc2": 2.0}, line_density={"body": 1.0},
                       name="synthetic", row_order=order)


def test_beam_rows_refuse_orders_the_model_does_not_provide():
    with pytest.raises(ValueError, match="beyond what synthetic provides"):
        _synthetic(0).beam_rows("body", [1.0], 1)
    assert _synthetic(2).beam_rows("body", [1.0], 2).shape == (1, 1)


@pytest.mark.parametrize("args, match", [(("body", [1.0], 3), "order = 3"), (("wing", [1.0], 0), "part"),
                                         (("bars", [1.0], 0), "bar coordinates"),
                                         (("body", [11.0], 0), r"in \[0, 10\] m"),
                                         (("body", [np.nan], 0), "finite")])
def test_beam_rows_bad_input_names_the_parameter(args, match):
    with pytest.raises(ValueError, match=match):
        _synthetic(2).beam_rows(*args)


def test_both_builders_provide_curvature_rows():
    v = paper_vehicle("abb", kz=1e9)
    for m in (reduced.build(v), reduced.build(v.like_for_like(), basis="enriched"), _abb_full()):
        assert m.row_order == 2
        assert m.beam_rows("bars", [1.0], 2).shape == (1, m.n)


def test_beam_grid_puts_both_sides_of_each_support():
    _, full, _ = _spring()
    x = beam_grid(full, "body")
    for s in (10.56, 15.84, 3.7, 22.7, 13.2):
        near = x[np.abs(x - s) < 1e-6]
        assert near.size == 2 and near[0] < s < near[1]
    assert x[0] == 0.0 and x[-1] == 26.4 and np.all(np.diff(x) > 0)
