"""Very stiff fastenings: every accepted kz and K gives the rigid limit's answer, approached
monotonically; a value beyond what the eigen-solution resolves is refused (carriage/limits.py):
by the vehicle itself for the full model's default mesh, and by a model whose discretisation
resolves less.

Expected values come from other routes: K = ∞ is an exact constraint in the full model (no stiff
spring at all) and ke = k in the reduced one; the vertically rigid fastening is extrapolated
from kz = 1e9 and 1e10 N/m, where round-off is ~1e-7 (f(kz) = f_rigid − c/kz: the fastening is
a spring in series with the beams)."""

import math

import numpy as np
import pytest

import models
import reduced
from carriage.limits import RANGE_MESH, check_fastening, fastening_limits, mesh_inverse_mass
from carriage.modes import undamped_modes
from carriage.parameters import paper_vehicle

LABELS = ("carriage body bounce", "carriage body pitch", "carriage body bending 1")
# Round-off allowed between neighbouring K or kz values (carriage/limits.py: ≤ 1e-5 each, 2e-5 for
# the two fastening terms together); measured ≤ 2e-6 on bounce and pitch.
NOISE = 2e-5
# The usable range reaches the rigid limit to 0.1 % (measured: 2.2e-5 on full-model bending,
# 1.3e-4 on the one-mode reduced model's bending at the K limit).
RIGID = 1e-3


def freqs(model):
    m = undamped_modes(model, below_hz=30)
    return np.array([m.frequency_hz[m.find(lab)] for lab in LABELS])


def _build(which, v):
    return reduced.build(v) if which == "reduced" else models.build_linear(v)


def _limits(which, v):
    """The limits of the model (its default discretisation) and of the vehicle (carriage.limits.check_vehicle:
    the full model's default mesh), whichever is lower."""
    vehicle = fastening_limits(v, mesh_inverse_mass(v, *RANGE_MESH))
    if which == "full":
        return vehicle
    from carriage.limits import basis_eigenvalue, basis_inverse_mass
    from reduced.bases import make_bases

    b = make_bases(v, "modal")
    model = fastening_limits(v, basis_inverse_mass(v, *b), basis_eigenvalue(*b))
    return {k: min(model[k], vehicle[k]) for k in model}


@pytest.mark.parametrize("which", ["reduced", "full"])
def test_K_approaches_the_rigid_limit_monotonically_up_to_the_refusal(which):
    base = paper_vehicle("abb").like_for_like()
    K_max = _limits(which, base)["K"]
    Ks = [1.0, 10.0, 100.0, 1e3] + [0.99 * K_max]
    f = np.array([freqs(_build(which, base.with_fastening(K=K))) for K in Ks])
    f_inf = freqs(_build(which, base.with_fastening(K=math.inf)))
    # body bending rises with K (stiffer bars); bounce and pitch barely move: no step down
    # beyond round-off between neighbours, and the largest accepted K is at the limit
    assert np.all(np.diff(f, axis=0) >= -NOISE * f[:-1]), f
    np.testing.assert_allclose(f[-1], f_inf, rtol=RIGID)
    np.testing.assert_allclose(f[-1, :2], f_inf[:2], rtol=NOISE)  # bounce, pitch: round-off only


@pytest.mark.parametrize("which", ["reduced", "full"])
def test_kz_approaches_the_rigid_limit_monotonically_up_to_the_refusal(which):
    base = paper_vehicle("abb").like_for_like()
    kz_max = min(_limits(which, base)["kz"], fastening_limits(base)["kz"])  # the finest-mesh limit too
    a, b = (freqs(_build(which, base.with_fastening(kz=kz))) for kz in (1e9, 1e10))
    rigid = b + (b - a) / 9.0
    kzs = [1e10, 1e11, 0.99 * kz_max]
    f = np.array([freqs(_build(which, base.with_fastening(kz=kz))) for kz in kzs])
    assert np.all(np.diff(f, axis=0) >= -NOISE * f[:-1]), f
    np.testing.assert_allclose(f[-1], rigid, rtol=RIGID)


@pytest.mark.parametrize("kw, name", [({"K": 1e12}, "K = kx/k"), ({"K": 1e20}, "K = kx/k"),
                                      ({"kz": 1e17}, "kz"), ({"kz": 1e20}, "kz"), ({"kz": 1e308}, "kz")])
def test_beyond_the_limit_is_refused_by_the_vehicle_naming_the_range(kw, name):
    with pytest.raises(ValueError) as e:
        paper_vehicle("abb", **kw)
    msg = str(e.value)
    assert name in msg and "must be in (0, " in msg, msg
    if "K" in kw:
        assert "or inf" in msg and "use K = inf" in msg


@pytest.mark.parametrize("kw", [{"K": 2e4}, {"kz": 1e13}])
def test_a_finer_mesh_refuses_what_the_vehicle_accepts(kw):
    """Within the default mesh's limits (the vehicle's), beyond the 100 + 64-element mesh's: refused
    by the full model built on that mesh, before any Exudyn item."""
    v = paper_vehicle("abb", **kw).like_for_like()
    fine = fastening_limits(v, mesh_inverse_mass(v, 100, 64))
    assert all(kw[k] > fine[k] for k in kw)
    with pytest.raises(ValueError, match="must be in \\(0, "):
        models.build_linear(v, 100, 64)


def test_simulate_refuses_before_any_step():
    v = paper_vehicle("abb", K=2e4).like_for_like()
    with pytest.raises(ValueError, match="K = kx/k"):
        models.simulate(v, models.HarmonicProfile(0.001, 20.0), speed_kmh=100.0, duration_s=0.01, bar_elements=64)


def test_limits_are_those_of_the_mesh_and_never_refuse_the_papers_cases():
    v = paper_vehicle("abb")
    fine, default = fastening_limits(v), fastening_limits(v, mesh_inverse_mass(v, 24, 8))
    # the rotational term grows as N³: the finest mesh has the tighter limit
    assert fine["kz"] < default["kz"] and fine["K"] < default["K"]
    for kz in (1e7, 1e8, 1e9, 1e10):  # docs/model.md §7.2, with K up to 5 and ∞
        for K in (0.5, 5.0, math.inf):
            check_fastening(paper_vehicle("abb", kz=kz, K=K))
    for variant in ("none", "spring"):  # no fastening: nothing to refuse
        check_fastening(paper_vehicle(variant, kz=1e300, K=1e300))
