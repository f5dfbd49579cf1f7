"""One question, asked one way: how far are some models of a vehicle from a reference model?

A :class:`Case` names the vehicle, the models compared (:class:`~validation.registry.ModelSpec`:
the modelling choices of each explicit), the reference (the full model by default; None: no
comparison), the track and the speeds. :func:`evaluate` answers with a :class:`CaseResult`,
every number defined here and nowhere else:

- modes: each model's undamped modes; each reference mode below ``band_hz`` (30 Hz) paired with
  a mode of every compared model by MAC on shared physical outputs (carriage.pairing; the
  minimum MAC is the gate's, thresholds.toml [pairing]); a reference mode without a partner is
  *unpaired* and its error is infinite;
- body bending 1: the reference's mode labelled :data:`BENDING` and, in each compared model,
  its MAC partner (without a reference: each model's own mode of that label);
- the FRF error at each FRF speed V and point: ‖H − H_ref‖₂ / ‖H_ref‖₂ of the damped
  displacement FRF [m/m] on the metric grid (:func:`metric_grid`: 0.5–30 Hz every 0.01 Hz),
  and the same of the acceleration FRF (ω² H), which weights the bending range;
- the ride values (carriage.ride.spectral_ride: 0.5–100 Hz, EN 12299 Wb) at each speed and ride
  point, and the comfort error N / N_ref − 1 (None at V = 0, where N = 0 for every model).

Modal superposition on each model's one eigen-decomposition serves the FRFs and the ride
values (LinearModel.eig). Speeds are km/h, frequencies Hz, errors fractions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from carriage import error_estimate as ee
from carriage.frf import track_phases, wheelset_response
from carriage.linear import LinearModel
from carriage.modes import Modes, undamped_modes
from carriage.pairing import BAND_HZ, PAIR_MARGIN, assign_modes
from carriage.parameters import Vehicle
from carriage.reference import PAPER_SPEED_KMH
from carriage.ride import RideValues, spectral_ride
from carriage.track import OREB176, TrackSpectrum
from carriage.validate import number

from .registry import FULL, ModelCache, ModelSpec

BENDING = "carriage body bending 1"
METRIC_BAND_HZ = (0.5, 30.0)
METRIC_POINTS = 2951
"""The metric grid: 0.5–30 Hz every 0.01 Hz, a tenth of the body bending mode's half-power
width 2ζf ≈ 0.3 Hz and ≥ 10 points per half-power width of the bars' modes (ζ = 0.0025)."""
RIDE_BAND_HZ = (0.5, 100.0)
FRF_SPEED_KMH = PAPER_SPEED_KMH
"""The paper's FRF speed [km/h]: the FRF errors of the studies are taken there."""
HEADLINE_SPEEDS_KMH = (178.0, 250.0)
"""The speeds [km/h] of the report's headline comfort index."""
STANDARD = "EN12299"
METHOD = "modal"


def metric_grid() -> np.ndarray:
    """Frequencies [Hz] of every FRF error: :data:`METRIC_POINTS` uniform over :data:`METRIC_BAND_HZ`."""
    return np.linspace(*METRIC_BAND_HZ, METRIC_POINTS)


def check_track(track: TrackSpectrum, speeds_kmh, who: str, band_hz=RIDE_BAND_HZ) -> None:
    """ValueError unless ``track`` covers the wavenumbers 2π f / V of the band ``band_hz``
    (default the ride band :data:`RIDE_BAND_HZ`) at every speed V > 0 of ``speeds_kmh`` that
    ``who`` (a study, a command) evaluates ride values at."""
    v = np.asarray([x for x in speeds_kmh if x > 0], float)
    if v.size == 0:
        return
    lo, hi = track.band
    need = (2 * np.pi * band_hz[0] / (v.max() / 3.6), 2 * np.pi * band_hz[1] / (v.min() / 3.6))
    if need[0] < lo * (1 - 1e-12) or need[1] > hi * (1 + 1e-12):
        raise ValueError(f"--track {track.name}: its table covers {lo:.4g}–{hi:.4g} rad/m, but {who} needs "
                         f"{need[0]:.4g}–{need[1]:.4g} rad/m ({band_hz[0]:g}–{band_hz[1]:g} Hz at "
                         f"{v.min():g}–{v.max():g} km/h): extend the table"
                         + (", or leave the study out with --only" if who.startswith("study") else ""))


@lru_cache(maxsize=1)
def shipped_min_mac() -> float:
    """The gate's minimum MAC of a pair (validation/thresholds.toml [pairing] min_mac)."""
    from .checks import load_thresholds

    return float(load_thresholds()["pairing"]["min_mac"])


