"""Vehicle files: a carriage described in TOML (read with the standard library's tomllib).

Every quantity is SI with its unit in the schema (docs/vehicle_file.md, and the template that
:func:`template` writes); values a datasheet gives per bogie or per wheelset are named so
(``vertical_stiffness_per_bogie``), and converted here to the per-spring values the model uses
(docs/model.md §1.5). :func:`load_vehicle` refuses, before any work, an unknown key (naming the
nearest valid one), a missing key, a wrong type, a non-finite or out-of-range value and an
inconsistent geometry, always naming the file, the key, the value and what is allowed.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

from .beam import free_free_roots
from .limits import (Knob, NumericRangeError, fastening_limits, format_range, mesh_inverse_mass,
                     numeric_range, plain, range_mesh, refusal, vehicle_numbers)
from .parameters import Bars, Carriage, Fastening, Variant, Vehicle
from .validate import number, read_text

VEHICLES = Path(__file__).resolve().parents[1] / "vehicles"
"""The shipped vehicle files; ``paper.toml`` is the default everywhere."""
PAPER_FILE = VEHICLES / "paper.toml"


@dataclass(frozen=True)
class Key:
    """One key of a section: its unit, what it means, how it maps onto the parameters."""

    unit: str
    text: str
    target: str | None = None  # Carriage/Bars/Fastening field; None: handled by the loader
    factor: float = 1.0  # file value × factor = parameter (0.5: per bogie → per spring)
    required: bool = True
    kind: str = "positive"  # positive | non-negative | ratio | ratio-inf | bool | text | choice
    choices: tuple[str, ...] = ()


SCHEMA: dict[str, dict[str, Key]] = {
    "": {
        "name": Key("", "a short name of the vehicle", kind="text"),
        "description": Key("", "what it is", kind="text", required=False),
        "source": Key("", "where the values come from", kind="text", required=False),
        "illustrative": Key("", "true: made-up values that only illustrate the format", kind="bool",
                            required=False),
    },
    "body": {
        "mass": Key("kg", "body mass", "mc"),
        "length": Key("m", "body length", "lc"),
        "bending_stiffness": Key("N m²", "EI of the body (or give first_bending_frequency)", "EcIc",
                                 required=False),
        "first_bending_frequency": Key("Hz", "the free-free body's first bending frequency, instead of EI",
                                       required=False),
        "pitch_inertia": Key("kg m²", "about the centre of mass; absent: the uniform beam's m l²/12", "Jc",
                             required=False),
        "damping_ratio": Key("-", "structural damping ratio on the first bending mode (or give "
                             "tabulated_first_mode.modal_damping)", "zeta", required=False, kind="ratio"),
        "shear_stiffness": Key("N", "κGA: a shear-deformable (Timoshenko) body; absent: Euler–Bernoulli",
                               "shear_stiffness", required=False),
        "rotary_inertia": Key("kg m", "ρI, the sections' mass moment of inertia per length (with "
                              "shear_stiffness)", "rotary_inertia", required=False),
    },
    "body.tabulated_first_mode": {
        "modal_mass": Key("kg", "tabulated modal mass of bending 1 (the normalisation of docs/model.md §2.2)", "mmc"),
        "modal_stiffness": Key("N/m", "tabulated modal stiffness of bending 1", "kmc"),
        "modal_damping": Key("N s/m", "tabulated modal damping of bending 1", "cmc", required=False),
        "deliberate": Key("", "true: keep the tabulated values even where they differ from the beam's "
                          "own by more than 1 %", "table_deliberate", required=False, kind="bool"),
    },
    "bogies": {
        "mass": Key("kg", "one bogie", "mb"),
        "pitch_inertia": Key("kg m²", "one bogie", "Jb"),
        "wheelbase": Key("m", "axle distance within a bogie (2ab)", "ab", factor=0.5),
        "front_position": Key("m", "front bogie pivot (secondary suspension), from the body's rear end", "lc1"),
        "rear_position": Key("m", "rear bogie pivot, from the body's rear end", "lc2"),
    },
    "secondary": {
        "vertical_stiffness_per_bogie": Key("N/m", "both sides of one bogie together", "kzc", factor=0.5),
        "vertical_damping_per_bogie": Key("N s/m", "both sides of one bogie together", "czc", factor=0.5),
    },
    "traction_rods": {
        "stiffness_per_bogie": Key("N/m", "longitudinal, both rods of one bogie", "kxc", factor=0.5),
        "damping_per_bogie": Key("N s/m", "longitudinal, both rods of one bogie", "cxc", factor=0.5),
        "body_point_below_axis": Key("m", "rod end on the body, below its neutral axis", "hc", kind="non-negative"),
        "bogie_point_above_centre": Key("m", "rod end on the bogie, above its centre of mass", "hb",
                                        kind="non-negative"),
    },
    "primary": {
        "vertical_stiffness_per_wheelset": Key("N/m", "both sides of one wheelset together", "kzb", factor=0.5),
        "vertical_damping_per_wheelset": Key("N s/m", "both sides of one wheelset together", "czb", factor=0.5),
    },
    "bars": {
        "youngs_modulus": Key("Pa", "of the bar material", "E"),
        "diameter": Key("m", "solid circular section", "d"),
        "density": Key("kg/m³", "of the material (or give line_density)", required=False),
        "line_density": Key("kg/m", "mass per length of one bar, instead of density", "rho", required=False),
        "length": Key("m", "supports symmetric about the body centre (or give both supports)", required=False),
        "front_support": Key("m", "front support, from the body's rear end", "l1", required=False),
        "rear_support": Key("m", "rear support, from the body's rear end", "l2", required=False),
        "depth_below_body_axis": Key("m", "the bars' axis below the body's neutral axis", "h"),
        "damping_ratio": Key("-", "structural damping ratio on the bar's first bending mode (or give "
                             "tabulated_first_mode.modal_damping)", "zeta", required=False, kind="ratio"),
        "shear_stiffness": Key("N", "κGA of one bar (Timoshenko bars); absent: Euler–Bernoulli",
                               "shear_stiffness", required=False),
        "rotary_inertia": Key("kg m", "ρI of one bar (with shear_stiffness)", "rotary_inertia", required=False),
    },
    "bars.tabulated_first_mode": {
        "modal_mass": Key("kg", "one bar, bending 1", "mm"),
        "modal_stiffness": Key("N/m", "one bar, bending 1", "km"),
        "modal_damping": Key("N s/m", "one bar, bending 1", "cm", required=False),
        "deliberate": Key("", "true: keep them even where they differ from the beam's own by > 1 %",
                          "table_deliberate", required=False, kind="bool"),
    },
    "fastening": {
        "vertical_stiffness": Key("N/m", "each end of one bar (kz; rotational kz b²/3 with b = 1.3 d)", "kz"),
        "longitudinal_ratio": Key("-", "K = kx/k against the bar's axial stiffness; \"inf\": rigid", "K",
                                  kind="ratio-inf"),
    },
    "modelling": {
        "variant": Key("", "none | spring | abb (default: abb with bars, none without)", required=False,
                       kind="choice", choices=tuple(v.value for v in Variant)),
        "modal_values": Key("", "table | integrated (default: table where tabulated values are given)",
                            required=False, kind="choice", choices=("table", "integrated")),
        "pitch_inertia": Key("", "table: the given pitch_inertia; uniform: m l²/12 (default table)",
                             required=False, kind="choice", choices=("table", "uniform")),
    },
}
OPTIONAL_SECTIONS = ("traction_rods", "bars", "body.tabulated_first_mode", "bars.tabulated_first_mode",
                     "fastening", "modelling")


class VehicleFileError(ValueError):
    """A vehicle file that cannot be used; the message names the file, the key and the value."""


def _where(section: str, key: str) -> str:
    return f"[{section}] {key}" if section else key


def _suggest(word: str, options) -> str:
    near = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean {near[0]!r}?)" if near else ""


def _value(path, section: str, key: str, spec: Key, raw):
    name = f"{path}: {_where(section, key)}"
    if spec.kind == "text":
        if not isinstance(raw, str):
            raise VehicleFileError(f"{name} = {raw!r} must be a text string")
        return raw
    if spec.kind == "bool":
        if not isinstance(raw, bool):
            raise VehicleFileError(f"{name} = {raw!r} must be true or false")
        return raw
    if spec.kind == "choice":
        if raw not in spec.choices:
            raise VehicleFileError(f"{name} = {raw!r} must be one of {', '.join(spec.choices)}")
        return raw
    if spec.kind == "ratio-inf" and isinstance(raw, str) and raw.strip().lower() in ("inf", "infinity"):
        return math.inf
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise VehicleFileError(f"{name} = {raw!r} must be a number [{spec.unit}]")
    try:
        if spec.kind == "non-negative":
            return number(name, raw, spec.unit, low_inclusive=True)
        if spec.kind == "ratio":
            return number(name, raw, spec.unit, low=0.0, high=1.0)
        if spec.kind == "ratio-inf":
            return number(name, raw, "", high=math.inf, high_inclusive=True)
        return number(name, raw, spec.unit)
    except ValueError as e:
        raise VehicleFileError(str(e)) from None


def _sections(path, data: dict) -> dict[str, dict]:
    """{section: {key: checked value}} of the file; unknown, missing and ill-typed keys refused."""
    out: dict[str, dict] = {"": {}}
    tables = {"": {k: v for k, v in data.items() if not isinstance(v, dict)}}
    for top, val in data.items():
        if isinstance(val, dict):
            tables[top] = {k: v for k, v in val.items() if not isinstance(v, dict)}
            for sub, subval in val.items():
                if isinstance(subval, dict):
                    tables[f"{top}.{sub}"] = subval
    for section, entries in tables.items():
        if section not in SCHEMA:
            raise VehicleFileError(f"{path}: unknown section [{section}]{_suggest(section, SCHEMA)}; "
                                   f"sections: {', '.join(s for s in SCHEMA if s)}")
        keys = SCHEMA[section]
        checked = {}
        for key, raw in entries.items():
            if key not in keys:
                raise VehicleFileError(f"{path}: unknown key {_where(section, key)}{_suggest(key, keys)}; "
                                       f"keys of [{section or 'top level'}]: {', '.join(keys)}")
            checked[key] = _value(path, section, key, keys[key], raw)
        out[section] = checked
    for section, keys in SCHEMA.items():
        if section not in out and section in OPTIONAL_SECTIONS:
            continue
        given = out.get(section, {})
        if section and section not in out:
            raise VehicleFileError(f"{path}: missing section [{section}]")
        for key, spec in keys.items():
            if spec.required and key not in given:
                raise VehicleFileError(f"{path}: missing key {_where(section, key)} [{spec.unit}]: {spec.text}")
    return out


def _fields(section: dict, schema: dict[str, Key]) -> dict:
    return {schema[k].target: v * schema[k].factor if schema[k].factor != 1.0 else v
            for k, v in section.items() if schema[k].target is not None}


def vehicle_from_data(data: dict, path="<vehicle>") -> tuple[Vehicle, dict]:
    """(Vehicle, metadata {"name", "description", "source", "illustrative"}) of parsed TOML."""
    s = _sections(path, data)
    body, tab = s["body"], s.get("body.tabulated_first_mode")
    c_kw = _fields(body, SCHEMA["body"])
    if ("bending_stiffness" in body) == ("first_bending_frequency" in body):
        raise VehicleFileError(f"{path}: [body] give exactly one of bending_stiffness [N m²] and "
                               "first_bending_frequency [Hz]")
    if "first_bending_frequency" in body:  # p1 = (β1/L)² √(EI/ρ)
        rho, L = body["mass"] / body["length"], body["length"]
        p1 = 2 * math.pi * body["first_bending_frequency"]
        c_kw["EcIc"] = float(rho * (p1 * L**2 / free_free_roots(1)[0] ** 2) ** 2)  # a float: messages print it
    c_kw.setdefault("Jc", None)
    c_kw.update(mmc=None, kmc=None, cmc=None)
    if tab is not None:
        c_kw.update(_fields(tab, SCHEMA["body.tabulated_first_mode"]))
    c_kw.setdefault("zeta", None)
    if (c_kw.get("cmc") is None) == (c_kw["zeta"] is None):
        raise VehicleFileError(f"{path}: [body] give exactly one of damping_ratio and "
                               "[body.tabulated_first_mode] modal_damping")
    for sec in ("bogies", "secondary", "primary"):
        c_kw.update(_fields(s[sec], SCHEMA[sec]))
    if "traction_rods" in s:
        c_kw.update(_fields(s["traction_rods"], SCHEMA["traction_rods"]))
    else:
        c_kw.update(kxc=0.0, cxc=0.0, hc=0.0, hb=0.0)
    _check_geometry(path, s)
    try:
        carriage = Carriage(**c_kw)
    except ValueError as e:
        raise VehicleFileError(f"{path}: {e}") from None
    bars = _bars(path, s, carriage) if "bars" in s else None
    if bars is None and ("fastening" in s or "bars.tabulated_first_mode" in s):
        raise VehicleFileError(f"{path}: [fastening] and [bars.tabulated_first_mode] need a [bars] section")
    if bars is not None and "fastening" not in s:
        raise VehicleFileError(f"{path}: missing section [fastening] (the vehicle has bars)")
    fastening = Fastening(**_fields(s["fastening"], SCHEMA["fastening"])) if bars is not None else Fastening()
    m = s.get("modelling", {})
    variant = m.get("variant", "abb" if bars is not None else "none")
    tabulated = tab is not None and (bars is None or "bars.tabulated_first_mode" in s)
    modal_values = m.get("modal_values", "table" if tabulated else "integrated")
    try:
        vehicle = Vehicle(variant=variant, carriage=carriage, bars=bars, fastening=fastening,
                          modal_values=modal_values, jc=m.get("pitch_inertia", "table"))
    except NumericRangeError as e:  # named again by the file's key, in the file's units
        raise VehicleFileError(f"{path}: {_range_refusal(s, e)}") from None
    except ValueError as e:
        raise VehicleFileError(f"{path}: {e}") from None
    meta = {k: s[""].get(k) for k in ("name", "description", "source")}
    meta["illustrative"] = bool(s[""].get("illustrative", False))
    return vehicle, meta


def _check_geometry(path, s) -> None:
    body, bog = s["body"], s["bogies"]
    lc, front, rear, half = body["length"], bog["front_position"], bog["rear_position"], 0.5 * bog["wheelbase"]
    if not 0 < rear < front < lc:
        raise VehicleFileError(f"{path}: [bogies] rear_position = {rear!r} m and front_position = {front!r} m "
                               f"must lie on the body in that order: 0 < rear < front < [body] length = {lc!r} m")
    if not (rear - half > 0 and front + half < lc and 2 * half < front - rear):
        raise VehicleFileError(f"{path}: [bogies] wheelbase = {2 * half!r} m must fit under the body: every axle "
                               f"between 0 and {lc!r} m and the bogies apart (wheelbase < {front - rear!r} m)")
    if "bars" not in s:
        return
    b = s["bars"]
    if "length" in b and ("front_support" in b or "rear_support" in b):
        raise VehicleFileError(f"{path}: [bars] give length (supports symmetric about the body centre) or both "
                               "front_support and rear_support, not both")
    if "length" in b:
        l2, l1 = 0.5 * lc - 0.5 * b["length"], 0.5 * lc + 0.5 * b["length"]
        what = f"length = {b['length']!r} m (supports at {l2:.4g} and {l1:.4g} m)"
    elif "front_support" in b and "rear_support" in b:
        l2, l1 = b["rear_support"], b["front_support"]
        what = f"rear_support = {l2!r} m, front_support = {l1!r} m"
    else:
        raise VehicleFileError(f"{path}: [bars] needs length [m] or both front_support and rear_support [m]")
    if not rear < l2 < l1 < front:
        raise VehicleFileError(f"{path}: [bars] {what}: the supports must lie between the secondary suspensions, "
                               f"[bogies] rear_position = {rear!r} m < rear support < front support < "
                               f"front_position = {front!r} m (a support may not coincide with a suspension)")


def _range_refusal(s: dict, e: NumericRangeError) -> str:
    """The message of a value outside its numerical range (carriage/limits.py), naming the file's
    key and giving the range in the file's units."""
    if e.field in ("kz", "K"):  # the fastening: a bound of its own (carriage.limits.check_fastening)
        key = "vertical_stiffness" if e.field == "kz" else "longitudinal_ratio"
        unit = " N/m" if e.field == "kz" else ""
        tail = ' or "inf"' if e.field == "K" else ""
        return (f"[fastening] {key} = {plain(e.value)}{unit} must be in (0, {e.range[1]:.2g}]{unit}{tail} for this "
                f"vehicle: {e.reason}")
    knobs = _file_knobs(s, e.numbers)
    return str(refusal(e.numbers, e.resolution, knobs.get))


