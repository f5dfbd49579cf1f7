"""The report's headline (validation.summary, validation.report): the table joins the studies'
numbers per variant with errors against the full model, the page leads with it, then the
gate's verdict, the contents (a link per study) and a condensed summary. Synthetic study
results with hand-picked numbers; the expected cells are typed by hand."""

from __future__ import annotations

import re

from validation.checks import at_most
from validation.report import headline_rows, report_html, results_json
from validation.study import Result
from validation.summary import headline_and_summary, headline_figure


def _results():
    att = Result("attribution", "Attribution")
    att.data["bending"] = [
        {"variant": "without ABBs", "paper_hz": 8.0, "full_hz": 8.0, "truncation_order": 1.2},
        {"variant": "ABBs–spring", "paper_hz": 15.0, "full_hz": 10.0, "truncation_order": 1.05},
    ]
    att.data["ABBs–spring"] = {"vehicle": "ABBs–spring", "rows": [
        {"label": "carriage body bending 1", "class": "truncation", "largest": "truncation 1→20"}]}
    ride = Result("ride", "Ride")
    ride.data["comfort_difference"] = [
        {"variant": "without ABBs", "speeds_kmh": [178.0, 250.0], "paper": [0.5, 1.0], "full": [0.5, 1.25]},
        {"variant": "ABBs–spring", "speeds_kmh": [178.0, 250.0], "paper": [0.3, 0.6], "full": [0.4, 0.6]},
        {"variant": "ABB kz=1e+07 K=∞ l=5.28", "speeds_kmh": [178.0, 250.0], "paper": [0.2, 0.4], "full": [0.25, 0.5]},
    ]
    enr = Result("enriched-cases", "Enriched")
    enr.data["headline"] = [{"variant": "ABBs–spring", "dof": 9, "body_bending_hz": 10.01,
                             "speeds_kmh": [178.0, 250.0], "comfort_index": [0.404, 0.6]}]
    enr.findings = ["Enriched basis: fine."]
    modes = Result("modes", "Modes", findings=["Paper reproduced."])
    modes.checks = [at_most("a check", 0.1, 1.0)]
    extra = Result("fig3", "Fig. 3", findings=["A per-figure detail that stays in its section."])
    return [modes, extra, att, ride, enr]


def test_headline_table_joins_the_studies_with_errors_against_the_full_model():
    headline, _ = headline_and_summary(_results())
    t = {r["variant"]: r for r in headline["table"]}
    assert list(t) == ["without ABBs", "ABBs–spring", "ABB kz=1e+07 K=∞ l=5.28"]  # attribution's order, then ride's
    s = t["ABBs–spring"]
    assert s["body_bending_hz"] == {"paper": 15.0, "enriched": 10.01, "full": 10.0}
    assert abs(s["body_bending_error"]["paper"] - 0.5) < 1e-12 and abs(s["body_bending_error"]["enriched"] - 0.001) < 1e-12
    assert [round(e, 12) for e in s["comfort_error"]["paper"]] == [-0.25, 0.0]
    assert [round(e, 12) for e in s["comfort_error"]["enriched"]] == [0.01, 0.0]
    k = t["ABB kz=1e+07 K=∞ l=5.28"]  # no attribution and no enriched numbers for it: absent, not invented
    assert k["body_bending_hz"] == {"paper": None, "enriched": None, "full": None}
    assert k["comfort_error"]["enriched"] is None
    cols, rows = headline_rows(headline["table"])
    assert cols[1:4] == ["body bending 1 [Hz], paper's model", "body bending 1 [Hz], enriched basis",
                         "body bending 1 [Hz], full model"]
    spring = next(r for r in rows if r[0] == "ABBs–spring")
    assert spring[1:4] == ["15.000 (+50.00 %)", "10.010 (+0.10 %)", "10.000"]
    assert spring[4:7] == ["0.300 (-25.00 %)", "0.404 (+1.00 %)", "0.400"]


def test_summary_is_condensed_and_names_the_cause():
    _, lines = headline_and_summary(_results())
    assert len(lines) <= 6
    assert lines[0].startswith("Body bending 1, paper's model against the full model: +0.00 % (without ABBs), "
                               "+50.0 % (ABBs–spring); the enriched basis within 0.10 %")
    assert "truncation (truncation 1→20) for ABBs–spring" in lines[0] and "order 1.05 in N" in lines[0]
    assert "-25.0 % to +0.00 % (worst -25.0 %, ABBs–spring, 178 km/h)" in lines[1]
    assert "A per-figure detail that stays in its section." not in lines
    assert "Paper reproduced." in lines and "Enriched basis: fine." in lines


def test_report_leads_with_the_answer_then_gate_contents_and_summary():
    results = _results()
    headline, lines = headline_and_summary(results)
    doc = results_json(results, meta={}, headline=headline, headline_figure="figures/headline.png")
    png = headline_figure(headline)
    assert png.startswith(b"\x89PNG")
    text = report_html(results, doc, lines, png)
    order = [text.index(s) for s in ("id='answer'", "15.000 (+50.00 %)", "Headline: body bending 1",
                                     "id='gate'", "id='contents'", "id='findings'", "id='modes'")]
    assert order == sorted(order)
    toc = text[text.index("id='contents'"):text.index("id='findings'")]
    assert re.findall(r"href='#([^']+)'", toc) == ["findings", "studies"] + [r.name for r in results] + ["all-checks"]
    assert "CI gate: PASSED" in text[order[3] - 200:order[4]]


def test_without_the_studies_the_answer_says_so():
    results = [Result("modes", "Modes")]
    headline, lines = headline_and_summary(results)
    assert "table" not in headline and headline_figure(headline) is None
    text = report_html(results, results_json(results, meta={}, headline=headline), lines)
    assert "needs the attribution, ride and enriched-cases studies" in text
