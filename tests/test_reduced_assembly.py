"""The reduced model's assembly against the paper's equations of motion (docs/model.md §2.7),
its matrix properties, the static limit, the paper's frequencies and Rayleigh–Ritz behaviour."""

from dataclasses import replace

import numpy as np
import pytest

import reduced
from carriage.modes import undamped_modes
from carriage.parameters import Variant, paper_vehicle
from carriage.reference import PAPER_FREQUENCIES_HZ

Q10 = ["zc", "θc", "Tc", "z", "θ", "T", "zb1", "zb2", "θb1", "θb2"]
BAR = ("z", "θ", "T")


def appendix_a(v):
    """M, C, K, P, R typed from the printed equations (14)–(19), (23)–(26) as written out in docs/model.md §2.7.

    Each equation is one row: {coordinate: coefficient} for q̈, q̇, q, and the right-hand side
    in z̃ = [z1+z2, z3+z4, z1−z2, z3−z4] for the bogie rows.
    """
    c, b = v.carriage, v.bars
    assert v.jc == "table" and v.modal_values == "table"  # the printed Jc, mmc, kmc, mm, km
    mc, Jc, mmc, kmc, cmc = c.mc, c.Jc, c.mmc, c.kmc, c.cmc
    kzc, czc, kxc, cxc, kzb, czb = c.kzc, c.czc, c.kxc, c.cxc, c.kzb, c.czb
    ac, ab, hc, hb, mb, Jb = (c.lc1 - c.lc2) / 2, c.ab, c.hc, c.hb, c.mb, c.Jb

    def Y(x, length):
        """The first free-free mode in the paper's normalisation, and its slope, typed here."""
        bl = 4.730040744862704  # first root of cos βl cosh βl = 1
        a = bl / length
        D = (np.sin(bl) - np.sinh(bl)) / (np.cosh(bl) - np.cos(bl))
        x = np.asarray(x, dtype=float)
        ax = a * x
        return (np.sin(ax) + np.sinh(ax) + D * (np.cos(ax) + np.cosh(ax)),
                a * (np.cos(ax) + np.cosh(ax) + D * (np.sinh(ax) - np.sin(ax))))

    (eps, eps2), (lam, lam2) = Y([c.lc1, c.lc2], c.lc)
    # Y's symmetry about the beam's centre, to the round-off of sinh αx ≤ 57 (measured ≤ 6.7e-15)
    assert abs(eps - eps2) < 3e-14 and abs(lam + lam2) < 3e-14  # symmetric suspensions
    # fastening and bar stiffnesses from the base parameters: the bar's
    # k = π d² E/(4l) in series with its two end fastenings kx = K k
    h, l = b.h, b.l
    k_bar = np.pi * b.d**2 * b.E / (4 * l)
    ke = {"none": 0.0, "spring": k_bar}.get(v.variant.value)
    if ke is None:
        K = v.fastening.K
        ke = k_bar if np.isinf(K) else 1 / (1 / k_bar + 2 / (K * k_bar))
    kz = v.fastening.kz if v.variant is Variant.ABB else 0.0
    kth = kz * (1.3 * b.d) ** 2 / 3
    (beta, beta2), (betap, betap2) = Y([b.l1, b.l2], c.lc)
    assert abs(beta - beta2) < 3e-14 and abs(betap + betap2) < 3e-14  # symmetric supports
    m = b.rho * l
    J, mm, km, cm = m * l**2 / 12, b.mm, b.km, b.cm
    (gam, gam2), (gamp, gamp2) = Y([0.0, l], l)
    assert abs(gam - gam2) < 3e-14 and abs(gamp + gamp2) < 3e-14

    mass = dict(zc=mc, θc=Jc, Tc=mmc, z=2 * m, θ=2 * J, T=2 * mm, zb1=mb, zb2=mb, θb1=Jb, θb2=Jb)
    damp, stiff = {}, {}
    # carriage body bounce
    damp["zc"] = dict(zc=4 * czc, Tc=4 * eps * czc, zb1=-2 * czc, zb2=-2 * czc)
    stiff["zc"] = dict(zc=4 * (kzc + kz), Tc=4 * (eps * kzc + beta * kz), z=-4 * kz, T=-4 * gam * kz,
                       zb1=-2 * kzc, zb2=-2 * kzc)
    # bars bounce
    damp["z"] = {}
    stiff["z"] = dict(z=4 * kz, T=4 * gam * kz, zc=-4 * kz, Tc=-4 * beta * kz)
    # carriage body pitch: 2czc ac[2ac θ̇c − (żb1 − żb2)] + 2cxc hc[2hc θ̇c + hb(θ̇b1 + θ̇b2)]
    damp["θc"] = dict(θc=2 * czc * ac * 2 * ac + 2 * cxc * hc * 2 * hc, zb1=-2 * czc * ac, zb2=2 * czc * ac,
                      θb1=2 * cxc * hc * hb, θb2=2 * cxc * hc * hb)
    stiff["θc"] = dict(θc=2 * kzc * ac * 2 * ac + 2 * kxc * hc * 2 * hc + (l**2 * kz + 4 * kth),
                       zb1=-2 * kzc * ac, zb2=2 * kzc * ac, θb1=2 * kxc * hc * hb, θb2=2 * kxc * hc * hb,
                       θ=-(l**2 * kz + 4 * kth))
    # bars pitch
    damp["θ"] = {}
    stiff["θ"] = dict(θ=l**2 * kz + 4 * kth, θc=-(l**2 * kz + 4 * kth))
    # carriage body bending
    damp["Tc"] = dict(Tc=cmc + 4 * eps**2 * czc + 2 * cxc * hc * lam * 2 * hc * lam, zc=4 * eps * czc,
                      θb1=2 * cxc * hc * lam * hb, θb2=-2 * cxc * hc * lam * hb,
                      zb1=-2 * eps * czc, zb2=-2 * eps * czc)
    stiff["Tc"] = dict(
        Tc=kmc + 4 * eps**2 * kzc + 4 * beta**2 * kz + 4 * betap**2 * kth + 8 * betap**2 * h**2 * ke
        + 2 * kxc * hc * lam * 2 * hc * lam,
        zc=4 * eps * kzc + 4 * beta * kz, z=-4 * beta * kz, T=-4 * (beta * gam * kz - betap * gamp * kth),
        θb1=2 * kxc * hc * lam * hb, θb2=-2 * kxc * hc * lam * hb, zb1=-2 * eps * kzc, zb2=-2 * eps * kzc)
    # bars bending
    damp["T"] = dict(T=2 * cm)
    stiff["T"] = dict(T=2 * (km + 2 * gam**2 * kz + 2 * gamp**2 * kth), z=4 * gam * kz, zc=-4 * gam * kz,
                      Tc=-4 * (beta * gam * kz - betap * gamp * kth))
    # bogie bounce; the bogie 2 rows differ by the sign of ac
    for i, s in (("1", 1), ("2", -1)):
        damp["zb" + i] = {"zb" + i: 4 * czb + 2 * czc, "zc": -2 * czc, "θc": -s * 2 * czc * ac, "Tc": -2 * czc * eps}
        stiff["zb" + i] = {"zb" + i: 4 * kzb + 2 * kzc, "zc": -2 * kzc, "θc": -s * 2 * kzc * ac, "Tc": -2 * kzc * eps}
    # bogie pitch: 2cxc hb[hb θ̇b + hc(θ̇c ± λ Ṫc)]
        damp["θb" + i] = {"θb" + i: 4 * czb * ab**2 + 2 * cxc * hb**2, "θc": 2 * cxc * hb * hc,
                          "Tc": s * 2 * cxc * hb * hc * lam}
        stiff["θb" + i] = {"θb" + i: 4 * kzb * ab**2 + 2 * kxc * hb**2, "θc": 2 * kxc * hb * hc,
                           "Tc": s * 2 * kxc * hb * hc * lam}
    # right-hand sides: P ż̃ + R z̃
    Pt = dict(zb1=2 * czb, zb2=2 * czb, θb1=2 * ab * czb, θb2=2 * ab * czb)
    Rt = dict(zb1=2 * kzb, zb2=2 * kzb, θb1=2 * ab * kzb, θb2=2 * ab * kzb)
    z_tilde = dict(zb1=[1, 1, 0, 0], zb2=[0, 0, 1, 1], θb1=[1, -1, 0, 0], θb2=[0, 0, 1, -1])

    q = Q10 if v.variant is Variant.ABB else [x for x in Q10 if x not in BAR]
    n = len(q)

    def matrix(rows):
        A = np.zeros((n, n))
        for i, qi in enumerate(q):
            for qj, val in rows.get(qi, {}).items():
                if qj in q:
                    A[i, q.index(qj)] += val
                else:  # a bar coordinate in a 7-DOF variant: its coefficient must vanish
                    assert val == 0.0, (qi, qj)
        return A

    M = np.diag([mass[x] for x in q])
    P, R = np.zeros((n, 4)), np.zeros((n, 4))
    for x, zt in z_tilde.items():
        P[q.index(x)] = Pt[x] * np.array(zt)
        R[q.index(x)] = Rt[x] * np.array(zt)
    return M, matrix(damp), matrix(stiff), P, R


