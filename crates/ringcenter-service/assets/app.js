// The operator's page (docs/operator.md): one WebSocket (GET /api/stream, docs/protocol.md)
// feeds a state object; drawing happens once per animation frame and only for what changed,
// into canvases and DOM nodes made once, so a 10 Hz stream does not flicker. Plain script, no
// build step, nothing fetched from outside the station.
"use strict";

const PUSH_PHASES = new Set(["jump_in", "pause", "controlled_move"]);
// The reports' conventions (crates/ringcenter-report: polar.rs, svg.rs).
const MODEL_COLOUR = "#1f77b4";
const TOLERANCE_COLOUR = "#c00000";
const GRID = "#e3e3e3";
const MUTED = "#777";
const POLAR_FLOOR_M = 0.1e-6;

const token = new URLSearchParams(location.search).get("access_token");
const $ = (id) => document.getElementById(id);

// ---- state -------------------------------------------------------------------------------

const S = {
  connected: false,
  retryAt: 0,
  status: null,
  cycle: null, // the cycle view (GET /api/cycles/{id})
  cycleId: null,
  phase: null,
  t: 0,
  samples: [], // {theta_deg, r_mm} of the last two turns
  model: null, // newest model event
  validModel: null,
  pushes: new Map(), // number -> {plan, t, done, judged}
  pushesMade: 0,
  lastPushDoneT: -Infinity,
  afterLastPush: null, // first valid model after the last push
  nextPush: null,
  force: [], // [t, force_n] of the current push
  forcePush: null,
  final: null, // {offset_um, uncertainty_um}
  verdict: null,
  decidedBy: null,
  faults: [],
  result: null,
  roundness: null,
  timing: null,
};
const dirty = new Set(["all"]);
function touch(...what) {
  for (const w of what) dirty.add(w);
}

function resetCycle(id) {
  Object.assign(S, {
    cycleId: id, cycle: null, phase: null, t: 0, samples: [], model: null, validModel: null, pushes: new Map(), pushesMade: 0,
    lastPushDoneT: -Infinity, afterLastPush: null, nextPush: null, force: [], forcePush: null, final: null, verdict: null,
    decidedBy: null, faults: [], result: null, roundness: null,
  });
  touch("all");
}

// ---- talking to the station --------------------------------------------------------------

function api(path) {
  return token ? path + (path.includes("?") ? "&" : "?") + "access_token=" + encodeURIComponent(token) : path;
}

async function request(method, path, body) {
  const opts = { method, headers: {} };
  if (body !== undefined) {
    opts.headers["Content-Type"] = "application/json";
    opts.body = JSON.stringify(body);
  }
  const res = await fetch(api(path), opts);
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch (_) { json = { message: text }; }
  return { ok: res.ok, status: res.status, json };
}

async function loadCycle(id) {
  try {
    const r = await request("GET", "/api/cycles/" + id);
    if (r.ok && S.cycleId === id) {
      S.cycle = r.json;
      touch("verdict", "polar", "roundness");
      if (r.json.roundness && !S.roundness) loadRoundness(id);
    }
  } catch (_) { /* the stream's own reconnection will bring the state back */ }
}

async function loadRoundness(id) {
  try {
    const r = await request("GET", "/api/cycles/" + id + "/roundness");
    if (r.ok && S.cycleId === id) {
      S.roundness = r.json;
      touch("roundness");
    }
  } catch (_) { /* shown as not available */ }
}

let ws = null;
let lastHeard = 0;
let retries = 0;

function connect() {
  const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + api("/api/stream");
  const sock = new WebSocket(url);
  ws = sock;
  sock.onopen = () => {
    retries = 0;
    lastHeard = performance.now();
  };
  sock.onmessage = (m) => {
    lastHeard = performance.now();
    if (!S.connected) {
      S.connected = true;
      touch("connection", "controls");
    }
    let msg;
    try { msg = JSON.parse(m.data); } catch (_) { return; }
    handle(msg);
  };
  sock.onclose = () => {
    if (ws !== sock) return;
    ws = null;
    S.connected = false;
    retries += 1;
    const wait = Math.min(5000, 250 * 2 ** Math.min(retries, 5));
    S.retryAt = performance.now() + wait;
    touch("connection", "controls");
    setTimeout(connect, wait);
  };
  sock.onerror = () => { /* onclose follows and reconnects */ };
}

// A stream that stays silent is as good as lost: ping it, and drop it when nothing comes.
setInterval(() => {
  if (!ws || ws.readyState !== WebSocket.OPEN) return;
  if (performance.now() - lastHeard > 6000) {
    ws.close();
    return;
  }
  ws.send('{"type":"ping"}');
}, 2000);