def _file_knobs(s: dict, p: dict) -> dict[str, Knob]:
    """{field of carriage.limits.vehicle_numbers: the Knob of the file key that sets it}: the key's
    value and unit as written, and what changing it does to the numbers (a uniform body's pitch
    inertia follows its mass and length, a bending frequency gives EI, a density the line
    density, a bar length both supports)."""
    body, bars, lc = s["body"], s.get("bars", {}), p["lc"]
    uniform_jc = "pitch_inertia" not in body or s.get("modelling", {}).get("pitch_inertia") == "uniform"
    beta2 = float(free_free_roots(1)[0]) ** 2
    p1 = 2 * math.pi * body.get("first_bending_frequency", 0.0) / beta2

    def body_shape(q, mc, length):  # what mass and length set besides themselves (and a uniform Jc)
        q = {**q, "mc": mc, "lc": length}
        if "first_bending_frequency" in body:
            q["EcIc"] = mc / length * (p1 * length**2) ** 2
        if "length" in bars:
            q.update(bar_l1=0.5 * length + 0.5 * bars["length"], bar_l2=0.5 * length - 0.5 * bars["length"])
        return q

    def bar_d(q, d):
        return {**q, "bar_d": d, **({"bar_rho": bars["density"] * math.pi * d * d / 4.0} if "density" in bars else {})}

    out = {"mc": Knob("[body] mass", "kg", body["mass"], lambda q, x: body_shape(q, x, q["lc"])),
           "lc": Knob("[body] length", "m", body["length"], lambda q, x: body_shape(q, q["mc"], x))}
    if "first_bending_frequency" in body:
        out["EcIc"] = Knob("[body] first_bending_frequency", "Hz", body["first_bending_frequency"],
                           lambda q, x: {**q, "EcIc": q["mc"] / q["lc"] * (2 * math.pi * x * q["lc"] ** 2 / beta2) ** 2})
    if "length" in bars:
        out["bar_l1"] = out["bar_l2"] = Knob(
            "[bars] length", "m", bars["length"],
            lambda q, x: {**q, "bar_l1": 0.5 * q["lc"] + 0.5 * x, "bar_l2": 0.5 * q["lc"] - 0.5 * x}, (0.0, lc), True)
    if "density" in bars:
        out["bar_rho"] = Knob("[bars] density", "kg/m³", bars["density"],
                              lambda q, x: {**q, "bar_rho": x * math.pi * q["bar_d"] ** 2 / 4.0})
        out["bar_d"] = Knob("[bars] diameter", "m", bars["diameter"], bar_d)
    if not uniform_jc:
        out["Jc"] = Knob("[body] pitch_inertia", "kg m²", body["pitch_inertia"], lambda q, x: {**q, "Jc": x})
    for section, entries in s.items():
        for key, value in entries.items():
            spec = SCHEMA[section][key]
            field = spec.target if section.split(".")[0] != "bars" else f"bar_{spec.target}"
            if spec.target is None or field in out or spec.kind not in ("positive", "non-negative", "ratio"):
                continue
            if section == "body" and key == "pitch_inertia":  # above, where it is used
                continue
            domain = (0.0, lc) if field in ("lc1", "lc2", "bar_l1", "bar_l2") else (0.0, 1.0) if spec.kind == "ratio" \
                else (0.0, math.inf)
            out[field] = Knob(f"[{section}] {key}", spec.unit, value,
                              lambda q, x, f=field, k=spec.factor: {**q, f: x * k}, domain,
                              domain[1] == lc, spec.kind == "non-negative")
    return out