VEHICLES = {
    "none": paper_vehicle("none"),
    "spring": paper_vehicle("spring"),
    "abb": paper_vehicle("abb"),
    "abb kz=1e8 K=2": paper_vehicle("abb", kz=1e8, K=2.0),
}


@pytest.mark.parametrize("name", list(VEHICLES))
def test_assembly_equals_the_papers_equations(name):
    v = VEHICLES[name]
    model = reduced.build(v)
    ref = appendix_a(v)
    assert model.n == (10 if v.variant is Variant.ABB else 7)
    for key, A in zip("MCKPR", ref):
        got = getattr(model, key)
        # both sides are sums of a few products: equal to round-off of the matrix norm
        # (measured ≤ 2.5e-15 of it, K of the ABBs–spring model)
        np.testing.assert_allclose(got, A, rtol=0, atol=1e-14 * np.linalg.norm(A), err_msg=key)
        if key in "MCK":  # the printed equations themselves are symmetric
            np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-12 * np.linalg.norm(A))


def test_dof_labels_and_components():
    m = reduced.build(VEHICLES["abb"])
    assert m.dof_labels == ("zc", "θc", "Tc1", "z", "θ", "T1", "zb1", "zb2", "θb1", "θb2")
    assert sorted(np.concatenate(list(m.components.values()))) == list(range(10))
    assert reduced.build(VEHICLES["none"]).bar_rows is None


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
@pytest.mark.parametrize("nm", [1, 4])
def test_matrix_properties(variant, nm):
    m = reduced.build(paper_vehicle(variant), nm, nm)
    for key in "MCK":
        A = getattr(m, key)
        np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-14 * np.abs(A).max(), err_msg=key)
    np.linalg.cholesky(m.M)  # positive definite
    for key in "CK":
        w = np.linalg.eigvalsh(getattr(m, key))
        assert w.min() >= -1e-12 * w.max(), key  # positive semi-definite, to round-off
    np.linalg.cholesky(m.K)  # in fact definite: the primary suspension grounds every motion
    assert undamped_modes(m).frequency_hz.min() > 0.5


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
@pytest.mark.parametrize("nm", [1, 3])
def test_unit_wheelset_displacement_is_a_rigid_translation(variant, nm):
    m = reduced.build(paper_vehicle(variant), nm, nm)
    q = m.static_input_response()
    x = np.linspace(0, m.geometry["lc"], 9)
    # K q = R 1 has the rigid translation as its solution: any residual is round-off of K's condition
    np.testing.assert_allclose(m.body_rows(x) @ q, 1.0, atol=1e-9)
    if m.has_bars:
        np.testing.assert_allclose(m.bar_rows(np.linspace(0, m.geometry["l"], 5)) @ q, 1.0, atol=1e-9)
    np.testing.assert_allclose(m.bogie_rows @ q, [[1.0, 0.0], [1.0, 0.0]], atol=1e-9)
    # no damper sees relative motion in a translation: C q = P 1 too (a static FRF of 1 at any V)
    np.testing.assert_allclose(m.C @ q, m.P.sum(axis=1), atol=1e-9 * np.abs(m.C).max())


