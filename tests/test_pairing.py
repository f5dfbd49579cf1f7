"""MAC pairing and its shared outputs, against known answers.

Pairing: hand-built modes on a 5-coordinate synthetic vehicle whose observed shapes are
orthogonal by construction, so every MAC is known exactly (cos² of a mixing angle), and the
paper's one-mode reduced model against a 20-mode one, where it is known which modes exist.
Observation rows: each row against the reduced model's closed-form displacement field, and
against an imposed deformation of the full model (cubic fields, which its Hermite elements
reproduce exactly); the bogie rows against the primary springs' own input rows.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import models
import reduced
from carriage.linear import LinearModel
from carriage.modes import Modes, undamped_modes
from carriage.pairing import observation_rows, pair_modes, unpaired
from carriage.parameters import paper_vehicle

AB = 1.28  # half bogie wheelbase of the paper's vehicle [m] (2ab = 2.56 m)
AC = 9.5  # half vehicle wheelbase [m] (2ac = 19 m)
LC = 26.4  # body length [m]
BAR = 5.28  # bar length [m]
TWO_KZB = 2.2e6  # primary vertical stiffness per wheelset [N/m] (4kzb = 4.4 MN/m)


def _reduced(vehicle, body_modes=1, bar_modes=1):
    return reduced.build(vehicle, body_modes, bar_modes)


def _full(vehicle):
    return models.build_linear(vehicle)


# --- a synthetic vehicle with known observed shapes -----------------------------------------
# q = [zc, zb1, θb1, zb2, θb2]: a rigid body that can only bounce, two bogies. Observed, the
# unit shapes below are mutually orthogonal whatever the number of body points: BOUNCE1 and
# BOUNCE2 give (1, 1, 0, 0) and (0, 0, 1, 1) at the wheelbase ends, PITCH1 and PITCH2 (θb = 1/ab)
# give (1, −1, 0, 0) and (0, 0, 1, −1): all four of squared norm 2.
BODY = np.array([1.0, 0, 0, 0, 0])
BOUNCE1 = np.array([0, 1.0, 0, 0, 0])
PITCH1 = np.array([0, 0, 1.0 / AB, 0, 0])
BOUNCE2 = np.array([0, 0, 0, 1.0, 0])
PITCH2 = np.array([0, 0, 0, 0, 1.0 / AB])


def _synthetic() -> LinearModel:
    n = 5
    bogie_rows = np.zeros((2, 2, n))
    bogie_rows[0, 0, 1] = bogie_rows[0, 1, 2] = bogie_rows[1, 0, 3] = bogie_rows[1, 1, 4] = 1.0

    def body_rows(xc):
        out = np.zeros((np.size(xc), n))
        out[:, 0] = 1.0
        return out

    return LinearModel(
        M=np.eye(n), C=np.zeros((n, n)), K=np.eye(n), P=np.zeros((n, 4)), R=np.zeros((n, 4)),
        dof_labels=("zc", "zb1", "θb1", "zb2", "θb2"),
        axle_offsets=np.array([AC + AB, AC - AB, -(AC - AB), -(AC + AB)]),
        body_rows=body_rows, bar_rows=None,
        components={"body": np.array([0]), "bogie1": np.array([1, 2]), "bogie2": np.array([3, 4])},
        bogie_rows=bogie_rows, geometry={"lc": LC, "lc1": 22.7, "lc2": 3.7},
        line_density={"body": 34000 / LC}, name="synthetic",
    )


def _modes(freq_hz, shapes, labels) -> Modes:
    shapes = np.column_stack(shapes)
    k = shapes.shape[1]
    return Modes(np.asarray(freq_hz, float), np.zeros(k), shapes, tuple(labels),
                 ("body", "bogie1", "bogie2"), np.full((k, 3), 1 / 3))


def _as_tuples(pairs):
    return [(p.i, p.j) for p in pairs]


def test_a_mode_without_partner_stays_unpaired():
    """B's bogie-1 bounce has no partner in A: its best candidate mixes 0.6 of it with 0.8 of a
    bogie pitch, MAC = 0.6² = 0.36 exactly, below min_mac = 0.5."""
    m = _synthetic()
    B = _modes([1.0, 6.0, 6.5], [BODY, BOUNCE1, BOUNCE2], ["body", "bounce 1", "bounce 2"])
    A = _modes([1.02, 6.1, 6.6], [BODY, 0.6 * BOUNCE1 + 0.8 * PITCH1, BOUNCE2], ["a0", "a1", "a2"])
    pairs = pair_modes(m, A, m, B, below_hz=10.0, min_mac=0.5)
    assert _as_tuples(pairs) == [(0, 0), (2, 2)]
    assert unpaired(pairs, B, 10.0) == [1]
    # the threshold acts on that MAC: lowered below 0.36, the pair is kept with its MAC
    pairs = pair_modes(m, A, m, B, below_hz=10.0, min_mac=0.3)
    assert _as_tuples(pairs) == [(0, 0), (1, 1), (2, 2)]
    assert pairs[1].mac == pytest.approx(0.36, abs=1e-15)  # round-off, measured 2e-16


def test_candidates_above_the_margin_are_never_used():
    """below_hz = 12 Hz, margin 1.5: A's exact copy of B's mode at 19 Hz (> 18 Hz) is not a
    candidate, so the 17 Hz mode with MAC 0.9² = 0.81 is paired instead; a wider margin
    (1.7: 20.4 Hz) admits the copy. B's mode at 13 Hz (> below_hz) is never paired, though A
    holds its exact copy."""
    m = _synthetic()
    B = _modes([1.0, 10.0, 13.0], [BODY, BOUNCE1, BOUNCE2], ["body", "bounce 1", "bounce 2"])
    A = _modes([1.0, 13.2, 17.0, 19.0],
               [BODY, BOUNCE2, 0.9 * BOUNCE1 + np.sqrt(0.19) * BOUNCE2, BOUNCE1], ["a0", "a1", "a2", "a3"])
    pairs = pair_modes(m, A, m, B, below_hz=12.0, min_mac=0.5)
    assert _as_tuples(pairs) == [(0, 0), (2, 1)]
    assert pairs[1].mac == pytest.approx(0.81, abs=1e-15)  # round-off, measured 0
    pairs = pair_modes(m, A, m, B, below_hz=12.0, min_mac=0.5, margin=1.7)
    assert _as_tuples(pairs) == [(0, 0), (3, 1)]
    assert pairs[1].mac == pytest.approx(1.0, abs=1e-15)


def test_assignment_maximises_the_total_mac_not_each_pair():
    """MACs (A rows, B columns) [[0.55, 0.45], [0.45, 0.10]]: the best total (0.90) crosses
    the pairs; pairing by index or greedily (0.55 + 0.10, one pair dropped at min_mac 0.4)
    does not. Pairs come sorted by B's frequency, with B's labels."""
    m = _synthetic()
    B = _modes([6.0, 6.5], [BOUNCE1, BOUNCE2], ["bogie bounce 1", "bogie bounce 2"])
    a0 = np.sqrt(0.55) * BOUNCE1 + np.sqrt(0.45) * BOUNCE2
    a1 = np.sqrt(0.45) * BOUNCE1 + np.sqrt(0.10) * BOUNCE2 + np.sqrt(0.45) * PITCH1
    A = _modes([6.1, 6.4], [a0, a1], ["a0", "a1"])
    pairs = pair_modes(m, A, m, B, below_hz=10.0, min_mac=0.4)
    assert _as_tuples(pairs) == [(1, 0), (0, 1)]
    assert [p.label for p in pairs] == ["bogie bounce 1", "bogie bounce 2"]
    assert [(p.freq_a, p.freq_b) for p in pairs] == [(6.4, 6.0), (6.1, 6.5)]
    assert pairs[0].rel_error == pytest.approx(6.4 / 6.0 - 1, rel=1e-14)
    np.testing.assert_allclose([p.mac for p in pairs], [0.45, 0.45], atol=1e-15)  # measured 2e-16


def test_pairing_follows_shapes_when_close_modes_swap_order():
    """A's two bogie modes come in the opposite order to B's (close frequencies, as the
    in-phase / anti-phase pairs do between models): each is paired with its own shape."""
    m = _synthetic()
    B = _modes([1.0, 6.0, 6.1], [BODY, BOUNCE1 + BOUNCE2, BOUNCE1 - BOUNCE2],
               ["body bounce", "bogie bounce in phase", "bogie bounce anti-phase"])
    A = _modes([1.01, 6.05, 6.08], [-2 * BODY, 3 * (BOUNCE2 - BOUNCE1), 0.5 * (BOUNCE1 + BOUNCE2)], ["x", "y", "z"])
    pairs = pair_modes(m, A, m, B, below_hz=10.0, min_mac=0.9)
    assert _as_tuples(pairs) == [(0, 0), (2, 1), (1, 2)]
    assert [p.label for p in pairs] == list(B.labels)
    np.testing.assert_allclose([p.mac for p in pairs], 1.0, atol=1e-15)  # measured 0


def test_assignment_is_the_best_of_all_assignments():
    """Random bogie shapes, 5 candidates for 4 modes: the pairs are the injective assignment of
    largest total MAC, found by trying all 120; MACs from the wheelbase-end displacements
    zb ± ab θb typed here."""
    rng = np.random.default_rng(7)
    m = _synthetic()
    sa, sb = rng.normal(size=(4, 5)), rng.normal(size=(4, 4))
    A = _modes(np.linspace(1, 2, 5), [np.r_[0.0, c] for c in sa.T], "abcde")
    B = _modes(np.linspace(1, 2, 4), [np.r_[0.0, c] for c in sb.T], "ABCD")

    def ends(s):  # (4, k) coordinates [zb1, θb1, zb2, θb2] → (4, k) wheelbase-end displacements
        return np.array([s[0] + AB * s[1], s[0] - AB * s[1], s[2] + AB * s[3], s[2] - AB * s[3]])

    ea, eb = ends(sa), ends(sb)
    mac = (ea.T @ eb) ** 2 / np.outer((ea**2).sum(0), (eb**2).sum(0))
    best = max(itertools.permutations(range(5), 4), key=lambda rows: sum(mac[r, j] for j, r in enumerate(rows)))
    pairs = pair_modes(m, A, m, B, below_hz=3.0, min_mac=1e-9)  # every pair kept
    assert sorted(_as_tuples(pairs), key=lambda t: t[1]) == [(r, j) for j, r in enumerate(best)]
    # the same MACs by another summation order: round-off, measured 6e-16 relative
    np.testing.assert_allclose([p.mac for p in pairs], [mac[r, j] for j, r in enumerate(best)], rtol=5e-15)


def test_one_mode_model_against_twenty_modes():
    """Without ABBs: the one-mode model has no body bending 2 or 3 (22.1 and 43.3 Hz for a
    free-free body); below 45 Hz those stay unpaired and every other mode of the 20-mode
    model finds the one-mode model's mode of the same name (MAC > 0.9999, measured ≥ 0.99998:
    higher modes barely change these shapes)."""
    v = paper_vehicle("none").like_for_like()
    a, b = _reduced(v, 1), _reduced(v, 20)
    ma, mb = undamped_modes(a), undamped_modes(b)
    pairs = pair_modes(a, ma, b, mb, below_hz=45.0, min_mac=0.9)
    assert [mb.labels[j] for j in unpaired(pairs, mb, 45.0)] == ["carriage body bending 2", "carriage body bending 3"]
    assert [ma.labels[p.i] for p in pairs] == [p.label for p in pairs]
    assert min(p.mac for p in pairs) > 0.9999


def test_margin_on_real_models():
    """ABBs–spring: the one-mode model puts body bending 1 at 14.10 Hz (paper), the 20-mode
    model at 10.4 Hz. Below 12 Hz it is paired with margin 1.5 (18 Hz) but not with margin
    1.1 (13.2 Hz < 14.10 Hz), where it stays unpaired."""
    v = paper_vehicle("spring")
    a, b = _reduced(v, 1), _reduced(v, 20)
    ma, mb = undamped_modes(a), undamped_modes(b)
    bend_a, bend_b = ma.find("carriage body bending 1"), mb.find("carriage body bending 1")
    assert ma.frequency_hz[bend_a] == pytest.approx(14.10, abs=0.005)  # paper's rounding; 14.096
    pairs = pair_modes(a, ma, b, mb, below_hz=12.0, min_mac=0.9)
    assert (bend_a, bend_b) in _as_tuples(pairs) and unpaired(pairs, mb, 12.0) == []
    pairs = pair_modes(a, ma, b, mb, below_hz=12.0, min_mac=0.9, margin=1.1)
    assert unpaired(pairs, mb, 12.0) == [bend_b]


# --- observation rows -----------------------------------------------------------------------
BETA1 = 4.730040744862704  # first root of cos βl cosh βl = 1


def _free_free_1(x, length):
    """The paper's first free-free bending shape Y(x) on a beam of ``length`` [m]."""
    a = BETA1 / length
    D = (np.sin(BETA1) - np.sinh(BETA1)) / (np.cosh(BETA1) - np.cos(BETA1))
    return np.sin(a * x) + np.sinh(a * x) + D * (np.cos(a * x) + np.cosh(a * x))