function handle(msg) {
  switch (msg.type) {
    case "snapshot":
      S.status = msg.status;
      S.timing = msg.status.timing || null;
      if (msg.cycle) {
        resetCycle(msg.cycle.cycle.id);
        S.cycle = msg.cycle.cycle;
        S.t = msg.cycle.cycle.station_time_s;
        S.phase = msg.cycle.cycle.phase;
        applyEvents(msg.cycle.events);
        if (msg.cycle.live) applyLive([msg.cycle.live]);
        S.nextPush = msg.cycle.next_push;
        if (S.cycle.result) S.result = S.cycle.result;
        if (S.cycle.roundness) loadRoundness(S.cycle.id);
      } else {
        resetCycle(null);
      }
      touch("all");
      break;
    case "status":
      S.status = msg.status;
      if (msg.status.timing) S.timing = msg.status.timing;
      if (msg.status.cycle_id != null && msg.status.cycle_id !== S.cycleId) {
        resetCycle(msg.status.cycle_id);
        loadCycle(msg.status.cycle_id);
      }
      touch("status", "health", "controls");
      break;
    case "events":
      if (msg.cycle_id !== S.cycleId) {
        resetCycle(msg.cycle_id);
        loadCycle(msg.cycle_id);
      }
      S.t = Math.max(S.t, msg.t);
      applyEvents(msg.events);
      touch("status");
      break;
    case "live":
      if (msg.cycle_id !== S.cycleId) return;
      applyLive(msg.samples);
      if (!same(S.nextPush, msg.next_push)) {
        S.nextPush = msg.next_push;
        touch("polar", "pushes");
      }
      break;
    case "timing":
      S.timing = msg.timing;
      touch("health");
      break;
    case "cycle_ended":
      if (msg.cycle_id !== S.cycleId) return;
      S.result = msg.result;
      S.verdict = msg.verdict;
      S.nextPush = null;
      S.phase = "done";
      touch("verdict", "status", "polar", "pushes");
      loadCycle(msg.cycle_id);
      break;
    default:
      break; // pong, lagged (a snapshot follows), error: nothing to draw
  }
}

function same(a, b) {
  return JSON.stringify(a) === JSON.stringify(b);
}

function applyEvents(events) {
  for (const e of events) {
    S.t = Math.max(S.t, e.t);
    switch (e.event) {
      case "phase":
        S.phase = e.phase;
        break;
      case "sample":
        S.samples.push({ theta_deg: e.theta_deg, r_mm: e.r_mm });
        touch("revolution");
        break;
      case "model":
        S.model = e;
        if (e.valid) {
          S.validModel = e;
          if (e.t > S.lastPushDoneT && !S.afterLastPush) S.afterLastPush = e;
        }
        touch("revolution", "polar", "verdict");
        break;
      case "push_planned":
        push(e.number).plan = e;
        push(e.number).t = e.t;
        S.nextPush = null;
        touch("pushes", "polar");
        break;
      case "push_started":
        push(e.number).started = e.t;
        S.force = [];
        S.forcePush = e.number;
        touch("force", "pushes");
        break;
      case "push_done":
        push(e.number).done = e;
        S.pushesMade = Math.max(S.pushesMade, e.number);
        S.lastPushDoneT = e.t;
        S.afterLastPush = null;
        touch("pushes", "polar", "verdict");
        break;
      case "push_judged":
        push(e.number).judged = e;
        touch("pushes");
        break;
      case "centred":
      case "not_decidable":
        S.final = { offset_um: e.offset_um, uncertainty_um: e.uncertainty_um, rule: e.rule };
        touch("verdict");
        break;
      case "verdict":
        S.verdict = e.verdict;
        S.decidedBy = e.decided_by;
        touch("verdict");
        break;
      case "fault":
        S.faults.push(e);
        touch("health");
        break;
      default:
        break;
    }
  }
  // Keep the last two turns of samples: the current one is drawn, the one before greyed.
  if (S.samples.length) {
    const newest = S.samples[S.samples.length - 1].theta_deg;
    let cut = 0;
    while (cut < S.samples.length && newest - S.samples[cut].theta_deg > 720) cut++;
    if (cut) S.samples.splice(0, cut);
  }
}

function push(n) {
  if (!S.pushes.has(n)) S.pushes.set(n, { number: n });
  return S.pushes.get(n);
}

function applyLive(samples) {
  for (const s of samples) {
    S.t = Math.max(S.t, s.t);
    if (PUSH_PHASES.has(s.phase)) {
      if (S.force.length === 0 || s.t > S.force[S.force.length - 1][0]) S.force.push([s.t, s.force_n]);
      touch("force");
    }
  }
  // The live samples carry the servo's phase at 50 per second: the phase shown follows them.
  if (samples.length) {
    S.phase = samples[samples.length - 1].phase;
    touch("clock");
  }
}

// ---- commands ----------------------------------------------------------------------------

let partFileText = null;

function say(text, ok) {
  const m = $("command-message");
  m.textContent = text;
  m.className = ok ? "message ok" : "message";
}

async function command(name, path, body) {
  try {
    const r = await request("POST", path, body === undefined ? {} : body);
    if (r.ok) {
      say(name + ": accepted" + (r.json && r.json.id ? " (cycle " + r.json.id + ")" : ""), true);
    } else {
      say(name + " refused: " + ((r.json && r.json.message) || "HTTP " + r.status), false);
    }
    return r;
  } catch (e) {
    say(name + " not sent: the station cannot be reached (" + e.message + ")", false);
    return null;
  }
}

