"""Vehicle parameters: the tables' derived values and the validation of bad input."""

import math
from dataclasses import fields, replace
from decimal import Decimal

import numpy as np
import pytest

import reduced
from carriage.beam import FreeFreeModes
from carriage.parameters import UNITS, Bars, Carriage, Fastening, Variant, Vehicle, paper_vehicle


def assert_printed(value: float, printed: str, scale: float = 1.0):
    """``value`` rounds to ``printed`` (a decimal string, in units of ``scale``)."""
    d = Decimal(printed)
    half_ulp = 0.5 * 10.0 ** d.as_tuple().exponent
    assert abs(value / scale - float(d)) <= half_ulp * (1 + 1e-12), (value / scale, printed)


V = paper_vehicle()
C, B = V.carriage, V.bars


def test_bar_table_values_follow_from_d_E_l():
    assert_printed(B.k, "902.76", 1e6)  # k = π d² E/(4l) [MN/m]
    assert_printed(B.I, "4.0998", 1e-5)  # π d⁴/64 [m⁴]
    assert_printed(B.m, "941")  # ρ l [kg]
    assert_printed(7850.0 * math.pi * B.d**2 / 4, "178.18")  # ρ of a steel bar [kg/m]


def test_modal_values_integrated_from_the_mode_shapes():
    body, bar = FreeFreeModes(C.lc, 1), FreeFreeModes(B.l, 1)
    mmc, kmc = body.modal_mass(C.rho_c)[0], body.modal_stiffness(C.EcIc)[0]
    mm, km = bar.modal_mass(B.rho)[0], bar.modal_stiffness(B.EI)[0]
    assert_printed(mm, "975")
    assert_printed(km, "30.33", 1e6)
    # mmc, kmc: integrated values "agree with the tables to 0.01 %" (docs/model.md §1.9); the next test shows the
    # tables rounded ∫Y²/l and f1 before multiplying, which is why the integrals differ in
    # the 5th digit (35 221.8 kg, 89.0006 MN/m).
    assert abs(mmc / C.mmc - 1) < 1e-4 and abs(kmc / C.kmc - 1) < 1e-4
    np.testing.assert_allclose(V.body_modal(1)[0], [C.mmc])  # "table" keeps the printed ones
    np.testing.assert_allclose(replace(V, modal_values="integrated").body_modal(1)[0], [mmc])


def test_body_table_values_reproduced_with_the_papers_rounding():
    body = FreeFreeModes(C.lc, 1)
    ratio = body.modal_mass(1.0)[0] / C.lc  # ∫Y²/l = 1.03594
    f1 = body.frequencies(C.rho_c, C.EcIc)[0] / (2 * math.pi)  # 8.0003 Hz
    mmc = C.mc * round(ratio, 3)  # 34 000 kg × 1.036
    assert_printed(mmc, "35224")
    assert_printed(mmc * (2 * math.pi * round(f1, 2)) ** 2, "88.998", 1e6)


def test_damping_values_follow_from_the_stated_ratios():
    assert_printed(2 * 0.015 * math.sqrt(C.kmc * C.mmc), "53.117", 1e3)  # cmc, body 0.015
    assert_printed(2 * 0.12 * math.sqrt(2 * C.kzc * C.mc / 2), "34.28", 1e3)  # 2czc, secondary
    assert_printed(2 * 0.22 * math.sqrt(4 * C.kzb * C.mb), "52.21", 1e3)  # 4czb, primary
    assert_printed(2 * C.czc, "34.28", 1e3)
    assert_printed(4 * C.czb, "52.21", 1e3)
    # bars: cm = 860 N s/m is a ratio of 0.0025, not the stated 0.005 (docs/model.md §1.9)
    assert_printed(B.cm / (2 * math.sqrt(B.km * B.mm)), "0.0025")


