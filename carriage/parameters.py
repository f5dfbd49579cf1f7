"""The vehicle's parameters: one typed, validated place shared by both models.

Values are the paper's Tables 1–2 (SI units). Geometry: xc is measured from the body's rear
end, bogie 1 is the front one (above xc = lc1), the bar coordinate is x = xc − l2.
Quantities the paper prints per bogie or per vehicle (2kzc, 4kzb, …) are stored per spring
unit as the paper's equations use them (kzc is one side of one bogie's secondary stage).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Literal

from .beam import FreeFreeModes
from .limits import check_vehicle
from .timoshenko import TimoshenkoModes
from .validate import non_negative, number, positive


class Variant(str, Enum):
    """The paper's three vehicle variants."""

    NONE = "none"  # without anti-bending bars
    SPRING = "spring"  # ABBs–spring model: the bars as an axial spring 2k, no bar mass
    ABB = "abb"  # new ABB model: the bars as a flexible beam on elastic fastenings

    @property
    def has_bar_dofs(self) -> bool:
        return self is Variant.ABB


ModalValues = Literal["table", "integrated"]

UNITS = {
    "mc": "kg", "Jc": "kg m²", "EcIc": "N m²", "lc": "m", "lc1": "m", "lc2": "m", "mb": "kg", "Jb": "kg m²",
    "ab": "m", "hc": "m", "hb": "m", "kzc": "N/m", "czc": "N s/m", "kxc": "N/m", "cxc": "N s/m", "kzb": "N/m",
    "czb": "N s/m", "mmc": "kg", "kmc": "N/m", "cmc": "N s/m",
    "E": "Pa", "d": "m", "rho": "kg/m", "l1": "m", "l2": "m", "h": "m", "mm": "kg", "km": "N/m", "cm": "N s/m",
    "shear_stiffness": "N", "rotary_inertia": "kg m",
}
"""The unit of every numeric parameter of :class:`Carriage` and :class:`Bars` (SI)."""


TABLE_TOLERANCE = 0.01
"""Tabulated modal values more than this far (relative) from the beam's own integrated values
are refused unless declared deliberate: they would override the beam without a word (a changed
EI would leave the bending frequency where the table puts it)."""


def _section(obj, part: str) -> None:
    """The shear-deformable section of a beam: κGA and ρI positive where given, and ρI only
    with κGA (the Rayleigh beam, rotary inertia without shear, is not a model here)."""
    _optional_positive(obj, ("shear_stiffness", "rotary_inertia"))
    if obj.rotary_inertia is not None and obj.shear_stiffness is None:
        key = "[body]" if part == "body" else "[bars]"
        raise ValueError(f"{key} rotary_inertia = {obj.rotary_inertia!r} kg m needs {key} shear_stiffness κGA [N] "
                         "as well: the section's rotary inertia belongs to the Timoshenko beam")


def _optional_positive(obj, names):
    for name in names:
        if getattr(obj, name) is not None:
            positive(name, getattr(obj, name), UNITS[name])


def _ratio(name: str, value):
    if value is not None:
        number(name, value, low=0.0, high=1.0)