function startCycle() {
  const sel = $("part-select").value;
  let part = sel;
  if (sel === "__file__") {
    if (!partFileText) {
      say("choose a part file first", false);
      return;
    }
    part = partFileText;
  }
  const body = { part };
  const seed = $("seed").value.trim();
  if (seed !== "") {
    const n = Number(seed);
    if (!Number.isInteger(n) || n < 0) {
      say("seed '" + seed + "' must be a whole number of 0 or more", false);
      return;
    }
    body.seed = n;
  }
  command("start", "/api/cycles", body);
}

function estop() {
  command("E-stop", "/api/estop");
}

$("start").addEventListener("click", startCycle);
$("stop").addEventListener("click", () => command("stop", "/api/stop"));
$("reset").addEventListener("click", () => command("reset", "/api/reset"));
$("estop").addEventListener("click", estop);
// E-stop on the keyboard from anywhere on the page (Escape, or the Pause key), never behind a
// dialog.
document.addEventListener("keydown", (ev) => {
  if (ev.key === "Escape" || ev.key === "Pause") {
    ev.preventDefault();
    estop();
  }
});
$("part-select").addEventListener("change", () => {
  if ($("part-select").value === "__file__") $("part-file").click();
});
$("part-file").addEventListener("change", () => {
  const f = $("part-file").files[0];
  if (!f) return;
  f.text().then((text) => {
    partFileText = text;
    $("part-file-option").textContent = "part file: " + f.name;
    say("part file " + f.name + " read (" + text.length + " characters)", true);
  });
});

// ---- drawing -----------------------------------------------------------------------------

function fmt(v, p) {
  return v == null || !Number.isFinite(v) ? "-" : v.toFixed(p);
}

function setText(id, text) {
  const el = $(id);
  if (el.textContent !== text) el.textContent = text;
}

/// A canvas sized to its box and the screen's pixel ratio; returns its 2D context in CSS px.
function canvasOf(id) {
  const c = $(id);
  const r = c.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(r.width * dpr));
  const h = Math.max(1, Math.round(r.height * dpr));
  if (c.width !== w || c.height !== h) {
    c.width = w;
    c.height = h;
  }
  const g = c.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, r.width, r.height);
  g.font = "13px system-ui, sans-serif";
  return { g, w: r.width, h: r.height };
}

/// Ticks at 1, 2 or 5 times a power of ten covering [lo, hi].
function ticks(lo, hi, count) {
  const span = hi - lo || 1;
  const raw = span / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((k) => k * p).find((s) => s >= raw) || 10 * p;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return { step, values: out };
}

function tickLabel(v, step) {
  const d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(Math.min(d, 6));
}

/// Axes for an x-y plot in a box: returns the mapping. Every axis has its title with its unit.
function axes(g, box, xr, yr, xTitle, yTitle, xTicks) {
  const { x0, y0, x1, y1 } = box;
  const X = (v) => x0 + ((v - xr[0]) / (xr[1] - xr[0])) * (x1 - x0);
  const Y = (v) => y1 - ((v - yr[0]) / (yr[1] - yr[0])) * (y1 - y0);
  g.strokeStyle = GRID;
  g.lineWidth = 1;
  g.fillStyle = "#444";
  const xt = xTicks || ticks(xr[0], xr[1], 6);
  const yt = ticks(yr[0], yr[1], 5);
  g.textAlign = "center";
  g.textBaseline = "top";
  for (const v of xt.values) {
    const x = X(v);
    g.beginPath(); g.moveTo(x, y0); g.lineTo(x, y1); g.stroke();
    g.fillText(tickLabel(v, xt.step), x, y1 + 4);
  }
  g.textAlign = "right";
  g.textBaseline = "middle";
  for (const v of yt.values) {
    const y = Y(v);
    g.beginPath(); g.moveTo(x0, y); g.lineTo(x1, y); g.stroke();
    g.fillText(tickLabel(v, yt.step), x0 - 5, y);
  }
  g.strokeStyle = "#999";
  g.strokeRect(x0, y0, x1 - x0, y1 - y0);
  g.fillStyle = "#333";
  g.textAlign = "center";
  g.textBaseline = "bottom";
  g.fillText(xTitle, (x0 + x1) / 2, y1 + 36);
  g.save();
  g.translate(x0 - 52, (y0 + y1) / 2);
  g.rotate(-Math.PI / 2);
  g.textBaseline = "top";
  g.fillText(yTitle, 0, 0);
  g.restore();
  return { X, Y };
}

function range(values, pad) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (Number.isFinite(v)) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }
  if (!Number.isFinite(lo)) return [-1, 1];
  if (hi - lo < 1e-9) return [lo - 1, hi + 1];
  const p = (hi - lo) * pad;
  return [lo - p, hi + p];
}

