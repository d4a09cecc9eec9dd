// softlub explorer: the page translates controls into API requests and draws
// what the server computed. No physics is computed here.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);

  // ---------------------------------------------------------------- controls
  const PARAMS = [
    { key: "alpha_deg", label: "\u03b1 (deg)", min: 0, max: 90, step: 0.5 },
    { key: "xi", label: "\u03be", min: 0.01, max: 20, step: 0.01 },
    { key: "kappa", label: "\u03ba", min: 0, max: 1, step: 0.001 },
    { key: "epsilon", label: "\u03b5", min: 0.001, max: 0.999, step: 0.001 },
    { key: "delta0", label: "\u0394(0)", min: 0.05, max: 5, step: 0.01 },
    { key: "delta_dot0", label: "\u0394\u2032(0)", min: -10, max: 10, step: 0.01 },
    { key: "x_dot0", label: "X<sub>G</sub>\u2032(0)", min: -20, max: 20, step: 0.01 },
    { key: "theta_dot0", label: "\u0398\u2032(0)", min: -20, max: 20, step: 0.01 },
    { key: "t_end", label: "T<sub>end</sub>", min: 0.1, max: 1000, step: 0.1 },
  ];
  const MODELS = ["asymptotic", "rigid", "order-reduced", "full"];
  const MODEL_WORDS = {
    asymptotic: "Asymptotic model",
    rigid: "Rigid wall",
    "order-reduced": "Order-reduced model",
    order_reduced: "Order-reduced model",
    full: "Full thin-film model",
  };
  const AXES = ["x_dot0", "theta_dot0", "delta_dot0", "delta0", "alpha_deg", "xi", "kappa", "epsilon", "t_end"];
  const SAMPLES = 1001;
  const SNAPSHOTS = 41;

  let presets = {}; // name -> run-config keys
  let limits = null;
  const S = {
    view: "traj",
    preset: "fig7",
    model: "asymptotic",
    overlay: "", // "" = off, else a model name
    params: {},
    snap: 0,
    phase: {
      x: { axis: "x_dot0", start: 0.5, stop: 5, n: 20, log: false },
      y: { axis: "kappa", start: 0.01, stop: 0.2, n: 12, log: false },
    },
  };

  function fmt(x, digits) {
    if (x === null || x === undefined) return "\u2014";
    if (typeof x !== "number") return String(x);
    if (x === 0) return "0";
    const d = digits || 4;
    const a = Math.abs(x);
    if (a >= 1e5 || a < 1e-3) return x.toExponential(d - 1);
    return String(parseFloat(x.toPrecision(d)));
  }

  function buildParams() {
    const box = $("params");
    for (const p of PARAMS) {
      const row = document.createElement("div");
      row.className = "param";
      row.id = "row-" + p.key;
      row.innerHTML =
        `<label for="p-${p.key}">${p.label}</label>` +
        `<input type="range" id="r-${p.key}" min="${p.min}" max="${p.max}" step="${p.step}">` +
        `<input type="number" id="p-${p.key}" step="any">`;
      box.appendChild(row);
      const num = row.querySelector("#p-" + p.key);
      const rng = row.querySelector("#r-" + p.key);
      rng.addEventListener("input", () => {
        num.value = rng.value;
        userChange(p.key, parseFloat(rng.value), true);
      });
      num.addEventListener("change", () => {
        const v = parseFloat(num.value);
        if (Number.isFinite(v)) {
          rng.value = v;
          userChange(p.key, v, false);
        }
      });
    }
  }

  function showParams() {
    for (const p of PARAMS) {
      const v = S.params[p.key];
      $("p-" + p.key).value = v === undefined ? "" : v;
      $("r-" + p.key).value = v === undefined ? p.min : v;
    }
    $("preset").value = S.preset;
    $("model").value = S.model;
    $("overlay-on").checked = S.overlay !== "";
    if (S.overlay) $("overlay-model").value = S.overlay;
    for (const t of document.querySelectorAll(".tab")) t.classList.toggle("active", t.dataset.view === S.view);
    $("view-traj").hidden = S.view !== "traj";
    $("view-phase").hidden = S.view !== "phase";
    for (const ax of ["x", "y"]) {
      const a = S.phase[ax];
      $(`ax-${ax}-axis`).value = a.axis;
      $(`ax-${ax}-start`).value = a.start;
      $(`ax-${ax}-stop`).value = a.stop;
      $(`ax-${ax}-n`).value = a.n;
      $(`ax-${ax}-log`).checked = a.log;
    }
  }

  // Run-config keys of a preset, as the controls show them.
  function presetParams(name) {
    const c = presets[name || "fig7"] || {};
    const out = {};
    for (const p of PARAMS) {
      if (p.key === "alpha_deg") {
        const deg = c.alpha_deg !== undefined && c.alpha_deg !== null ? c.alpha_deg : (c.alpha || 0) * 180 / Math.PI;
        out.alpha_deg = parseFloat(deg.toPrecision(12));
      } else if (c[p.key] !== undefined && c[p.key] !== null) {
        out[p.key] = c[p.key];
      }
    }
    return out;
  }
  function presetModel(name) {
    const c = presets[name || "fig7"] || {};
    return (c.model || "asymptotic").replace("_", "-");
  }

  // ---------------------------------------------------------------- URL state
  function toQuery() {
    const q = new URLSearchParams();
    q.set("view", S.view);
    if (S.preset) q.set("preset", S.preset);
    q.set("model", S.model);
    q.set("overlay", S.overlay || "none");
    for (const p of PARAMS) if (S.params[p.key] !== undefined) q.set(p.key, String(S.params[p.key]));
    if (S.snap) q.set("snap", String(S.snap));
    for (const ax of ["x", "y"]) {
      const a = S.phase[ax];
      q.set(`${ax}axis`, a.axis);
      q.set(`${ax}range`, `${a.start},${a.stop},${a.n}${a.log ? ",log" : ""}`);
    }
    return "?" + q.toString();
  }

  function fromQuery(search) {
    const q = new URLSearchParams(search);
    S.view = q.get("view") === "phase" ? "phase" : "traj";
    S.preset = q.has("preset") ? q.get("preset") : "fig7";
    if (S.preset && !presets[S.preset]) S.preset = "fig7";
    S.params = presetParams(S.preset);
    S.model = MODELS.includes(q.get("model")) ? q.get("model") : presetModel(S.preset);
    const ov = q.get("overlay");
    S.overlay = MODELS.includes(ov) ? ov : "";
    for (const p of PARAMS) {
      if (q.has(p.key)) {
        const v = parseFloat(q.get(p.key));
        if (Number.isFinite(v)) S.params[p.key] = v;
      }
    }
    S.snap = parseInt(q.get("snap") || "0", 10) || 0;
    for (const ax of ["x", "y"]) {
      const a = S.phase[ax];
      if (AXES.includes(q.get(`${ax}axis`))) a.axis = q.get(`${ax}axis`);
      const r = (q.get(`${ax}range`) || "").split(",");
      if (r.length >= 3) {
        const [s0, s1, n] = [parseFloat(r[0]), parseFloat(r[1]), parseInt(r[2], 10)];
        if (Number.isFinite(s0) && Number.isFinite(s1) && n >= 2) Object.assign(a, { start: s0, stop: s1, n, log: r[3] === "log" });
      }
    }
  }

  function pushState() {
    const url = toQuery();
    if (url !== location.search) history.pushState(null, "", url);
    $("permalink").href = location.pathname + url;
  }

  // ---------------------------------------------------------------- requests
  function body(model, extra) {
    const b = { model, samples: SAMPLES };
    if (S.preset) b.preset = S.preset;
    for (const p of PARAMS) if (S.params[p.key] !== undefined) b[p.key] = S.params[p.key];
    return Object.assign(b, extra || {});
  }

  async function post(path, b, signal) {
    const r = await fetch(path, {
      method: "POST",
      headers: { "content-type": "application/json" },
      body: JSON.stringify(b),
      signal,
    });
    const ct = r.headers.get("content-type") || "";
    const data = ct.includes("json") ? await r.json() : await r.text();
    if (!r.ok) {
      const e = new Error((data && data.error && data.error.message) || `HTTP ${r.status}`);
      e.field = data && data.error && data.error.field;
      e.status = r.status;
      throw e;
    }
    return data;
  }

  function showError(e) {
    for (const row of document.querySelectorAll(".param.bad")) row.classList.remove("bad");
    if (!e) {
      $("error").hidden = true;
      $("error").textContent = "";
      return;
    }
    $("error").hidden = false;
    $("error").textContent = e.message;
    if (e.field && $("row-" + e.field)) $("row-" + e.field).classList.add("bad");
  }

  // ---------------------------------------------------------------- words
  function stopWords(sum) {
    const s = sum.stop;
    const f = sum.final;
    const T = fmt(s.t, 6);
    let why;
    switch (s.reason) {
      case "end_time":
        why = `reached the end time T = ${T}`;
        break;
      case "singularity": {
        const block = s.block === "tangential" ? "tangential" : "normal";
        why = s.kind === "while_sliding"
          ? `captured while sliding: reached the singular height \u0394 = ${fmt(s.height, 6)} (${block} block of det M) gently at T = ${T}`
          : `crash onto the singular height \u0394 = ${fmt(s.height, 6)} (${block} block of det M) at T = ${T}: the velocity diverges`;
        break;
      }
      case "contact":
        why = `contact: the gap reached the floor \u0394 = ${fmt(s.floor)} at T = ${T}`;
        break;
      case "lubrication_lost":
        why = `lift-off: \u0394 exceeded 1/\u03b5 = ${fmt(s.threshold)} at T = ${T}, where the lubrication approximation no longer holds`;
        break;
      case "blow_up":
        why = `blow-up: the velocities diverge (|speed| = ${fmt(s.speed)}) at T = ${T}, away from any singular height`;
        break;
      case "deflection_front":
        why = `deflection front: the wall deflection steepened below the grid spacing at s = ${fmt(s.position)}, T = ${T}, where the thin-layer law no longer holds`;
        break;
      default:
        why = `stopped (${s.reason}) at T = ${T}`;
    }
    const fin = `final \u0394 = ${fmt(f.delta)}, X_G\u2032 = ${fmt(f.x_g_dot)}, \u0398\u2032 = ${fmt(f.theta_dot)}`;
    const terminal = s.reason === "end_time" ? `; terminal speed X_G\u2032 = ${fmt(f.x_g_dot)} at \u0394 = ${fmt(f.delta)}` : "";
    return `${MODEL_WORDS[sum.model] || sum.model}: ${why}. ${fin}${terminal}.`;
  }

  const PREDICTION_WORDS = {
    sliding_speed: "sliding speed used for \u0394_eq: X_G\u2032(0)",
    delta_eq: "\u0394_eq, quasi-static sliding height at that speed, Eq. (splan)",
    u_c: "U_c, sedimentation\u2013sliding threshold, Eq. (tresh)",
    u_inf: "U_\u221e, terminal sliding speed, Eq. (ssv)",
    delta_inf: "\u0394_\u221e, terminal sliding height, Eq. (ssh)",
    decay_time: "decay time of the oscillations, \u0394_eq^(3/2)/\u03be",
    oscillation_period_scaling: "oscillation period, scaling estimate",
    oscillation_period_linear: "oscillation period, linearised normal mode",
    singular_height_normal: "singular height, normal block (m_z = 0)",
    singular_height_tangential: "singular height, tangential block (1 \u2212 3a = 0)",
    delta_c1: "paper's \u0394_c1, Eq. (crit)",
    delta_c2: "paper's \u0394_c2, Eq. (crit)",
    delta_c3: "paper's \u0394_c3, Eq. (crit)",
    u_inf_lubrication_bound: "largest U_\u221e within lubrication (\u0394_\u221e < 1/\u03b5)",
  };

  function showPredictions(pr) {
    const tb = $("predictions").querySelector("tbody");
    tb.innerHTML = "";
    for (const [k, v] of Object.entries(pr)) {
      if (typeof v === "object" && v !== null) continue;
      const tr = document.createElement("tr");
      tr.dataset.key = k;
      tr.innerHTML = `<td>${PREDICTION_WORDS[k] || k}</td><td class="num">${v === null ? "none" : fmt(v, 6)}</td>`;
      tb.appendChild(tr);
    }
  }

  // ---------------------------------------------------------------- plots
  const plots = {};
  let runs = { main: null, overlay: null };
  const COLORS = { main: "#1565c0", overlay: "#ef6c00" };

  // Place reference-line labels so that none covers another. Each label
  // wants to sit just above its line at the left edge; one that would
  // overlap a label already placed moves right past it, then below its line,
  // and when neither has room it takes the free row nearest to its line.
  // items: [{y, w, label}] (y: the line's pixel height, w: text width);
  // returns boxes {x, y, w, h, label, line} (y: top of the box, line: the
  // line's height), in the order placed (top line first).
  function placeRefLabels(items, left, top, width, height, h, pad) {
    const placed = [];
    const hit = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
    const fits = (b) => b.x + b.w <= left + width && b.y >= top && b.y + b.h <= top + height;
    const scan = (y, w) => {
      let x = left + pad;
      for (;;) {
        const b = { x, y, w, h };
        if (!fits(b)) return null;
        const other = placed.find((p) => hit(p, b));
        if (!other) return b;
        x = other.x + other.w + 2 * pad;
      }
    };
    const sorted = items.slice().sort((a, b) => a.y - b.y);
    for (const it of sorted) {
      let box = scan(it.y - pad - h, it.w) || scan(it.y + pad, it.w);
      // Then the free row nearest to the line, half a row at a time.
      for (let k = 1; !box && k * h < 2 * height; k++) {
        box = scan(it.y - pad - h - (k * h) / 2, it.w) || scan(it.y + pad + (k * h) / 2, it.w);
      }
      // No free place at all (a plot too small for its labels): above the line.
      if (!box) box = { x: left + pad, y: it.y - pad - h, w: it.w, h };
      placed.push({ ...box, label: it.label, line: it.y });
    }
    return placed;
  }

  function refLines(u, refs) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    const px = devicePixelRatio;
    ctx.save();
    ctx.lineWidth = px;
    ctx.setLineDash([6 * px, 4 * px]);
    ctx.font = `${11 * px}px sans-serif`;
    const shown = [];
    for (const r of refs) {
      if (r.value === null || r.value === undefined) continue;
      const y = u.valToPos(r.value, "y", true);
      if (!(y >= top && y <= top + height)) continue;
      ctx.strokeStyle = r.color;
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(left + width, y);
      ctx.stroke();
      shown.push({ y, w: ctx.measureText(r.label).width, label: r.label, color: r.color });
    }
    const boxes = placeRefLabels(shown, left, top, width, height, 13 * px, 3 * px);
    // uPlot leaves its axes' alignment on the context: set both.
    ctx.textAlign = "left";
    ctx.textBaseline = "bottom";
    for (const b of boxes) {
      ctx.fillStyle = shown.find((s) => s.label === b.label).color;
      ctx.fillText(b.label, b.x, b.y + b.h);
    }
    ctx.restore();
    // For the browser test: where the labels went, in canvas pixels.
    u.refLabelBoxes = boxes;
  }

  function plotWidth(el) {
    return Math.max(320, el.clientWidth - 4);
  }

  let syncing = false;
  const SPECS = {};
  // (Re)create plot `k` with these series ({label, color}) and data.
  function draw(k, series, data) {
    const spec = SPECS[k];
    const el = $(spec.id);
    const opts = {
      width: plotWidth(el),
      height: 210,
      cursor: { sync: { key: spec.x ? "snap" : "traj" }, drag: { x: true, y: false } },
      scales: { x: { time: false } },
      axes: [{ label: spec.x || "T" }, { label: spec.ylabel }],
      series: [{ label: spec.x || "T" }].concat(
        series.map((l) => ({ label: l.label, stroke: l.color, width: 1.5, spanGaps: true }))),
      hooks: {
        draw: [(u) => refLines(u, spec.refsOf ? spec.refsOf() : [])],
        setScale: [
          (u, key) => {
            if (key !== "x" || syncing || spec.x) return;
            syncing = true;
            for (const o of ["delta", "xdot", "thetadot"]) {
              const p = plots[o];
              if (p && p !== u) p.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
            }
            syncing = false;
          },
        ],
      },
    };
    if (plots[k]) plots[k].destroy();
    el.innerHTML = "";
    plots[k] = new uPlot(opts, data, el);
  }

  function singularRefs(sum) {
    if (!sum) return [];
    const out = (sum.singular_heights || []).map((s) => ({
      value: s.height,
      label: `singular height \u0394 = ${fmt(s.height)} (${s.block})`,
      color: "#c62828",
    }));
    const p = sum.predictions || {};
    out.push({ value: p.delta_eq, label: `\u0394_eq = ${fmt(p.delta_eq)}`, color: "#2e7d32" });
    out.push({ value: p.delta_inf, label: `\u0394_\u221e = ${fmt(p.delta_inf)}`, color: "#6a1b9a" });
    return out;
  }

  function initPlots() {
    SPECS.delta = { id: "plot-delta", ylabel: "\u0394(T)", refsOf: () => singularRefs(runs.main && runs.main.summary) };
    SPECS.xdot = {
      id: "plot-xdot",
      ylabel: "X_G\u2032(T)",
      refsOf: () => {
        const p = runs.main && runs.main.summary.predictions;
        return p ? [{ value: p.u_inf, label: `U_\u221e = ${fmt(p.u_inf)}`, color: "#6a1b9a" }] : [];
      },
    };
    SPECS.thetadot = { id: "plot-thetadot", ylabel: "\u0398\u2032(T)" };
    SPECS.p = { id: "plot-p", ylabel: "P(s)", x: "s = X \u2212 X_G" };
    SPECS.h = { id: "plot-h", ylabel: "H(s)", x: "s = X \u2212 X_G" };
  }

  function drawTrajectories() {
    const list = [["main", runs.main], ["overlay", runs.overlay]].filter(([, r]) => r);
    const cols = { delta: "delta", xdot: "x_g_dot", thetadot: "theta_dot" };
    const series = list.map(([k, r]) => ({ label: MODEL_WORDS[r.summary.model] || r.summary.model, color: COLORS[k] }));
    for (const [pk, col] of Object.entries(cols)) {
      const tables = list.map(([, r]) => [r.summary.samples.t, r.summary.samples[col]]);
      const data = tables.length === 1 ? [tables[0][0], tables[0][1]] : uPlot.join(tables);
      draw(pk, series, data);
    }
  }

  function snapRun() {
    if (runs.main && runs.main.summary.snapshots) return runs.main;
    if (runs.overlay && runs.overlay.summary.snapshots) return runs.overlay;
    return null;
  }

  function drawSnapshot() {
    const r = snapRun();
    $("snap-section").hidden = !r;
    if (!r) return;
    const snaps = r.summary.snapshots;
    const sl = $("snap-slider");
    sl.max = String(snaps.length - 1);
    if (S.snap > snaps.length - 1) S.snap = snaps.length - 1;
    sl.value = String(S.snap);
    const sn = snaps[S.snap];
    $("snap-time").textContent = fmt(sn.t, 5);
    const idx = [];
    sn.s.forEach((s, i) => { if (Math.abs(s) <= 3) idx.push(i); });
    const s = idx.map((i) => sn.s[i]);
    for (const [k, arr] of [["p", sn.p], ["h", sn.h]]) {
      draw(k, [{ label: `T = ${fmt(sn.t, 5)}`, color: COLORS[r === runs.main ? "main" : "overlay"] }], [s, idx.map((i) => arr[i])]);
    }
  }

  function drawText() {
    const m = runs.main;
    $("stop").textContent = m ? stopWords(m.summary) : "";
    const o = runs.overlay;
    $("overlay-stop").hidden = !o;
    $("overlay-stop").textContent = o ? stopWords(o.summary) : "";
    const ul = $("warnings");
    ul.innerHTML = "";
    for (const [k, r] of [["main", m], ["overlay", o]]) {
      if (!r) continue;
      for (const w of r.summary.warnings || []) {
        const li = document.createElement("li");
        li.textContent = `${MODEL_WORDS[r.summary.model] || r.summary.model}: warning: ${w}`;
        li.dataset.run = k;
        ul.appendChild(li);
      }
    }
  }

  // A short fingerprint of what the plots show (read by the browser test).
  function plotDigest() {
    const d = plots.delta && plots.delta.data;
    if (!d || !d[0] || !d[0].length) return "";
    const n = d[0].length;
    const last = d.slice(1).map((s) => { for (let i = n - 1; i >= 0; i--) if (s[i] !== null && s[i] !== undefined) return s[i]; return null; });
    return JSON.stringify({ n, series: d.length - 1, t_last: d[0][n - 1], last });
  }

  // ---------------------------------------------------------------- compute
  let seq = 0;
  let computes = 0; // finished computations (read by the browser test)
  let current = null;
  async function compute() {
    const my = ++seq;
    if (current) current.abort();
    current = new AbortController();
    const signal = current.signal;
    $("status").textContent = "computing\u2026";
    document.body.dataset.busy = "1";
    try {
      const wantsSnaps = (m) => (m === "full" ? { snapshots: SNAPSHOTS } : {});
      const jobs = [
        post("/api/run", body(S.model, wantsSnaps(S.model)), signal),
        post("/api/predict", body(S.model), signal),
      ];
      if (S.overlay) jobs.push(post("/api/run", body(S.overlay, S.model === "full" ? {} : wantsSnaps(S.overlay)), signal));
      const [main, pred, ov] = await Promise.all(jobs);
      if (my !== seq) return;
      runs = { main: { summary: main }, overlay: ov ? { summary: ov } : null };
      showError(null);
      drawTrajectories();
      drawText();
      drawSnapshot();
      showPredictions(pred);
      $("status").textContent = `done (${main.stats.steps} steps${ov ? ", overlay " + ov.stats.steps : ""})`;
    } catch (e) {
      if (e.name === "AbortError" || my !== seq) return;
      showError(e);
      $("status").textContent = "error";
    } finally {
      if (my === seq) {
        computes += 1;
        document.body.dataset.busy = "0";
      }
    }
  }

  let timer = null;
  function userChange(key, value, debounce) {
    S.params[key] = value;
    schedule(debounce);
  }
  function schedule(debounce) {
    clearTimeout(timer);
    const go = () => { pushState(); compute(); };
    if (debounce) timer = setTimeout(go, 250);
    else go();
  }

  // ---------------------------------------------------------------- downloads
  function download(name, type, text) {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([text], { type }));
    a.download = name;
    document.body.appendChild(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
  }
  function stem() {
    return `softlub-${S.preset || "custom"}-${S.model}`;
  }

  // ---------------------------------------------------------------- phase diagram
  const OUTCOME_COLORS = {
    singular_crash: "#c62828",
    singular_while_sliding: "#ff8f00",
    steady_sliding: "#2e7d32",
    lift_off: "#1565c0",
    contact: "#4e342e",
    blow_up: "#6a1b9a",
    deflection_front: "#f0e442",
    reversal: "#00838f",
    still_running: "#9e9e9e",
    solver_failure: "#f06292",
  };
  let phase = null; // {axes, cells: Map i -> row, base, model}
  let sweepCtrl = null;

  function buildAxisControls() {
    for (const ax of ["x", "y"]) {
      const fs = $("axis-" + ax);
      const opts = AXES.map((a) => `<option value="${a}">${a}</option>`).join("");
      fs.insertAdjacentHTML("beforeend",
        `<label>key <select id="ax-${ax}-axis">${opts}</select></label>` +
        `<label>from <input type="number" step="any" id="ax-${ax}-start"></label>` +
        `<label>to <input type="number" step="any" id="ax-${ax}-stop"></label>` +
        `<label>points <input type="number" min="2" step="1" id="ax-${ax}-n"></label>` +
        `<label><input type="checkbox" id="ax-${ax}-log"> logarithmic</label>`);
      for (const f of ["axis", "start", "stop", "n", "log"]) {
        $(`ax-${ax}-${f}`).addEventListener("change", () => {
          const a = S.phase[ax];
          a.axis = $(`ax-${ax}-axis`).value;
          a.start = parseFloat($(`ax-${ax}-start`).value);
          a.stop = parseFloat($(`ax-${ax}-stop`).value);
          a.n = parseInt($(`ax-${ax}-n`).value, 10);
          a.log = $(`ax-${ax}-log`).checked;
          pushState();
        });
      }
    }
  }

  function drawPhase() {
    const cv = $("phase-canvas");
    const ctx = cv.getContext("2d");
    ctx.clearRect(0, 0, cv.width, cv.height);
    const legend = $("phase-legend");
    legend.innerHTML = "";
    // Nothing to draw before the sweep's start event has named the axes.
    if (!phase || !phase.axes.length) return;
    const [ax, ay] = phase.axes;
    const nx = ax.values.length;
    const ny = ay ? ay.values.length : 1;
    const m = { l: 60, r: 10, t: 10, b: 40 };
    const w = (cv.width - m.l - m.r) / nx;
    const h = (cv.height - m.t - m.b) / ny;
    const counts = {};
    for (const row of phase.cells.values()) {
      const o = row.record.outcome;
      counts[o] = (counts[o] || 0) + 1;
      ctx.fillStyle = OUTCOME_COLORS[o] || "#000";
      // Vertical axis grows upwards.
      ctx.fillRect(m.l + row.ix * w, m.t + (ny - 1 - row.iy) * h, Math.ceil(w), Math.ceil(h));
    }
    ctx.fillStyle = "#222";
    ctx.font = "12px sans-serif";
    ctx.fillText(`${ax.axis}: ${fmt(ax.values[0])} \u2192 ${fmt(ax.values[nx - 1])}`, m.l, cv.height - 12);
    if (ay) {
      ctx.save();
      ctx.translate(14, cv.height - m.b);
      ctx.rotate(-Math.PI / 2);
      ctx.fillText(`${ay.axis}: ${fmt(ay.values[0])} \u2192 ${fmt(ay.values[ny - 1])}`, 0, 0);
      ctx.restore();
    }
    for (const [o, c] of Object.entries(OUTCOME_COLORS)) {
      if (!counts[o]) continue;
      const li = document.createElement("li");
      li.dataset.outcome = o;
      li.innerHTML = `<span class="sw" style="background:${c}"></span>${o.replace(/_/g, " ")}: ${counts[o]}`;
      legend.appendChild(li);
    }
    phase.geom = { m, w, h, nx, ny };
  }

  function cellAt(ev) {
    if (!phase || !phase.geom) return null;
    const cv = $("phase-canvas");
    const r = cv.getBoundingClientRect();
    const x = (ev.clientX - r.left) * (cv.width / r.width);
    const y = (ev.clientY - r.top) * (cv.height / r.height);
    const { m, w, h, nx, ny } = phase.geom;
    const ix = Math.floor((x - m.l) / w);
    const iy = ny - 1 - Math.floor((y - m.t) / h);
    if (ix < 0 || ix >= nx || iy < 0 || iy >= ny) return null;
    return phase.cells.get(iy * nx + ix) || null;
  }

  async function runSweep() {
    if (sweepCtrl) sweepCtrl.abort();
    sweepCtrl = new AbortController();
    const axes = [S.phase.x];
    if (S.phase.y.axis !== S.phase.x.axis) axes.push(S.phase.y);
    const base = body(S.model);
    delete base.samples;
    for (const a of axes) delete base[a.axis];
    const req = {
      base,
      axes: axes.map((a) => ({ axis: a.axis, start: a.start, stop: a.stop, n: a.n, scale: a.log ? "log" : "linear" })),
    };
    $("sweep-run").disabled = true;
    $("sweep-cancel").disabled = false;
    $("sweep-progress").textContent = "starting\u2026";
    showError(null);
    phase = { axes: [], cells: new Map(), base: body(S.model) };
    drawPhase();
    try {
      const r = await fetch("/api/sweep", {
        method: "POST",
        headers: { "content-type": "application/json" },
        body: JSON.stringify(req),
        signal: sweepCtrl.signal,
      });
      if (!r.ok) {
        const e = await r.json();
        const err = new Error(e.error.message);
        err.field = e.error.field;
        throw err;
      }
      const reader = r.body.getReader();
      const dec = new TextDecoder();
      let buf = "";
      let lastDraw = 0;
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        buf += dec.decode(value, { stream: true });
        let k;
        while ((k = buf.indexOf("\n\n")) >= 0) {
          const chunk = buf.slice(0, k);
          buf = buf.slice(k + 2);
          let name = "message";
          const data = [];
          for (const line of chunk.split("\n")) {
            if (line.startsWith("event:")) name = line.slice(6).trim();
            else if (line.startsWith("data:")) data.push(line.slice(5).replace(/^ /, ""));
          }
          if (!data.length) continue;
          const d = JSON.parse(data.join("\n"));
          if (name === "start") {
            phase.axes = d.axes;
            phase.total = d.total;
          } else if (name === "row") {
            phase.cells.set(d.i, d);
            $("sweep-progress").textContent = `${d.done} / ${d.total} points`;
            if (performance.now() - lastDraw > 100) { drawPhase(); lastDraw = performance.now(); }
          } else if (name === "end") {
            $("sweep-progress").textContent = `${d.done} / ${d.total} points in ${fmt(d.elapsed_s, 3)} s${d.cancelled ? " (stopped)" : ""}`;
          } else if (name === "error") {
            throw new Error(d.error.message);
          }
        }
      }
      drawPhase();
    } catch (e) {
      if (e.name === "AbortError") {
        $("sweep-progress").textContent = `cancelled after ${phase.cells.size} points`;
        drawPhase();
      } else {
        showError(e);
        $("sweep-progress").textContent = "error";
      }
    } finally {
      $("sweep-run").disabled = false;
      $("sweep-cancel").disabled = true;
      sweepCtrl = null;
    }
  }

  // ---------------------------------------------------------------- wiring
  function wire() {
    $("preset").addEventListener("change", () => {
      S.preset = $("preset").value;
      S.params = presetParams(S.preset);
      S.model = presetModel(S.preset);
      S.snap = 0;
      showParams();
      schedule(false);
    });
    $("reset").addEventListener("click", () => {
      S.params = presetParams(S.preset);
      showParams();
      schedule(false);
    });
    $("model").addEventListener("change", () => { S.model = $("model").value; schedule(false); });
    $("overlay-on").addEventListener("change", () => {
      if ($("overlay-on").checked) {
        // The default comparison: the full model beside the asymptotic one.
        if (!S.overlay) S.overlay = S.model === "full" ? "asymptotic" : "full";
        $("overlay-model").value = S.overlay;
      } else {
        S.overlay = "";
      }
      schedule(false);
    });
    $("overlay-model").addEventListener("change", () => {
      if ($("overlay-on").checked) { S.overlay = $("overlay-model").value; schedule(false); }
    });
    $("snap-slider").addEventListener("input", () => {
      S.snap = parseInt($("snap-slider").value, 10);
      drawSnapshot();
      clearTimeout(timer);
      timer = setTimeout(pushState, 300);
    });
    for (const t of document.querySelectorAll(".tab")) {
      t.addEventListener("click", () => { S.view = t.dataset.view; showParams(); pushState(); });
    }
    $("dl-csv").addEventListener("click", async () => {
      try {
        const r = await fetch("/api/run?format=csv", {
          method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body(S.model)),
        });
        if (!r.ok) throw new Error((await r.json()).error.message);
        download(stem() + ".csv", "text/csv", await r.text());
      } catch (e) { showError(e); }
    });
    $("dl-json").addEventListener("click", () => {
      if (!runs.main) return;
      const s = Object.assign({}, runs.main.summary);
      delete s.samples;
      delete s.snapshots;
      download(stem() + ".json", "application/json", JSON.stringify(s, null, 2) + "\n");
    });
    $("sweep-run").addEventListener("click", runSweep);
    $("sweep-cancel").addEventListener("click", () => { if (sweepCtrl) sweepCtrl.abort(); });
    $("phase-canvas").addEventListener("mousemove", (ev) => {
      const c = cellAt(ev);
      $("phase-hover").textContent = c
        ? Object.entries(c.point).map(([k, v]) => `${k} = ${fmt(v)}`).join(", ") + `: ${c.record.outcome.replace(/_/g, " ")}`
        : "";
    });
    $("phase-canvas").addEventListener("click", (ev) => {
      const c = cellAt(ev);
      if (!c) return;
      for (const [k, v] of Object.entries(c.point)) S.params[k] = v;
      S.view = "traj";
      showParams();
      schedule(false);
    });
    window.addEventListener("popstate", () => {
      fromQuery(location.search);
      showParams();
      $("permalink").href = location.pathname + location.search;
      compute();
    });
    let rt = null;
    window.addEventListener("resize", () => {
      clearTimeout(rt);
      rt = setTimeout(() => {
        for (const [k, u] of Object.entries(plots)) u.setSize({ width: plotWidth($("plot-" + k)), height: 210 });
      }, 150);
    });
  }

  async function start() {
    buildParams();
    buildAxisControls();
    const [pr, health] = await Promise.all([
      fetch("/api/presets").then((r) => r.json()),
      fetch("/api/health").then((r) => r.json()),
    ]);
    limits = health.limits;
    const sel = $("preset");
    for (const p of pr.presets) {
      presets[p.name] = p.config;
      const o = document.createElement("option");
      o.value = p.name;
      o.textContent = `${p.name}: ${p.title}`;
      sel.appendChild(o);
    }
    const tEnd = PARAMS.find((p) => p.key === "t_end");
    tEnd.max = limits.max_t_end;
    $("r-t_end").max = String(limits.max_t_end);
    initPlots();
    wire();
    fromQuery(location.search);
    showParams();
    history.replaceState(null, "", toQuery());
    $("permalink").href = location.pathname + location.search;
    await compute();
  }

  window.__softlub = {
    state: S,
    plotDigest,
    runs: () => runs,
    computes: () => computes,
    placeRefLabels,
    refLabels: (k) => (plots[k] && plots[k].refLabelBoxes) || [],
  };
  start().catch((e) => {
    window.__errors.push("start: " + e);
    $("status").textContent = "error: " + e;
  });
})();