@dataclass(frozen=True)
class Case:
    """What to compare: ``models`` against ``reference`` on ``vehicle`` (as given: each spec
    applies its own choices), on ``track``; ride values at ``speeds_kmh`` [km/h] and
    ``ride_points``; FRF errors at ``frf_speeds_kmh`` and ``frf_points``; modes compared below
    ``band_hz`` [Hz]; ``modes_below_hz``: the highest mode each model's table holds (at least
    PAIR_MARGIN × band); ``grid``: spectral_ride's integration grid; ``name`` for reports; ``estimates``: each reduced
    model's own error estimate too (:class:`Estimate`, without the full model)."""

    vehicle: Vehicle
    models: tuple[ModelSpec, ...]
    reference: ModelSpec | None = FULL
    track: TrackSpectrum = OREB176("low")
    speeds_kmh: tuple[float, ...] = ()
    frf_speeds_kmh: tuple[float, ...] = ()
    ride_points: tuple = ("body-centre",)
    frf_points: tuple = ("body-centre",)
    band_hz: float = BAND_HZ
    modes_below_hz: float = 0.0
    min_mac: float = field(default_factory=shipped_min_mac)
    grid: str = "default"
    name: str = ""
    estimates: bool = False

    def __post_init__(self):
        object.__setattr__(self, "models", tuple(self.models))
        object.__setattr__(self, "speeds_kmh", tuple(float(s) for s in self.speeds_kmh))
        object.__setattr__(self, "frf_speeds_kmh", tuple(float(s) for s in self.frf_speeds_kmh))
        if self.reference is not None and self.reference in self.models:
            raise ValueError(f"the reference {self.reference.name!r} is what the models are compared with: "
                             "leave it out of models")
        if len(set(self.models)) != len(self.models):
            raise ValueError(f"a model is named twice in {[m.name for m in self.models]}")
        number("min_mac", self.min_mac, "", high=1.0, high_inclusive=True)
        number("band_hz", self.band_hz, "Hz")

    @property
    def specs(self) -> tuple[ModelSpec, ...]:
        """The reference (if any) first, then the compared models."""
        return ((self.reference,) if self.reference is not None else ()) + self.models


@dataclass(frozen=True, eq=False)
class ModelResult:
    """One model's answers: its modes (undamped, below the case's limit), the frequency [Hz] of
    its own mode labelled :data:`BENDING` (None: none), ride values (None without speeds) and
    the FRFs on the metric grid (nv, nf, p) [m/m] at the FRF speeds (None without)."""

    spec: ModelSpec
    model: LinearModel
    modes: Modes
    labelled_bending_hz: float | None
    ride: RideValues | None
    frf: np.ndarray | None

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def n_dof(self) -> int:
        return self.model.n


@dataclass(frozen=True)
class ModePair:
    """A reference mode below the band (``label``, ``reference_hz``) and its partner in the
    compared model (``hz``, ``mac``; both None when unpaired: no mode with MAC ≥ the limit).
    ``best_hz``, ``best_mac``: the mode the MAC assignment gave it, paired or not (None: none)."""

    label: str
    reference_hz: float
    hz: float | None
    mac: float | None
    index: int | None = None  # the partner's index in the compared model's modes
    reference_index: int = -1
    best_hz: float | None = None
    best_mac: float | None = None

    @property
    def error(self) -> float:
        """hz / reference_hz − 1; inf when unpaired."""
        return math.inf if self.hz is None else self.hz / self.reference_hz - 1.0


@dataclass(frozen=True)
class Comparison:
    """A compared model against the reference: mode pairs (one per reference mode below the
    band, in the reference's order), the FRF errors (nv, p) of the displacement and the
    acceleration FRF at the case's FRF speeds and points, and the comfort errors (ns, p) at the
    ride speeds and points (NaN where undefined: V = 0)."""

    pairs: tuple[ModePair, ...]
    body_bending_hz: float | None
    reference_bending_hz: float | None
    frf_error: np.ndarray
    frf_error_acceleration: np.ndarray
    comfort_error: np.ndarray
    rms_error: np.ndarray

    @property
    def unpaired(self) -> tuple[str, ...]:
        return tuple(p.label for p in self.pairs if p.hz is None)

    @property
    def frequency_error(self) -> float:
        """The worst |error| over the reference's modes below the band (inf: one is unpaired)."""
        return max((abs(p.error) for p in self.pairs), default=math.nan)

    @property
    def body_bending_error(self) -> float | None:
        if self.body_bending_hz is None or self.reference_bending_hz is None:
            return None
        return self.body_bending_hz / self.reference_bending_hz - 1.0

    def pair(self, label: str) -> ModePair | None:
        return next((p for p in self.pairs if p.label == label), None)

    @property
    def body_bending_best(self) -> tuple[float | None, float | None]:
        """(Hz, MAC) of the mode the MAC assignment gave body bending 1, paired or not."""
        p = self.pair(BENDING)
        return (None, None) if p is None else (p.best_hz, p.best_mac)

    def worst_comfort_error(self, point: int = 0) -> float:
        """max over the positive speeds of |N / N_ref − 1| at ride point ``point``."""
        e = np.abs(self.comfort_error[:, point])
        return float(np.nanmax(e)) if np.any(np.isfinite(e)) else math.nan