def test_geometry_and_derived_stiffnesses():
    assert_printed(2 * C.ac, "19")
    assert C.axle_offsets == pytest.approx((10.78, 8.22, -8.22, -10.78), abs=1e-12)
    assert_printed(C.mc * 7.6**2, "1963840")
    assert 1 - C.Jc / C.Jc_uniform == pytest.approx(0.0055, abs=5e-5)  # "0.55 % below"
    # mc lc²/12 = 34 000 × 26.4²/12 kg m²; round-off measured 1.1e-16
    assert replace(V, jc="uniform").Jc == pytest.approx(1_974_720.0, rel=1e-15)
    assert V.b == pytest.approx(1.3 * 0.17)
    for kz, K in [(1e7, 0.5), (1e9, 5.0), (1e10, math.inf)]:
        v = paper_vehicle("abb", kz=kz, K=K)
        # the bar (k) in series with its two end fastenings (kx = K k each)
        series = 1 / (1 / B.k + 2 / (K * B.k))
        assert v.ke == pytest.approx(series, rel=1e-15)  # round-off of two formulas, measured ≤ 2.2e-16
        assert v.ktheta == pytest.approx(kz * (1.3 * 0.17) ** 2 / 3, rel=1e-15)
        assert v.kx == K * B.k
    assert paper_vehicle("spring").ke == B.k and paper_vehicle("spring").kz == 0
    assert paper_vehicle("none").ke == 0 and paper_vehicle("none").ktheta == 0


def test_bar_length_keeps_supports_symmetric_and_rescales_k():
    v = replace(V, modal_values="integrated").with_bar_length(8.48)
    assert v.bars.l == pytest.approx(8.48)
    assert v.bars.l1 + v.bars.l2 == pytest.approx(C.lc)
    assert v.bars.k == pytest.approx(B.k * 5.28 / 8.48)


BAD = [0.0, -1.0, math.nan, math.inf, "x"]


POSITIVE = ("mc", "EcIc", "lc", "lc1", "lc2", "mb", "Jb", "ab", "kzc", "czc", "kzb", "czb", "Jc", "mmc", "kmc", "cmc",
            "shear_stiffness")
NON_NEGATIVE = ("hc", "hb", "kxc", "cxc")  # 0: no traction rods, or a rod at the axis


@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("bad", BAD)
def test_carriage_rejects_non_positive_or_non_finite(name, bad):
    with pytest.raises(ValueError) as e:
        Carriage(**{name: bad})
    assert str(e.value) == f"{name} = {bad!r} {UNITS[name]} must be a finite number in (0, ∞)"


@pytest.mark.parametrize("name", NON_NEGATIVE)
@pytest.mark.parametrize("bad", BAD[1:])
def test_carriage_rejects_negative_or_non_finite(name, bad):
    with pytest.raises(ValueError) as e:
        Carriage(**{name: bad})
    assert str(e.value) == f"{name} = {bad!r} {UNITS[name]} must be a finite number in [0, ∞)"


def test_every_numeric_carriage_field_is_checked():
    assert (set(POSITIVE) | set(NON_NEGATIVE) | {"zeta", "table_deliberate", "rotary_inertia"}
            == {f.name for f in fields(Carriage)})


@pytest.mark.parametrize("bad", BAD)
def test_rotary_inertia_must_be_positive(bad):
    with pytest.raises(ValueError) as e:
        Carriage(shear_stiffness=1e9, rotary_inertia=bad)
    assert str(e.value) == f"rotary_inertia = {bad!r} kg m must be a finite number in (0, ∞)"


@pytest.mark.parametrize("part, make", [(r"\[body\]", Carriage), (r"\[bars\]", Bars)])
def test_rotary_inertia_without_shear_is_refused(part, make):
    """ρI alone would be the Rayleigh beam, which no model here is: refused, naming κGA."""
    with pytest.raises(ValueError, match=f"{part} rotary_inertia = 100.0 kg m needs {part} shear_stiffness"):
        make(rotary_inertia=100.0)


