"""Unit tests of the harness's machinery: MAC pairing, checks, thresholds, atomic writes,
FRF metrics, Richardson extrapolation, support rotation."""

from __future__ import annotations

import math
import tomllib
from dataclasses import replace

import numpy as np
import pytest

import reduced
from carriage.beam import FreeFreeModes
from carriage.modes import undamped_modes
from carriage.parameters import Variant, paper_vehicle
from carriage import atomic
from validation.evaluation import metric_grid
from validation.checks import THRESHOLDS, at_least, at_most, failed, format_table, load_thresholds, missing
from carriage.pairing import mac_matrix, observation_rows, pair_modes, unpaired
from validation.studies.common import peak, richardson
from validation.studies.support_rotation import bending_slope_at_supports
from validation.studies.truncation import frf_metrics


# --- MAC pairing ---------------------------------------------------------------------------
def test_mac_is_one_for_scaled_shapes_and_zero_for_orthogonal():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(20, 1))
    b = np.linalg.qr(np.hstack([a, rng.normal(size=(20, 1))]))[0][:, 1:]  # orthogonal to a
    m = mac_matrix(np.hstack([a, b]), np.hstack([-3.0 * a, (2 + 1j) * b]))
    np.testing.assert_allclose(m, np.eye(2), atol=1e-12)


def _permuted(md, order):
    return replace(md, frequency_hz=md.frequency_hz[order], damping_ratio=md.damping_ratio[order],
                   shapes=-2.0 * md.shapes[:, order], labels=tuple(md.labels[i] for i in order),
                   energy=md.energy[order])


def test_pairing_follows_shapes_not_sorted_index():
    m = reduced.build(paper_vehicle(Variant.ABB), 3, 3)
    md = undamped_modes(m)
    k = int(np.sum(md.frequency_hz < 30))
    order = np.arange(md.frequency_hz.size)
    order[:k] = order[:k][::-1]  # reversed and sign-flipped: index order says nothing any more
    shuffled = _permuted(md, order)
    pairs = pair_modes(m, shuffled, m, md, below_hz=30.0, min_mac=0.99)
    assert len(pairs) == k
    for p in pairs:
        assert order[p.i] == p.j
        assert p.mac == pytest.approx(1.0, abs=1e-9)
        assert p.rel_error == pytest.approx(0.0, abs=1e-12)


def test_pairing_across_models_with_different_coordinates():
    """One-mode and 10-mode reduced models (different coordinates) pair every mode below
    12 Hz without ABBs, with the same labels (truncation changes those little)."""
    v = paper_vehicle(Variant.NONE).like_for_like()
    a, b = reduced.build(v, 10, 1), reduced.build(v, 1, 1)
    ma, mb = undamped_modes(a), undamped_modes(b)
    pairs = pair_modes(a, ma, b, mb, below_hz=12.0, min_mac=0.9)
    assert unpaired(pairs, mb, 12.0) == []
    assert [ma.labels[p.i] for p in pairs] == [p.label for p in pairs]
    assert all(abs(p.rel_error) < 1e-3 for p in pairs)


def test_observation_rows_need_bars_when_asked():
    m = reduced.build(paper_vehicle(Variant.NONE))
    assert observation_rows(m, with_bars=False).shape[1] == m.n
    with pytest.raises(ValueError, match="no bar coordinates"):
        observation_rows(m, with_bars=True)


def test_pairing_rejects_bad_limits():
    m = reduced.build(paper_vehicle(Variant.NONE))
    md = undamped_modes(m)
    with pytest.raises(ValueError, match="min_mac"):
        pair_modes(m, md, m, md, below_hz=30.0, min_mac=0.0)
    with pytest.raises(ValueError, match="below_hz"):
        pair_modes(m, md, m, md, below_hz=-1.0, min_mac=0.8)


# --- checks and thresholds -------------------------------------------------------------------
def test_checks_pass_and_fail_on_the_limit():
    assert at_most("a", 0.004, 0.005).passed and not at_most("a", 0.006, 0.005).passed
    assert at_least("b", 0.9, 0.8).passed and not at_least("b", 0.7, 0.8).passed
    # a value equal to its limit passes ("value must not exceed" / "must reach"), e.g. a count
    # of unpaired modes gated at 0
    assert at_most("a", 0.005, 0.005).passed and at_most("count", 0, 0).passed
    assert at_least("b", 0.8, 0.8).passed
    assert not at_most("a", math.nextafter(0.005, 1.0), 0.005).passed
    assert not at_least("b", math.nextafter(0.8, 0.0), 0.8).passed
    assert (at_most("a", 0.0, 1.0).kind, at_least("b", 1.0, 0.0).kind) == ("max", "min")
    assert not at_most("nan", math.nan, 1.0).passed
    assert not at_most("none", None, 1.0).passed
    assert not at_least("nan", math.nan, 0.0).passed and not at_least("none", None, 0.0).passed