@dataclass(frozen=True, eq=False)
class Estimate:
    """A reduced model's a-posteriori estimate of its errors against the full model, from the
    estimates' reference model (reduced.estimator, carriage.error_estimate; docs/model.md §2.10):
    per mode below the band (``modes``), of body bending 1, of the FRF norm (nv, p) at the FRF
    speeds and points and of the comfort index (ns, p) at the ride speeds and points (NaN at
    V = 0); relative, positive; None / NaN where the reference has no partner mode."""

    modes: tuple[ee.ModeEstimate, ...]
    body_bending: float | None
    frf_error: np.ndarray
    comfort_error: np.ndarray
    reference_dof: int

    def as_dict(self) -> dict:
        return {"modes": [m.as_dict() for m in self.modes], "body_bending_error_estimate": self.body_bending,
                "frf_error_estimate": self.frf_error.tolist(), "comfort_error_estimate": self.comfort_error.tolist(),
                "reference_dof": self.reference_dof}


@dataclass(frozen=True, eq=False)
class CaseResult:
    """The answer to a :class:`Case`: a :class:`ModelResult` per model (by name, the reference
    first) and a :class:`Comparison` per compared model (none without a reference); ``failed``:
    {name: message} of the models that could not be computed (only with ``failures`` given to
    :func:`evaluate`; a model compared with a failed reference has no comparison)."""

    case: Case
    results: dict[str, ModelResult]
    comparisons: dict[str, Comparison]
    failed: dict[str, str] = field(default_factory=dict)
    estimates: dict[str, Estimate] = field(default_factory=dict)
    estimate_failed: dict[str, str] = field(default_factory=dict)  # {name: message}: no estimate, the model's answers stand

    @property
    def reference(self) -> ModelResult | None:
        return None if self.case.reference is None else self.results[self.case.reference.name]

    def body_bending_hz(self, name: str) -> float | None:
        """Body bending 1 [Hz] of model ``name``: the reference's labelled mode, a compared model's
        MAC partner of it (None: no partner); its own labelled mode without a reference."""
        if name in self.comparisons:
            return self.comparisons[name].body_bending_hz
        return self.results[name].labelled_bending_hz

    def as_dict(self) -> dict:
        """JSON-able summary (frequencies Hz, speeds km/h, errors fractions; no FRF arrays)."""
        c = self.case
        out = {"case": c.name, "speeds_kmh": list(c.speeds_kmh), "frf_speeds_kmh": list(c.frf_speeds_kmh),
               "ride_points": [str(p) for p in c.ride_points], "frf_points": [str(p) for p in c.frf_points],
               "reference": None if c.reference is None else c.reference.name, "models": {}}
        for name, r in self.results.items():
            rec = {"dof": r.n_dof, "body_bending_hz": self.body_bending_hz(name),
                   "modes": [{"label": lab, "frequency_hz": float(f)}
                             for f, lab in zip(r.modes.frequency_hz, r.modes.labels) if f < c.band_hz]}
            if r.ride is not None:
                rec["comfort_index"] = r.ride.comfort_index.tolist()
                rec["rms_acceleration"] = r.ride.rms_acceleration.tolist()
            cmp = self.comparisons.get(name)
            if cmp is not None:
                rec.update(pairs=[{"label": p.label, "reference_hz": p.reference_hz, "hz": p.hz, "mac": p.mac,
                                   "error": p.error} for p in cmp.pairs],
                           unpaired=list(cmp.unpaired), frequency_error=cmp.frequency_error,
                           body_bending_error=cmp.body_bending_error, frf_error=cmp.frf_error.tolist(),
                           frf_error_acceleration=cmp.frf_error_acceleration.tolist(),
                           comfort_error=cmp.comfort_error.tolist())
            if name in self.estimates:
                rec["error_estimate"] = self.estimates[name].as_dict()
            out["models"][name] = rec
        return out