def test_shear_parameters():
    """s = EI/(κGA L²) and r² = ρI/(ρ L²), typed from the paper's body (EI 3.158e9 N m², 26.4 m, 34 t)."""
    c = Carriage(shear_stiffness=3.158e9 / (5e-3 * 26.4**2), rotary_inertia=34000 / 26.4 * 1.2**2)
    assert c.shear_parameter == pytest.approx(5e-3, rel=1e-12)
    assert c.rotary_parameter == pytest.approx((1.2 / 26.4) ** 2, rel=1e-12)
    assert c.Jc_uniform == pytest.approx(34000 * 26.4**2 / 12 + 34000 / 26.4 * 1.2**2 * 26.4, rel=1e-12)
    assert Carriage().shear_parameter == 0.0 and Carriage().Jc_uniform == 34000 * 26.4**2 / 12


def test_carriage_without_traction_rods():
    c = Carriage(kxc=0.0, cxc=0.0)
    assert not c.has_traction_rods and Carriage().has_traction_rods


def test_body_damping_from_a_ratio():
    """ζ on bending 1 instead of cmc: η = 2ζ/p1, so the body's bending-1 modal damping ratio
    c/(2√(k m)) is ζ (here with the integrated modal values)."""
    v = replace(V, carriage=replace(C, cmc=None, zeta=0.02), modal_values="integrated")
    m, k, c = v.body_modal(2)
    assert c[0] / (2 * math.sqrt(k[0] * m[0])) == pytest.approx(0.02, rel=1e-12)
    for kw, what in ((dict(zeta=0.02), "exactly one"), (dict(cmc=None), "exactly one"),
                     (dict(cmc=None, zeta=1.5), r"zeta = 1.5 must be a finite number in \(0, 1\)"),
                     (dict(mmc=None), "need both mmc and kmc")):
        with pytest.raises(ValueError, match=what):
            replace(C, **kw)


def test_wheelbase_must_fit_under_the_body():
    for ab in (20.0, 3.8, 9.6):  # beyond the body's ends; bogies overlapping (2ab > lc1 − lc2 = 19 m)
        with pytest.raises(ValueError, match=r"bogie wheelbase 2ab = .* must fit under the body"):
            Carriage(ab=ab)


def test_tabulated_values_must_agree_with_the_beam_unless_deliberate():
    """A changed EI with the table's modal stiffness would leave the bending frequency where the
    table puts it: refused, unless the table is declared deliberate."""
    stiff = replace(C, EcIc=1.3 * C.EcIc)
    with pytest.raises(ValueError, match=r"body's tabulated modal stiffness .* differs from the beam's own .* by -23\.08 %"):
        replace(V, carriage=stiff)
    replace(V, carriage=replace(stiff, table_deliberate=True))  # accepted, as declared
    replace(V, carriage=stiff, modal_values="integrated")  # the beam's own values: fine


def test_vehicle_without_bars():
    v = Vehicle(variant=Variant.NONE, bars=None)
    assert v.geometry == {"lc": 26.4, "lc1": 22.7, "lc2": 3.7}
    for var in (Variant.SPRING, Variant.ABB):
        with pytest.raises(ValueError, match=f"variant = '{var.value}' needs bars, and this vehicle has none"):
            Vehicle(variant=var, bars=None)


def test_bar_diameter_changes_mass_with_the_section():
    """Solid bars: ρ ∝ d², EI ∝ d⁴, k ∝ d², b = 1.3 d; the damping ratio on bending 1 is kept."""
    v = V.with_bar_diameter(0.2)
    r = 0.2 / 0.17
    assert v.bars.m == pytest.approx(B.m * r**2, rel=1e-14)
    assert v.bars.EI == pytest.approx(B.EI * r**4, rel=1e-14)
    assert v.bars.k == pytest.approx(B.k * r**2, rel=1e-14) and v.b == pytest.approx(0.26)
    assert v.modal_values == "integrated" and v.bars.mm is None
    m, k, c = v.bar_modal(1)
    m0, k0, c0 = replace(V, modal_values="integrated").bar_modal(1)
    assert c[0] / (2 * math.sqrt(k[0] * m[0])) == pytest.approx(c0[0] / (2 * math.sqrt(k0[0] * m0[0])), rel=1e-12)


