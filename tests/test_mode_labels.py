"""Labels of damped (complex) modes beyond the one-mode vehicles.

A damped mode is the undamped mode of the same name, shifted and made complex by damping.
Each undamped mode below 80 Hz is paired with a damped mode by the mass-weighted MAC over all
coordinates (unit-consistent, and independent of the shared outputs the harness pairs on);
the two labels must agree. The vehicles include two with soft fastenings (kz = 10 MN/m) where
body bending 3 and bars bending 1 lie close and damping mixes them: there the body's
displacement is out of phase with the mode's largest coordinate (on the bars) by more than
45°, so that its label needs the phase alignment of the shape.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

import models
import reduced
from carriage.modes import damped_modes, undamped_modes
from carriage.parameters import paper_vehicle

BAND_HZ = 80.0  # body bending 1–4 of every variant lie below, bending 5 (≥ 107 Hz) above


def _reduced(vehicle, body_modes, bar_modes):
    return reduced.build(vehicle, body_modes, bar_modes)


def _full(vehicle):
    return models.build_linear(vehicle.like_for_like())


VEHICLES = {
    "reduced 5+5, none": lambda: _reduced(paper_vehicle("none"), 5, 5),
    "reduced 5+5, spring": lambda: _reduced(paper_vehicle("spring"), 5, 5),
    "reduced 5+5, abb": lambda: _reduced(paper_vehicle("abb"), 5, 5),
    "reduced 5+5, abb kz=1e7": lambda: _reduced(paper_vehicle("abb", kz=1e7), 5, 5),
    "full, none": lambda: _full(paper_vehicle("none")),
    "full, abb": lambda: _full(paper_vehicle("abb")),
    "full, abb kz=1e7": lambda: _full(paper_vehicle("abb", kz=1e7)),
}

BODY = ["carriage body bounce", "carriage body pitch"] + [f"carriage body bending {k}" for k in range(1, 5)]
BOGIE = ["bogie bounce in phase", "bogie bounce anti-phase", "bogie pitch in phase", "bogie pitch anti-phase"]
BARS = {"abb": ["bars bounce", "bars pitch"], "abb kz=1e7": ["bars bounce", "bars pitch", "bars bending 1"]}


def _pair(model, damped, undamped):
    """For each undamped mode, the damped one of largest total mass-weighted MAC
    |φdᴴ M φu|² / (φdᴴ M φd · φuᵀ M φu) (Hungarian assignment); (indices, MACs)."""
    M, d, u = model.M, damped.shapes, undamped.shapes
    num = np.abs(d.conj().T @ M @ u) ** 2
    den = np.outer(np.real(np.einsum("ik,ij,jk->k", d.conj(), M, d)), np.einsum("ik,ij,jk->k", u, M, u))
    mac = num / den
    rows, cols = linear_sum_assignment(-mac)
    j = np.empty(u.shape[1], dtype=int)
    j[cols] = rows
    return j, mac[j, np.arange(u.shape[1])]


@pytest.mark.parametrize("name", VEHICLES)
def test_damped_labels_are_the_undamped_labels_of_the_same_mode(name):
    """Every undamped mode below 80 Hz (body bounce, pitch, bending 1–4; the four bogie
    modes; bar modes) has a damped partner with the same label, at a frequency within 5 %
    (measured ≤ 3.2 %, the mixed bending 3 / bars bending 1 at kz = 10 MN/m) and with MAC
    > 0.5 (measured ≥ 0.52, the same pair: a near 50/50 mixture; all others ≥ 0.68)."""
    m = VEHICLES[name]()
    und, dmp = undamped_modes(m, below_hz=BAND_HZ), damped_modes(m)
    variant = name.split(", ")[1]
    expected = BODY + BOGIE + BARS.get(variant, [])
    assert sorted(und.labels) == sorted(expected)  # each mode named, and named once
    j, mac = _pair(m, dmp, und)
    assert np.all(mac > 0.5), dict(zip(und.labels, mac.round(3)))
    np.testing.assert_array_less(np.abs(dmp.frequency_hz[j] / und.frequency_hz - 1), 0.05)
    got = [dmp.labels[i] for i in j]
    wrong = [(f"{f:.2f} Hz", a, b) for f, a, b in zip(und.frequency_hz, und.labels, got) if a != b]
    assert got == list(und.labels), wrong


@pytest.mark.parametrize("name, label", [("reduced 5+5, abb kz=1e7", "carriage body bending 3"),
                                         ("full, abb kz=1e7", "carriage body bending 3")])
def test_these_vehicles_need_the_phase_alignment(name, label):
    """Why the soft-fastening vehicles are in the test above: in their damped body bending 3
    the largest coordinate is on the bars, and the body's largest displacement is out of phase
    with it by 45°–135° (measured 97° reduced, 47° full), so the real part of the unaligned
    body displacement holds less than half of its energy (cos² 45° = 0.5)."""
    m = VEHICLES[name]()
    dmp = damped_modes(m)
    phi = dmp.shapes[:, dmp.find(label)]
    assert np.argmax(np.abs(phi)) in m.components["bars"]
    u = m.body_rows(np.linspace(0, m.geometry["lc"], 401)) @ phi
    lag = np.degrees(abs(np.angle(u[np.argmax(np.abs(u))] / phi[np.argmax(np.abs(phi))])))
    assert 45 < lag < 135, lag


@pytest.mark.parametrize("name", ["reduced 5+5, none", "reduced 5+5, abb", "full, abb"])
def test_nearly_undamped_shapes_are_the_undamped_shapes(name):
    """With the damping scaled by 1e-6 every damped shape, scaled to unit max |entry| with the
    largest entry real positive, is the undamped shape (up to the sign of near-tied largest
    entries, as in antisymmetric modes) to O(1e-6): measured ≤ 1.9e-6 (tolerance 1e-5)."""
    m = VEHICLES[name]()
    light = replace(m, C=1e-6 * m.C)
    und, dmp = undamped_modes(light, below_hz=BAND_HZ), damped_modes(light)
    k = len(und)
    phi_d, phi_u = dmp.shapes[:, :k], und.shapes
    err = np.minimum(np.abs(phi_d - phi_u).max(axis=0), np.abs(phi_d + phi_u).max(axis=0))
    assert err.max() < 1e-5, dict(zip(und.labels, err))