def test_absent_data_never_passes():
    c = missing("full vs reduced", 0.005, "models not importable")
    assert c.value is None and not c.passed and "not computed" in c.detail
    assert failed([c]) == [c]
    assert "NO" in format_table([c])


def test_thresholds_file_is_versioned_and_positive():
    th = load_thresholds()
    assert isinstance(th["version"], int)
    limits = [(s, k, v) for s, sec in th.items() if isinstance(sec, dict) for k, v in sec.items()]
    assert limits and all(v > 0 for _, _, v in limits)
    assert th["paper"]["frequency_rel"] == 0.005  # the paper-reproduction gate (docs/model.md §7.5)
    assert th["none"]["frequency_rel"] == 0.005 and th["none"]["below_hz"] == 12.0


def test_thresholds_without_version_are_refused(tmp_path):
    p = tmp_path / "t.toml"
    p.write_text("[paper]\nfrequency_rel = 0.005\n")
    with pytest.raises(ValueError, match="version"):
        load_thresholds(p)
    with open(THRESHOLDS, "rb") as f:
        tomllib.load(f)


# --- atomic writes -----------------------------------------------------------------------------
def test_atomic_write_replaces_whole_file_and_leaves_no_temp(tmp_path):
    p = tmp_path / "sub" / "f.json"
    atomic.write_json(p, {"a": 1})
    atomic.write_text(p, "new")
    assert p.read_text() == "new"
    assert [x.name for x in p.parent.iterdir()] == ["f.json"]


def test_atomic_write_failure_keeps_old_file(tmp_path):
    p = tmp_path / "f.txt"
    atomic.write_text(p, "old")
    with pytest.raises(TypeError):
        atomic.write_bytes(p, "not bytes")
    assert p.read_text() == "old"
    assert [x.name for x in tmp_path.iterdir()] == ["f.txt"]
    with pytest.raises(ValueError):
        atomic.write_json(p, {"x": math.nan})  # results.json is strict JSON
    assert p.read_text() == "old"


# --- metrics ----------------------------------------------------------------------------------
def _sdof(f, fn, zeta=0.02):
    r = f / fn
    return 1.0 / (1 - r**2 + 2j * zeta * r)


def test_frf_metrics_measure_a_known_shift():
    f = metric_grid()
    ref = _sdof(f, 10.0)
    m = frf_metrics(f, 1.1 * _sdof(f, 10.3), ref)
    # the parabolic refinement locates each peak to well below the 0.01 Hz grid step
    assert m["peak_shift_hz"] == pytest.approx(0.3 * math.sqrt(1 - 2 * 0.02**2), abs=2e-3)
    assert m["peak_ratio"] == pytest.approx(1.1, rel=2e-3)
    assert frf_metrics(f, ref, ref)["rel_norm"] == 0.0


def test_peak_ignores_a_higher_but_different_resonance():
    """The model's peak is sought near the reference's, not wherever the model is largest."""
    f = metric_grid()
    ref = _sdof(f, 10.0)
    model = _sdof(f, 10.2) + 5 * _sdof(f, 25.0, 0.005)
    # the 25 Hz mode's tail moves the 10.2 Hz peak a little; what matters is which peak is found
    assert 0.0 < frf_metrics(f, model, ref)["peak_shift_hz"] < 0.3
    assert peak(f, model)[0] == pytest.approx(25.0, abs=5e-3)


def test_richardson_recovers_the_limit_of_a_first_order_series():
    f = lambda n: 10.0 + 2.6 / n  # noqa: E731
    finf, order = richardson(f(20), f(40), f(80))
    assert order == pytest.approx(1.0, abs=1e-12) and finf == pytest.approx(10.0, abs=1e-12)
    # not monotone: no extrapolation
    assert math.isnan(richardson(10.0, 10.1, 10.05)[1])


def test_support_slope_of_the_one_mode_model_is_the_free_free_slope():
    """With one bending mode the body deflection is rigid + Tc·Y1, and the measure removes
    bounce and pitch exactly: it must return Y1'(l1) of the free-free mode."""
    v = paper_vehicle(Variant.ABB)
    m = reduced.build(v)
    md = undamped_modes(m)
    i = md.find("carriage body bending 1")
    ff = FreeFreeModes(v.carriage.lc, 1)
    s = bending_slope_at_supports(m, md, i, v.bars.l1, v.bars.l2)
    # central difference with h = 1e-4 lc: O(h²) error, ~1e-8 relative
    assert s == pytest.approx(float(ff.slope([v.bars.l1])[0, 0]), rel=1e-6)
