// The explorer page: sliders in, one update out (matrices, roots, names, Levels,
// responses), then the drawing. `explorer.compute(values)` is the whole computation without
// the page, for the tests and the benchmark.
"use strict";
var explorer = (function () {
  const E = EXPLORER, X = EXPLORER_MODES, FL = EXPLORER_FLIGHT;
  const DATA = JSON.parse(document.getElementById("explorer-data").textContent);
  const F = DATA.flight;
  const DEG = Math.PI / 180;
  const LEVEL = { 0: "not rated", 1: "Level 1", 2: "Level 2", 3: "Level 3", 4: "worse than Level 3" };
  const ANGLES = new Set(["theta", "phi", "psi", "beta", "alpha", "gamma", "p", "q", "r",
    "delta_e", "delta_a", "delta_r"]);
  const base = {};
  for (const s of DATA.sliders) base[s.name] = s.value;
  const values = Object.assign({}, base);
  // The flight condition (altitude, airspeed, weight) and, away from the condition's own
  // point, every family's parameters there (null at the condition's point: its own data).
  const flightBase = {};
  if (F) for (const s of F.sliders) flightBase[s.name] = s.value;
  const flight = Object.assign({}, flightBase);
  let flightPoint = null, flightParameters = null;

  function flownAt(f) {
    const at = FL.point(F, f.altitude, f.airspeed, f.weight);
    return { at, parameters: FL.parameters(F, at) };
  }

  function setFlight(f) {
    Object.assign(flight, f);
    const home = F.sliders.every((s) => flight[s.name] === s.value);
    const moved = flownAt(flight);
    flightPoint = moved.at;
    flightParameters = home ? null : moved.parameters;
  }

  // A family's parameters: the condition's, or the flown ones, each derivative slider
  // scaling its derivative by its ratio to the condition's value.
  function parametersOf(family, v, flown = flightParameters) {
    const p = Object.assign({}, DATA.families[family].parameters), fp = flown && flown[family];
    if (fp) for (const k of Object.keys(p)) p[k] = fp[k] || 0;
    for (const s of DATA.sliders) if (s.family === family) p[s.name] = fp ? p[s.name] * (v[s.name] / s.value) : v[s.name];
    return p;
  }

  // Ã, B̃ and C of a generated form at parameters p.
  function model(form, p) {
    const G = SMALLPERT[form], m = G.matrices(p), s = E.solve(m.M, m.A, m.B);
    return { A: s.A, B: s.B, C: G.outputMatrix(p), Araw: m.A, Braw: m.B, G };
  }

  // Roots of one family's Ã at parameters p (the 1,000-point test reads these).
  function roots(family, p) {
    const m = model(DATA.families[family].form, p);
    return E.eigenvalues(m.A);
  }

  // n/α from the generated A, B: the steady w, q of the w and q rows under a step of δe at
  // constant speed and attitude, n/α = U0²·q/(g·w) (MIL-F-8785C 6.2.5).
  function loadFactorPerAlpha(m, p) {
    const st = m.G.states, iw = st.indexOf("w"), iq = st.indexOf("q"), ie = m.G.inputs.indexOf("delta_e");
    const a = m.Araw, b = m.Braw;
    const det = a[iw][iw] * a[iq][iq] - a[iw][iq] * a[iq][iw];
    const w = (-b[iw][ie] * a[iq][iq] + a[iw][iq] * b[iq][ie]) / det;
    const q = (-a[iw][iw] * b[iq][ie] + a[iq][iw] * b[iw][ie]) / det;
    const n = p.U0 * p.U0 * q / (p.g * w);
    return Number.isFinite(n) ? n : null;
  }

  function compute(v, flown = flightParameters) {
    const out = { families: {}, responses: [], parameters: {} };
    let nAlpha = null;
    for (const family of Object.keys(DATA.families)) {
      const f = DATA.families[family], p = out.parameters[family] = parametersOf(family, v, flown);
      const m = model(f.form, p);
      const ia = m.G.outputs.indexOf("alpha");
      const alpha0 = ia >= 0 ? Math.atan2(-m.C[ia][m.G.states.indexOf("u")], m.C[ia][m.G.states.indexOf("w")]) : 0;
      out.families[family] = X.namedModes(family, m.A, m.G.states, alpha0, DATA.naming);
      if (family === "longitudinal") nAlpha = loadFactorPerAlpha(m, p);
      const r = f.responseForm === f.form ? m : model(f.responseForm, p);
      const runs = {};
      for (const c of DATA.channels.filter((c) => c.family === family)) {
        const run = runs[c.input] = runs[c.input] || X.stepResponse(r.A, r.B, r.G.inputs.indexOf(c.input),
          ANGLES.has(c.input) ? DEG : 1, f.horizon, f.steps);
        const y = run(r.C[r.G.outputs.indexOf(c.output)]);
        out.responses.push({ channel: c, horizon: f.horizon, y: ANGLES.has(c.output) ? y.map((x) => x / DEG) : y });
      }
    }
    const lo = out.families.longitudinal, la = out.families.lateral;
    const { q, why } = X.quantities(lo && lo.modes, la && la.modes, nAlpha);
    out.quantities = q;
    out.ratings = DATA.criteria.map((c) => X.rateCriterion(c, q, why, DATA.context && DATA.context.class));
    const rated = out.ratings.filter((r) => r.level > 0).map((r) => r.level);
    out.level = rated.length ? Math.max(...rated) : 0;
    return out;
  }

  // ---- drawing -------------------------------------------------------------------------
  const fmt = (x, d = 4) => (x === null || x === undefined ? "—" : !Number.isFinite(x) ? (x > 0 ? "∞" : "−∞") : Number(x.toPrecision(d)).toString());
  // Significant figures for a value beside its limit, never printed as the limit or past
  // it (beside.digits_beside).
  const digitsBeside = (x, limit, d = 4) => {
    if (!Number.isFinite(x) || !Number.isFinite(limit) || x === limit) return d;
    for (let n = d; n < 18; n++) { const s = Number(x.toPrecision(n)); if (s !== limit && (s > limit) === (x > limit)) return n; }
    return 17;
  };
  const COLORS = { "short period": "#1f77b4", "phugoid": "#ff7f0e", "pitch subsidence": "#17becf",
    "speed subsidence": "#bcbd22", "third oscillatory mode": "#8c564b", "roll": "#2ca02c",
    "dutch roll": "#d62728", "spiral": "#9467bd", "lateral phugoid": "#e377c2" };

  function svg(w, h, body) { return `<svg viewBox="0 0 ${w} ${h}" width="${w}" height="${h}">${body}</svg>`; }

  function rootPoints(result) {
    const pts = [];
    for (const fam of Object.values(result.families)) for (const m of fam.modes) for (const z of m.roots) pts.push([z[0], z[1], m.name]);
    return pts;
  }

  // Two views: every root, and the roots near the origin (those under a fifth of the
  // largest |λ|: phugoid, spiral) at their own scale.
  function splanes(result) {
    const pts = rootPoints(result), size = (p) => Math.max(Math.abs(p[0]), Math.abs(p[1]));
    const big = Math.max(0.05, ...pts.map(size)) * 1.15;
    const slow = pts.filter((p) => size(p) < big / 5);
    const small = Math.max(1e-3, ...slow.map(size)) * 1.3;
    return `<div class="row"><div>${splane(pts, big, 420, 320)}</div><div>${splane(pts.filter((p) => size(p) <= small), small, 260, 320)}<p class="note">near the origin</p></div></div>`;
  }

  function splane(pts, R, W, H) {
    // One scale on both axes, so that the ζ lines are at their true angles.
    const k = Math.min(W * 0.8, H * 0.48) / R, sx = (x) => W * 0.85 + x * k, sy = (y) => H / 2 - y * k;
    let b = `<line x1="0" y1="${sy(0)}" x2="${W}" y2="${sy(0)}" class="axis"/><line x1="${sx(0)}" y1="0" x2="${sx(0)}" y2="${H}" class="axis"/>`;
    for (const zeta of [0.1, 0.2, 0.3, 0.5, 0.7, 0.9]) {
      const a = Math.acos(zeta), x = -R * 2 * Math.cos(a), y = R * 2 * Math.sin(a);
      b += `<line x1="${sx(0)}" y1="${sy(0)}" x2="${sx(x)}" y2="${sy(y)}" class="grid"/><line x1="${sx(0)}" y1="${sy(0)}" x2="${sx(x)}" y2="${sy(-y)}" class="grid"/>`;
      b += `<text x="${sx(-R * 0.97 * Math.cos(a)) + 2}" y="${sy(R * 0.97 * Math.sin(a))}" class="lab">ζ ${zeta}</text>`;
    }
    const step = Math.pow(10, Math.floor(Math.log10(R))) * (R / Math.pow(10, Math.floor(Math.log10(R))) > 4 ? 1 : 0.5);
    for (let wn = step; wn < R * 1.2; wn += step) {
      b += `<circle cx="${sx(0)}" cy="${sy(0)}" r="${wn * k}" class="grid"/><text x="${sx(-wn) + 2}" y="${sy(0) - 3}" class="lab">ωn ${fmt(wn, 2)}</text>`;
    }
    for (const [x, y, name] of pts) b += `<g><title>${name}: ${fmt(x)} ${y >= 0 ? "+" : "−"} ${fmt(Math.abs(y))}j</title><text x="${sx(x)}" y="${sy(y) + 5}" text-anchor="middle" fill="${COLORS[name] || "#000"}" class="root">×</text></g>`;
    return svg(W, H, b) + `<p class="note">Re (1/s) horizontal, Im (rad/s) vertical; half-width ${fmt(R, 3)} 1/s</p>`;
  }

  function modeTable(result) {
    let rows = "";
    for (const [family, fam] of Object.entries(result.families)) {
      for (const m of fam.modes) {
        const oneOverT = m.timeConstant ? 1 / m.timeConstant : null;
        const roots = m.roots.length === 2 && m.roots[0][1] !== 0
          ? `${fmt(m.roots[0][0])} ± ${fmt(Math.abs(m.roots[0][1]))}j` : m.roots.map((z) => fmt(z[0])).join(", ");
        rows += `<tr data-mode="${m.name}"><td>${family}</td><td class="name" style="color:${COLORS[m.name] || "#000"}">${m.name}</td><td>${roots}</td><td>${fmt(m.omega)}</td><td>${fmt(m.zeta)}</td><td>${fmt(m.period)}</td><td>${fmt(oneOverT)}</td><td>${fmt(m.timeConstant)}</td><td>${m.status}</td><td>${m.ambiguous ? "ambiguous: " + m.ambiguous : ""}</td></tr>`;
      }
    }
    return `<table id="modes"><thead><tr><th>family</th><th>mode</th><th>roots (1/s)</th><th>ωn (rad/s)</th><th>ζ</th><th>period (s)</th><th>1/T (1/s)</th><th>T (s)</th><th>status</th><th></th></tr></thead><tbody>${rows}</tbody></table>`;
  }

  function levelTable(result) {
    if (!DATA.context) return `<p id="overall">not rated: ${DATA.unrated}</p>`;
    const rows = result.ratings.map((r) => {
      const d = r.deciding, detail = r.level === 0 ? r.reason : d ? `${d.quantity} ${d.bound === "min" ? (d.exclusive ? ">" : "≥") : (d.exclusive ? "<" : "≤")} ${fmt(d.value)}${d.level === r.level ? "" : ` (Level ${d.level})`}: ${fmt(d.measured, digitsBeside(d.measured, d.value))}` : "";
      return `<tr data-criterion="${r.key}" class="L${r.level}"><td>${DATA.criteria.find((c) => c.key === r.key).title}</td><td class="verdict">${LEVEL[r.level]}</td><td>${detail || ""}</td></tr>`;
    }).join("");
    return `<table id="levels"><thead><tr><th>criterion (MIL-F-8785C, Class ${DATA.context.class}, Category ${DATA.context.category})</th><th>verdict</th><th>deciding limit: measured</th></tr></thead><tbody>${rows}</tbody></table><p id="overall">Level of the condition (its worst criterion): <b>${LEVEL[result.level]}</b></p>`;
  }

  function rowsOf(key) { const c = DATA.criteria.find((c) => c.key === key); return c ? c.rows : []; }
  function bound(rows, level, quantity, which) {
    const row = rows.find((r) => r.level === level);
    const l = row && row.limits.find((l) => l.quantity === quantity && l.bound === which);
    return l ? l.value : null;
  }

  function capChart(result) {
    const W = 300, H = 240, x0 = 40, y0 = 200, lx = (z) => x0 + (Math.log10(z) + 1) / 1.6 * (W - x0 - 10), ly = (c) => y0 - (Math.log10(c) + 2) / 4 * (y0 - 10);
    const zr = rowsOf("short_period_damping"), cr = rowsOf("short_period_frequency");
    let b = `<rect x="${x0}" y="10" width="${W - x0 - 10}" height="${y0 - 10}" class="frame"/>`;
    for (const level of [2, 1]) {
      const z1 = bound(zr, level, "short_period_damping", "min"), z2 = bound(zr, level, "short_period_damping", "max");
      const c1 = bound(cr, level, "control_anticipation_parameter", "min"), c2 = bound(cr, level, "control_anticipation_parameter", "max");
      if (z1 && z2 && c1 && c2) b += `<rect x="${lx(z1)}" y="${ly(c2)}" width="${lx(z2) - lx(z1)}" height="${ly(c1) - ly(c2)}" class="lev${level}"/><text x="${lx(z1) + 3}" y="${ly(c2) + 12}" class="lab">Level ${level}</text>`;
    }
    for (const t of [0.1, 1]) b += `<text x="${lx(t)}" y="${y0 + 14}" class="lab" text-anchor="middle">${t}</text>`;
    for (const t of [0.01, 0.1, 1, 10, 100]) b += `<text x="${x0 - 3}" y="${ly(t) + 4}" class="lab" text-anchor="end">${t}</text>`;
    b += `<text x="${(W + x0) / 2}" y="${H - 4}" class="lab" text-anchor="middle">ζsp</text><text x="10" y="12" class="lab">CAP</text>`;
    const z = result.quantities.short_period_damping, c = result.quantities.control_anticipation_parameter;
    if (z > 0 && c > 0) b += `<circle id="cap-point" cx="${lx(Math.min(Math.max(z, 0.1), 3.9))}" cy="${ly(Math.min(Math.max(c, 0.01), 100))}" r="5" class="point"/>`;
    return svg(W, H, b);
  }

  function dutchChart(result) {
    const W = 300, H = 240, x0 = 40, y0 = 200, zx = (z) => x0 + (z + 0.2) / 1.2 * (W - x0 - 10), wy = (w) => y0 - w / 5 * (y0 - 10);
    const rows = rowsOf("dutch_roll");
    let b = `<rect x="${x0}" y="10" width="${W - x0 - 10}" height="${y0 - 10}" class="frame"/><line x1="${zx(0)}" y1="10" x2="${zx(0)}" y2="${y0}" class="grid"/>`;
    for (const level of [1, 2, 3]) {
      const zmin = bound(rows, level, "dutch_roll_damping", "min"), zw = bound(rows, level, "dutch_roll_zeta_omega", "min"), wmin = bound(rows, level, "dutch_roll_frequency", "min");
      if (zmin === null || zw === null || wmin === null) continue;
      const pts = [];
      for (let w = 5; w >= wmin; w -= 0.05) pts.push(`${zx(Math.max(zmin, zw / w))},${wy(w)}`);
      pts.push(`${zx(Math.max(zmin, zw / wmin))},${wy(wmin)}`, `${zx(1)},${wy(wmin)}`);
      b += `<polyline points="${pts.join(" ")}" class="bound${level}"/><text x="${zx(Math.max(zmin, zw / 5)) + 3}" y="${wy(4.8) + 10}" class="lab">${level}</text>`;
    }
    for (const t of [0, 0.5, 1]) b += `<text x="${zx(t)}" y="${y0 + 14}" class="lab" text-anchor="middle">${t}</text>`;
    for (const t of [0, 1, 2, 3, 4, 5]) b += `<text x="${x0 - 3}" y="${wy(t) + 4}" class="lab" text-anchor="end">${t}</text>`;
    b += `<text x="${(W + x0) / 2}" y="${H - 4}" class="lab" text-anchor="middle">ζd (a Level: right of and above its line)</text><text x="6" y="12" class="lab">ωnd</text>`;
    const z = result.quantities.dutch_roll_damping, w = result.quantities.dutch_roll_frequency;
    if (z !== null && w !== null) b += `<circle id="dutch-point" cx="${zx(Math.min(Math.max(z, -0.2), 1))}" cy="${wy(Math.min(Math.max(w, 0), 5))}" r="5" class="point"/>`;
    return svg(W, H, b);
  }

  function responsePlot(r) {
    const W = 260, H = 150, x0 = 44, y0 = 128, y = r.y;
    let lo = Math.min(0, ...y), hi = Math.max(0, ...y);
    if (hi - lo < 1e-12) hi = lo + 1;
    const px = (k) => x0 + k / (y.length - 1) * (W - x0 - 6), py = (v) => y0 - (v - lo) / (hi - lo) * (y0 - 16);
    const unit = ANGLES.has(r.channel.output) ? "deg" : "";
    const per = ANGLES.has(r.channel.input) ? "1 deg" : `1 ${r.channel.inputUnit}`;
    let b = `<rect x="${x0}" y="16" width="${W - x0 - 6}" height="${y0 - 16}" class="frame"/><line x1="${x0}" y1="${py(0)}" x2="${W - 6}" y2="${py(0)}" class="grid"/>`;
    b += `<polyline points="${y.map((v, k) => `${px(k).toFixed(1)},${py(v).toFixed(1)}`).join(" ")}" class="resp"/>`;
    b += `<text x="${x0}" y="11" class="lab">${r.channel.output} (${unit}) after a ${per} step of ${r.channel.input}</text>`;
    b += `<text x="${x0 - 3}" y="${py(hi) + 4}" class="lab" text-anchor="end">${fmt(hi, 3)}</text><text x="${x0 - 3}" y="${py(lo) + 4}" class="lab" text-anchor="end">${fmt(lo, 3)}</text>`;
    b += `<text x="${W - 6}" y="${H - 6}" class="lab" text-anchor="end">${r.horizon} s</text>`;
    return svg(W, H, b);
  }

  function changed(result) {
    const here = (s) => (flightParameters ? flightParameters[s.family][s.name] || 0 : s.value);
    const list = F ? F.sliders.filter((s) => flight[s.name] !== s.value)
      .map((s) => `<li data-name="${s.name}">${s.symbol}: ${fmt(s.value, 6)} → <b>${fmt(flight[s.name], 6)}</b> ${s.unit}</li>`) : [];
    list.push(...DATA.sliders.filter((s) => values[s.name] !== s.value)
      .map((s) => `<li data-name="${s.name}">${s.symbol}: ${fmt(here(s))} → <b>${fmt(result.parameters[s.family][s.name], 6)}</b> ${s.unit} (${values[s.name] / s.value >= 1 ? "+" : "−"}${fmt(Math.abs(100 * (values[s.name] / s.value - 1)), 3)} %)</li>`));
    return list.length ? `<ul>${list.join("")}</ul>` : "<p>none: the condition's data</p>";
  }

  // The flight condition's state: what the sliders set and what follows from it.
  function flightState() {
    const a = flightPoint, m = F.reference;
    const rows = [["ρ", a.density.toExponential(5), "slug/ft³"], ["q̄", fmt(a.qbar, 5), "lbf/ft²"],
      ["Mach", fmt(a.mach, 4), `(the data's: ${fmt(m.mach, 4)})`], ["U0", fmt(a.airspeed * Math.cos(m.alpha0), 5), "ft/s"],
      ["m", fmt(a.mass, 5), "slug"]];
    if (a.CL !== null) rows.push(["CL", fmt(a.CL, 4), "level flight"]);
    return `<table id="flight-values"><tbody>${rows.map((r) => `<tr><td>${r[0]}</td><td class="val">${r[1]}</td><td class="unit">${r[2]}</td></tr>`).join("")}</tbody></table>`;
  }

  let last = null;
  function render() {
    const result = last = compute(values);
    document.getElementById("splane").innerHTML = splanes(result);
    document.getElementById("table").innerHTML = modeTable(result);
    document.getElementById("rating").innerHTML = levelTable(result);
    document.getElementById("cap").innerHTML = capChart(result);
    document.getElementById("dutch").innerHTML = dutchChart(result);
    document.getElementById("responses").innerHTML = result.responses.map(responsePlot).join("");
    document.getElementById("changed").innerHTML = changed(result);
    for (const s of DATA.sliders) document.getElementById("value-" + s.name).textContent = fmt(result.parameters[s.family][s.name]);
    if (F) document.getElementById("flight-state").innerHTML = flightState();
    return result;
  }

  function buildFlight() {
    if (!F) return;
    let html = "";
    for (const s of F.sliders) {
      const step = s.name === "altitude" ? 100 : (s.max - s.min) / 1000;
      html += `<label><span class="sym">${s.symbol}</span><input type="range" id="slider-${s.name}" data-name="${s.name}" min="${s.min}" max="${s.max}" step="${step}" value="${s.value}"><span class="val" id="value-${s.name}">${fmt(s.value, 6)}</span><span class="unit">${s.unit}</span></label><p class="note range">${s.name}: ${fmt(s.min, 6)} to ${fmt(s.max, 6)} ${s.unit}</p>`;
    }
    document.getElementById("flight-sliders").innerHTML = html;
    for (const input of document.querySelectorAll("#flight-sliders input")) {
      input.addEventListener("input", () => {
        setFlight({ [input.dataset.name]: Number(input.value) });
        document.getElementById("value-" + input.dataset.name).textContent = fmt(flight[input.dataset.name], 6);
        render();
      });
    }
    setFlight(flightBase);
  }

  function build() {
    buildFlight();
    let html = "";
    for (const family of Object.keys(DATA.families)) {
      html += `<h3>${family}</h3>`;
      for (const s of DATA.sliders.filter((s) => s.family === family)) {
        html += `<label title="${s.description}"><span class="sym">${s.symbol}</span><input type="range" id="slider-${s.name}" data-name="${s.name}" min="${s.min}" max="${s.max}" step="${(s.max - s.min) / 1000}" value="${s.value}"><span class="val" id="value-${s.name}">${fmt(s.value)}</span><span class="unit">${s.unit}</span></label>`;
      }
    }
    if (DATA.held.length) html += `<p class="note">Zero in the data, held at zero (±100 % of zero is zero): ${DATA.held.map((s) => s.symbol).join(", ")}.</p>`;
    document.getElementById("sliders").innerHTML = html;
    for (const input of document.querySelectorAll("#sliders input")) {
      input.addEventListener("input", () => {
        values[input.dataset.name] = Number(input.value);
        document.getElementById("value-" + input.dataset.name).textContent = fmt(values[input.dataset.name]);
        render();
      });
    }
    document.getElementById("reset").addEventListener("click", () => {
      Object.assign(values, base);
      for (const s of DATA.sliders.concat(F ? F.sliders : [])) {
        document.getElementById("slider-" + s.name).value = s.value;
        document.getElementById("value-" + s.name).textContent = fmt(s.value, F && F.sliders.includes(s) ? 6 : 4);
      }
      if (F) setFlight(flightBase);
      render();
    });
    render();
  }

  // The in-browser roots of many parameter sets at once: [[re...], [im...]] per set.
  function rootsBatch(family, sets) {
    return sets.map((p) => { const r = roots(family, p); return [r.re, r.im]; });
  }

  // Median time of one update, ms: compute() alone (timed in blocks of ten updates, the
  // browser's clock being coarse), and compute with the drawing.
  function benchmark(count) {
    const times = [], drawn = [], v = Object.assign({}, base), block = 10;
    for (let i = 0; i < count; i += block) {
      const t0 = performance.now();
      for (let k = i; k < i + block; k++) {
        const s = DATA.sliders[k % DATA.sliders.length];
        v[s.name] = s.min + (s.max - s.min) * ((k * 0.618034) % 1);
        compute(v);
      }
      times.push((performance.now() - t0) / block);
    }
    for (let i = 0; i < Math.min(count, 200); i++) {
      const t0 = performance.now(); render(); drawn.push(performance.now() - t0);
    }
    // A flight-condition update: the atmosphere, the conversion, then the same computation.
    const flown = [];
    for (let i = 0; F && i < count; i += block) {
      const t0 = performance.now();
      for (let k = i; k < i + block; k++) {
        const f = {};
        F.sliders.forEach((s, j) => { f[s.name] = s.min + (s.max - s.min) * (((k + j) * 0.618034) % 1); });
        compute(base, flownAt(f).parameters);
      }
      flown.push((performance.now() - t0) / block);
    }
    const median = (a) => { const b = a.slice().sort((x, y) => x - y); return b[Math.floor(b.length / 2)]; };
    return { compute: median(times), render: median(drawn), flight: F ? median(flown) : null, count: times.length * block };
  }

  window.addEventListener("DOMContentLoaded", build);
  // The flown parameters and roots at many flight points [[altitude, airspeed, weight]...]
  // (the browser-vs-Python test reads these).
  function flightBatch(points) {
    return points.map(([altitude, airspeed, weight]) => {
      const { at, parameters } = flownAt({ altitude, airspeed, weight }), roots = {};
      for (const family of Object.keys(DATA.families)) {
        const r = E.eigenvalues(model(DATA.families[family].form, parametersOf(family, base, parameters)).A);
        roots[family] = [r.re, r.im];
      }
      return { point: at, parameters, roots };
    });
  }

  return { DATA, values, flight, compute, roots, rootsBatch, flightBatch, render, benchmark, last: () => last };
})();
