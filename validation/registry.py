"""Models by name: the one place a model of a vehicle is built from what a user or a study asks for.

A :class:`ModelSpec` names a model and the modelling choices it is built with, explicitly:

- ``modal-N``: the paper's basis, rigid modes and N free-free bending modes per beam;
- ``enriched``: free-free modes plus static corrections (reduced.enriched);
- ``fe``: Hermite finite elements, every mode kept (the truncation-free reduced reference);
- ``full``: the full flexible multibody model (Exudyn);
- ``paper``: ``modal-1`` with the vehicle's own choices — the paper-faithful model.

A name ending in ``-eb`` (``full-eb``, ``fe-eb``, ``modal-20-eb``, ``paper-eb``) is the same model
with Euler–Bernoulli beams: the vehicle's shear stiffness and rotary inertia left out (the same
model as without the suffix where the vehicle gives none), so that a model with and without
shear flexibility can be compared like any two models.

Every other name is built *like-for-like*: integrated modal values and Jc = mc lc²/12, the
choices the uniform-beam full model makes, so that what remains between two like-for-like
models is truncation or discretisation, never a modelling choice. The fields ``modal_values``
and ``jc`` hold the choice (None: the vehicle's own); the full model has no other.

:class:`ModelCache` builds each (spec, vehicle) once.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

from carriage.limits import MAX_MODES
from carriage.linear import LinearModel
from carriage.parameters import Vehicle

KINDS = ("modal", "enriched", "fe", "full")
OPTIONS = {"modal": ("bar_modes",), "enriched": ("body_modes", "bar_modes", "corrections"),
           "fe": ("max_element", "body_modes", "bar_modes"),
           "full": ("body_elements", "bar_elements", "body_axial_stiffness")}
NAMES = "paper, modal-N (1 <= N <= %d), enriched, fe, full, each also with -eb (Euler–Bernoulli beams)" % MAX_MODES
BEAMS = (None, "euler-bernoulli")
EB_SUFFIX = "-eb"


@dataclass(frozen=True)
class ModelSpec:
    """A model: its ``kind`` (:data:`KINDS`), ``modes`` (modal: bending modes per beam), the
    modelling choices ``modal_values`` ("table" | "integrated") and ``jc`` ("table" |
    "uniform"), None for the vehicle's own, and ``options`` ((name, value) pairs of
    :data:`OPTIONS`: another number of bar modes than body modes, the enriched basis's sizes, the
    FE element size [m] and kept modes, the full model's element counts and body axial stiffness
    [N])."""

    kind: str
    modes: int | None = None
    modal_values: str | None = "integrated"
    jc: str | None = "uniform"
    options: tuple[tuple[str, float], ...] = ()
    beam: str | None = None  # None: the vehicle's beams; "euler-bernoulli": no shear, no rotary inertia

    def __post_init__(self):
        if self.beam not in BEAMS:
            raise ValueError(f"beam = {self.beam!r} must be None (the vehicle's own) or 'euler-bernoulli'")
        if self.kind not in KINDS:
            raise ValueError(f"model kind {self.kind!r} must be one of {', '.join(KINDS)}")
        if (self.kind == "modal") != (self.modes is not None):
            raise ValueError(f"model {self.kind!r}: modes = {self.modes!r} is given for (and only for) the modal basis")
        if self.modes is not None and not (isinstance(self.modes, int) and 1 <= self.modes <= MAX_MODES):
            raise ValueError(f"modal-N: N = {self.modes!r} must be an integer in [1, {MAX_MODES}]")
        if self.modal_values not in (None, "table", "integrated") or self.jc not in (None, "table", "uniform"):
            raise ValueError(f"model choices modal_values = {self.modal_values!r}, jc = {self.jc!r}: "
                             "modal_values table | integrated, jc table | uniform, or None (the vehicle's own)")
        if self.kind == "full" and not self.like_for_like:
            raise ValueError("the full model is a uniform beam: its choices are like-for-like (integrated modal "
                             "values, Jc = mc lc²/12), never the vehicle's own")
        for key, _ in self.options:
            if key not in OPTIONS[self.kind]:
                raise ValueError(f"option {key!r} does not apply to the {self.kind} model "
                                 f"(its options: {', '.join(OPTIONS[self.kind]) or 'none'})")

    @property
    def like_for_like(self) -> bool:
        return self.modal_values == "integrated" and self.jc == "uniform"

    @property
    def name(self) -> str:
        """"paper", "modal-20", "enriched", "fe", "full" ("-eb" appended for Euler–Bernoulli beams);
        a spec with other choices or options says them ("modal-1 (jc uniform)", "full (body_elements
        96, bar_elements 32)")."""
        eb = EB_SUFFIX if self.beam else ""
        if replace(self, beam=None) == PAPER:
            return "paper" + eb
        base = (f"modal-{self.modes}" if self.kind == "modal" else self.kind) + eb
        extra = [] if self.like_for_like else [f"{k} {'own' if v is None else v}" for k, v in
                                               (("modal_values", self.modal_values), ("jc", self.jc))]
        extra += [f"{k} {v:g}" for k, v in self.options]
        return f"{base} ({', '.join(extra)})" if extra else base

    def with_options(self, **options) -> "ModelSpec":
        return replace(self, options=tuple(sorted({**dict(self.options), **options}.items())))

    def vehicle(self, vehicle: Vehicle) -> Vehicle:
        """``vehicle`` with this spec's modelling choices applied."""
        v = vehicle.euler_bernoulli() if self.beam else vehicle
        return replace(v, modal_values=self.modal_values or v.modal_values, jc=self.jc or v.jc)

    def euler_bernoulli(self) -> "ModelSpec":
        """The same model with Euler–Bernoulli beams."""
        return replace(self, beam="euler-bernoulli")