def _pairs(modes, label):
    return [f for f, lab in zip(modes.frequency_hz, modes.labels) if lab.startswith(label)]


@pytest.mark.parametrize("variant", ["none", "spring"])
def test_reference_frequencies_of_the_paper(variant):
    modes = undamped_modes(reduced.build(paper_vehicle(variant)))
    for label, f_paper in PAPER_FREQUENCIES_HZ[variant].items():
        found = _pairs(modes, label)
        if label.startswith("bogie"):
            # the paper's one value stands for the in-phase / anti-phase pair: the pair is
            # nearly degenerate (split < 1 %) and the paper's value is one of its members
            assert len(found) == 2, (label, modes.labels)
            assert abs(found[1] / found[0] - 1) < 0.01
            found = [min(found, key=lambda f: abs(f - f_paper))]
        assert len(found) == 1, (label, modes.labels)
        # 0.5 %: the paper prints 3 significant figures (±0.4 % at 1.17 Hz)
        assert abs(found[0] / f_paper - 1) < 0.005, (label, found[0], f_paper)


def test_abb_model_tends_to_the_spring_model_as_the_fastening_softens():
    # kz → 0 leaves the bars hanging free: the body and bogies see only the axial spring 2k;
    # kz = 1 µN/m shifts the body's frequencies by ~4kz/kzc ~ 1e-11 relative
    spring = undamped_modes(reduced.build(paper_vehicle("spring"), 3)).frequency_hz
    abb = undamped_modes(reduced.build(paper_vehicle("abb", kz=1e-6), 3, 2))
    body = [f for f, lab in zip(abb.frequency_hz, abb.labels) if not lab.startswith("bars")]
    # the bars' modes sit near 0 Hz: they are what the 7-DOF variants drop
    assert sum(lab.startswith("bars") for lab in abb.labels) == 4
    np.testing.assert_allclose(body, spring, rtol=1e-9)


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
def test_rayleigh_ritz_body_bending_does_not_rise_as_modes_are_added(variant):
    v = paper_vehicle(variant)
    prev_sorted, prev_bend = None, {}
    for nb in range(1, 7):
        modes = undamped_modes(reduced.build(v, nb, 1))
        bend = {lab: f for f, lab in zip(modes.frequency_hz, modes.labels) if lab.startswith("carriage body bending")}
        assert len(bend) == nb, modes.labels
        # 1e-10: the modal integrals of the shared modes are recomputed for each nb (round-off)
        for lab, f in prev_bend.items():
            assert bend[lab] <= f * (1 + 1e-10), (nb, lab, bend[lab], f)
        if prev_sorted is not None:  # Cauchy interlacing: every sorted frequency does not rise
            assert np.all(modes.frequency_hz[: prev_sorted.size] <= prev_sorted * (1 + 1e-10))
        prev_sorted, prev_bend = modes.frequency_hz, bend