@dataclass(frozen=True)
class Carriage:
    """Carriage body, bogies and suspensions (the paper's Table 1 by default). SI units.

    Springs are stored per spring unit as the equations use them (docs/model.md §1.5): kzc is
    one of the two secondary springs of a bogie, kzb one of the two primary springs of a
    wheelset. kxc = cxc = 0: no traction rods. Jc None: the uniform beam's mc lc²/12.
    Structural damping: the tabulated modal damping cmc (η = cmc/kmc) or the ratio ``zeta`` on
    the first free-free bending mode.
    """

    mc: float = 34_000.0  # body mass [kg]
    Jc: float | None = 1_963_840.0  # body pitch inertia [kg m²] (= mc·7.6², 0.55 % below mc lc²/12)
    EcIc: float = 3.158e9  # body bending stiffness [N m²]
    lc: float = 26.4  # body length [m]
    lc1: float = 22.7  # front secondary suspension, from the rear end [m]
    lc2: float = 3.7  # rear secondary suspension [m]
    mb: float = 3_200.0  # bogie mass [kg]
    Jb: float = 2_048.0  # bogie pitch inertia [kg m²]
    ab: float = 1.28  # half bogie wheelbase [m] (2ab = 2.56 m)
    hc: float = 1.3  # traction-rod point below the body's neutral axis [m]
    hb: float = 0.2  # traction-rod point above the bogie's centre of mass [m]
    kzc: float = 0.6e6  # secondary vertical, one of two per bogie [N/m] (2kzc = 1.2 MN/m)
    czc: float = 17.14e3  # [N s/m] (2czc = 34.28 kN s/m)
    kxc: float = 2.0e6  # traction rod, one of two per bogie [N/m] (2kxc = 4 MN/m); 0: none
    cxc: float = 25.0e3  # [N s/m] (2cxc = 50 kN s/m)
    kzb: float = 1.1e6  # primary vertical, one of two per wheelset [N/m] (2kzb = 2.2 MN/m)
    czb: float = 13.0525e3  # [N s/m] (2czb = 26.105 kN s/m)
    # body's first bending mode as tabulated (used with modal_values="table"); None: not given
    mmc: float | None = 35_224.0  # modal mass [kg]
    kmc: float | None = 88.998e6  # modal stiffness [N/m]
    cmc: float | None = 53.117e3  # modal damping [N s/m] (ratio 0.015)
    zeta: float | None = None  # structural damping ratio on bending 1, when cmc is not given
    table_deliberate: bool = False  # tabulated values kept even where they differ from the beam's
    # shear-deformable (Timoshenko) body; both None: the Euler–Bernoulli beam
    shear_stiffness: float | None = None  # κGA [N]
    rotary_inertia: float | None = None  # ρI, the section's mass moment of inertia per length [kg m]

    def __post_init__(self):
        _section(self, "body")
        for name in ("mc", "EcIc", "lc", "lc1", "lc2", "mb", "Jb", "ab", "kzc", "czc", "kzb", "czb"):
            positive(name, getattr(self, name), UNITS[name])
        for name in ("hc", "hb", "kxc", "cxc"):
            non_negative(name, getattr(self, name), UNITS[name])
        _optional_positive(self, ("Jc", "mmc", "kmc", "cmc"))
        _ratio("zeta", self.zeta)
        if (self.mmc is None) != (self.kmc is None):
            raise ValueError(f"tabulated body modal values need both mmc and kmc, not mmc = {self.mmc!r}, "
                             f"kmc = {self.kmc!r}")
        if (self.cmc is None) == (self.zeta is None) or (self.cmc is not None and self.kmc is None):
            raise ValueError(f"body structural damping: give exactly one of the tabulated modal damping cmc "
                             f"(with kmc) or the ratio zeta, not cmc = {self.cmc!r}, zeta = {self.zeta!r}")
        if not self.lc2 < self.lc1 < self.lc:
            raise ValueError(
                f"secondary suspensions lc2 = {self.lc2!r} m, lc1 = {self.lc1!r} m must satisfy "
                f"0 < lc2 < lc1 < lc = {self.lc!r} m"
            )
        if not (self.lc2 - self.ab > 0 and self.lc1 + self.ab < self.lc and 2 * self.ab < self.lc1 - self.lc2):
            raise ValueError(
                f"bogie wheelbase 2ab = {2 * self.ab!r} m must fit under the body: axles between 0 and "
                f"lc = {self.lc!r} m (lc2 − ab > 0, lc1 + ab < lc) and the bogies apart "
                f"(2ab < lc1 − lc2 = {self.lc1 - self.lc2!r} m)"
            )

    @property
    def has_traction_rods(self) -> bool:
        return self.kxc > 0 or self.cxc > 0

    @property
    def rho_c(self) -> float:
        """Body line density [kg/m]."""
        return self.mc / self.lc

    @property
    def ac(self) -> float:
        """Half the vehicle wheelbase (lc1 − lc2)/2 [m]."""
        return 0.5 * (self.lc1 - self.lc2)

    @property
    def Jc_uniform(self) -> float:
        """Pitch inertia of the uniform beam, mc lc²/12 + ρI lc [kg m²] (the sections' rotary
        inertia turns with the body in rigid pitch; docs/model.md §2.11)."""
        return self.mc * self.lc**2 / 12.0 + (self.rotary_inertia or 0.0) * self.lc

    @property
    def shear_parameter(self) -> float:
        """s = EcIc / (κGA lc²) (0: no shear flexibility, the Euler–Bernoulli body)."""
        return 0.0 if self.shear_stiffness is None else self.EcIc / (self.shear_stiffness * self.lc**2)

    @property
    def rotary_parameter(self) -> float:
        """r² = ρI / (ρ lc²), the section's radius of gyration over the length, squared."""
        return 0.0 if self.rotary_inertia is None else self.rotary_inertia / (self.rho_c * self.lc**2)

    @property
    def axle_offsets(self) -> tuple[float, float, float, float]:
        """Axles' longitudinal positions ahead of the vehicle centre [m], axle 1 leading."""
        a, b = self.ac, self.ab
        return (a + b, a - b, -(a - b), -(a + b))

    @property
    def centre(self) -> float:
        """Vehicle centre, midway between the secondary suspensions, as xc [m]."""
        return 0.5 * (self.lc1 + self.lc2)