/// A polyline; NaN breaks it.
function line(g, pts, X, Y, colour, width, dash) {
  g.strokeStyle = colour;
  g.lineWidth = width;
  g.setLineDash(dash || []);
  g.beginPath();
  let pen = false;
  for (const [x, y] of pts) {
    if (!Number.isFinite(x) || !Number.isFinite(y)) {
      pen = false;
      continue;
    }
    if (pen) g.lineTo(X(x), Y(y));
    else g.moveTo(X(x), Y(y));
    pen = true;
  }
  g.stroke();
  g.setLineDash([]);
}

function legend(g, x, y, entries) {
  g.textAlign = "left";
  g.textBaseline = "middle";
  // A backing so that the legend stays readable over the data.
  const wide = Math.max(...entries.map(([label]) => g.measureText(label).width)) + 36;
  g.fillStyle = "rgba(255, 255, 255, 0.85)";
  g.fillRect(x - 4, y - 9, wide, entries.length * 17 + 2);
  entries.forEach(([label, colour, dash], i) => {
    const yy = y + i * 17;
    g.strokeStyle = colour;
    g.lineWidth = 2;
    g.setLineDash(dash || []);
    g.beginPath(); g.moveTo(x, yy); g.lineTo(x + 22, yy); g.stroke();
    g.setLineDash([]);
    g.fillStyle = "#333";
    g.fillText(label, x + 28, yy);
  });
}

/// The model's reading at table angle theta: the circle seen through the roller tip
/// (ringcenter_station::Cycle::reading_of, surface_on_line of eq. 5.6), mm.
function modelReading(m, rollerMm, thetaDeg) {
  const e = m.offset_um * 1e-3;
  const R = m.radius_mm + rollerMm;
  const psi = ((m.direction_deg - thetaDeg) * Math.PI) / 180;
  const s = e * Math.sin(psi);
  return e * Math.cos(psi) + Math.sqrt(Math.max(0, R * R - s * s)) - rollerMm;
}

function drawRevolution() {
  const { g, w, h } = canvasOf("revolution-plot");
  const el = $("revolution-plot");
  const n = S.samples.length;
  const newest = n ? S.samples[n - 1].theta_deg : 0;
  const turnStart = 360 * Math.floor(newest / 360);
  const cur = S.samples.filter((s) => s.theta_deg >= turnStart);
  const prev = S.samples.filter((s) => s.theta_deg < turnStart && s.theta_deg >= turnStart - 360);
  el.dataset.samples = String(cur.length);
  const m = S.model;
  const roller = S.cycle ? S.cycle.roller_radius_mm : 0;
  const R = m ? m.radius_mm : cur.length ? cur.reduce((a, s) => a + s.r_mm, 0) / cur.length : 0;
  const deg = (s) => s.theta_deg - 360 * Math.floor(s.theta_deg / 360);
  const withBreaks = (list, f) => {
    const out = [];
    let last = -1;
    for (const s of list) {
      const d = deg(s);
      if (d < last) out.push([NaN, NaN]);
      out.push([d, f(s)]);
      last = d;
    }
    return out;
  };
  const measured = withBreaks(cur, (s) => (s.r_mm - R) * 1e3);
  const before = withBreaks(prev, (s) => (s.r_mm - R) * 1e3);
  const modelPts = [];
  if (m) for (let d = 0; d <= 360; d += 2) modelPts.push([d, (modelReading(m, roller, d) - R) * 1e3]);
  const resid = m ? withBreaks(cur, (s) => (s.r_mm - modelReading(m, roller, s.theta_deg)) * 1e3) : [];
  const top = { x0: 72, y0: 10, x1: w - 18, y1: h * 0.6 - 40 };
  const bot = { x0: 72, y0: h * 0.6 + 4, x1: w - 18, y1: h - 44 };
  const xt = { step: 60, values: [0, 60, 120, 180, 240, 300, 360] };
  const yTop = range(measured.concat(modelPts, before).map((p) => p[1]), 0.08);
  const a = axes(g, top, [0, 360], yTop, "", "r − R (µm)", xt);
  line(g, before, a.X, a.Y, "#c4c4c4", 1.2);
  line(g, measured, a.X, a.Y, MODEL_COLOUR, 1.6);
  if (m) line(g, modelPts, a.X, a.Y, "#d62728", 1.6);
  legend(g, top.x0 + 8, top.y0 + 12, [["measured, this turn", MODEL_COLOUR], ["previous turn", "#c4c4c4"], ["model (circle through the roller tip)", "#d62728"]]);
  const yBot = range(resid.map((p) => p[1]), 0.1);
  const b = axes(g, bot, [0, 360], yBot, "angle of the turn, table frame (°)", "measured − model (µm)", xt);
  line(g, resid, b.X, b.Y, "#555", 1.2);
  if (m && m.residual_rms_um > 0 && m.residual_rms_um < Math.max(Math.abs(yBot[0]), Math.abs(yBot[1]))) {
    line(g, [[0, m.residual_rms_um], [360, m.residual_rms_um]], b.X, b.Y, "#2ca02c", 1, [6, 4]);
    line(g, [[0, -m.residual_rms_um], [360, -m.residual_rms_um]], b.X, b.Y, "#2ca02c", 1, [6, 4]);
    legend(g, bot.x0 + 8, bot.y0 + 12, [["residual", "#555"], ["± the fit's residual RMS", "#2ca02c", [6, 4]]]);
  }
  const about = m
    ? "Newest model (" + (m.valid ? "valid" : "not valid") + "): offset " + fmt(m.offset_um, 2) + " µm at " + fmt(m.direction_deg, 1) +
      "°, radius " + fmt(m.radius_mm, 4) + " mm, " + m.points + " points over " + fmt(m.span_deg, 0) +
      "°. The fit states a residual RMS of " + fmt(m.residual_rms_um, 2) +
      " µm about its own model (circle + the form learnt on the first revolution, after the first push); the curve drawn is the circle, so the residual here still holds the part's form."
    : "No model yet: the first one comes after the part has turned through its window.";
  setText("model-about", about);
}

