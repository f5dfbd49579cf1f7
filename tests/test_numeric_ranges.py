"""Every vehicle key has a numerical range (carriage/limits.py, docs/model.md §3.13): a value the
eigen-solutions cannot resolve is refused when the Vehicle is made — naming the vehicle-file key
and the range in its units on the file's path — and never reaches a model.

Each refusal test is one of the inputs that used to give wrong numbers with exit code 0 (or a
traceback). Where a test needs an expected number it comes from another route: the per-bogie
keys' ranges are twice the per-spring field's (docs/vehicle_file.md), and the round-off of the
reported modes is measured against inverse iteration in extended precision (x86 long double,
ε = 1.1e-19) on the same matrices, with a hand-written LU below."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import models
import reduced
from carriage.limits import ROUND_OFF_TOLERANCE, NumericRangeError, resolution, vehicle_numbers
from carriage.modes import undamped_modes
from carriage.parameters import Carriage, Vehicle, paper_vehicle
from carriage.ride import spectral_ride
from carriage.vehicle_file import PAPER_FILE, VEHICLES, VehicleFileError, load_vehicle, vehicle_from_data
from validation.catalogue import Catalogue

ROOT = Path(__file__).resolve().parents[1]
BASE = paper_vehicle("abb").like_for_like()  # integrated modal values: a changed EI is not checked by the table
RANGE = re.compile(r"must be in [\[(]([-+.\deinf]+), ([-+.\de]+|∞)[\])]")


def _bounds(message: str) -> tuple[float, float]:
    m = RANGE.search(message)
    assert m, message
    return float(m.group(1)), (math.inf if m.group(2) == "∞" else float(m.group(2)))


def _file(text_edits=(), append: str = "", source: Path = PAPER_FILE) -> dict:
    text = source.read_text(encoding="utf-8")
    for old, new in text_edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    return tomllib.loads(text + append)


INTEGRATED = '\n[modelling]\nmodal_values = "integrated"\n'


def _refused_file(data: dict) -> str:
    with pytest.raises(VehicleFileError) as e:
        vehicle_from_data(data, "v.toml")
    return str(e.value)


# --- the inputs that gave wrong numbers ---------------------------------------------------------
@pytest.mark.parametrize("EI", [1e15, 1e20, 1e300])
def test_a_huge_body_bending_stiffness_is_refused(EI):
    """EI = 1e15 N m² gave the full model a comfort index 0.583 against the reduced models' 0.493,
    1e20 gave 1e-5, 1e300 NaN."""
    with pytest.raises(ValueError) as e:
        replace(BASE, carriage=replace(BASE.carriage, EcIc=EI))
    lo, hi = _bounds(str(e.value))
    assert str(e.value).startswith(f"EcIc = {EI!r} N m² must be in [") and lo < 3.158e9 < hi < EI
    msg = _refused_file(_file([("bending_stiffness = 3.158e9", f"bending_stiffness = {EI!r}")], INTEGRATED))
    assert f"[body] bending_stiffness = {EI!r} N m² must be in [" in msg and _bounds(msg) == (lo, hi)


@pytest.mark.parametrize("key, line, field, factor", [
    ("[secondary] vertical_stiffness_per_bogie", "vertical_stiffness_per_bogie = 1.2e6", "kzc", 2.0),
    ("[primary] vertical_stiffness_per_wheelset", "vertical_stiffness_per_wheelset = 2.2e6", "kzb", 2.0),
    ("[secondary] vertical_damping_per_bogie", "vertical_damping_per_bogie = 34280.0", "czc", 2.0),
    ("[primary] vertical_damping_per_wheelset", "vertical_damping_per_wheelset = 26105.0", "czb", 2.0),
    ("[traction_rods] damping_per_bogie", "damping_per_bogie = 50000.0", "cxc", 2.0),
])
def test_a_stiffness_or_damping_of_1e300_is_refused_naming_the_key_in_its_units(key, line, field, factor):
    """Primary or secondary stiffness 1e300 gave NaN / inf, secondary damping 1e300 N = 9.9e59. The
    file's per-bogie or per-wheelset range is twice the per-spring field's (docs/vehicle_file.md)."""
    with pytest.raises(ValueError) as e:
        replace(BASE, carriage=replace(BASE.carriage, **{field: 1e300}))
    api = _bounds(str(e.value))
    assert str(e.value).startswith(f"{field} = 1e+300 ")
    msg = _refused_file(_file([(line, line.split(" = ")[0] + " = 1e300")], INTEGRATED))
    assert msg.startswith(f"v.toml: {key} = 1e+300 ") and "must be in" in msg, msg
    lo, hi = _bounds(msg)
    assert hi == pytest.approx(factor * api[1], rel=1e-2) and hi < 1e300  # printed to 3 figures
    assert lo == 0 or lo == pytest.approx(factor * api[0], rel=1e-2)


@pytest.mark.parametrize("mass", [1e300, 1e-300])
def test_an_extreme_body_mass_is_refused_at_the_vehicle(mass):
    """Body mass 1e300 passed the vehicle checks and only failed later, per model."""
    msg = _refused_file(_file([("mass = 34000.0", f"mass = {mass!r}")], INTEGRATED))
    assert msg.startswith(f"v.toml: [body] mass = {mass!r} kg must be in ["), msg
    lo, hi = _bounds(msg)
    assert lo < 34000 < hi


def test_a_bar_support_a_hair_from_a_suspension_is_refused():
    """bar_length = 18.9999 m (the geometric limit: 19 m) put a 5e-5 m element between a bar support
    and a suspension node in the full model's mesh: its body bending came out 0.0 Hz and its comfort
    index 0.0039 against 0.567. Such geometry is refused (docs/model.md §3.13: merging the two
    nodes would move a support), and the longest bar accepted still leaves the design space's 12 m."""
    with pytest.raises(ValueError) as e:
        BASE.with_bar_length(18.9999)
    lo, hi = _bounds(str(e.value))
    assert str(e.value).startswith("bar length l = 18.9999") and 12.0 < hi < 19.0 and lo < 3.0
    # regional.toml gives its bars a length: the file's key is named (its limit is 21 − 3.5 = 17.5 m)
    msg = _refused_file(_file([("length = 5.0 ", "length = 17.4999 ")], source=VEHICLES / "regional.toml"))
    assert msg.startswith("v.toml: [bars] length = 17.4999 m must be in ["), msg
    assert 12.0 < _bounds(msg)[1] < 17.5