@dataclass(frozen=True)
class Bars:
    """One anti-bending bar (paper's Table 2) and its supports. SI units.

    The two bars move together; models use one beam of twice the mass and bending stiffness.
    """

    E: float = 210e9  # Young's modulus [Pa]
    d: float = 0.17  # diameter [m]
    rho: float = 178.18  # line density of one bar [kg/m]
    l1: float = 15.84  # front support, from the body's rear end [m]
    l2: float = 10.56  # rear support [m]
    length: float | None = None  # bar length l [m]; None: l1 − l2 (the paper: 5.28 m)
    h: float = 1.2  # depth of the bar axis below the body's neutral axis [m]
    # one bar's first bending mode as tabulated (for the paper's l = 5.28 m); None: not given
    mm: float | None = 975.0  # modal mass [kg]
    km: float | None = 30.33e6  # modal stiffness [N/m]
    cm: float | None = 860.0  # modal damping [N s/m] (ratio 0.0025; docs/model.md §1.9)
    zeta: float | None = None  # structural damping ratio on bending 1, when cm is not given
    table_length: float | None = None  # bar length [m] the tabulated mm, km hold for (None: l)
    table_deliberate: bool = False
    shear_stiffness: float | None = None  # κGA of one bar [N]; None (with rotary_inertia): Euler–Bernoulli
    rotary_inertia: float | None = None  # ρI of one bar [kg m]

    def __post_init__(self):
        _section(self, "bar")
        for name in ("E", "d", "rho", "l1", "l2", "h"):
            positive(name, getattr(self, name), UNITS[name])
        _optional_positive(self, ("mm", "km", "cm"))
        _ratio("bar zeta", self.zeta)
        if self.length is not None:
            positive("bar length l", self.length, "m")
        if (self.mm is None) != (self.km is None):
            raise ValueError(f"tabulated bar modal values need both mm and km, not mm = {self.mm!r}, km = {self.km!r}")
        if (self.cm is None) == (self.zeta is None) or (self.cm is not None and self.km is None):
            raise ValueError(f"bar structural damping: give exactly one of the tabulated modal damping cm (with "
                             f"km) or the ratio zeta, not cm = {self.cm!r}, zeta = {self.zeta!r}")
        if not self.l1 > self.l2:
            raise ValueError(f"bar supports l1 = {self.l1!r} m, l2 = {self.l2!r} m must satisfy l1 > l2")
        if not math.isclose(self.l, self.l1 - self.l2, rel_tol=1e-9):
            raise ValueError(
                f"bar length l = {self.l!r} m must span its supports: l1 − l2 = {self.l1 - self.l2!r} m"
            )

    @property
    def l(self) -> float:
        """Bar length [m]."""
        return self.l1 - self.l2 if self.length is None else float(self.length)

    @property
    def m(self) -> float:
        """Mass of one bar [kg]."""
        return self.rho * self.l

    @property
    def J(self) -> float:
        """Pitch inertia of one bar about its centre, m l²/12 + ρI l [kg m²] (not in the paper;
        the sections' rotary inertia turns with the bar in rigid pitch, as for the body)."""
        return self.m * self.l**2 / 12.0 + (self.rotary_inertia or 0.0) * self.l

    @property
    def shear_parameter(self) -> float:
        """s = EI / (κGA l²) of one bar (0: Euler–Bernoulli)."""
        return 0.0 if self.shear_stiffness is None else self.EI / (self.shear_stiffness * self.l**2)

    @property
    def rotary_parameter(self) -> float:
        """r² = ρI / (ρ l²) of one bar."""
        return 0.0 if self.rotary_inertia is None else self.rotary_inertia / (self.rho * self.l**2)

    @property
    def I(self) -> float:
        """Second moment of area of one bar, π d⁴/64 [m⁴]."""
        return math.pi * self.d**4 / 64.0

    @property
    def EI(self) -> float:
        """Bending stiffness of one bar [N m²]."""
        return self.E * self.I

    @property
    def k(self) -> float:
        """Axial stiffness of one bar, π d² E/(4 l) [N/m]."""
        return math.pi * self.d**2 * self.E / (4.0 * self.l)

    @property
    def EA(self) -> float:
        """Axial rigidity of one bar [N]."""
        return math.pi * self.d**2 * self.E / 4.0