@pytest.mark.parametrize("name", ["E", "d", "rho", "l1", "l2", "h", "mm", "km", "cm"])
@pytest.mark.parametrize("bad", BAD[:4])
def test_bars_reject_non_positive_or_non_finite(name, bad):
    with pytest.raises(ValueError, match=rf"^{name} = {bad!r} {UNITS[name]} must be a finite number in \(0, ∞\)"):
        Bars(**{name: bad})


@pytest.mark.parametrize("bad", BAD[:4])
def test_fastening_rejects_bad_kz(bad):
    with pytest.raises(ValueError, match=rf"fastening vertical stiffness kz = {bad!r} N/m must be a finite number in \(0, ∞\)"):
        Fastening(kz=bad)


@pytest.mark.parametrize("bad", [0.0, -2.0, -math.inf, math.nan, "x", None])
def test_fastening_rejects_K_not_positive(bad):
    with pytest.raises(ValueError, match=rf"K = kx/k = {bad!r} must be a number in \(0, ∞\]"):
        Fastening(K=bad)
    if bad is not None:  # with_fastening(K=None) keeps the current K
        with pytest.raises(ValueError, match=r"K = kx/k"):
            V.with_fastening(K=bad)


def test_secondary_suspensions_must_lie_on_the_body_in_order():
    for kw in (dict(lc1=30.0), dict(lc2=23.0)):
        with pytest.raises(ValueError, match=r"lc2 = .* lc1 = .* must satisfy 0 < lc2 < lc1 < lc = 26.4"):
            Carriage(**kw)


def test_bar_supports_outside_the_body():
    bars = Bars(l1=27.0, l2=21.72)
    for var in Variant:  # the supports of a vehicle's bars are meshed in every variant
        with pytest.raises(ValueError, match=r"l2 = 21.72 m, l1 = 27.0 m must lie on the body between the "
                                             r"secondary suspensions: lc2 = 3.7 m < l2 < l1 < lc1 = 22.7 m"):
            Vehicle(variant=var, bars=bars)


def test_bar_supports_out_of_order():
    with pytest.raises(ValueError, match=r"l1 = 10.0 m, l2 = 10.56 m must satisfy l1 > l2"):
        Bars(l1=10.0, l2=10.56)
    with pytest.raises(ValueError, match=r"l1 = 10.56 m, l2 = 10.56 m must satisfy l1 > l2"):
        Bars(l1=10.56)


def test_bar_must_fit_between_its_supports():
    with pytest.raises(ValueError, match=r"bar length l = 6.0 m must span its supports: l1 − l2 = 5.2"):
        Bars(length=6.0)
    with pytest.raises(ValueError, match=r"bar length l = 27.0 m must be shorter than the body, lc = 26.4"):
        replace(V, modal_values="integrated").with_bar_length(27.0)
    with pytest.raises(ValueError, match=r"bar length l = -1.0 m must be a finite number in \(0, ∞\)"):
        V.with_bar_length(-1.0)
    with pytest.raises(ValueError, match=r"bar length l = 1e-300 m is too short: its two supports would coincide"):
        V.with_bar_length(1e-300)


def test_table_modal_values_only_for_the_papers_bar_length():
    with pytest.raises(ValueError, match=r"modal_values = 'table' .* \(5.28 m\), not l = 6.0"):
        V.with_bar_length(6.08)


@pytest.mark.parametrize("bad", [0, -1, 1.5, math.nan, math.inf, "2"])
def test_fewer_than_one_mode(bad):
    for name in ("body_modes", "bar_modes"):
        with pytest.raises(ValueError, match=rf"{name} = {bad!r} must be an integer >= 1"):
            reduced.build(V, **{name: bad})


def test_bad_basis():
    with pytest.raises(ValueError, match=r"basis = 'bogus' must be one of \('modal'"):
        reduced.build(V, basis="bogus")
