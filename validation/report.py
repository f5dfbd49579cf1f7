"""results.json and the self-contained report.html (figures embedded as base64 PNG)."""

from __future__ import annotations

import base64
import html
from typing import Iterable

from .study import Result, as_json

SCHEMA_VERSION = 2


def results_json(results: Iterable[Result], *, meta: dict, headline: dict, headline_figure: str | None = None) -> dict:
    results = list(results)
    checks = [dict(c.as_dict(), study=r.name) for r in results for c in r.checks]
    return as_json({
        "schema_version": SCHEMA_VERSION,
        **meta,
        "passed": all(c["passed"] for c in checks) and not any(r.error for r in results),
        "checks": checks,
        "headline": headline,
        "headline_figure": headline_figure,
        "missing": sorted({m for r in results for m in r.missing}),
        "studies": [
            {"name": r.name, "title": r.title, "seconds": r.seconds, "error": r.error,
             "findings": r.findings, "missing": r.missing,
             "figures": [f"figures/{f.name}.png" for f in r.figures],
             "tables": [t.as_dict() for t in r.tables], "data": as_json(r.data)}
            for r in results
        ],
    })


CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;margin:1.5em auto;max-width:1250px;
color:#222;line-height:1.4;padding:0 1em}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:2em}h3{font-size:1em}
table{border-collapse:collapse;margin:.6em 0;font-size:.85em}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}
th{background:#eee}td:first-child,th:first-child{text-align:left}
.fail{background:#fdd}.pass{background:#dfd}.missing{color:#a00}.note{font-size:.85em;color:#555}
img{max-width:100%;border:1px solid #ddd;margin:.4em 0}figure{margin:1em 0}figcaption{font-size:.85em;color:#444}
.summary{background:#f6f8fa;border:1px solid #ddd;padding:.6em 1em}
table.headline td{white-space:nowrap}table.headline th{text-align:center}
"""


def _cell(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return html.escape(f"{v:.6g}")
    return html.escape(str(v))


def html_table(title, columns, rows, note="", row_class=None) -> str:
    out = [f"<h3>{html.escape(title)}</h3>" if title else "", "<table><tr>"]
    out += [f"<th>{html.escape(str(c))}</th>" for c in columns]
    out.append("</tr>")
    for i, r in enumerate(rows):
        cls = f' class="{row_class(i)}"' if row_class else ""
        out.append(f"<tr{cls}>" + "".join(f"<td>{_cell(v)}</td>" for v in r) + "</tr>")
    out.append("</table>")
    if note:
        out.append(f'<p class="note">{html.escape(note)}</p>')
    return "".join(out)


def _check_rows(checks):
    return [[c["name"], c["value"], ("≤ " if c["kind"] == "max" else "≥ ") + f"{c['limit']:.4g}",
             "passed" if c["passed"] else "FAILED", c["detail"]] for c in checks]


MODEL_DOC = ("The models and what is computed from them are described in the project's docs/model.md: the vehicle "
             "and its conventions §1, the reduced model §2, the full model §3, the FRF §4, track spectra §5, "
             "ride comfort (Wb, comfort index) §6, the paper's studies and the accuracy targets §7 (§7.5), "
             "the design rule §8.1; the thresholds of the gate, each with its reason, are in "
             "validation/thresholds.toml.")


def _vehicle_html(doc: dict) -> str:
    """Which vehicle and track the run used, with the files' contents."""
    v, t = doc.get("vehicle"), doc.get("track")
    if not v:
        return ""
    kind = "the paper's vehicle" if v.get("paper") else "not the paper's vehicle: the paper's figures and values do not apply"
    out = [f"<p><b>Vehicle:</b> {html.escape(str(v.get('name')))} (<code>{html.escape(str(v.get('file')))}</code>, "
           f"{kind}); <b>track:</b> {html.escape(str(t.get('name')))}.</p>"]
    if doc.get("not_applicable"):
        out.append(f"<p class='note'>Studies not applicable to this vehicle: "
                   f"{html.escape(', '.join(doc['not_applicable']))}.</p>")
    out.append(f"<details><summary>vehicle file</summary><pre>{html.escape(v.get('contents', ''))}</pre></details>")
    if t.get("contents"):
        out.append(f"<details><summary>track file</summary><pre>{html.escape(t['contents'])}</pre></details>")
    return "".join(out)


def _with_error(x, err, spec=".3f", estimate=None):
    """"x (actual error %)", with "; estimated e %" when the model's own estimate is given."""
    if x is None:
        return None
    if err is None:
        return format(x, spec)
    est = "" if estimate is None else f"; estimated {100 * estimate:.2f} %"
    return format(x, spec) + f" ({100 * err:+.2f} %{est})"


def headline_rows(table: list[dict]) -> tuple[list[str], list[list]]:
    """(columns, rows) of the headline table: per variant, body bending 1 [Hz] and the comfort
    index at each headline speed of the paper's model, the enriched basis and the full model,
    the first two with their error against the full model."""
    speeds = next((r["speeds_kmh"] for r in table if r["speeds_kmh"]), [])
    names = {"paper": "paper's model", "enriched": "enriched basis", "full": "full model"}
    cols = ["variant"] + [f"body bending 1 [Hz], {names[m]}" for m in names]
    for s in speeds:
        cols += [f"comfort index N at {s:g} km/h, {names[m]}" for m in names]
    rows = []
    for r in table:
        row = [r["variant"]]
        for m in names:
            cell = _with_error(r["body_bending_hz"][m], r["body_bending_error"].get(m),
                               estimate=(r.get("body_bending_estimate") or {}).get(m))
            best = (r.get("body_bending_best") or {}).get(m)
            if cell is None and best and best[1] is not None:
                cell = f"no MAC partner (best {best[1]:.2f}: {best[0]:.3f} Hz)"
            row.append(cell)
        for j, _ in enumerate(speeds):
            for m in names:
                N = r["comfort_index"][m]
                e = r["comfort_error"].get(m)
                est = (r.get("comfort_estimate") or {}).get(m)
                row.append(None if N is None else _with_error(N[j], None if e is None else e[j],
                                                              estimate=None if est is None else est[j]))
        rows.append(row)
    return cols, rows


def _headline_table(table: list[dict]) -> str:
    """The headline table with grouped headers: a column group per quantity, a column per model."""
    cols, rows = headline_rows(table)
    models = ["paper's model", "enriched basis", "full model"]
    groups = ["body bending 1 [Hz]"] + [c.split(", ")[0] for c in cols[4::3]]
    out = ["<table class='headline'><tr><th rowspan='2'>variant</th>"]
    out += [f"<th colspan='3'>{html.escape(g)}</th>" for g in groups]
    out.append("</tr><tr>" + "".join(f"<th>{m}</th>" for _ in groups for m in models) + "</tr>")
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{_cell(v)}</td>" for v in r) + "</tr>")
    out.append("</table>")
    return "".join(out)


def figure_html(name: str, png_bytes: bytes, title: str, caption: str = "") -> str:
    b64 = base64.b64encode(png_bytes).decode("ascii")
    cap = html.escape(title) + (" — " + html.escape(caption) if caption else "")
    return (f"<figure><img alt='{html.escape(title)}' src='data:image/png;base64,{b64}'>"
            f"<figcaption>{cap}</figcaption></figure>")


ANSWER = "headline"
"""The study whose table and figure open the report ("The answer"), not repeated as a section."""


def report_html(results: Iterable[Result], doc: dict, summary: list[str]) -> str:
    """The whole report as one HTML string; every image is a data: URI. It leads with the
    answer (the headline study's table and figure), then the gate's verdict, the contents and
    the summary; then a section per other study and every check."""
    results = list(results)
    answer = next((r for r in results if r.name == ANSWER), None)
    headline_fig = answer.figures[0] if answer is not None and answer.figures else None
    results = [r for r in results if r.name != ANSWER]
    checks = doc["checks"]
    bad = [c for c in checks if not c["passed"]]
    p = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
         f"<title>Reduced vs full carriage model — validation report</title><style>{CSS}</style></head><body>",
         "<h1>How far can the reduced modal model be trusted? — validation report</h1>",
         f"<p class='note'>Generated {html.escape(doc.get('generated_utc', ''))}; "
         f"mode: {'quick subset' if doc.get('quick') else 'full run'}; thresholds version "
         f"{html.escape(str(doc.get('thresholds_version')))}; total {doc.get('seconds', 0):.1f} s.</p>", _vehicle_html(doc)]
    table = doc.get("headline", {}).get("table", [])
    p.append("<div class='summary'><h2 id='answer' style='margin-top:.2em'>The answer</h2>")
    if table:
        p.append(_headline_table(table))
        names = {r.name for r in results}
        why = [f"<a href='#{n}'>{t}</a>" for n, t in (("shapes", "mode shapes"), ("attribution", "attribution"))
               if n in names]
        p.append(f"<p class='note'>Body bending 1 (undamped) and the comfort index N at the body centre "
                 f"({html.escape(str(doc.get('headline', {}).get('track', '')))}, EN 12299 Wb); in brackets the error "
                 "against the full model (actual) and, after 'estimated', the reduced model's own estimate of its |error|, "
                 "made without the full model (docs/model.md §2.10); '—': not computed in this run (no MAC partner). "
                 + (f"Why they differ: {', '.join(why)}; " if why else "") +
                 "one case in depth: <code>python -m validation.compare</code>.</p>")
    else:
        p.append("<p class='note'>The headline table comes from the headline study, not run here.</p>")
    if headline_fig is not None:
        p.append(figure_html(headline_fig.name, headline_fig.png, headline_fig.title, headline_fig.caption))
    status = "PASSED" if doc["passed"] else "FAILED"
    p.append(f"<p id='gate'><b>CI gate: {status}</b> — {len(checks) - len(bad)} of {len(checks)} checks passed"
             f"{' (failed checks listed below)' if bad else ''}.</p>")
    p.append(f"<p class='note'>{MODEL_DOC}</p>")
    if doc["missing"]:
        p.append("<p class='missing'><b>Not computed (pieces missing or failing):</b></p><ul class='missing'>")
        p += [f"<li>{html.escape(m)}</li>" for m in doc["missing"]]
        p.append("</ul>")
    errs = [r for r in results if r.error]
    if errs:
        p.append("<p class='missing'><b>Studies that crashed:</b> " +
                 html.escape(", ".join(r.name for r in errs)) + "</p>")
    p.append("</div>")
    if bad:
        p.append(html_table("Failed checks", ["check", "value", "limit", "", "detail"], _check_rows(bad),
                        row_class=lambda i: "fail"))
    p.append("<nav><h2 id='contents'>Contents</h2><ol>"
             "<li><a href='#findings'>Summary of findings</a></li>"
             "<li><a href='#studies'>Studies and their run times</a></li>" +
             "".join(f"<li><a href='#{html.escape(r.name)}'>{html.escape(r.title)}</a></li>" for r in results) +
             "<li><a href='#all-checks'>All checks</a></li></ol></nav>")
    p.append("<h2 id='findings'>Summary of findings</h2><ul>")
    p += [f"<li>{html.escape(s)}</li>" for s in summary]
    p.append("</ul>")
    p.append("<h2 id='studies'>Studies and their run times</h2>")
    p.append(html_table("", ["study", "title", "time [s]", "figures", "status"],
                    [[r.name, r.title, round(r.seconds, 2), len(r.figures),
                      "crashed" if r.error else ("incomplete" if r.missing else "ok")] for r in results]))
    for r in results:
        p.append(f"<h2 id='{html.escape(r.name)}'>{html.escape(r.title)}</h2>")
        p.append(f"<p class='note'>study <code>{html.escape(r.name)}</code>, {r.seconds:.2f} s</p>")
        if r.findings:
            p.append("<ul>" + "".join(f"<li>{html.escape(s)}</li>" for s in r.findings) + "</ul>")
        for m in r.missing:
            p.append(f"<p class='missing'>Not computed: {html.escape(m)}</p>")
        if r.error:
            p.append(f"<pre class='missing'>{html.escape(r.error)}</pre>")
        for f in r.figures:
            p.append(figure_html(f.name, f.png, f.title, f.caption))
        for t in r.tables:
            p.append(html_table(t.title, t.columns, t.rows, t.note))
    p.append("<h2 id='all-checks'>All checks</h2>")
    p.append(html_table("", ["check", "value", "limit", "", "detail"], _check_rows(checks),
                    row_class=lambda i: "pass" if checks[i]["passed"] else "fail"))
    p.append("</body></html>\n")
    return "".join(p)
