"""Euler–Bernoulli against Timoshenko on the validation side: model names with -eb, the
attribution's beam-theory step, the check command's expected shift."""

import pytest

from carriage.parameters import paper_vehicle
from validation.registry import FULL, PAPER, modal, parse, parse_list


@pytest.mark.parametrize("name, spec", [("full-eb", FULL.euler_bernoulli()), ("paper-eb", PAPER.euler_bernoulli()),
                                        ("modal-20-eb", modal(20).euler_bernoulli()), ("modal-020-eb", modal(20).euler_bernoulli())])
def test_eb_names(name, spec):
    assert parse(name) == spec and spec.beam == "euler-bernoulli"
    assert parse(spec.name) == spec


@pytest.mark.parametrize("bad", ["-eb", "full-eb-eb", "fem-eb", "modal-0-eb"])
def test_bad_eb_names_are_refused(bad):
    with pytest.raises(ValueError, match="is not a model"):
        parse(bad)


def test_a_model_with_and_without_eb_is_two_models():
    assert parse_list("full,full-eb") == ("full", "full-eb")
    with pytest.raises(ValueError, match="twice"):
        parse_list("full-eb,full-eb")


def test_eb_of_a_vehicle_without_shear_is_the_vehicle():
    v = paper_vehicle()
    assert FULL.euler_bernoulli().vehicle(v) == FULL.vehicle(v)


def _shear_vehicle(s=5e-3, rotary=True):
    from dataclasses import replace
    v = paper_vehicle("none").like_for_like()
    c = v.carriage
    return replace(v, carriage=replace(c, shear_stiffness=c.EcIc / (s * c.lc**2),
                                       rotary_inertia=c.rho_c * 1.2**2 if rotary else None))


def test_the_check_command_shift_is_the_closed_form():
    """vehicle check's 'shift from Euler–Bernoulli' of bending 1–3 against the frequency equation
    (tests/timoshenko_closed_form.py) and the Euler–Bernoulli roots: 0.05 % of each shift's
    frequency (the closed form and the modes agree far better; the issue's target)."""
    from timoshenko_closed_form import free_free_frequencies_hz
    from validation.vehicle import _beam
    v = _shear_vehicle()
    c = v.carriage
    got = _beam(v)
    want = free_free_frequencies_hz(c.lc, c.rho_c, c.EcIc, c.shear_stiffness, c.rotary_inertia, 3)
    eb = got["euler_bernoulli_hz"]
    assert [e * (1 + x) for e, x in zip(eb, got["shift_rel"])] == pytest.approx(want, rel=5e-4)


def test_the_attribution_step_is_the_beam_theory_difference():
    """The 'Euler–Bernoulli → Timoshenko' step is f(modal-1) − f(modal-1-eb) of the full model's
    body bending partner, computed here from the two models directly."""
    from validation.registry import ModelCache, build
    from validation.studies.attribution import SHEAR, attribute
    from carriage.modes import undamped_modes
    v = _shear_vehicle()
    a = attribute(v, min_mac=0.8, models=ModelCache(), labels=("carriage body bending 1",))
    row = a.row("carriage body bending 1")
    f = {}
    for spec in (modal(1), modal(1).euler_bernoulli()):
        md = undamped_modes(build(spec, v))
        f[spec.name] = md.frequency_hz[md.labels.index("carriage body bending 1")]
    assert row.parts[SHEAR] == pytest.approx(f["modal-1"] - f["modal-1-eb"], rel=1e-9)
    assert row.parts[SHEAR] < 0


def test_a_shearing_vehicles_extrapolation_is_confirmed_by_the_fe_basis():
    """With a shear-deformable beam the truncation gate's second estimate is the fe basis, not a
    second Richardson extrapolation. Synthetic series f_N = 9 + 1/N (order 1, f∞ = 9 exactly, typed
    here): fe at 9.0005 agrees within 1e-4 of the reference 9.5 → passes; fe at 9.02 → fails."""
    from validation.checks import load_thresholds
    from validation.evaluation import ModePair
    from validation.studies.truncation import Convergence, Entry, FrfMetrics, RideErrors, _vehicle_checks

    ride, frf = RideErrors((0.0,), (0.0,), (0.0,)), {"body-centre": FrfMetrics(0.0, 1.0, 0.0, 9.5, 9.5)}

    def entry(n):
        return Entry(n, 10, (ModePair("carriage body bending 1", 9.5, 9.0 + 1.0 / n, 0.99),), frf, ride)

    th = load_thresholds()
    for fe_hz, ok in ((9.0005, True), (9.02, False)):
        conv = Convergence("v", "abb", "full model", ("body-centre",), ("body-centre",),
                           tuple(entry(n) for n in (20, 40, 80)), {"carriage body bending 1": fe_hz}, True)
        c = next(c for c in _vehicle_checks(conv, th, 80) if "truncation-free fe basis agree" in c.name)
        assert c.value == pytest.approx(abs(fe_hz - 9.0) / 9.5, rel=1e-9) and c.passed is ok


def test_run_all_refuses_a_shear_body_without_rotary_inertia_before_any_work(tmp_path):
    """The full model's Timoshenko elements need ρI (massless rotations otherwise); every study
    compares with it, so run_all refuses the vehicle before any study, naming the key, and
    leaves no output folder."""
    from carriage.vehicle_file import PAPER_FILE
    from validation.run_all import parse_args

    text = PAPER_FILE.read_text(encoding="utf-8").replace(
        "[body]\n", "[body]\nshear_stiffness = 9.06e8\n", 1) + '\n[modelling]\nmodal_values = "integrated"\n'
    f = tmp_path / "shear.toml"
    f.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match=r"\[body\] rotary_inertia must be given"):
        parse_args(["--quick", "--vehicle", str(f), "--out", str(tmp_path / "out")])
    assert not (tmp_path / "out").exists()


def test_an_eb_models_estimate_is_taken_against_the_vehicles_own_beams():
    """modal-1-eb is estimated against the shear-deformable body the full model has (its error
    includes the beam theory), not against its own Euler–Bernoulli vehicle."""
    from validation.evaluation import reference_size

    v = _shear_vehicle()
    got, _, _ = reference_size(modal(1).euler_bernoulli(), v)
    assert got.carriage.shear_stiffness == v.carriage.shear_stiffness
    assert got == reference_size(modal(1), v)[0]
