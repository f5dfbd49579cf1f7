"""Every study reports the run's vehicle's own numbers: run on vehicles/regional.toml and on a
generated vehicle, every frequency a study's data holds is one of that vehicle's own modes,
computed here directly (reduced.build, models.build_linear) — never the paper's vehicle's.

The frequencies are those the studies take from modes: keys frequency_hz, reference_hz, hz,
best_hz, full_hz, paper_hz, reduced_hz, body_bending_hz, reduced20_hz, reduced80_hz and the
N = 160 check (check_hz); the beam-theory study's check is of this vehicle made shear-deformable. Not modes, so left out: FRF peaks (peak_hz), Richardson limits
(reduced_inf_hz, the chains' "inf"), the design rule's closed-form bar bending (bar_bending_hz)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import models
import reduced
from carriage.modes import undamped_modes
from carriage.vehicle_file import VEHICLES, vehicle_from_data
from validation.catalogue import Catalogue
from validation.checks import load_thresholds
from validation.studies import STUDIES
from validation.studies.beam_theory import CHECK_S, with_shear
from validation.study import Context, as_json, run

pytestmark = pytest.mark.slow  # every study that applies, twice: ~1 min
KEYS = {"frequency_hz", "reference_hz", "hz", "best_hz", "full_hz", "paper_hz", "reduced_hz", "body_bending_hz",
        "reduced20_hz", "reduced80_hz", "check_hz"}
MODES = (1, 2, 3, 5, 10, 20, 40, 80, 160)  # the modal sizes the studies use
MATCH = 1e-9  # the same eigenvalue through another call: round-off (measured ≤ 2e-13)


def _reported(x, key=None):
    """Every number under a frequency key of JSON-able data (dicts of them included)."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _reported(v, k if k in KEYS else (key if key == "check_hz" or key == "body_bending_hz" else None))
    elif isinstance(x, list):
        for v in x:
            yield from _reported(v, key)
    elif key is not None and isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x):
        yield key, float(x)


def _own(cat: Catalogue) -> np.ndarray:
    """Every undamped frequency [Hz] below 60 Hz of the vehicle's variants on every model the studies use."""
    out = []
    variants = cat.reference() + ([cat.design] if cat.has_bars else [])
    for v in variants:
        lfl = v.like_for_like()
        ms = [reduced.build(v, 1, 1), models.build_linear(lfl)]
        ms += [reduced.build(lfl, basis="enriched", corrections=r) for r in (None, 0, 1, 2, 3)]
        ms += [reduced.build(lfl, n, n) for n in MODES]
        out += [undamped_modes(m, below_hz=60.0).frequency_hz for m in ms]
    # the beam-theory study's check: this vehicle (without bars) made shear-deformable
    shear = with_shear(cat.variant("none").like_for_like(), CHECK_S, True)
    out += [undamped_modes(m, below_hz=60.0).frequency_hz for m in (reduced.build(shear, basis="fe"),
                                                                    models.build_linear(shear))]
    return np.sort(np.concatenate(out))


def _generated() -> Catalogue:
    """A carriage the harness has never seen: 22 m, lighter and softer than the paper's, with
    traction rods and a finite fastening ratio (values made up, within the design space)."""
    data = {"name": "generated", "body": {"mass": 27500.0, "length": 22.0, "bending_stiffness": 2.6e9,
                                           "damping_ratio": 0.018},
            "bogies": {"mass": 2900.0, "pitch_inertia": 1800.0, "wheelbase": 2.4, "front_position": 18.6,
                       "rear_position": 3.4},
            "secondary": {"vertical_stiffness_per_bogie": 0.95e6, "vertical_damping_per_bogie": 26e3},
            "traction_rods": {"stiffness_per_bogie": 3e6, "damping_per_bogie": 40e3, "body_point_below_axis": 1.1,
                              "bogie_point_above_centre": 0.25},
            "primary": {"vertical_stiffness_per_wheelset": 2.4e6, "vertical_damping_per_wheelset": 28e3},
            "bars": {"youngs_modulus": 210e9, "diameter": 0.15, "density": 7850.0, "length": 4.6,
                     "depth_below_body_axis": 1.0, "damping_ratio": 0.004},
            "fastening": {"vertical_stiffness": 3e8, "longitudinal_ratio": 2.0}}
    v, meta = vehicle_from_data(data, "generated")
    return Catalogue(v, name=meta["name"], paper=False)


CATALOGUES = {"regional": lambda: Catalogue.from_files(VEHICLES / "regional.toml"), "generated": _generated}


@pytest.mark.parametrize("which", list(CATALOGUES))
def test_every_study_reports_the_vehicles_own_frequencies(which):
    cat = CATALOGUES[which]()
    assert not cat.paper
    ctx = Context(quick=True, thresholds=load_thresholds(), catalogue=cat)
    own = _own(cat)
    ran = []
    for s in (s for s in STUDIES if s.applies(cat)):
        res = run(s, ctx)
        assert not res.error, res.error
        ran.append(s.name)
        for key, f in _reported(as_json(res.data)):
            i = np.searchsorted(own, f)
            near = min(abs(own[max(i - 1, 0)] / f - 1), abs(own[min(i, own.size - 1)] / f - 1))
            assert near <= MATCH, f"{which}: study {s.name} reports {key} = {f!r} Hz, not a mode of this vehicle"
    assert {"headline", "shapes", "attribution", "truncation-ref", "enriched-cases"} <= set(ran), ran