@dataclass(frozen=True)
class Fastening:
    """Fastening of a bar end to its support.

    kz: vertical stiffness [N/m]; K = kx/k, the longitudinal stiffness relative to the bar's
    axial stiffness (math.inf: rigid); rotational kθ = kz b²/3 with b = 1.3 d.
    """

    kz: float = 1e9
    K: float = math.inf

    def __post_init__(self):
        positive("fastening vertical stiffness kz", self.kz, "N/m")
        number("fastening stiffness ratio K = kx/k", self.K, high=math.inf, high_inclusive=True)


@dataclass(frozen=True)
class Vehicle:
    """The whole vehicle: variant, carriage, bars, fastening, and the modelling choices.

    bars: None for a vehicle without anti-bending bars (variant "none" only).
    modal_values: "table" uses the tabulated first bending modes (mmc, kmc; mm, km at the bar
    length they were tabulated for), "integrated" computes every modal mass and stiffness from
    the mode shapes. jc: "table" uses the given Jc, "uniform" mc lc²/12 (the uniform beam that the
    full model is; also used when no Jc is given).
    """

    variant: Variant = Variant.ABB
    carriage: Carriage = field(default_factory=Carriage)
    bars: Bars | None = field(default_factory=Bars)
    fastening: Fastening = field(default_factory=Fastening)
    modal_values: ModalValues = "table"
    jc: Literal["table", "uniform"] = "table"

    def __post_init__(self):
        object.__setattr__(self, "variant", Variant(self.variant))
        if self.modal_values not in ("table", "integrated"):
            raise ValueError(f"modal_values = {self.modal_values!r} must be 'table' or 'integrated'")
        if self.jc not in ("table", "uniform"):
            raise ValueError(f"jc = {self.jc!r} must be 'table' or 'uniform'")
        c, b = self.carriage, self.bars
        if b is None and self.variant is not Variant.NONE:
            raise ValueError(f"variant = {self.variant.value!r} needs bars, and this vehicle has none: "
                             "use variant 'none'")
        if b is not None:
            if not (c.lc2 < b.l2 and b.l1 < c.lc1):
                raise ValueError(
                    f"bar supports l2 = {b.l2!r} m, l1 = {b.l1!r} m must lie on the body between the "
                    f"secondary suspensions: lc2 = {c.lc2!r} m < l2 < l1 < lc1 = {c.lc1!r} m"
                )
        if self.modal_values == "table":
            self._check_table_given()
        # every number within what the models resolve (carriage/limits.py), before the table's
        # agreement computes the beams' modes (a Timoshenko beam's from κGA, ρI: hostile values
        # such as 1e-300 would fail there with a singular matrix instead of being refused)
        check_vehicle(self)
        if self.modal_values == "table":
            self._check_table()

    def _check_table_given(self):
        c = self.carriage
        if c.mmc is None:
            raise ValueError("modal_values = 'table' needs the body's tabulated modal mass and stiffness "
                             "(mmc, kmc): use modal_values = 'integrated'")
        if self.variant.has_bar_dofs:
            b = self.bars
            at = b.l if b.table_length is None else b.table_length
            if b.mm is None or not math.isclose(b.l, at, rel_tol=1e-9):
                raise ValueError(
                    f"modal_values = 'table' holds only for the bar length the bar's modal values were "
                    f"tabulated for ({at:g} m), not l = {b.l!r} m: use modal_values = 'integrated'"
                )

    def _check_table(self):
        c = self.carriage
        modes = self.body_modes(1)
        _table_agrees("body", (c.mmc, c.kmc), (modes.modal_mass(c.rho_c)[0], modes.modal_stiffness(c.EcIc)[0]),
                      c.table_deliberate, c.shear_stiffness is not None)
        if self.variant.has_bar_dofs:
            b = self.bars
            modes = self.bar_modes(1)
            _table_agrees("bar", (b.mm, b.km), (modes.modal_mass(b.rho)[0], modes.modal_stiffness(b.EI)[0]),
                          b.table_deliberate, b.shear_stiffness is not None)

    # --- derived values -------------------------------------------------------------
    @property
    def geometry(self) -> dict[str, float]:
        """Named lengths [m] of :class:`carriage.linear.LinearModel`: "lc", "lc1", "lc2" and, with
        bars (either bar variant), "l", "l1", "l2"."""
        c, b = self.carriage, self.bars
        g = {"lc": c.lc, "lc1": c.lc1, "lc2": c.lc2}
        if self.variant is not Variant.NONE:
            g.update(l=b.l, l1=b.l1, l2=b.l2)
        return g

    @property
    def Jc(self) -> float:
        """Body pitch inertia used [kg m²]."""
        c = self.carriage
        return c.Jc if self.jc == "table" and c.Jc is not None else c.Jc_uniform

    @property
    def ke(self) -> float:
        """Longitudinal stiffness of one bar with its two end fastenings in series [N/m]."""
        if self.variant is Variant.NONE:
            return 0.0
        k = self.bars.k
        if self.variant is Variant.SPRING:
            return k
        K = self.fastening.K
        return k if math.isinf(K) else k * K / (2.0 + K)

    @property
    def kz(self) -> float:
        """Fastening vertical stiffness [N/m] (0 without bar coordinates)."""
        return self.fastening.kz if self.variant is Variant.ABB else 0.0

    @property
    def b(self) -> float:
        """Half fastening width, 1.3 d [m]."""
        return 1.3 * self.bars.d

    @property
    def ktheta(self) -> float:
        """Fastening rotational stiffness kz b²/3 [N m/rad]."""
        return self.kz * self.b**2 / 3.0

    @property
    def kx(self) -> float:
        """Fastening longitudinal stiffness K·k [N/m] (inf for K = ∞)."""
        return self.fastening.K * self.bars.k

    def body_modes(self, n: int) -> FreeFreeModes | TimoshenkoModes:
        """The body's first n free–free bending modes: Timoshenko where it has shear_stiffness."""
        c = self.carriage
        if c.shear_stiffness is None:
            return FreeFreeModes(c.lc, n)
        return TimoshenkoModes(c.lc, n, c.shear_parameter, c.rotary_parameter)

    def body_bending_hz(self, n: int, euler_bernoulli: bool = False):
        """The free–free body's first n bending frequencies [Hz], (n,) (``euler_bernoulli``: of the
        same body without shear flexibility and rotary inertia)."""
        c = self.carriage
        v = self.euler_bernoulli() if euler_bernoulli else self
        return v.body_modes(n).frequencies(c.rho_c, c.EcIc) / (2 * math.pi)

    def bar_modes(self, n: int) -> FreeFreeModes | TimoshenkoModes:
        """One bar's (and the pair's: s, r² are the same) first n free–free bending modes."""
        b = self.bars
        if b.shear_stiffness is None:
            return FreeFreeModes(b.l, n)
        return TimoshenkoModes(b.l, n, b.shear_parameter, b.rotary_parameter)

    @property
    def body_eta(self) -> float:
        """Kelvin–Voigt factor η [s] of the body: c_n = η k_n (cmc/kmc, or 2ζ/p1 of bending 1)."""
        c = self.carriage
        return _eta(c.cmc, c.kmc, c.zeta, self._body_mass_stiffness)

    @property
    def bar_eta(self) -> float:
        """Kelvin–Voigt factor η [s] of the bars (cm/km, or 2ζ/p1 of the bar's bending 1)."""
        b = self.bars
        return _eta(b.cm, b.km, b.zeta, self._bar_mass_stiffness)

    def _body_mass_stiffness(self, n: int):
        c = self.carriage
        modes = self.body_modes(n)
        mass, stiff = modes.modal_mass(c.rho_c), modes.modal_stiffness(c.EcIc)
        if self.modal_values == "table":
            mass[0], stiff[0] = c.mmc, c.kmc
        return mass, stiff

    def _bar_mass_stiffness(self, n: int):
        b = self.bars
        modes = self.bar_modes(n)
        mass, stiff = modes.modal_mass(b.rho), modes.modal_stiffness(b.EI)
        if self.modal_values == "table" and self.variant.has_bar_dofs:
            mass[0], stiff[0] = b.mm, b.km
        return mass, stiff

    def body_modal(self, n: int):
        """(mass [kg], stiffness [N/m], damping [N s/m]) of the body's first n bending modes.

        Damping is Kelvin–Voigt: c_n = η k_n (:attr:`body_eta`), so the stated ratio holds on
        mode 1 and grows as p_n on higher modes.
        """
        mass, stiff = self._body_mass_stiffness(n)
        return mass, stiff, self.body_eta * stiff

    def bar_modal(self, n: int):
        """(mass, stiffness, damping) of ONE bar's first n bending modes, as body_modal."""
        mass, stiff = self._bar_mass_stiffness(n)
        return mass, stiff, self.bar_eta * stiff

    # --- convenience constructors ----------------------------------------------------
    def with_bar_length(self, l: float) -> "Vehicle":
        """Bars of length l, supports symmetric about the body centre (docs/model.md §7.2)."""
        positive("bar length l", l, "m")
        if self.bars is None:
            raise ValueError("bar length: this vehicle has no bars")
        mid = 0.5 * self.carriage.lc
        if not l < self.carriage.lc:
            raise ValueError(f"bar length l = {l!r} m must be shorter than the body, lc = {self.carriage.lc!r} m")
        if not mid + 0.5 * l > mid - 0.5 * l:
            raise ValueError(f"bar length l = {l!r} m is too short: its two supports would coincide")
        b = self.bars
        at = b.l if b.table_length is None else b.table_length  # the tabulated values stay where they hold
        return replace(self, bars=replace(b, l1=mid + 0.5 * l, l2=mid - 0.5 * l, length=None, table_length=at))

    def with_bar_diameter(self, d: float) -> "Vehicle":
        """Bars of solid section of diameter d [m]: line density ∝ d² (so the mass follows), EI, k
        and the fastening width b = 1.3 d from d; the tabulated bar values no longer hold."""
        positive("bar diameter d", d, "m")
        if self.bars is None:
            raise ValueError("bar diameter: this vehicle has no bars")
        b = self.bars
        zeta = b.zeta if b.cm is None else None
        if zeta is None:  # keep the bars' damping ratio on bending 1 (of the bar's own beam)
            modes = self.bar_modes(1)
            m, k = modes.modal_mass(b.rho)[0], modes.modal_stiffness(b.EI)[0]
            zeta = 0.5 * self.bar_eta * math.sqrt(k / m)
        r = d / b.d  # a solid section: κGA ∝ d², ρI ∝ d⁴
        bars = replace(b, d=d, rho=b.rho * r**2, mm=None, km=None, cm=None, zeta=zeta, table_length=None,
                       shear_stiffness=None if b.shear_stiffness is None else b.shear_stiffness * r**2,
                       rotary_inertia=None if b.rotary_inertia is None else b.rotary_inertia * r**4)
        return replace(self, bars=bars, modal_values="integrated")

    def with_fastening(self, kz: float | None = None, K: float | None = None) -> "Vehicle":
        f = self.fastening
        return replace(self, fastening=Fastening(f.kz if kz is None else kz, f.K if K is None else K))

    @property
    def has_shear(self) -> bool:
        """True when the body or the bars are shear-deformable (Timoshenko) beams."""
        return self.carriage.shear_stiffness is not None or (self.bars is not None and
                                                               self.bars.shear_stiffness is not None)

    def euler_bernoulli(self) -> "Vehicle":
        """The same vehicle with Euler–Bernoulli beams: no shear flexibility, no rotary inertia."""
        if not self.has_shear:
            return self
        bars = None if self.bars is None else replace(self.bars, shear_stiffness=None, rotary_inertia=None)
        return replace(self, carriage=replace(self.carriage, shear_stiffness=None, rotary_inertia=None), bars=bars)

    def like_for_like(self) -> "Vehicle":
        """The choices that a uniform-beam full model makes: integrated modal values, Jc = mc lc²/12."""
        return replace(self, modal_values="integrated", jc="uniform")