def test_rayleigh_ritz_bar_modes():
    v = paper_vehicle("abb")
    prev = None
    for nr in range(1, 5):
        f = undamped_modes(reduced.build(v, 2, nr)).frequency_hz
        if prev is not None:
            assert np.all(f[: prev.size] <= prev * (1 + 1e-10))
        prev = f


def test_table_and_integrated_modal_values_differ_only_slightly():
    # table mmc, kmc differ from the integrals by < 0.01 %: the bending frequency by less
    v = paper_vehicle("none")
    f_t = undamped_modes(reduced.build(v)).frequency_hz
    f_i = undamped_modes(reduced.build(replace(v, modal_values="integrated"))).frequency_hz
    np.testing.assert_allclose(f_t, f_i, rtol=1e-4)
    assert not np.allclose(f_t, f_i, rtol=1e-9)


def test_model_names_count_coordinates_by_kind():
    # the modal basis: its flexible coordinates are all bending modes
    assert reduced.build(paper_vehicle("abb")).name == "reduced (abb, 1+1 bending)"
    assert reduced.build(paper_vehicle("none"), 3).name == "reduced (none, 3+0 bending)"
    # the enriched bases: corrections and the bars' Craig–Bampton shapes are not bending modes
    m = reduced.build(paper_vehicle("abb"), basis="enriched")
    assert m.n == 16
    assert m.name == "reduced (abb, 16 DOF: body 2 bending + 2 correction; bars 2 clamped + 2 correction)"
    assert reduced.build(paper_vehicle("spring"), basis="enriched").name == (
        "reduced (spring, 9 DOF: body 2 bending + 1 correction)")


@pytest.mark.parametrize("variant", ["none", "abb"])
def test_enriched_counts_rejected_before_any_work(variant, monkeypatch):
    import reduced.enriched as en

    def no_work(*args, **kwargs):
        raise AssertionError("a basis was built before the counts were checked")

    for name in ("body_candidates", "bar_craig_bampton", "select_corrections", "_body"):
        monkeypatch.setattr(en, name, no_work)
    v = paper_vehicle(variant)
    for kw, name in (({"corrections": -1}, "corrections"), ({"corrections": 99}, "corrections"),
                     ({"corrections": 1.5}, "corrections"), ({"bar_modes": -1}, "bar_modes"),
                     ({"bar_modes": float("nan")}, "bar_modes"), ({"body_modes": 0}, "body_modes")):
        with pytest.raises(ValueError, match=rf"^{name} = "):
            reduced.build(v, basis="enriched", **kw)
    with pytest.raises(ValueError, match="^option corrections = 1 does not apply to basis 'modal'"):
        reduced.build(v, corrections=1)  # the modal basis has none
    with pytest.raises(ValueError, match="^bar_modes = "):
        reduced.build(v, bar_modes=0)  # modal bars need a bending mode, checked for every variant