def test_closed_form_shape_is_the_papers():
    # 16 digits of β times the slope d(cos β cosh β)/dβ ≈ 57: measured residual 1.5e-14
    np.testing.assert_allclose(np.cos(BETA1) * np.cosh(BETA1), 1.0, atol=1e-13)
    assert _free_free_1(0.0, LC) == pytest.approx(-2.0356, abs=5e-5)
    assert _free_free_1(LC / 2, LC) == pytest.approx(1.2373, abs=5e-5)


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
def test_observation_rows_of_the_one_mode_model(variant):
    """Rows over q = [zc, θc, Tc, (z, θ, T,) zb1, zb2, θb1, θb2]: the body displacement
    zc + (xc − lc/2) θc + Yc(xc) Tc at 27 points spanning [0, lc], the bars' z + (x − l/2) θ +
    Y(x) T at 9 points spanning [0, l], then zb ± ab θb (front end first) for each bogie."""
    m = _reduced(paper_vehicle(variant))
    bars = variant == "abb"
    n = 10 if bars else 7
    xc, x = np.linspace(0, LC, 27), np.linspace(0, BAR, 9)
    body = np.zeros((27, n))
    body[:, :3] = np.column_stack([np.ones(27), xc - LC / 2, _free_free_1(xc, LC)])
    expected = [body]
    if bars:
        bar = np.zeros((9, n))
        bar[:, 3:6] = np.column_stack([np.ones(9), x - BAR / 2, _free_free_1(x, BAR)])
        expected.append(bar)
    zb1, zb2, th1, th2 = n - 4, n - 3, n - 2, n - 1
    ends = np.zeros((4, n))
    ends[0, [zb1, th1]] = 1, AB
    ends[1, [zb1, th1]] = 1, -AB
    ends[2, [zb2, th2]] = 1, AB
    ends[3, [zb2, th2]] = 1, -AB
    expected = np.vstack(expected + [ends])
    got = observation_rows(m, with_bars=bars)
    assert got.shape == expected.shape
    # the library evaluates Y without overflow by another arrangement: round-off, measured 8.7e-15
    np.testing.assert_allclose(got, expected, rtol=0, atol=5e-14)
    if bars:
        np.testing.assert_allclose(observation_rows(m, with_bars=False), np.vstack([body, ends]), rtol=0, atol=5e-14)