def _eta(c_table, k_table, zeta, mass_stiffness) -> float:
    """η = c/k of the tabulated first mode, or 2ζ/p1 with p1 of the first mode's mass and stiffness."""
    if c_table is not None:
        return c_table / k_table
    m, k = mass_stiffness(1)
    return 2.0 * zeta / math.sqrt(k[0] / m[0])


def _table_agrees(part: str, table, beam, deliberate: bool, shear: bool = False) -> None:
    if deliberate:
        return
    why = (f" (the Timoshenko beam of the {part}'s shear_stiffness: a table of the Euler–Bernoulli beam does "
           "not hold for it)") if shear else ""
    for name, t, b in zip(("modal mass", "modal stiffness"), table, beam):
        if abs(t / b - 1.0) > TABLE_TOLERANCE:
            raise ValueError(
                f"the {part}'s tabulated {name} {t:.6g} differs from the beam's own {b:.6g}{why} by "
                f"{100 * (t / b - 1):+.2f} % (> {100 * TABLE_TOLERANCE:g} %): use modal_values = 'integrated', "
                "or declare the tabulated values deliberate"
            )


def paper_vehicle(variant: Variant | str = Variant.ABB, **fastening) -> Vehicle:
    """The paper's vehicle with table values and Jc as printed."""
    v = Vehicle(variant=Variant(variant))
    return v.with_fastening(**fastening) if fastening else v