/// The history as the report draws it (ringcenter_report::polar): point k is the centre
/// after k pushes, from the model push k + 1 was planned from, and after the last push the
/// first valid model since.
function historyPoints() {
  const pts = [];
  for (const p of [...S.pushes.values()].sort((a, b) => a.number - b.number)) {
    if (p.plan) pts.push({ number: p.number - 1, dir: p.plan.direction_before_deg, r: p.plan.offset_before_um * 1e-6 });
  }
  const last = S.afterLastPush || (S.pushes.size === 0 ? S.validModel : null);
  if (last && !pts.some((p) => p.number === S.pushesMade)) pts.push({ number: S.pushesMade, dir: last.direction_deg, r: last.offset_um * 1e-6 });
  return pts;
}

function lengthLabel(m) {
  const um = m * 1e6;
  return um >= 999.5 ? +(um / 1e3).toPrecision(3) + " mm" : +um.toPrecision(3) + " µm";
}

function drawPolar() {
  const { g, w, h } = canvasOf("polar-history");
  const pts = historyPoints();
  $("polar-history").dataset.points = String(pts.length);
  const tol = S.cycle ? S.cycle.tolerance_um * 1e-6 : null;
  const lo = POLAR_FLOOR_M;
  const hi = 1.25 * Math.max(10 * (tol || 0), 10 * lo, ...pts.map((p) => p.r), S.nextPush ? S.nextPush.offset_before_um * 1e-6 : 0);
  // Room below for the two caption lines.
  const cx = w / 2;
  const cy = (h - 34) / 2 + 4;
  const rr = Math.min(w, h - 34) / 2 - 26;
  const disc = 0.08 * rr;
  const q = (r) => disc + (Math.log10(Math.max(r, lo) / lo) / Math.log10(hi / lo)) * (rr - disc);
  const at = (deg, r) => {
    const a = (deg * Math.PI) / 180;
    return [cx + q(r) * Math.cos(a), cy - q(r) * Math.sin(a)];
  };
  g.fillStyle = "#f2f2f2";
  g.beginPath(); g.arc(cx, cy, disc, 0, 2 * Math.PI); g.fill();
  g.strokeStyle = GRID;
  g.lineWidth = 1;
  g.textAlign = "center";
  g.textBaseline = "middle";
  for (let k = 0; k < 12; k++) {
    const a = (k * Math.PI) / 6;
    g.beginPath();
    g.moveTo(cx + disc * Math.cos(a), cy - disc * Math.sin(a));
    g.lineTo(cx + rr * Math.cos(a), cy - rr * Math.sin(a));
    g.stroke();
    g.fillStyle = MUTED;
    g.fillText(k * 30 + "°", cx + (rr + 16) * Math.cos(a), cy - (rr + 16) * Math.sin(a));
  }
  g.strokeStyle = "#bbb";
  g.beginPath(); g.arc(cx, cy, rr, 0, 2 * Math.PI); g.stroke();
  const rings = [];
  for (let e = Math.floor(Math.log10(lo)); 10 ** e <= hi * (1 + 1e-9); e++) if (10 ** e >= lo * (1 - 1e-9)) rings.push(10 ** e);
  g.strokeStyle = "#cfcfcf";
  for (const r of rings) {
    g.beginPath(); g.arc(cx, cy, q(r), 0, 2 * Math.PI); g.stroke();
  }
  if (tol) {
    g.strokeStyle = TOLERANCE_COLOUR;
    g.lineWidth = 1.5;
    g.setLineDash([6, 4]);
    g.beginPath(); g.arc(cx, cy, q(tol), 0, 2 * Math.PI); g.stroke();
    g.setLineDash([]);
  }
  // Ring labels along 15 deg (between two spokes), with a halo.
  g.font = "11px system-ui, sans-serif";
  for (const r of rings) {
    const a = (15 * Math.PI) / 180;
    const x = cx + q(r) * Math.cos(a);
    const y = cy - q(r) * Math.sin(a);
    g.lineWidth = 3;
    g.strokeStyle = "#fff";
    g.strokeText(lengthLabel(r), x, y);
    g.fillStyle = MUTED;
    g.fillText(lengthLabel(r), x, y);
  }
  // Connectors straight in (log radius, angle), the short way round: they show the order.
  g.strokeStyle = "#999";
  g.lineWidth = 1;
  g.beginPath();
  for (let i = 1; i < pts.length; i++) {
    const [p0, p1] = [pts[i - 1], pts[i]];
    const da = ((((p1.dir - p0.dir + 180) % 360) + 360) % 360) - 180;
    const [l0, l1] = [Math.log(Math.max(p0.r, lo)), Math.log(Math.max(p1.r, lo))];
    for (let j = 0; j <= 24; j++) {
      const f = j / 24;
      const [x, y] = at(p0.dir + f * da, Math.exp(l0 + f * (l1 - l0)));
      if (i === 1 && j === 0) g.moveTo(x, y);
      else g.lineTo(x, y);
    }
  }
  g.stroke();
  // The next push's plan, before it is made: from the model it was planned from, towards the
  // axis (its aim), dashed.
  if (S.nextPush) {
    const p = S.nextPush;
    const [x0, y0] = at(p.direction_before_deg, p.offset_before_um * 1e-6);
    const [x1, y1] = at(p.direction_before_deg, lo);
    g.strokeStyle = "#ff7f0e";
    g.lineWidth = 2;
    g.setLineDash([5, 4]);
    g.beginPath(); g.moveTo(x0, y0); g.lineTo(x1, y1); g.stroke();
    g.setLineDash([]);
    g.beginPath(); g.arc(x0, y0, 8, 0, 2 * Math.PI); g.stroke();
  }
  g.font = "bold 12px system-ui, sans-serif";
  for (const p of pts) {
    const [x, y] = at(p.dir, p.r);
    g.strokeStyle = MODEL_COLOUR;
    g.lineWidth = 2;
    g.beginPath();
    if (p.r < lo) {
      g.moveTo(x - 4, y - 3); g.lineTo(x + 4, y - 3); g.lineTo(x, y + 4); g.closePath();
    } else {
      g.arc(x, y, 5.5, 0, 2 * Math.PI);
    }
    g.stroke();
    const a = (p.dir * Math.PI) / 180;
    const tx = x + 13 * Math.cos(a);
    const ty = y - 13 * Math.sin(a);
    g.lineWidth = 3;
    g.strokeStyle = "#fff";
    g.strokeText(String(p.number), tx, ty);
    g.fillStyle = "#111";
    g.fillText(String(p.number), tx, ty);
  }
  g.font = "12px system-ui, sans-serif";
  g.textAlign = "left";
  const entries = [["model (the station's estimate)", MODEL_COLOUR], ["models in order", "#999"]];
  if (tol) entries.push(["tolerance " + lengthLabel(tol), TOLERANCE_COLOUR, [6, 4]]);
  entries.push(["next push, planned", "#ff7f0e", [5, 4]]);
  legend(g, 8, 12, entries);
  g.fillStyle = MUTED;
  g.textBaseline = "alphabetic";
  g.fillText("numbers: pushes made (0: the first measurement)", 8, h - 22);
  g.fillText("radius: offset, log scale; angle: table frame, CCW", 8, h - 6);
  const p = S.nextPush;
  setText(
    "next-push",
    p
      ? "Next: push " + p.number + " (rule " + p.rule + ") at table angle " + fmt(p.theta_start_deg, 1) + "°: " + fmt(p.distance_mm, 3) +
          " mm at " + fmt(p.velocity_mm_per_min, 0) + " mm/min, lead " + fmt(p.lead_angle_deg, 1) + "°, from a model of " +
          fmt(p.offset_before_um, 1) + " µm at " + fmt(p.direction_before_deg, 1) + "°."
      : "No push planned.",
  );
}