@pytest.mark.parametrize("E", ["1e300", "1e20"])
def test_vehicle_check_refuses_a_huge_bar_modulus_in_one_line(tmp_path, E):
    """E = 1e300 in `python -m validation.vehicle check` printed a bar bending of 2.8e145 Hz (a file
    without tabulated bar values, which would be refused as inconsistent with such an E first)."""
    f = tmp_path / "v.toml"
    text = (VEHICLES / "regional.toml").read_text(encoding="utf-8")
    f.write_text(text.replace("youngs_modulus = 210e9", f"youngs_modulus = {E}"))
    r = subprocess.run([sys.executable, "-m", "validation.vehicle", "check", str(f)], cwd=ROOT, capture_output=True,
                       text=True, timeout=120, env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"})
    assert r.returncode == 2 and r.stdout == "", (r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert f"[bars] youngs_modulus = {float(E)!r} Pa must be in [" in lines[0], lines[0]


@pytest.mark.parametrize("digits", [400, 5000])
def test_a_huge_toml_integer_is_refused_without_a_traceback(tmp_path, digits):
    """`mass = 1` followed by 400 zeros raised OverflowError in float(); 5000 digits make Python's
    int-from-text limit raise inside the TOML reader."""
    f = tmp_path / "v.toml"
    f.write_text(PAPER_FILE.read_text(encoding="utf-8").replace("mass = 34000.0", "mass = 1" + "0" * digits))
    with pytest.raises(VehicleFileError) as e:
        load_vehicle(f)
    msg = str(e.value)
    assert ("[body] mass = 100000…(401 digits) kg must be a finite number" in msg if digits == 400
            else "a number cannot be read" in msg), msg
    with pytest.raises(ValueError, match=r"^mc = 100000…\(401 digits\) kg must be a finite"):
        Carriage(mc=10**400)


@pytest.mark.parametrize("kw, key, text", [
    ({"kz": 1e30}, "vertical_stiffness = 1e9", "[fastening] vertical_stiffness = 1e+30 N/m must be in (0, "),
    ({"K": 1e12}, 'longitudinal_ratio = "inf"', "[fastening] longitudinal_ratio = 1000000000000.0 must be in (0, "),
])
def test_a_fastening_beyond_its_limit_is_refused_by_the_vehicle(kw, key, text):
    """kz = 1e30 N/m and K = 1e12 passed the vehicle checks and only failed later, per model."""
    with pytest.raises(ValueError, match="is beyond what the models resolve"):
        paper_vehicle("abb", **kw)
    value = "1e30" if "kz" in kw else "1e12"
    msg = _refused_file(_file([(key, key.split(" = ")[0] + " = " + value)]))
    assert text in msg, msg


# --- every entry point refuses a vehicle that was never checked ---------------------------------
def _unchecked(**carriage):
    """A Vehicle made without its checks (as an unpickled one from an older version could be)."""
    v = object.__new__(Vehicle)
    for name in ("variant", "bars", "fastening", "modal_values", "jc"):
        object.__setattr__(v, name, getattr(BASE, name))
    object.__setattr__(v, "carriage", replace(BASE.carriage, **carriage))
    return v


@pytest.mark.parametrize("entry", ["reduced.build", "models.build_linear", "models.simulate"])
def test_every_entry_point_refuses_before_any_work(monkeypatch, entry):
    import models.builder as builder

    def no_work(*a, **k):
        raise AssertionError("an Exudyn system was made")

    monkeypatch.setattr(builder.exu, "SystemContainer", no_work)
    v = _unchecked(EcIc=1e20)
    call = {"reduced.build": lambda: reduced.build(v), "models.build_linear": lambda: models.build_linear(v),
            "models.simulate": lambda: models.simulate(v, models.HarmonicProfile(0.001, 20.0), speed_kmh=100.0,
                                                      duration_s=0.01)}[entry]
    with pytest.raises(NumericRangeError, match=r"^EcIc = 1e\+20 N m² must be in \["):
        call()


def test_messages_print_plain_numbers():
    """A NumPy number (regional.toml's EI follows from a frequency; a script's np.float64) is shown
    as a number, never as np.float64(...)."""
    v = load_vehicle(VEHICLES / "regional.toml")[0]
    with pytest.raises(ValueError) as e:
        replace(v, carriage=replace(v.carriage, EcIc=np.float64(1e20)))
    assert "np." not in str(e.value) and str(e.value).startswith("EcIc = 1e+20 N m² must be in [")


# --- the design space is accepted ----------------------------------------------------------------
def _design_space(v: Vehicle):
    """The studies' grid (docs/model.md §8.3) on vehicle v: bar lengths 3–12 m, diameters 0.10–0.25 m
    (solid steel), kz 1e7–1e10 N/m, K 0.5–100 and ∞, body EI ±30 %, in the three variants."""
    v = v.like_for_like()  # the tabulated values hold at the file's EI only
    c = v.carriage
    for ei in (0.7, 1.0, 1.3):
        body = replace(v, carriage=replace(c, EcIc=c.EcIc * ei))
        for variant in ("none", "spring", "abb"):
            for l in (3.0, 5.28, 8.48, 12.0):
                for d in (0.10, 0.17, 0.25):
                    w = replace(body, variant=variant).with_bar_length(l).with_bar_diameter(d)
                    for kz in (1e7, 1e8, 1e9, 1e10):
                        for K in (0.5, 5.0, 100.0, math.inf):
                            yield w.with_fastening(kz=kz, K=K)


@pytest.mark.parametrize("source", ["paper.toml", "regional.toml"])
def test_the_design_space_the_harness_sweeps_is_accepted(source):
    v = load_vehicle(VEHICLES / source)[0]
    worst = max(resolution(vehicle_numbers(w)).delta for w in _design_space(v))  # each one made: accepted
    assert worst <= ROUND_OFF_TOLERANCE
    cat = Catalogue.from_files(VEHICLES / source)  # every case of the studies, as the harness makes them
    for study in ("truncation-ref", "truncation-abb", "attribution", "shapes", "mesh", "enriched", "time"):
        for case in cat.vehicles(study, quick=False):
            case.with_fastening()
    for case in cat.enriched_cases(quick=False):
        case.with_fastening()


# --- any accepted vehicle computes; any refused one names a key ----------------------------------
KEYS = ("mc", "EcIc", "mb", "Jb", "kzc", "czc", "kzb", "czb", "kxc", "cxc", "hc", "hb", "cmc")
BAR_KEYS = ("E", "d", "rho", "h")
NAMES = tuple(f"{k} = " for k in KEYS + BAR_KEYS + ("Jc", "lc", "lc1", "lc2", "ab", "bar length l", "kmc", "mmc", "bar zeta",
                                                  "mm", "km", "cm",
                                                  "fastening vertical stiffness kz", "fastening stiffness ratio K"))
GEOMETRY = ("bar supports", "bar length l", "secondary suspensions", "bogie wheelbase")
mild = st.floats(-0.3, 0.3).map(lambda e: 10.0**e)
extreme = st.one_of(st.floats(-4.0, 4.0), st.floats(-300.0, 300.0), st.sampled_from([-300.0, -30.0, 30.0, 300.0])
                    ).map(lambda e: 10.0**e)


@st.composite
def vehicles(draw):
    """Factors on the paper's keys: every key within ×2, one or two of them by up to 1e±4 (or
    1e±300); a fastening (kz 1e5–1e13 N/m, or extreme) and any bar length: some of these vehicles
    are accepted, some refused."""
    wild = draw(st.lists(st.sampled_from(KEYS + BAR_KEYS + ("kz", "K")), min_size=1, max_size=2, unique=True))
    f = {k: draw(extreme if k in wild else mild) for k in KEYS + BAR_KEYS + ("kz", "K")}
    K = math.inf if draw(st.booleans()) and "K" not in wild else 5.0 * f["K"]
    return ({k: f[k] for k in KEYS}, {k: f[k] for k in BAR_KEYS}, 1e9 * f["kz"], K, draw(st.floats(0.1, 18.99)))


def _make(carriage, bars, kz, K, l, variant):
    c = replace(BASE.carriage, **{k: getattr(BASE.carriage, k) * f for k, f in carriage.items()})
    b = replace(BASE.bars, **{k: getattr(BASE.bars, k) * f for k, f in bars.items()})
    return replace(BASE, variant=variant, carriage=c, bars=b).with_fastening(kz=kz, K=K).with_bar_length(l)


def _finite(model) -> None:
    f = undamped_modes(model, below_hz=30).frequency_hz
    assert f.size and np.all(np.isfinite(f))
    try:
        N = spectral_ride(model, speeds_kmh=[100.0], grid="fast").comfort_index
    except ValueError as e:  # physics, not round-off: the bars' axial modes have no damping, and a
        # nearly free longitudinal fastening (K ~ 1e-4) brings one into the band, or bars on the
        # body's axis (h → 0) leave a bar mode nearly undamped, its peak narrower than the ride
        # grid can resolve; refused by name
        assert ("has an undamped or unstable mode" in str(e) or
                re.search(r"the frequency grid needs \d+ points \(> \d+\): a peak of .* is too narrow", str(e))), e
        return
    assert np.all(np.isfinite(N)) and np.all(N > 0)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(vehicles(), st.sampled_from(["none", "spring", "abb"]))
def test_an_accepted_vehicle_computes_and_a_refused_one_names_a_key(parts, variant):
    """Both models of an accepted vehicle give finite modes and a finite comfort index (the full
    model is where the values refused used to break); a refused one names its key."""
    try:
        v = _make(*parts, variant)
    except ValueError as e:
        assert str(e).startswith(NAMES + GEOMETRY), e  # a key (its range) or the geometry rule it breaks
        return
    _finite(reduced.build(v))
    _finite(models.build_linear(v))


# --- the criterion against a trusted route -------------------------------------------------------
def _lu(A):
    A = A.copy()
    piv = np.arange(A.shape[0])
    for k in range(A.shape[0] - 1):
        p = k + int(np.argmax(np.abs(A[k:, k])))
        A[[k, p]], piv[[k, p]] = A[[p, k]], piv[[p, k]]
        A[k + 1:, k] /= A[k, k]
        A[k + 1:, k + 1:] -= np.outer(A[k + 1:, k], A[k, k + 1:])
    return A, piv


def _solve(F, b):
    A, piv = F
    y = b[piv].copy()
    for k in range(y.size):
        y[k + 1:] -= A[k + 1:, k] * y[k]
    for k in range(y.size - 1, -1, -1):
        y[k] /= A[k, k]
        y[:k] -= A[:k, k] * y[k]
    return y


def _round_off(model) -> tuple[float, float]:
    """Largest relative error of the body's bounce and pitch frequencies: eigh (undamped) and the
    state-space eig (damped), each against inverse iteration in long double on the same matrices."""
    ld = np.longdouble
    M, C, K = (np.asarray(x, dtype=ld) for x in (model.M, model.C, model.K))
    n = model.n
    w2 = sla.eigh(model.K, model.M)[0]  # with vectors, as carriage.modes.undamped_modes
    modes = undamped_modes(model, below_hz=5)
    lam = model.eig()[0]
    FM = _lu(M)
    A = np.zeros((2 * n, 2 * n), dtype=np.clongdouble)
    A[:n, n:] = np.eye(n)
    for j in range(n):
        A[n:, j], A[n:, n + j] = -_solve(FM, K[:, j]), -_solve(FM, C[:, j])
    out = [0.0, 0.0]
    for label in ("carriage body bounce", "carriage body pitch"):
        f = modes.frequency_hz[modes.find(label)]
        k = int(np.argmin(np.abs(w2 - (2 * np.pi * f) ** 2)))
        F, x = _lu(K - ld(w2[k]) * M), np.ones(n, dtype=ld)
        for _ in range(6):
            x = _solve(F, M @ x)
            x /= np.sqrt(x @ M @ x)
        out[0] = max(out[0], abs(float(np.sqrt(w2[k] / (x @ K @ x))) - 1))
        l0 = lam[np.argmin(np.abs(lam - 2j * np.pi * f))]
        F, z = _lu(A - np.clongdouble(l0) * np.eye(2 * n)), np.ones(2 * n, dtype=np.clongdouble)
        for _ in range(6):
            y = _solve(F, z)
            mu = np.vdot(y, z) / np.vdot(y, y)
            z = y / np.sqrt(np.vdot(y, y))
        out[1] = max(out[1], abs(abs(l0) / abs(complex(np.clongdouble(l0) + mu)) - 1))
    return out[0], out[1]


@pytest.mark.slow
def test_just_inside_the_range_the_full_model_is_resolved_and_beyond_it_not(monkeypatch):
    """The full model (default mesh) at 0.9 and 10 times the upper bound of EI: within
    ROUND_OFF_TOLERANCE inside (measured 1.8e-7 undamped, 2.7e-6 damped), beyond it outside
    (measured 3e-3 damped: the body's structural damping on its stiff elements); the criterion's
    own estimate is above the error measured inside (it is conservative)."""
    with pytest.raises(ValueError) as e:
        replace(BASE, carriage=replace(BASE.carriage, EcIc=1e15))
    hi = _bounds(str(e.value))[1]
    inside = replace(BASE, carriage=replace(BASE.carriage, EcIc=0.9 * hi))
    u, d = _round_off(models.build_linear(inside))
    assert max(u, d) <= min(ROUND_OFF_TOLERANCE, resolution(vehicle_numbers(inside)).delta), (u, d)
    import models.builder as builder

    monkeypatch.setattr(builder, "check_vehicle", lambda *a, **k: None)  # build what is refused
    u, d = _round_off(models.build_linear(_unchecked(EcIc=10 * hi)))
    assert d > ROUND_OFF_TOLERANCE, (u, d)


# --- the documented ranges and the constants shared with the full model --------------------------
def test_the_documented_ranges_are_the_computed_ones():
    """docs/vehicle_file.md's table of the shipped vehicles' ranges is what load_vehicle computes."""
    from carriage.vehicle_file import key_ranges

    rows = {}
    for line in (ROOT / "docs" / "vehicle_file.md").read_text(encoding="utf-8").splitlines():
        m = re.match(r"\| `(\[[^`]+)` \| ([^|]*) \| ([^|]*) \| ([^|]*) \| ([^|]*) \|$", line)
        if m:
            rows[m.group(1)] = (m.group(3).strip(), m.group(5).strip())
    for i, name in enumerate(("paper.toml", "regional.toml")):
        computed = key_ranges(VEHICLES / name)
        documented = {k: v[i] for k, v in rows.items() if v[i]}
        assert documented == {k: r for k, (_, r) in computed.items()}, name


def test_the_ranges_assume_the_full_models_default_mesh_and_axial_stiffness():
    from carriage.limits import FULL_MODEL_BODY_AXIAL_STIFFNESS, RANGE_MESH
    from models.builder import BODY_AXIAL_STIFFNESS
    from models.mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS

    assert RANGE_MESH == (DEFAULT_BODY_ELEMENTS, DEFAULT_BAR_ELEMENTS)
    assert FULL_MODEL_BODY_AXIAL_STIFFNESS == BODY_AXIAL_STIFFNESS