def _bars(path, s, carriage: Carriage) -> Bars:
    b, tab = s["bars"], s.get("bars.tabulated_first_mode")
    kw = _fields(b, SCHEMA["bars"])
    if ("density" in b) == ("line_density" in b):
        raise VehicleFileError(f"{path}: [bars] give exactly one of density [kg/m³] and line_density [kg/m]")
    if "density" in b:
        kw["rho"] = b["density"] * math.pi * b["diameter"] ** 2 / 4.0
    if "length" in b:
        kw.update(l1=0.5 * carriage.lc + 0.5 * b["length"], l2=0.5 * carriage.lc - 0.5 * b["length"])
    kw.update(mm=None, km=None, cm=None, table_length=None)
    if tab is not None:
        kw.update(_fields(tab, SCHEMA["bars.tabulated_first_mode"]))  # at this length
    kw.setdefault("zeta", None)
    if (kw.get("cm") is None) == (kw["zeta"] is None):
        raise VehicleFileError(f"{path}: [bars] give exactly one of damping_ratio and "
                               "[bars.tabulated_first_mode] modal_damping")
    try:
        return Bars(**kw)
    except ValueError as e:
        raise VehicleFileError(f"{path}: {e}") from None


def vehicle_text(path) -> str:
    """The text of a vehicle file: UTF-8 (a byte-order mark dropped), or UTF-16/UTF-32 with their
    mark (carriage.validate.read_text); VehicleFileError naming the file otherwise."""
    try:
        return read_text(path, f"vehicle file {str(path)!r}")
    except ValueError as e:
        raise VehicleFileError(str(e)) from None