def _coordinate(model, label):
    return model.dof_labels.index(label)


def test_observation_rows_of_the_full_model_reproduce_an_imposed_deformation():
    """Full model: body nodes set to a cubic p(xc) (y = p, y' = p'), bar nodes to a cubic r(x),
    bogies to (zb, θb). Its Hermite elements reproduce cubics exactly, so the rows must give
    p at 27 points spanning [0, lc], r at 9 points spanning [0, l] and zb ± ab θb."""
    m = _full(paper_vehicle("abb").like_for_like())
    p = np.polynomial.Polynomial([1.0, 0.2, -0.03, 0.004])  # of s = xc − lc/2 [m] → [mm]
    r = np.polynomial.Polynomial([-0.5, 0.3, -0.1, 0.02])  # of x [m] → [mm]
    zb, th = (0.7, -0.2), (0.4, 0.9)  # [mm], [mrad]
    q = np.zeros(m.n)
    for x in m.info["body_nodes"]:
        q[_coordinate(m, f"body y({x:.4g})")] = p(x - LC / 2)
        q[_coordinate(m, f"body y'({x:.4g})")] = p.deriv()(x - LC / 2)
    for x in m.info["bar_nodes"]:
        q[_coordinate(m, f"bars y({x:.4g})")] = r(x)
        q[_coordinate(m, f"bars y'({x:.4g})")] = r.deriv()(x)
    for i in range(2):
        q[_coordinate(m, f"zb{i + 1}")], q[_coordinate(m, f"θb{i + 1}")] = zb[i], th[i]
    expected = np.concatenate([
        p(np.linspace(0, LC, 27) - LC / 2),
        r(np.linspace(0, BAR, 9)),
        [zb[0] + AB * th[0], zb[0] - AB * th[0], zb[1] + AB * th[1], zb[1] - AB * th[1]],
    ])
    got = observation_rows(m) @ q
    assert got.shape == expected.shape
    # round-off of the Hermite sums, measured 1.8e-15 mm on values up to 16 mm
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-14)