function drawForce() {
  const { g, w, h } = canvasOf("force-plot");
  const pts = S.force;
  const t0 = pts.length ? pts[0][0] : 0;
  const data = pts.map(([t, f]) => [t - t0, f]);
  const xr = [0, Math.max(0.05, data.length ? data[data.length - 1][0] : 1)];
  const yr = range(data.map((p) => p[1]).concat([0]), 0.1);
  const a = axes(g, { x0: 72, y0: 8, x1: w - 24, y1: h - 44 }, xr, yr, "time since the push started, station (s)", "force (N)");
  line(g, data, a.X, a.Y, "#9467bd", 1.5);
  g.fillStyle = MUTED;
  g.textAlign = "right";
  g.textBaseline = "top";
  g.fillText(S.forcePush ? "push " + S.forcePush : "no push yet", w - 18, 12);
}

function drawStatus() {
  const st = S.status;
  const stationPhase = st ? st.phase : "-";
  const el = $("station-state");
  if (el.textContent !== stationPhase) {
    el.textContent = stationPhase;
    el.className = "pill st-" + stationPhase;
  }
  setText("phase", S.phase || (st && st.cycle_phase) || "-");
  setText("elapsed", S.cycleId ? S.t.toFixed(2) + " s (station)" : "-");
  if (st) setText("station", st.station + " · speed " + st.speed + "× · protocol " + st.protocol_version);
  // Without the stream the page cannot tell what the station does: only the E-stop stays (it
  // is always enabled, and sent whatever the page knows).
  const live = st && S.connected;
  const running = live && st.phase === "running";
  $("start").disabled = !live || running || st.phase === "faulted";
  $("stop").disabled = !running;
  $("reset").disabled = !live || running;
}

