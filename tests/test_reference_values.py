"""The numbers the project states, recomputed (tests/reference_values.toml), and the README's
Python snippet run as written.

Each entry of the reference file is checked twice: its value against the code that makes it
(to the precision it is printed with), and its printed text against every file that states
it, so that neither the code nor the documents can drift from the record alone.
"""

from __future__ import annotations

import math
import re
import tomllib
from functools import lru_cache
from pathlib import Path

import pytest

import models
import reduced
from carriage.modes import undamped_modes
from carriage.parameters import paper_vehicle

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = tomllib.loads((Path(__file__).with_name("reference_values.toml")).read_text(encoding="utf-8"))


def _vehicle(variant):
    return paper_vehicle(variant, **({"kz": 1e9, "K": math.inf} if variant == "abb" else {}))


@lru_cache(maxsize=None)
def _freq(kind: str, variant: str, label: str = "carriage body bending 1", a=None, b=None, ea=None) -> float:
    v = _vehicle(variant)
    if kind == "paper":
        m = reduced.build(v)
    elif kind == "reduced":
        m = reduced.build(v.like_for_like(), a, b)
    else:
        kw = {} if ea is None else {"body_axial_stiffness": ea}
        m = models.build_linear(v.like_for_like(), a, b, **kw)
    md = undamped_modes(m, below_hz=60.0)
    return float(md.frequency_hz[md.find(label)])


def _truncation_pct(n):
    return 100 * (_freq("reduced", "spring", a=n, b=n) / _freq("full", "spring") - 1)


COMPUTE = {
    **{f"bending_{var}_paper": (lambda var=var: _freq("paper", var)) for var in ("none", "spring", "abb")},
    **{f"bending_{var}_reduced80": (lambda var=var: _freq("reduced", var, a=80, b=80))
       for var in ("none", "spring", "abb")},
    **{f"bending_{var}_full": (lambda var=var: _freq("full", var)) for var in ("none", "spring", "abb")},
    "bending_spring_full_EA_1e11": lambda: _freq("full", "spring", ea=1e11),
    "bending_spring_full_EA_1e10": lambda: _freq("full", "spring", ea=1e10),
    "bending_spring_full_mesh_96_32": lambda: _freq("full", "spring", a=96, b=32),
    "bending_abb_full_default_mesh": lambda: _freq("full", "abb"),
    "pitch_abb_full": lambda: _freq("full", "abb", "carriage body pitch"),
    "pitch_abb_reduced_30_10": lambda: _freq("reduced", "abb", "carriage body pitch", 30, 10),
    "bending2_abb_full": lambda: _freq("full", "abb", "carriage body bending 2"),
    "bending2_abb_reduced_30_10": lambda: _freq("reduced", "abb", "carriage body bending 2", 30, 10),
    "truncation_spring_N10_pct": lambda: _truncation_pct(10),
    "truncation_spring_N30_pct": lambda: _truncation_pct(30),
    "truncation_spring_N60_pct": lambda: _truncation_pct(60),
    "enriched_dof_spring": lambda: reduced.build(paper_vehicle("spring"), basis="enriched").n,
    "enriched_dof_abb": lambda: reduced.build(paper_vehicle("abb"), basis="enriched").n,
}


def test_every_entry_has_a_computation_and_its_fields():
    assert set(COMPUTE) == set(REFERENCE)
    for name, e in REFERENCE.items():
        assert {"value", "tol", "unit", "printed", "stated_in", "source", "changed"} <= set(e), name
        assert re.match(r"\d{4}-\d{2}-\d{2}: ", e["changed"]), name


@pytest.mark.parametrize("name", sorted(REFERENCE))
def test_reference_value_is_what_the_code_gives(name):
    e = REFERENCE[name]
    got = COMPUTE[name]()
    # tol: half a unit of the printed last digit (0 for counts): the record is what is printed
    assert abs(got - e["value"]) <= e["tol"], f"{name}: computed {got!r}, recorded {e['value']} ± {e['tol']}"


@pytest.mark.parametrize("name", sorted(REFERENCE))
def test_reference_value_is_what_the_documents_print(name):
    e = REFERENCE[name]
    for doc in e["stated_in"]:
        assert e["printed"] in (ROOT / doc).read_text(encoding="utf-8"), f"{doc} no longer prints {e['printed']!r}"


def test_readme_headline_table_matches_the_record():
    """Rows of the README's "What it finds" table: paper's model, 80 modes, full model."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    rows = {"without ABBs": "none", "ABBs–spring model": "spring", "new ABB model, kz = 1 GN/m, K = ∞": "abb"}
    for label, var in rows.items():
        line = next(ln for ln in text.splitlines() if ln.startswith(f"| {label} |"))
        printed = [float(x) for x in re.findall(r"(\d+\.\d+) Hz", line)]
        recorded = [REFERENCE[f"bending_{var}_{k}"]["value"] for k in ("paper", "reduced80", "full")]
        assert printed == recorded, (label, printed, recorded)


def test_readme_snippet_runs():
    """The README's Python example, executed as a user would paste it."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)  # noqa: S102 - the project's own text
    # the snippet's last model is the full one: its bending frequency is the README's
    assert abs(namespace["f"] - REFERENCE["bending_abb_full"]["value"]) <= REFERENCE["bending_abb_full"]["tol"]
    assert namespace["N"].shape == (2,) and namespace["H"].response.shape == (600, 1)