@pytest.mark.parametrize("which", ["reduced", "full"])
def test_bogie_rows_are_where_the_primary_springs_act(which):
    """The wheelbase-end rows are the bogie points above axles 1–4 (axle 1 leading): the
    primary spring 2kzb of axle j acts there, so its input column R[:, j] is 2kzb times that
    row. Checked against each model's own assembly (the full model's from Exudyn)."""
    v = paper_vehicle("abb")
    m = _reduced(v) if which == "reduced" else _full(v.like_for_like())
    ends = observation_rows(m)[-4:]
    # round-off of 2kzb·ab / 2kzb, measured 6.7e-16 in both models
    np.testing.assert_allclose(ends, m.R.T / TWO_KZB, rtol=0, atol=4e-15)


def test_the_models_own_minimum_mac_is_the_gates():
    """reduced/ cannot read the harness's thresholds: carriage.pairing.MIN_MAC (the reduced CLI's
    estimates) is the gate's [pairing] min_mac, and the harness's case evaluation uses the gate's."""
    import tomllib
    from pathlib import Path

    from carriage.pairing import MIN_MAC
    from validation.evaluation import Case, shipped_min_mac

    gate = tomllib.loads((Path(__file__).resolve().parents[1] / "validation/thresholds.toml").read_text())
    assert MIN_MAC == gate["pairing"]["min_mac"] == shipped_min_mac()
    assert Case(paper_vehicle("none"), ()).min_mac == gate["pairing"]["min_mac"]
