"""The CI gate's own logic on synthetic data with known answers: the Richardson agreement check
of the truncation study, comfort errors taken over all speeds, and the file mode of atomic
writes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from carriage.ride import RideValues
from validation.checks import load_thresholds
from validation.evaluation import Case, ModePair, ModelResult, compare
from validation.registry import PAPER, build
from validation.studies import truncation

ROOT = Path(__file__).resolve().parents[1]


# --- the code under test, called in one place --------------------------------------------------
def _truncation_checks(conv):
    th = load_thresholds()
    return truncation.checks(truncation.TruncationData((conv,), th["converged"]["body_modes"]), th)


# --- Richardson agreement (N = 20/40/80 against 40/80/160) -------------------------------------
F_INF, C1 = 14.0, 2.6  # a mode whose frequency converges as f(N) = F_INF + C1/N [Hz]
REF_HZ = 1.002 * F_INF  # the full model's frequency: 0.2 % off, below the 0.5 % gate
LABEL = "carriage body bending 1"


def _f(n):
    return F_INF + C1 / n


def _conv(check_hz):
    """A truncation series for one mode paired at N = 20, 40, 80 (and the gate's converged N);
    check_hz: the N = 160 frequencies by label."""
    nmax = load_thresholds()["converged"]["body_modes"]
    frf = {"body-centre": truncation.FrfMetrics(0.0, 1.0, 0.1, REF_HZ, REF_HZ)}
    ride = truncation.RideErrors((0.0,), (0.0,), (0.0,))
    entries = tuple(truncation.Entry(n, 7 + n, (ModePair(LABEL, REF_HZ, _f(n), 0.99, 0, 0),), frf, ride)
                    for n in sorted({20, 40, 80, nmax}))
    return truncation.Convergence("synthetic", "spring", "full model", ("body-centre",), ("body-centre",), entries,
                                  check_hz)


def _agreement(checks):
    found = [c for c in checks if "Richardson estimates" in c.name and "agree" in c.name]
    assert len(found) == 1, [c.name for c in checks]
    return found[0]


def _aitken(x0, x1, x2):
    """Limit of a geometric error sequence through three values (Aitken's Δ²)."""
    return x2 - (x2 - x1) ** 2 / ((x2 - x1) - (x1 - x0))


def test_agreement_is_zero_for_an_exact_first_order_series():
    """Both estimates are F_INF exactly; the N→∞ check sees the full model 0.2 % away."""
    checks = _truncation_checks(_conv({LABEL: _f(160)}))
    c = _agreement(checks)
    assert c.value == pytest.approx(0.0, abs=1e-12) and c.passed  # round-off of f(N) ~1e-15
    limit = [x for x in checks if "(N→∞) vs full" in x.name and LABEL in x.name]
    assert len(limit) == 1 and limit[0].value == pytest.approx(0.002 / 1.002, rel=1e-9) and limit[0].passed


@pytest.mark.parametrize("eps_hz, passes", [(0.004, True), (0.006, False)])
def test_agreement_value_and_verdict_for_a_perturbed_n160(eps_hz, passes):
    """N = 160 off the 1/N law by eps: the second estimate is Aitken's limit of f(40), f(80),
    f(160) + eps, and the check's value |f∞₂ − f∞₁| / f_ref (f∞₁ = F_INF)."""
    agree = load_thresholds()["converged"]["extrapolation_agreement_rel"]
    expected = abs(_aitken(_f(40), _f(80), _f(160) + eps_hz) - F_INF) / REF_HZ
    assert (expected <= agree) is passes  # 9.2e-4 and 1.25e-3 against the 1e-3 limit
    c = _agreement(_truncation_checks(_conv({LABEL: _f(160) + eps_hz})))
    assert c.value == pytest.approx(expected, rel=1e-9)
    assert c.passed is passes and c.limit == agree


def test_agreement_without_the_n160_mode_is_a_failed_check():
    c = _agreement(_truncation_checks(_conv({})))
    assert c.value is None and not c.passed


# --- comfort errors over all speeds ------------------------------------------------------------
SPEEDS = np.array([0.0, 50.0, 100.0, 150.0, 200.0])  # [km/h]; V = 0 gives zeros, excluded
# relative errors per speed > 0 (rows) and point (columns); the worst of each point is in the
# middle speed, and of negative sign
REL_RMS = np.array([[0.01, -0.02, 0.03], [-0.05, 0.04, -0.06], [0.02, 0.01, 0.02], [0.03, -0.01, 0.01]])
REL_N = np.array([[0.02, 0.01, -0.01], [-0.07, -0.03, 0.05], [0.01, 0.02, 0.04], [0.04, 0.00, -0.02]])


def _values(rms, comfort):
    z = np.zeros((1, 3))
    return RideValues(SPEEDS, np.vstack([z, rms]), np.vstack([z, comfort / 6]), np.vstack([z, comfort]),
                      ("body-centre", "bogie1", "bogie2"), (0.5, 100.0), "low", "EN12299", np.array([0.5, 100.0]))


def _comparison(ride, ref_ride):
    """validation.evaluation.compare of two results with the given ride values (the model itself
    is the reference's, so every mode pairs exactly)."""
    from carriage.modes import undamped_modes
    from carriage.parameters import paper_vehicle

    v = paper_vehicle("none")
    m = build(PAPER, v)
    md = undamped_modes(m, below_hz=45.0)
    case = Case(v, (), reference=None, speeds_kmh=SPEEDS, ride_points=("body-centre", "bogie1", "bogie2"))
    return compare(case, ModelResult(PAPER, m, md, None, ride, None), ModelResult(PAPER, m, md, None, ref_ride, None))


def test_comfort_and_rms_errors_per_speed_and_the_worst_over_the_speeds():
    ref_rms, ref_n = np.array([0.1, 0.2, 0.3]) * np.ones((4, 1)), np.array([0.4, 0.6, 0.8]) * np.ones((4, 1))
    c = _comparison(_values(ref_rms * (1 + REL_RMS), ref_n * (1 + REL_N)), _values(ref_rms, ref_n))
    assert np.all(np.isnan(c.comfort_error[0])) and np.all(np.isnan(c.rms_error[0]))  # V = 0: undefined
    np.testing.assert_allclose(c.comfort_error[1:], REL_N, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(c.rms_error[1:], REL_RMS, rtol=1e-12, atol=1e-15)
    assert c.worst_comfort_error(0) == pytest.approx(0.07, rel=1e-12)
    e = truncation.ride_errors(c)
    np.testing.assert_allclose(e.rms_max_rel, [0.05, 0.04, 0.06], rtol=1e-12)
    np.testing.assert_allclose(e.comfort_max_rel, [0.07, 0.03, 0.05], rtol=1e-12)
    np.testing.assert_allclose(e.comfort_rel_by_speed[1:], REL_N[:, 0], rtol=1e-12, atol=1e-15)


# --- file mode of atomic writes ----------------------------------------------------------------
_MODES = """
import os, sys
os.umask(int(sys.argv[1], 8))
from carriage import atomic
d = sys.argv[2]
atomic.write_bytes(os.path.join(d, "atomic"), b"x")
atomic.write_bytes(os.path.join(d, "atomic"), b"y")  # replacing the file keeps the mode
with open(os.path.join(d, "plain"), "wb") as f:
    f.write(b"x")
print(os.stat(os.path.join(d, "atomic")).st_mode & 0o777, os.stat(os.path.join(d, "plain")).st_mode & 0o777)
"""


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002], ids=oct)
def test_atomic_write_gives_new_files_the_mode_of_open(tmp_path, umask):
    """The process's umask is read when carriage.atomic is imported, so each umask runs in a
    fresh interpreter; the file's mode must be what open() gives: 0o666 & ~umask."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-c", _MODES, oct(umask), str(tmp_path)], env=env,
                       capture_output=True, text=True, timeout=60, check=True)
    atomic_mode, plain_mode = (int(x) for x in p.stdout.split())
    assert plain_mode == 0o666 & ~umask
    assert atomic_mode == plain_mode, (oct(atomic_mode), oct(plain_mode))
    assert sorted(x.name for x in tmp_path.iterdir()) == ["atomic", "plain"]