# --- evaluation ---------------------------------------------------------------------------------
def evaluate(case: Case, models: ModelCache | None = None, failures: tuple[type[BaseException], ...] = ()) -> CaseResult:
    """The :class:`CaseResult` of ``case``; models come from ``models`` (built once per
    (spec, vehicle); a new cache if None). An exception of a type in ``failures`` raised while
    building or evaluating one model is recorded in ``CaseResult.failed`` (``"Type: message"``)
    and the others go on; any other propagates."""
    cache = ModelCache() if models is None else models
    results, failed = {}, {}
    for spec in case.specs:
        try:
            results[spec.name] = model_result(case, spec, cache(spec, case.vehicle))
        except failures as e:
            failed[spec.name] = f"{type(e).__name__}: {e}"
    ref = None if case.reference is None else results.get(case.reference.name)
    comparisons = {} if ref is None else {s.name: compare(case, results[s.name], ref) for s in case.models
                                          if s.name in results}
    estimates, refs, no_estimate = {}, {}, {}
    for spec in (s for s in case.models if case.estimates and s.kind in ESTIMATED and s.name in results):
        try:
            estimates[spec.name] = estimate(case, results[spec.name], comparisons.get(spec.name), refs)
        except failures as e:
            no_estimate[spec.name] = f"{type(e).__name__}: {e}"
    return CaseResult(case, results, comparisons, failed, estimates, no_estimate)


ESTIMATED = ee.ESTIMATED_BASES
"""The kinds of model that carry an error estimate (validation.registry)."""


REFERENCE_GRID = "fast"
"""The estimates' reference takes spectral_ride's fast grid (within 1e-5 of the default one,
a tenth of the comfort estimate's floor)."""


def reference_size(spec: ModelSpec, vehicle: Vehicle) -> tuple[Vehicle, int, int]:
    """(vehicle, body modes, bar modes) of the estimates' reference of ``spec`` on ``vehicle``
    (reduced.estimator.reference_model's arguments: the spec's own modelling choices but the
    vehicle's own beams — a model with Euler–Bernoulli beams (``-eb``) is estimated against the
    shear-deformable body the full model has —, at least as many modes as the spec)."""
    opts = dict(spec.options)
    return (replace(spec, beam=None).vehicle(vehicle), int(opts.get("body_modes", spec.modes or 1)),
            int(opts.get("bar_modes", spec.modes or 1)))


def estimate_reference(case: Case, spec: ModelSpec, refs: dict | None = None) -> ModelResult:
    """The estimates' reference of ``spec`` (reduced.estimator.reference_model on the spec's
    vehicle, at least as many modes as the spec): its modes below PAIR_MARGIN × band, ride values
    and metric-grid FRFs for ``case``; ``refs`` (a dict) shares one per vehicle and size."""
    from reduced.estimator import reference_model

    key = reference_size(spec, case.vehicle)
    refs = {} if refs is None else refs
    if key not in refs:
        model = reference_model(*key)
        modes = ee.reference_modes(model, PAIR_MARGIN * case.band_hz)
        ride = None
        if case.speeds_kmh:
            ride = spectral_ride(model, list(case.ride_points), np.array(case.speeds_kmh), band_hz=RIDE_BAND_HZ,
                                 track=case.track, standard=STANDARD, method=METHOD, grid=REFERENCE_GRID)
        frf = metric_frf(model, case.frf_points, case.frf_speeds_kmh) if case.frf_speeds_kmh else None
        refs[key] = ModelResult(spec, model, modes, None, ride, frf)
    return refs[key]


def estimate(case: Case, r: ModelResult, cmp: Comparison | None = None, refs: dict | None = None) -> Estimate:
    """The :class:`Estimate` of model ``r`` in ``case``; body bending is the mode compared with
    the full model when ``cmp`` pairs one (else the model's own mode labelled BENDING); ``refs``:
    see :func:`estimate_reference`."""
    ref = estimate_reference(case, r.spec, refs)
    modes = ee.mode_estimates(r.model, r.modes, ref.model, ref.modes, case.band_hz, case.min_mac)
    index = None if cmp is None or cmp.pair(BENDING) is None else cmp.pair(BENDING).index
    bend, a = ee.bending(modes, index), ee.bending_axial(modes, index)
    nv, npt = len(case.frf_speeds_kmh), len(case.frf_points)
    frf = ee.frf_estimate(r.frf, ref.frf, a) if r.frf is not None else np.full((nv, npt), np.nan)
    comfort = np.full((len(case.speeds_kmh), len(case.ride_points)), np.nan)
    if r.ride is not None:
        comfort = ee.comfort_estimate(r.ride.comfort_index, ref.ride.comfort_index, a)
    return Estimate(tuple(modes), None if bend is None else bend.estimate, frf, comfort, ref.model.n)