function drawConnection() {
  const el = $("connection");
  const text = S.connected ? "connected" : "disconnected: reconnecting";
  if (el.textContent !== text) {
    el.textContent = text;
    el.className = "pill " + (S.connected ? "conn-on" : "conn-off");
  }
}

function drawVerdict() {
  const res = S.result;
  const v = S.verdict || (res && res.verdict) || null;
  const el = $("verdict");
  const word = v || (S.cycleId ? "running" : "-");
  if (el.textContent !== word) {
    el.textContent = word;
    el.className = "verdict v-" + (v || "none");
  }
  const off = res && res.final_offset_estimated_um != null ? res.final_offset_estimated_um : S.final ? S.final.offset_um : null;
  const unc = res && res.final_offset_uncertainty_um != null ? res.final_offset_uncertainty_um : S.final ? S.final.uncertainty_um : null;
  setText("final-offset-um", fmt(off, 2));
  setText("final-uncertainty-um", fmt(unc, 2));
  setText("tolerance", S.cycle ? fmt(S.cycle.tolerance_um, 1) + " µm (offset + uncertainty)" : "-");
  setText("decided-by", S.decidedBy || (res && res.decided_by) || "-");
  const m = S.validModel;
  setText("current-model", m ? fmt(m.offset_um, 2) + " µm at " + fmt(m.direction_deg, 1) + "° (± " + fmt(m.offset_std_um, 2) + " µm, 1σ)" : "-");
  setText("pushes-made", String(S.pushesMade));
  const c = S.cycle;
  setText("cycle-name", c ? "#" + c.id + " " + c.part + ", seed " + c.seed + ", start " + fmt(c.initial_offset_mm, 3) + " mm at " + fmt(c.initial_direction_deg, 1) + "°" : "-");
}

const pushRows = new Map();

function drawPushes() {
  const body = $("push-table").tBodies[0];
  const list = [...S.pushes.values()].sort((a, b) => a.number - b.number);
  const rows = list.map((p) => ({ key: "p" + p.number, planned: false, p: p.plan, t: p.t, done: p.done, judged: p.judged, number: p.number }));
  if (S.nextPush && !S.pushes.has(S.nextPush.number)) rows.push({ key: "next", planned: true, p: S.nextPush, number: S.nextPush.number });
  const keep = new Set(rows.map((r) => r.key));
  for (const [k, tr] of pushRows) {
    if (!keep.has(k)) {
      tr.remove();
      pushRows.delete(k);
    }
  }
  for (const r of rows) {
    let tr = pushRows.get(r.key);
    if (!tr) {
      tr = document.createElement("tr");
      for (let i = 0; i < 11; i++) tr.appendChild(document.createElement("td"));
      pushRows.set(r.key, tr);
    }
    body.appendChild(tr); // keeps the order; a node already in place only moves
    tr.className = r.planned ? "planned" : "";
    const p = r.p || {};
    const cells = [
      r.planned ? r.number + " (planned)" : String(r.number),
      p.rule || "-",
      r.planned ? "-" : fmt(r.t, 2),
      fmt(p.offset_before_um, 1),
      fmt(p.direction_before_deg, 1),
      fmt(p.distance_mm, 3),
      fmt(p.velocity_mm_per_min, 0),
      fmt(p.lead_angle_deg, 1),
      r.done ? fmt(r.done.peak_force_n, 1) : "-",
      r.judged ? fmt(r.judged.offset_after_um, 1) : "-",
      r.judged ? fmt(r.judged.direction_after_deg, 1) : "-",
    ];
    cells.forEach((text, i) => {
      if (tr.cells[i].textContent !== text) tr.cells[i].textContent = text;
    });
  }
}

function us(summary) {
  return summary ? fmt(summary.p99_us, 0) + " µs" : "-";
}