PAPER = ModelSpec("modal", 1, modal_values=None, jc=None)
ENRICHED = ModelSpec("enriched")
FE = ModelSpec("fe")
FULL = ModelSpec("full")


def modal(n: int) -> ModelSpec:
    """The like-for-like modal basis with n bending modes per beam."""
    return ModelSpec("modal", n)


def parse(text: str) -> ModelSpec:
    """A model by its name (:data:`NAMES`); ValueError listing the names otherwise. ``modal-01``
    is ``modal-1`` (names are compared after parsing)."""
    name = text.strip() if isinstance(text, str) else text
    if isinstance(name, str) and name.endswith(EB_SUFFIX) and name != EB_SUFFIX:
        try:
            base = parse(name[: -len(EB_SUFFIX)])
        except ValueError:
            base = None
        if base is None or base.beam:
            raise ValueError(f"model {text!r} is not a model; models: {NAMES}")
        return base.euler_bernoulli()
    if name == "paper":
        return PAPER
    if name in ("enriched", "fe", "full"):
        return ModelSpec(name)
    m = re.fullmatch(r"modal-(\d{1,6})", name) if isinstance(name, str) else None
    if m and 1 <= int(m.group(1)) <= MAX_MODES:
        return modal(int(m.group(1)))
    raise ValueError(f"model {text!r} is not a model; models: {NAMES}")


def parse_list(text, option: str = "--models", extra: tuple[str, ...] = ()) -> tuple[str, ...]:
    """Canonical names of a comma-separated list (or a sequence) of models, in order; ValueError
    for an unknown name or a model named twice (``modal-01,modal-1`` is one model twice).
    ``extra``: names a caller accepts besides the models (e.g. the sweep's "full-time")."""
    names = [m.strip() for m in (text.split(",") if isinstance(text, str) else text)]
    if not names or any(not m for m in names):
        raise ValueError(f"{option} = {text!r} must be a comma-separated list of models: {NAMES}")
    out = []
    for m in names:
        canonical = m if m in extra else parse(m).name
        if canonical in out:
            raise ValueError(f"{option} = {text!r} names the model {canonical!r} twice")
        out.append(canonical)
    return tuple(out)


def build(spec: ModelSpec, vehicle: Vehicle) -> LinearModel:
    """The LinearModel of ``spec`` for ``vehicle`` (its choices applied: :meth:`ModelSpec.vehicle`)."""
    v = spec.vehicle(vehicle)
    opts = dict(spec.options)
    if spec.kind == "full":
        import models

        return models.build_linear(v, **opts)
    import reduced

    body, bars = opts.pop("body_modes", spec.modes), opts.pop("bar_modes", spec.modes)
    return reduced.build(v, body, bars, basis=spec.kind, **opts)


class ModelCache:
    """The models of one computation, each (spec, vehicle) built once; call it as
    ``cache(spec, vehicle)``. A cache pickles empty: each process builds its own (a model
    itself pickles, so a caller may ship built ones explicitly)."""

    def __init__(self):
        self._built: dict[tuple[ModelSpec, Vehicle], LinearModel] = {}

    def __call__(self, spec: ModelSpec, vehicle: Vehicle) -> LinearModel:
        key = (spec, spec.vehicle(vehicle))
        if key not in self._built:
            self._built[key] = build(spec, vehicle)
        return self._built[key]

    def __reduce__(self):
        return (ModelCache, ())

    def __len__(self) -> int:
        return len(self._built)