def model_result(case: Case, spec: ModelSpec, model: LinearModel) -> ModelResult:
    """One model's modes, ride values and metric-grid FRFs for ``case``."""
    modes = undamped_modes(model, below_hz=max(PAIR_MARGIN * case.band_hz, case.modes_below_hz))
    bending = float(modes.frequency_hz[modes.labels.index(BENDING)]) if BENDING in modes.labels else None
    ride = None
    if case.speeds_kmh:
        ride = spectral_ride(model, list(case.ride_points), np.array(case.speeds_kmh), band_hz=RIDE_BAND_HZ,
                             track=case.track, standard=STANDARD, method=METHOD, grid=case.grid)
    frf = metric_frf(model, case.frf_points, case.frf_speeds_kmh) if case.frf_speeds_kmh else None
    return ModelResult(spec, model, modes, bending, ride, frf)


def metric_frf(model: LinearModel, points, speeds_kmh) -> np.ndarray:
    """(nv, nf, p) damped displacement FRF [m/m] to the track on the metric grid at each speed
    (NaN at V = 0): the wheelset responses once, the axles' phases per speed."""
    w = 2 * np.pi * metric_grid()
    rows, _ = model.output_rows(list(points))
    H = wheelset_response(model, w, rows, method=METHOD)  # (nf, p, 4)
    v = np.asarray(speeds_kmh, float)
    out = np.einsum("fpj,vfj->vfp", H, track_phases(model, w, v))
    out[v <= 0] = np.nan
    return out


def relative_norm(h: np.ndarray, ref: np.ndarray, weight: np.ndarray | None = None) -> np.ndarray:
    """‖w (h − ref)‖₂ / ‖w ref‖₂ over the frequency axis (axis −2 of (…, nf, p)): (…, p)."""
    w = 1.0 if weight is None else weight[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.linalg.norm(w * (h - ref), axis=-2) / np.linalg.norm(w * ref, axis=-2)


def compare(case: Case, r: ModelResult, ref: ModelResult) -> Comparison:
    """Model ``r`` against the reference ``ref`` (the definitions of the module docstring)."""
    pairs = mode_pairs(r, ref, case.band_hz, case.min_mac)
    bend = next((p for p in pairs if p.label == BENDING), None)
    omega2 = (2 * np.pi * metric_grid()) ** 2
    nv, npt = len(case.frf_speeds_kmh), len(case.frf_points)
    frf = relative_norm(r.frf, ref.frf) if r.frf is not None else np.full((nv, npt), np.nan)
    frf_acc = relative_norm(r.frf, ref.frf, omega2) if r.frf is not None else np.full((nv, npt), np.nan)
    comfort = rms = np.full((len(case.speeds_kmh), len(case.ride_points)), np.nan)
    if r.ride is not None:
        comfort, rms = (_relative(getattr(r.ride, q), getattr(ref.ride, q)) for q in
                        ("comfort_index", "rms_acceleration"))
    return Comparison(tuple(pairs), None if bend is None else bend.hz, None if bend is None else bend.reference_hz,
                      frf, frf_acc, comfort, rms)


def _relative(a: np.ndarray, ref: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ref > 0, a / np.where(ref > 0, ref, 1.0) - 1.0, np.nan)


def mode_pairs(r: ModelResult, ref: ModelResult, band_hz: float, min_mac: float) -> list[ModePair]:
    """A :class:`ModePair` for every reference mode below ``band_hz``, in the reference's order:
    the MAC assignment (carriage.pairing), a pair kept with MAC ≥ ``min_mac``."""
    got = {p.j: p for p in assign_modes(r.model, r.modes, ref.model, ref.modes, below_hz=band_hz, margin=PAIR_MARGIN)}
    out = []
    for j in np.flatnonzero(ref.modes.frequency_hz < band_hz):
        p = got.get(int(j))
        ok = p is not None and p.mac >= min_mac
        out.append(ModePair(ref.modes.labels[j], float(ref.modes.frequency_hz[j]), p.freq_a if ok else None,
                            p.mac if ok else None, p.i if ok else None, int(j), None if p is None else p.freq_a,
                            None if p is None else p.mac))
    return out
