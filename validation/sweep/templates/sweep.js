// The sweep page: reads the data of validation.sweep.maps.page_data (the <script id="sweep-data">
// element) and draws every plot with BokehJS (inlined in the page). Nothing is fetched.
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("sweep-data").textContent);
  const NPTS = D.points.key.length;
  const decode = (v) => (v === null ? NaN : v === "inf" ? Infinity : v === "-inf" ? -Infinity : v);
  const COLS = {};
  for (const k of Object.keys(D.columns)) COLS[k] = Float64Array.from(D.columns[k], decode);
  const Q = {};
  for (const q of D.quantities) Q[q.id] = q;
  const PARAMS = D.quantities.filter((q) => q.group === "parameters");
  const INF_COLOUR = "#d62728", NAN_COLOUR = "#bbbbbb";
  const TOOLS = "pan,wheel_zoom,box_zoom,reset,save";
  const state = {speed: D.speeds.length ? String(fmtSpeed(D.speeds[D.speeds.length - 1])) : "worst",
                 rule: "all", errQ: "", errLevel: NaN, selected: null};
  const views = {};
  const $ = (id) => document.getElementById(id);

  function fmtSpeed(v) { return Number(v.toPrecision(6)).toString(); }
  function speedText() { return state.speed === "worst" ? "worst over the speeds" : state.speed + " km/h"; }
  function values(id) {
    const q = Q[id];
    if (!q) return null;
    return COLS[q.speed ? id + "|" + state.speed : id] || null;
  }
  function label(id) {
    const q = Q[id];
    return q.label + (q.unit ? " [" + q.unit + "]" : "") + (q.speed ? ", " + speedText() : "");
  }
  function fmt(v, q) {
    if (Number.isNaN(v)) return "—";
    if (v === Infinity) return "∞";
    if (v === -Infinity) return "−∞";
    if (q && q.group === "parameters") return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(4);
    return Number(v.toPrecision(5)).toString();
  }
  // why quantity ``id`` has no value at point i (validation.sweep.maps.page_data's notes), or null
  function reason(id, i) {
    const q = Q[id], n = D.notes && D.notes.columns[q.speed ? id + "|" + state.speed : id];
    return n && n[i] !== null && n[i] !== undefined ? D.notes.texts[n[i]] : null;
  }
  function withUnit(v, q) { return fmt(v, q) + (q.unit && q.unit !== "-" ? " " + q.unit : ""); }

  // --- filters --------------------------------------------------------------------------------
  function mask() {
    const m = new Uint8Array(NPTS).fill(1);
    const ratio = COLS["rule|ratio"];
    if (state.rule !== "all" && ratio) {
      for (let i = 0; i < NPTS; i++) {
        if (Number.isNaN(ratio[i]) || (ratio[i] >= D.rule_ratio) !== (state.rule === "met")) m[i] = 0;
      }
    }
    if (state.errQ && !Number.isNaN(state.errLevel)) {
      const e = values(state.errQ);
      for (let i = 0; i < NPTS; i++) if (!(e[i] > state.errLevel)) m[i] = 0;
    }
    return m;
  }

  // --- axes: log scales and the infinite values at a labelled edge ----------------------------
  function usable(v, log) { return !Number.isNaN(v) && v !== -Infinity && (!log || v > 0); }

  // positions on an axis: the finite values as they are, +inf at an edge beyond the largest one
  function place(vals, log) {
    const t = log ? (v) => Math.log10(v) : (v) => v, back = log ? (u) => Math.pow(10, u) : (u) => u;
    let lo = Infinity, hi = -Infinity, inf = false;
    for (const v of vals) {
      if (v === Infinity) inf = true;
      else { lo = Math.min(lo, t(v)); hi = Math.max(hi, t(v)); }
    }
    if (lo > hi) { lo = log ? 0 : 0; hi = lo; }
    let span = hi - lo;
    if (span === 0) span = Math.abs(hi) > 0 ? 0.2 * Math.abs(hi) : 1;
    const edge = back(hi + 0.12 * span), boundary = back(hi + 0.06 * span);
    return {pos: vals.map((v) => (v === Infinity ? edge : v)), inf: inf, edge: edge, boundary: boundary,
            end: back(hi + 0.18 * span)};
  }

  function markInfinity(fig, a, dim, q) {
    if (!a.inf) return;
    const x = dim === "x";
    fig.add_layout(new Bokeh.BoxAnnotation(x ? {left: a.boundary, fill_color: "#999", fill_alpha: 0.15, line_alpha: 0}
                                             : {bottom: a.boundary, fill_color: "#999", fill_alpha: 0.15, line_alpha: 0}));
    fig.add_layout(new Bokeh.Span({location: a.boundary, dimension: x ? "height" : "width", line_dash: "dashed",
                                   line_color: "#555"}));
    const text = (q.name || q.label) + " = ∞";
    fig.add_layout(new Bokeh.Label(x ? {x: a.edge, y: 6, y_units: "screen", text: text, text_align: "center",
                                        text_font_size: "11px", text_color: "#333"}
                                     : {x: 6, x_units: "screen", y: a.edge, text: text, text_baseline: "middle",
                                        text_font_size: "11px", text_color: "#333"}));
    const axis = (x ? fig.below : fig.left).find((m) => m instanceof Bokeh.Axis || (m.formatter !== undefined));
    if (axis) {
      axis.formatter = new Bokeh.CustomJSTickFormatter({
        args: {boundary: a.boundary, edge: a.edge},
        code: "if (tick > boundary) { return Math.abs(tick - edge) <= 1e-9 * Math.abs(edge) ? '∞' : ''; }" +
              "const a = Math.abs(tick); if (a !== 0 && (a >= 1e5 || a < 1e-3)) { return tick.toExponential(1); }" +
              "return Number(tick.toPrecision(4)).toString();"});
    }
  }

  // --- what a point is: tooltip, details ------------------------------------------------------
  function rows(i, ids) {
    const out = [["point", "#" + (i + 1) + " (" + D.points.key[i] + ")"]];
    for (const q of PARAMS) out.push([q.name + (q.unit && q.unit !== "-" ? " [" + q.unit + "]" : ""),
                                      fmt(COLS[q.id][i], q)]);
    const seen = new Set(PARAMS.map((q) => q.id));
    for (const id of ids) {
      if (!id || seen.has(id) || !Q[id]) continue;
      seen.add(id);
      const v = values(id)[i], why = Number.isNaN(v) ? reason(id, i) : null;
      out.push([label(id), fmt(v, Q[id]) + (why ? " " + why : "")]);
    }
    if (D.points.failed[i]) out.push(["failed", D.points.failed[i]]);
    return out;
  }

  function tip(i, ids) {
    const div = document.createElement("div");
    div.className = "sweep-tip";
    div.style.cssText = "font:12px system-ui,sans-serif;max-width:560px;white-space:normal";
    const table = document.createElement("table");
    table.style.cssText = "border-collapse:collapse";
    for (const [k, v] of rows(i, ids)) {
      const tr = table.insertRow();
      const a = tr.insertCell(), b = tr.insertCell();
      a.textContent = k;
      b.textContent = v;
      a.style.cssText = "color:#555;padding:0 8px 0 0;vertical-align:top";
      b.style.cssText = "text-align:" + (v.length > 40 ? "left" : "right") + ";vertical-align:top";
    }
    div.appendChild(table);
    const p = document.createElement("div");
    p.style.cssText = "margin-top:4px;color:#555";
    p.textContent = "open this design in depth (click the point to copy):";
    const code = document.createElement("code");
    code.className = "sweep-command";
    code.style.cssText = "display:block;font-size:11px;word-break:break-all;color:#000";
    code.textContent = D.points.command[i];
    div.append(p, code);
    return div;
  }

  function select(i) {
    state.selected = i;
    $("selected-command").value = D.points.command[i];
    $("selected-command").select();
    const all = D.quantities.map((q) => q.id);
    const table = $("selected-table");
    table.innerHTML = "";
    for (const [k, v] of rows(i, all)) {
      const tr = table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    $("selected").hidden = false;
  }

  function interact(fig, renderers, idxOf, ids) {
    fig.add_tools(new Bokeh.HoverTool({renderers: renderers,
                                       tooltips: (source, info) => tip(idxOf(source, info.index), ids)}));
    for (const r of renderers) {
      const source = r.data_source;
      fig.add_tools(new Bokeh.TapTool({renderers: [r], callback: {execute: () => {
        const s = source.selected.indices;
        if (s.length) select(source.data.i[s[0]]);
      }}}));
    }
  }

  // --- plots ------------------------------------------------------------------------------------
  function show(slot, fig, caption) {
    if (views[slot]) { views[slot].remove(); delete views[slot]; }
    const el = $(slot);
    el.innerHTML = "";
    $(slot + "-caption").textContent = caption;
    return Bokeh.Plotting.show(fig, el).then((v) => { views[slot] = Array.isArray(v) ? v[0] : v; });
  }

  function figure(slot, title, x, y, logx, logy, width, height) {
    return Bokeh.Plotting.figure({name: slot, title: title, width: width, height: height, tools: TOOLS,
                                  x_axis_type: logx ? "log" : "linear", y_axis_type: logy ? "log" : "linear",
                                  x_axis_label: x, y_axis_label: y});
  }

  // the points of the mask with a usable value on both axes: {idx, xs, ys, dropped}
  function points(xid, yid, logx, logy, m) {
    const X = values(xid), Y = values(yid), idx = [];
    let dropped = 0;
    for (let i = 0; i < NPTS; i++) {
      if (!m[i]) continue;
      if (usable(X[i], logx) && usable(Y[i], logy)) idx.push(i); else dropped++;
    }
    return {idx: idx, ax: place(idx.map((i) => X[i]), logx), ay: place(idx.map((i) => Y[i]), logy),
            dropped: dropped};
  }

  function caption(p, m, extra) {
    const shown = m.reduce((a, b) => a + b, 0);
    let s = p.idx.length + " of " + NPTS + " points drawn";
    if (shown < NPTS) s += " (" + (NPTS - shown) + " left out by the filters)";
    if (p.dropped) s += "; " + p.dropped + " without a value that this plot can draw (a failed model, or ≤ 0 on a log axis)";
    return s + (extra ? "; " + extra : "") + ".";
  }

  function mapper(vals, log) {
    let lo = Infinity, hi = -Infinity, inf = false, nan = false;
    for (const v of vals) {
      if (v === Infinity) inf = true;
      else if (Number.isNaN(v) || (log && !(v > 0))) nan = true;
      else { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    }
    if (lo > hi) { lo = log ? 1 : 0; hi = log ? 10 : 1; }
    if (lo === hi) { hi = log ? lo * 10 : lo + (Math.abs(lo) || 1) * 0.1; }
    const Cls = log ? Bokeh.LogColorMapper : Bokeh.LinearColorMapper;
    return {m: new Cls({palette: D.palette, low: lo, high: hi, high_color: INF_COLOUR, nan_color: NAN_COLOUR}),
            inf: inf, nan: nan};
  }

  function scatter(slot, cfg) {
    const m = mask();
    const p = points(cfg.x, cfg.y, cfg.logx, cfg.logy, m);
    const fig = figure(slot, cfg.title, label(cfg.x), label(cfg.y), cfg.logx, cfg.logy, cfg.width, cfg.height);
    const C = cfg.c ? values(cfg.c) : null;
    const data = {x: p.ax.pos, y: p.ay.pos, i: p.idx};
    let fill = "#1f77b4", extra = "";
    if (C) {
      const cv = p.idx.map((i) => (cfg.logc && !(C[i] > 0) && C[i] !== Infinity ? NaN : C[i]));
      const cm = mapper(cv, cfg.logc);
      data.c = cv;
      fill = {field: "c", transform: cm.m};
      const notes = (cm.inf ? ["∞ in red"] : []).concat(cm.nan ? ["grey: no value"] : []);
      fig.add_layout(new Bokeh.ColorBar({color_mapper: cm.m, title: label(cfg.c) + (notes.length ? " (" + notes.join(", ") + ")" : ""),
                                         title_text_font_size: "11px", width: 14}), "right");
    }
    const groups = cfg.groups ? cfg.groups(p.idx) : [{label: null, sel: p.idx.map((_, k) => k)}];
    const renderers = [];
    for (const g of groups) {
      if (!g.sel.length) continue;
      const sub = {};
      for (const k of Object.keys(data)) sub[k] = g.sel.map((j) => data[k][j]);
      const src = new Bokeh.ColumnDataSource({data: sub});
      const opts = {x: {field: "x"}, y: {field: "y"}, source: src, size: g.size || 7, marker: g.marker || "circle",
                    fill_color: g.colour || fill, line_color: g.line || "#333", line_width: 0.4, fill_alpha: 0.9};
      if (g.label) opts.legend_label = g.label;
      renderers.push(fig.scatter(opts));
    }
    markInfinity(fig, p.ax, "x", Q[cfg.x]);
    markInfinity(fig, p.ay, "y", Q[cfg.y]);
    if (cfg.extra) extra = cfg.extra(fig, p) || "";
    legendBelow(fig);
    interact(fig, renderers, (source, k) => source.data.i[k], [cfg.x, cfg.y, cfg.c].concat(cfg.more || []));
    return show(slot, fig, caption(p, m, extra));
  }

  // the legend under the plot, where it hides no point; a click on an entry hides its points
  function legendBelow(fig) {
    const lg = fig.center.find((m) => m instanceof Bokeh.Legend);
    if (!lg) return;
    fig.center = fig.center.filter((m) => m !== lg);
    lg.orientation = "horizontal";
    lg.click_policy = "hide";
    lg.label_text_font_size = "11px";
    fig.add_layout(lg, "below");
  }

  function ruleGroups(idx) {
    const r = COLS["rule|ratio"];
    if (!r) return [{label: null, sel: idx.map((_, k) => k)}];
    const met = [], not = [], none = [];
    idx.forEach((i, k) => (Number.isNaN(r[i]) ? none : r[i] >= D.rule_ratio ? met : not).push(k));
    return [{label: "design rule met (bar bending ≥ " + D.rule_ratio + " × body bending)", sel: met, marker: "circle"},
            {label: "design rule not met", sel: not, marker: "triangle", size: 8},
            {label: "rule unknown (no value)", sel: none, marker: "square"}];
  }

  // --- the four views ---------------------------------------------------------------------------
  function explorer() {
    const x = $("explorer-x").value, y = $("explorer-y").value, c = $("explorer-c").value;
    if (!x || !y) return Promise.resolve();
    return scatter("explorer-plot", {x: x, y: y, c: c || null, logx: $("explorer-logx").checked,
                                     logy: $("explorer-logy").checked, logc: $("explorer-logc").checked,
                                     title: Q[y].label + " against " + Q[x].label, width: 1150, height: 560});
  }

  function design() {
    const v = D.views.design;
    if (!v.x || !v.y) return Promise.resolve();
    const x = $("design-x").value, y = $("design-y").value, c = $("design-c").value;
    return scatter("design-plot", {
      x: x, y: y, c: c || null, logx: $("design-logx").checked, logy: $("design-logy").checked, logc: false,
      title: "Design map (" + D.reference + ")", width: 760, height: 520, groups: ruleGroups, more: ["rule|ratio"],
      extra: (fig) => {
        if (!v.boundary || !v.boundary.length || x !== v.x || y !== v.y) return "";
        const xs = [], ys = [];
        for (const s of v.boundary) { xs.push(s[0][0], s[1][0], NaN); ys.push(s[0][1], s[1][1], NaN); }
        fig.line({x: xs, y: ys, line_color: "#d62728", line_width: 2, line_dash: "dashed",
                  legend_label: "bar bending = " + D.rule_ratio + " × body bending"});
        return "dashed: where the design rule is just met";
      }});
  }

  function pareto() {
    const v = D.views.pareto;
    if (!v) return Promise.resolve();
    return scatter("pareto-plot", {
      x: v.x, y: v.y, c: null, logx: false, logy: false, width: 760, height: 520, more: ["rule|ratio"],
      title: "Lighter bars against ride comfort (" + D.reference + "), " + speedText(),
      groups: (idx) => ruleGroups(idx).map((g, k) => Object.assign(g, {colour: ["#2ca02c", "#d62728", "#999"][k]})),
      extra: (fig, p) => {
        const X = values(v.x), Y = values(v.y);
        const front = p.idx.filter((i) => !p.idx.some((j) => X[j] <= X[i] && Y[j] <= Y[i] && (X[j] < X[i] || Y[j] < Y[i])));
        front.sort((a, b) => X[a] - X[b]);
        fig.line({x: front.map((i) => X[i]), y: front.map((i) => Y[i]), line_color: "#1f77b4", line_width: 2,
                  legend_label: "Pareto front (" + front.length + " designs)"});
        fig.scatter({x: front.map((i) => X[i]), y: front.map((i) => Y[i]), size: 12, marker: "circle",
                     fill_alpha: 0, line_color: "#1f77b4", line_width: 1.5});
        $("pareto-plot").dataset.front = String(front.length);
        return front.length + " designs on the front (none lighter and more comfortable at once)";
      }});
  }

  function estimates() {
    const pairs = D.views.estimates;
    if (!pairs.length) return Promise.resolve();
    const pr = pairs[Number($("estimate-pair").value) || 0];
    const A = values(pr.actual), E = values(pr.estimate);
    let holds = 0, n = 0;
    const m = mask();
    for (let i = 0; i < NPTS; i++) {
      if (!m[i] || Number.isNaN(A[i]) || Number.isNaN(E[i])) continue;
      n++;
      if (E[i] >= A[i]) holds++;
    }
    const frac = n ? (100 * holds / n).toFixed(1) + " %" : "—";
    return scatter("estimate-plot", {
      x: pr.actual, y: pr.estimate, c: null, logx: true, logy: true, width: 760, height: 520,
      title: pr.model + ", " + pr.quantity + ": the estimate holds (≥ actual) at " + holds + " of " + n + " points (" + frac + ")",
      groups: (idx) => {
        const ok = [], bad = [];
        idx.forEach((i, k) => (E[i] >= A[i] ? ok : bad).push(k));
        return [{label: "estimate ≥ actual (holds)", sel: ok, colour: "#1f77b4"},
                {label: "estimate < actual", sel: bad, colour: "#ff7f0e", marker: "triangle", size: 8}];
      },
      extra: (fig, p) => {
        const all = p.idx.map((i) => A[i]).concat(p.idx.map((i) => E[i])).filter((v) => v > 0 && v < Infinity);
        if (!all.length) return "";
        const lo = Math.min(...all), hi = Math.max(...all);
        fig.line({x: [lo, hi], y: [lo, hi], line_color: "#000", line_dash: "dashed", legend_label: "estimate = actual"});
        return "the estimate holds at " + frac + " of the " + n + " points with both";
      }});
  }

  // --- controls ---------------------------------------------------------------------------------
  function options(sel, ids, chosen, blank) {
    sel.innerHTML = "";
    if (blank) sel.add(new Option(blank, ""));
    const groups = {};
    for (const id of ids) {
      const q = Q[id];
      if (!groups[q.group]) { groups[q.group] = document.createElement("optgroup"); groups[q.group].label = q.group; sel.appendChild(groups[q.group]); }
      const o = new Option(q.label + (q.unit ? " [" + q.unit + "]" : ""), id);
      groups[q.group].appendChild(o);
    }
    sel.value = chosen || (blank ? "" : ids[0] || "");
  }

  function logBox(sel, box) {
    const sync = () => { const q = Q[sel.value]; box.checked = !!(q && q.log); };
    sel.addEventListener("change", sync);
    sync();
  }

  const axisIds = () => D.quantities.filter((q) => !q.constant || !PARAMS.some((p) => !p.constant)).map((q) => q.id);

  function redraw() {
    const t0 = performance.now();
    const m = mask(), shown = m.reduce((a, b) => a + b, 0);
    $("shown").textContent = shown + " of " + NPTS + " points pass the filters";
    return Promise.all([explorer(), design(), pareto(), estimates()]).then(() => {
      document.documentElement.dataset.drawnMs = String(Math.round(performance.now() - t0));
      document.documentElement.dataset.draws = String(Number(document.documentElement.dataset.draws || 0) + 1);
    });
  }

  function setup() {
    const speed = $("speed");
    for (const v of D.speeds) speed.add(new Option(fmtSpeed(v) + " km/h", fmtSpeed(v)));
    if (D.speeds.length > 1) speed.add(new Option("worst over the speeds", "worst"));
    speed.value = state.speed;
    speed.addEventListener("change", () => { state.speed = speed.value; redraw(); });
    const rule = $("rule");
    if (!COLS["rule|ratio"]) rule.disabled = true;
    rule.addEventListener("change", () => { state.rule = rule.value; redraw(); });
    const errIds = D.quantities.filter((q) => q.group === "errors" || q.group === "estimates").map((q) => q.id);
    options($("err-q"), errIds, "", "no error filter");
    const errChange = () => {
      state.errQ = $("err-q").value;
      const lv = $("err-level").value.trim();
      state.errLevel = lv === "" ? NaN : Number(lv);
      redraw();
    };
    $("err-q").addEventListener("change", errChange);
    $("err-level").addEventListener("change", errChange);
    const ids = axisIds(), v = D.views;
    for (const [name, view] of [["explorer", v.explorer], ["design", v.design]]) {
      if (!$(name + "-x")) continue;
      options($(name + "-x"), ids, view.x);
      options($(name + "-y"), ids, view.y);
      options($(name + "-c"), ids, view.colour, "no colour");
      logBox($(name + "-x"), $(name + "-logx"));
      logBox($(name + "-y"), $(name + "-logy"));
      if ($(name + "-logc")) logBox($(name + "-c"), $(name + "-logc"));
      for (const s of ["x", "y", "c", "logx", "logy", "logc"]) {
        const el = $(name + "-" + s);
        if (el) el.addEventListener("change", () => (name === "explorer" ? explorer() : design()));
      }
    }
    if (v.estimates.length) {
      const sel = $("estimate-pair");
      v.estimates.forEach((p, k) => sel.add(new Option(p.model + ": " + p.quantity, String(k))));
      sel.addEventListener("change", estimates);
    }
    $("selected-command").addEventListener("focus", (e) => e.target.select());
    return redraw();
  }

  setup().catch((e) => { console.error(e); });
})();