def load_vehicle(path) -> tuple[Vehicle, dict]:
    """(Vehicle, metadata) of a vehicle file; VehicleFileError (a ValueError) for any problem."""
    path = Path(path)
    text = vehicle_text(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise VehicleFileError(f"{path}: not valid TOML: {e}") from None
    except ValueError as e:  # an integer of more than 4300 digits (Python's int-from-text limit)
        raise VehicleFileError(f"{path}: a number cannot be read: {e}") from None
    return vehicle_from_data(data, path)


def key_ranges(path) -> dict[str, tuple[float, str]]:
    """{"[section] key": (value, its numerical range as text)} of every numeric key of a vehicle
    file, each with the other keys at their values (docs/vehicle_file.md, carriage/limits.py)."""
    vehicle = load_vehicle(path)[0]
    s = _sections(path, tomllib.loads(vehicle_text(path)))
    p = vehicle_numbers(vehicle)
    out = {}
    for field, k in _file_knobs(s, p).items():
        if k.name in out or field in ("kz", "K"):
            continue
        rng = numeric_range(p, k.apply, k.value, domain=k.domain, linear=k.linear)
        unit = "" if k.unit == "-" else k.unit
        open_high = rng is not None and not k.linear and k.domain[1] == 1.0 and rng[1] == 1.0
        out[k.name] = (k.value, format_range(*rng, unit, zero_allowed=k.zero_allowed, high_open=open_high)
                       if rng else "none")
    if vehicle.bars is not None:
        lim = fastening_limits(vehicle, mesh_inverse_mass(vehicle, *range_mesh(p)))
        out["[fastening] vertical_stiffness"] = (vehicle.fastening.kz, f"(0, {lim['kz']:.2g}] N/m")
        out["[fastening] longitudinal_ratio"] = (vehicle.fastening.K, f'(0, {lim["K"]:.2g}] or "inf"')
    return dict(sorted(out.items(), key=lambda kv: _schema_position(kv[0])))


def _schema_position(name: str) -> tuple[int, int]:
    section, key = name[1:].split("] ")
    return list(SCHEMA).index(section), list(SCHEMA[section]).index(key)


def paper_file_vehicle() -> Vehicle:
    """The vehicle of vehicles/paper.toml (equal to :func:`carriage.parameters.paper_vehicle`)."""
    return load_vehicle(PAPER_FILE)[0]


def template() -> str:
    """The paper's vehicle file, a template to start from (vehicles/paper.toml as shipped)."""
    return PAPER_FILE.read_text(encoding="utf-8")


def with_variant(vehicle: Vehicle, variant) -> Vehicle:
    """The same vehicle modelled as another variant (bars needed for spring and abb)."""
    return replace(vehicle, variant=Variant(variant))
