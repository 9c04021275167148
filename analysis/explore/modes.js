// Ports to the browser of smallpert's mode naming (analysis/linear/classify.py and
// modes.py), its flying-qualities metrics and rating (analysis/flying_qualities/), and the
// step responses. Every constant, name and limit comes from the page's data (emitted by
// analysis/explore/data.py from the Python modules and mil_f_8785c.toml); none is typed here.
"use strict";
var EXPLORER_MODES = (function () {
  const E = EXPLORER;

  function modulus(re, im) { return Math.hypot(re, im); }

  // Stable order of the four roots by key (ties in the given order), as classify._order.
  function order(key) {
    return [0, 1, 2, 3].sort((a, b) => (key[a] - key[b]) || (a - b));
  }

  // Conjugate pairs and single real roots (modes._units), pairs with the positive root first.
  function units(re, im) {
    const used = new Set(), out = [];
    for (let i = 0; i < re.length; i++) {
      if (used.has(i)) continue;
      used.add(i);
      if (im[i] !== 0) {
        let partner = -1, best = Infinity;
        for (let j = 0; j < re.length; j++) {
          if (used.has(j)) continue;
          const d = modulus(re[j] - re[i], im[j] + im[i]);
          if (d < best) { best = d; partner = j; }
        }
        used.add(partner);
        out.push(im[i] > 0 ? [i, partner] : [partner, i]);
      } else out.push([i]);
    }
    return out;
  }

  function classifyLongitudinal(im, r, N) {
    const ids = N.codes;
    r = r.map((x) => (Number.isNaN(x) ? 1 : x));
    const o = order(r), rs = o.map((k) => r[k]), pair = o.map((k) => im[k] !== 0);
    const coupled = pair[1] && !pair[0];
    const sorted = coupled ? [ids.PS, ids.TH, ids.TH, ids.SS] : [ids.SP, ids.SP, ids.PH, ids.PH];
    const speed = rs.map((x) => x < 1 / N.speedRatioLimit);
    const incidence = rs.map((x) => x > N.speedRatioLimit);
    const pitchReason = (k) => (speed[k] ? 0 : 1), speedReason = (k) => (incidence[k] ? 0 : 2);
    const thirdReason = (k) => (speed[k] ? 3 : incidence[k] ? 4 : 0);
    const reasons = [pitchReason(0), coupled ? thirdReason(1) : pitchReason(1),
      coupled ? thirdReason(2) : speedReason(2), speedReason(3)];
    return unsort(o, sorted, reasons);
  }

  function classifyLateral(im, s, h, N) {
    const ids = N.codes, C = N.sideslipContrast;
    s = s.map((x) => (Number.isNaN(x) ? 0 : x));
    const o = order(s.map((x) => -x));
    const ss = o.map((k) => s[k]), hs = o.map((k) => h[k]), pair = o.map((k) => im[k] !== 0);
    const straddle = pair[1] && !pair[0], coupled = pair[3], realPair = !coupled;
    const ha = straddle ? hs[0] : hs[2], hb = hs[3], spiralIsB = hb >= ha;
    const aCode = realPair ? (spiralIsB ? ids.ROLL : ids.SPIRAL) : ids.LP;
    const bCode = realPair ? (spiralIsB ? ids.SPIRAL : ids.ROLL) : ids.LP;
    const sorted = [straddle ? aCode : ids.DR, ids.DR, straddle ? ids.DR : aCode, bCode];
    const unclear = realPair && !(Math.max(ha, hb) >= C * Math.min(ha, hb));
    const limit = (straddle ? ss[2] : ss[1]) / C;
    const competeA = (straddle ? ss[0] : ss[2]) > limit, competeB = ss[3] > limit;
    const dutch = competeA || competeB ? 5 : 0;
    const aReason = competeA ? 6 : unclear ? 7 : 0, bReason = competeB ? 6 : unclear ? 7 : 0;
    const reasons = [straddle ? aReason : dutch, dutch, straddle ? dutch : aReason, bReason];
    return unsort(o, sorted, reasons);
  }

  function unsort(o, codes, reasons) {
    const c = new Array(4), r = new Array(4);
    o.forEach((k, i) => { c[k] = codes[i]; r[k] = reasons[i]; });
    return { codes: c, reasons: r };
  }

  // Named modes of Ã (4×4): the roots, one eigenvector per root, the naming rule, then the
  // figures of each mode (modes._make_mode).
  function namedModes(family, At, states, alpha0, N) {
    const lam = E.eigenvalues(At), re = lam.re, im = lam.im;
    const groups = units(re, im);
    for (const g of groups) if (g.length === 2) { re[g[1]] = re[g[0]]; im[g[1]] = -im[g[0]]; }
    const vectors = re.map((_, k) => E.nullVector(At, re[k], im[k]));
    const comp = (k, name) => { const i = states.indexOf(name); return [vectors[k].re[i], vectors[k].im[i]]; };
    let named, content = [];
    if (family === "longitudinal") {
      const c = Math.cos(alpha0), s = Math.sin(alpha0);
      content = re.map((_, k) => {
        const [ur, ui] = comp(k, "u"), [wr, wi] = comp(k, "w");
        return modulus(c * ur + s * wr, c * ui + s * wi) / modulus(c * wr - s * ur, c * wi - s * ui);
      });
      for (const g of groups) if (g.length === 2) content[g[1]] = content[g[0]];
      named = classifyLongitudinal(im, content, N);
    } else {
      const share = [], heading = [];
      re.forEach((_, k) => {
        const b = modulus(...comp(k, "beta")), bank = modulus(...comp(k, "phi"));
        const psi = modulus(...comp(k, "r")) / Math.max(modulus(re[k], im[k]), 1e-300);
        share.push(b / Math.sqrt(b * b + bank * bank + psi * psi)); heading.push(psi / bank);
      });
      for (const g of groups) if (g.length === 2) { share[g[1]] = share[g[0]]; heading[g[1]] = heading[g[0]]; }
      named = classifyLateral(im, share, heading, N);
      content = share;
    }
    const names = N.names[family], found = {};
    named.codes.forEach((code, k) => { (found[names[code]] = found[names[code]] || []).push(k); });
    let largest = 1;
    re.forEach((_, k) => { largest = Math.max(largest, modulus(re[k], im[k])); });
    const tolerance = N.neutralTolerance * largest;
    const modes = Object.keys(found).sort((a, b) => N.order.indexOf(a) - N.order.indexOf(b)).map((name) => {
      const idx = found[name];
      const why = [...new Set(idx.filter((k) => named.reasons[k]).map((k) => N.ambiguity[named.reasons[k]]))];
      const mode = figures(name, idx.map((k) => [re[k], im[k]]), tolerance);
      mode.ambiguous = why.length ? why.join("; ") : null;
      const up = idx.find((k) => im[k] >= 0);
      if (family === "lateral" && up !== undefined) {
        const phi = modulus(...comp(up, "phi")), beta = modulus(...comp(up, "beta"));
        mode.phiBeta = beta > 0 ? phi / beta : null;
      }
      return mode;
    });
    return { re, im, modes };
  }

  function figures(name, roots, tolerance) {
    const sigma = Math.max(...roots.map((z) => z[0]));
    const status = Math.abs(sigma) <= tolerance ? "neutral" : sigma > 0 ? "divergent" : "convergent";
    const m = { name, roots, status, omega: null, zeta: null, timeConstant: null, period: null,
      timeToHalf: status === "convergent" ? E.LN2 / -sigma : null,
      timeToDouble: status === "divergent" ? E.LN2 / sigma : null };
    if (roots.length === 1) {
      const l = roots[0][0];
      if (Math.abs(l) > tolerance) { m.omega = Math.abs(l); m.zeta = l > 0 ? -1 : 1; m.timeConstant = -1 / l; } else m.omega = 0;
    } else if (roots[0][1] !== 0) {
      m.omega = modulus(roots[0][0], roots[0][1]);
      m.zeta = m.omega > 0 ? -roots[0][0] / m.omega : null;
      m.period = 2 * Math.PI / Math.abs(roots[0][1]);
    } else {
      const product = roots[0][0] * roots[1][0];
      if (product > 0) { m.omega = Math.sqrt(product); m.zeta = -(roots[0][0] + roots[1][0]) / (2 * m.omega); }
    }
    return m;
  }

  // The rated quantities (metrics.metrics_from_modes and FlyingQualityMetrics.quantities).
  function quantities(longModes, latModes, nAlpha) {
    const found = {};
    for (const m of (longModes || []).concat(latModes || [])) found[m.name] = m;
    const q = {}, why = {};
    const missing = (names, reason) => names.forEach((n) => { q[n] = null; why[n] = reason; });
    const oscillatory = (m) => m && m.roots.length === 2 && m.roots[0][1] !== 0;
    const t2 = (m) => (m.status === "divergent" ? m.timeToDouble : Infinity);
    const sp = found["short period"];
    if (sp && sp.omega !== null) { q.short_period_damping = sp.zeta; q.short_period_frequency = sp.omega; }
    else missing(["short_period_damping", "short_period_frequency"], "no short-period frequency");
    const ph = found["phugoid"];
    if (oscillatory(ph)) { q.phugoid_damping = ph.zeta; q.phugoid_frequency = ph.omega; q.phugoid_time_to_double = t2(ph); }
    else missing(["phugoid_damping", "phugoid_frequency", "phugoid_time_to_double"], "no oscillatory phugoid");
    const dr = found["dutch roll"];
    q.dutch_roll_phi_beta = null; why.dutch_roll_phi_beta = "no oscillatory Dutch roll";
    if (oscillatory(dr)) { q.dutch_roll_damping = dr.zeta; q.dutch_roll_frequency = dr.omega; q.dutch_roll_phi_beta = dr.phiBeta; }
    else missing(["dutch_roll_damping", "dutch_roll_frequency"], "no oscillatory Dutch roll identified");
    const roll = found["roll"], spiral = found["spiral"];
    if (roll && roll.timeConstant !== null) q.roll_time_constant = roll.timeConstant;
    else missing(["roll_time_constant"], "no roll mode");
    if (spiral && spiral.roots.length === 1) q.spiral_time_to_double = t2(spiral);
    else missing(["spiral_time_to_double"], "no spiral mode");
    q.load_factor_per_alpha = nAlpha;
    why.load_factor_per_alpha = "n/α undefined";
    const w = q.short_period_frequency;
    q.control_anticipation_parameter = nAlpha !== null && w !== null && nAlpha > 0 ? w * w / nAlpha : null;
    why.control_anticipation_parameter = nAlpha !== null && nAlpha <= 0 ? "n/α is not positive" : why.short_period_frequency || why.load_factor_per_alpha;
    q.dutch_roll_zeta_omega = q.dutch_roll_damping !== null && q.dutch_roll_frequency !== null ? q.dutch_roll_damping * q.dutch_roll_frequency : null;
    why.dutch_roll_zeta_omega = why.dutch_roll_damping;
    return { q, why };
  }

  // One criterion against its three emitted rows (levels._rate_criterion): the best Level
  // whose limits all hold, 4 for worse than Level 3, 0 for not rated. Its deciding limit
  // (levels.CriterionRating.deciding): at Level 1 the one nearest to failing, at Level 2
  // or 3 the most missed of the Level above, worse than Level 3 the most missed of Level 3.
  function rateCriterion(c, q, why, cls) {
    const relative = (m, v) => (v !== 0 ? m / Math.abs(v) : m !== 0 ? Math.sign(m) * Infinity : 0);
    const least = (checks) => checks.reduce((a, b) => (a === null || b.relative < a.relative ? b : a), null);
    let failedLast = [];
    for (const row of c.rows) {
      const absent = row.limits.find((l) => q[l.quantity] === null || q[l.quantity] === undefined);
      if (absent) return { key: c.key, title: c.title, level: 0, reason: why[absent.quantity] };
      const checks = row.limits.map((l) => {
        const x = q[l.quantity];
        let v = l.value;
        const inc = c.increase;
        if (inc && l.quantity === inc.quantity && q.dutch_roll_frequency !== null && q.dutch_roll_phi_beta !== null) {
          const s = q.dutch_roll_frequency * q.dutch_roll_frequency * q.dutch_roll_phi_beta;
          if (s > inc.threshold) v += inc.coefficients[row.level - 1] * (s - inc.threshold);
        }
        let met = l.bound === "min" ? (l.exclusive ? x > v : x >= v) : (l.exclusive ? x < v : x <= v);
        const ce = c.ceiling;
        if (!met && ce && ce.classes.includes(cls) && ce.replaces.includes(l.quantity)) {
          const ok = q[ce.quantity];
          if (ok !== null && ok >= ce.value) met = true;
        }
        const margin = l.bound === "min" ? x - v : v - x;
        return { level: row.level, quantity: l.quantity, bound: l.bound, exclusive: l.exclusive, value: v, measured: x, margin, relative: relative(margin, v), met };
      });
      if (checks.every((k) => k.met)) return { key: c.key, title: c.title, level: row.level, deciding: row.level === 1 ? least(checks) : least(failedLast) };
      failedLast = checks.filter((k) => !k.met);
    }
    return { key: c.key, title: c.title, level: 4, deciding: least(failedLast) };
  }

  // exp(X) of a small n×n matrix (flat, row-major) by scaling and squaring with a Taylor
  // series (16 terms after scaling to norm ≤ 1/2: truncation below 1e-20).
  function expm(X, n) {
    let norm = 0;
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let j = 0; j < n; j++) s += Math.abs(X[i * n + j]);
      norm = Math.max(norm, s);
    }
    const k = Math.max(0, Math.ceil(Math.log2(norm / 0.5)));
    const f = Math.pow(2, -k), A = new Float64Array(n * n);
    for (let i = 0; i < n * n; i++) A[i] = X[i] * f;
    let term = new Float64Array(n * n), sum = new Float64Array(n * n), tmp = new Float64Array(n * n);
    for (let i = 0; i < n; i++) { term[i * n + i] = 1; sum[i * n + i] = 1; }
    for (let m = 1; m <= 16; m++) {
      mul(term, A, tmp, n);
      for (let i = 0; i < n * n; i++) { term[i] = tmp[i] / m; sum[i] += term[i]; }
    }
    for (let i = 0; i < k; i++) { mul(sum, sum, tmp, n); const t = sum; sum = tmp; tmp = t; }
    return sum;
  }

  function mul(P, Q, R, n) {
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        let v = 0;
        for (let k = 0; k < n; k++) v += P[i * n + k] * Q[k * n + j];
        R[i * n + j] = v;
      }
    }
  }

  // States after a step of input `inp` (exact zero-order-hold discretisation of
  // ẋ = Ãx + B̃u: exp of [[Ã, B̃], [0, 0]]·dt), `steps` steps over `horizon` seconds;
  // returns a function giving the response of one output row of C.
  function stepResponse(At, Bt, inp, size, horizon, steps) {
    const n = At.length, m = n + 1, dt = horizon / steps, aug = new Float64Array(m * m);
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) aug[i * m + j] = At[i][j] * dt;
      aug[i * m + n] = Bt[i][inp] * dt;
    }
    const F = expm(aug, m), xs = new Float64Array((steps + 1) * n);
    for (let s = 0; s < steps; s++) {
      const now = s * n, next = now + n;
      for (let i = 0; i < n; i++) {
        let v = F[i * m + n] * size;
        for (let j = 0; j < n; j++) v += F[i * m + j] * xs[now + j];
        xs[next + i] = v;
      }
    }
    return (row) => {
      const y = new Array(steps + 1);
      for (let s = 0; s <= steps; s++) {
        let v = 0;
        for (let j = 0; j < n; j++) v += row[j] * xs[s * n + j];
        y[s] = v;
      }
      return y;
    };
  }

  return { namedModes, quantities, rateCriterion, stepResponse, expm, units };
})();