function drawHealth() {
  const t = S.timing;
  setText("t-misses", t ? String(t.deadline_misses) : "-");
  setText("t-overruns", t ? String(t.overruns) : "-");
  setText("t-wake", t ? us(t.wake_latency) : "-");
  setText("t-tick", t ? us(t.tick) : "-");
  setText("t-servo", t ? fmt(t.servo_rate_hz, 0) + " Hz, period " + fmt(t.period_us, 0) + " µs wall at " + t.speed + "×" + (t.servo_fifo ? ", SCHED_FIFO" : "") : "-");
  setText("t-dropped", t ? t.events_dropped + " / " + t.live_dropped : "-");
  const rt = S.status && S.status.realtime;
  setText("t-rt", rt ? (rt.granted ? "granted" : "not granted: " + (rt.warning || "")) : "-");
  const box = $("faults");
  const list = [];
  const sf = S.status && S.status.fault;
  if (sf) list.push({ head: (S.status.phase === "faulted" ? "holds the station: " : "ended the last cycle: ") + sf.reason, cat: sf.stop_category, detail: sf.detail });
  for (const f of S.faults) if (!sf || f.reason !== sf.reason) list.push({ head: "cycle fault: " + f.reason, cat: f.stop_category, detail: f.detail });
  const html = list.length
    ? list.map((f) => '<div class="fault"><b>' + esc(f.head) + "</b> (stop category " + f.cat + ")" + (f.detail ? "<br>" + esc(detailWords(f.detail)) : "") + "</div>").join("")
    : "none";
  if (box.innerHTML !== html) box.innerHTML = html;
}

function detailWords(detail) {
  try {
    const d = JSON.parse(detail);
    return Object.entries(d).map(([k, v]) => k.replace(/_/g, " ") + ": " + (typeof v === "number" ? +v.toPrecision(4) : JSON.stringify(v))).join(", ");
  } catch (_) {
    return detail;
  }
}

function esc(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
}

function drawRoundness() {
  const r = S.roundness;
  const c = S.cycle;
  const link = $("report-link");
  if (c && c.report) {
    link.href = api("/api/cycles/" + c.id + "/report");
    link.textContent = "The HTML report of cycle " + c.id;
    link.hidden = false;
  } else {
    link.hidden = true;
  }
  const kv = $("roundness-kv");
  const table = $("roundness-table");
  if (!r) {
    $("roundness-profile").innerHTML = "";
    $("roundness-spectrum").innerHTML = "";
    kv.innerHTML = "";
    table.tHead.innerHTML = "";
    table.tBodies[0].innerHTML = "";
    setText("roundness-about", c && c.state === "done" ? "This cycle ended without a full final revolution: no roundness record." : "Shown when a cycle has ended with a full final revolution.");
    return;
  }
  setText("roundness-about", "Cycle " + S.cycleId + ": the final revolution (roller runout removed, filtered) against the four reference circles, and its harmonic spectrum, as the HTML report draws them.");
  $("roundness-profile").innerHTML = r.profile_svg;
  $("roundness-spectrum").innerHTML = r.spectrum_svg;
  const pairs = [
    ["filter", r.filter],
    ["points", r.points + " (" + r.nyquist_upr + " UPR resolvable)"],
    ["MMC radius about the axis", fmt(r.mmc_radius_mm, 4) + " mm"],
    ["MMC radius about the part's centre", fmt(r.mmc_radius_about_centre_mm, 4) + " mm"],
    ["roller runout removed", r.runout || "-"],
    ["strongest harmonics", r.harmonics.slice(0, 5).map((h) => h.upr + " UPR " + fmt(h.amplitude_um, 3) + " µm").join(", ") || "-"],
  ];
  kv.innerHTML = pairs.map(([k, v]) => "<dt>" + esc(k) + "</dt><dd>" + esc(v) + "</dd>").join("");
  table.tHead.innerHTML = "<tr>" + r.reference_headers.map((h) => "<th>" + esc(h) + "</th>").join("") + "</tr>";
  table.tBodies[0].innerHTML = r.references.map((row) => "<tr>" + row.map((v) => "<td>" + esc(v) + "</td>").join("") + "</tr>").join("");
}

function drawParts() {
  const sel = $("part-select");
  const parts = (S.status && S.status.parts) || [];
  const have = [...sel.options].filter((o) => o.value !== "__file__").map((o) => o.value);
  if (same(have, parts)) return;
  const chosen = sel.value;
  sel.innerHTML = "";
  for (const p of parts) sel.add(new Option(p, p));
  const f = new Option("part file…", "__file__");
  f.id = "part-file-option";
  sel.add(f);
  if (chosen && [...sel.options].some((o) => o.value === chosen)) sel.value = chosen;
}

function frame() {
  if (dirty.size) {
    const now = new Set(dirty);
    dirty.clear();
    const has = (k) => now.has("all") || now.has(k);
    if (has("status") || has("clock") || has("controls")) drawStatus();
    if (has("connection") || has("status")) drawConnection();
    if (has("status")) drawParts();
    if (has("revolution")) drawRevolution();
    if (has("polar")) drawPolar();
    if (has("force")) drawForce();
    if (has("verdict")) drawVerdict();
    if (has("pushes")) drawPushes();
    if (has("health") || has("status")) drawHealth();
    if (has("roundness")) drawRoundness();
  }
  requestAnimationFrame(frame);
}

window.addEventListener("resize", () => touch("all"));
connect();
requestAnimationFrame(frame);
