"""The report's headline and summary (validation.summary, validation.report), built from the
studies' typed data: the page leads with the headline study's table, then the gate's verdict,
the contents (a link per study) and a condensed summary. Synthetic study data with hand-picked
numbers; the expected cells are typed by hand."""

from __future__ import annotations

import re

from validation.checks import at_most, load_thresholds
from validation.report import headline_rows, report_html, results_json
from validation.studies.attribution import Attribution, AttributionData, AttributionRow
from validation.studies.headline import HeadlineData, HeadlineRow, figures
from validation.study import Result
from validation.summary import headline, summary

BENDING = "carriage body bending 1"


def _row(variant, f, N):
    """A headline row: f = (paper, enriched, full) [Hz], N = {model: (N at 178, at 250)}."""
    bend = dict(zip(("paper", "enriched", "full"), f))
    return HeadlineRow(variant, {"paper": 7, "enriched": 9, "full": 103}, bend,
                       {k: bend[k] / bend["full"] - 1 for k in ("paper", "enriched")}, (178.0, 250.0), N,
                       {k: tuple(a / b - 1 for a, b in zip(N[k], N["full"])) for k in ("paper", "enriched")})


def _attribution(vehicle, paper, full, cls, largest, order):
    row = AttributionRow(BENDING, {"paper": paper, "full": full}, {}, (), full - paper, 0.0, cls, largest, (), True,
                         order)
    return Attribution(vehicle, "spring", (row,), ())


def _results():
    head = Result("headline", "The answer", data=HeadlineData((
        _row("without ABBs", (8.0, 8.0, 8.0), {"paper": (0.5, 1.0), "enriched": (0.5, 1.25), "full": (0.5, 1.25)}),
        _row("ABBs–spring", (15.0, 10.01, 10.0), {"paper": (0.3, 0.6), "enriched": (0.404, 0.6), "full": (0.4, 0.6)}),
    ), "ore-b176-low"))
    head.figures = figures(head.data)
    att = Result("attribution", "Attribution", data=AttributionData((
        _attribution("without ABBs", 8.0, 8.0, "agree (|Δ| ≤ 0.01 %)", "Jc", 1.2),
        _attribution("ABBs–spring", 15.0, 10.0, "truncation", "truncation 1→20", 1.05))))
    enr = Result("enriched-cases", "Enriched", data=object(), findings=["Enriched basis: fine."])
    modes = Result("modes", "Modes", data=object(), findings=["Paper reproduced."])
    modes.checks = [at_most("a check", 0.1, 1.0)]
    extra = Result("fig3", "Fig. 3", data=object(), findings=["A per-figure detail that stays in its section."])
    return [head, modes, extra, att, enr]


def test_headline_table_is_the_headline_studys_rows_with_their_errors():
    h = headline(_results())
    t = {r["variant"]: r for r in h["table"]}
    assert list(t) == ["without ABBs", "ABBs–spring"] and h["track"] == "ore-b176-low"
    s = t["ABBs–spring"]
    assert s["body_bending_hz"] == {"paper": 15.0, "enriched": 10.01, "full": 10.0}
    assert abs(s["body_bending_error"]["paper"] - 0.5) < 1e-12 and abs(s["body_bending_error"]["enriched"] - 0.001) < 1e-12
    cols, rows = headline_rows(h["table"])
    assert cols[1:4] == ["body bending 1 [Hz], paper's model", "body bending 1 [Hz], enriched basis",
                         "body bending 1 [Hz], full model"]
    spring = next(r for r in rows if r[0] == "ABBs–spring")
    assert spring[1:4] == ["15.000 (+50.00 %)", "10.010 (+0.10 %)", "10.000"]
    assert spring[4:7] == ["0.300 (-25.00 %)", "0.404 (+1.00 %)", "0.400"]


def test_summary_is_condensed_and_names_the_cause():
    lines = summary(_results(), load_thresholds())
    assert len(lines) <= 6
    assert lines[0].startswith("Body bending 1, paper's model against the full model: +0.00 % (without ABBs), "
                               "+50.0 % (ABBs–spring); the enriched basis within 0.10 %")
    assert "truncation (truncation 1→20) for ABBs–spring" in lines[0] and "order 1.05 in N" in lines[0]
    assert "-25.0 % to +0.00 % (worst -25.0 %, ABBs–spring, 178 km/h)" in lines[1]
    assert "A per-figure detail that stays in its section." not in lines
    assert "Paper reproduced." in lines and "Enriched basis: fine." in lines


def test_report_leads_with_the_answer_then_gate_contents_and_summary():
    results = _results()
    doc = results_json(results, meta={}, headline=headline(results), headline_figure="figures/headline.png")
    text = report_html(results, doc, summary(results, load_thresholds()))
    order = [text.index(s) for s in ("id='answer'", "15.000 (+50.00 %)", "Headline: body bending 1",
                                     "id='gate'", "id='contents'", "id='findings'", "id='modes'")]
    assert order == sorted(order)
    toc = text[text.index("id='contents'"):text.index("id='findings'")]
    # the headline study is the answer, not a section of its own
    assert re.findall(r"href='#([^']+)'", toc) == ["findings", "studies"] + [r.name for r in results[1:]] + ["all-checks"]
    assert "CI gate: PASSED" in text[order[3] - 200:order[4]]


def test_without_the_headline_study_the_answer_says_so():
    results = [Result("modes", "Modes", data=object())]
    h = headline(results)
    assert h == {}
    text = report_html(results, results_json(results, meta={}, headline=h), summary(results, load_thresholds()))
    assert "The headline table comes from the headline study, not run here." in text


def test_headline_cells_give_the_estimate_beside_the_actual_error():
    """With the reduced models' own estimates in the row, each cell reads
    "value (actual %; estimated %)"; without them (the rows above) the cell is unchanged."""
    table = [{"variant": "ABBs–spring", "speeds_kmh": [178.0],
              "body_bending_hz": {"paper": 14.096, "enriched": 10.31, "full": 10.303},
              "body_bending_error": {"paper": 0.3681, "enriched": 0.0007},
              "body_bending_estimate": {"paper": 0.3682, "enriched": 0.0009},
              "comfort_index": {"paper": [0.3], "enriched": [0.4], "full": [0.4]},
              "comfort_error": {"paper": [-0.25], "enriched": [0.001]},
              "comfort_estimate": {"paper": [0.2503], "enriched": [0.0013]}}]
    _, rows = headline_rows(table)
    assert rows[0][1:4] == ["14.096 (+36.81 %; estimated 36.82 %)", "10.310 (+0.07 %; estimated 0.09 %)", "10.303"]
    assert rows[0][4:7] == ["0.300 (-25.00 %; estimated 25.03 %)", "0.400 (+0.10 %; estimated 0.13 %)", "0.400"]
