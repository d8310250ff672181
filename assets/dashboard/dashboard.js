// cycletune dashboard: reads the JSON routes of this service (same origin only) and draws
// tables and inline SVG plots; the cells page polls, a session page follows the session's
// server-sent events. No library, no external request.
"use strict";

const POLL_MS = 1500;
const FALLBACK_POLL_MS = 15000; // session page: events say when to refresh, this is a safety net
const NEAR_LIMIT = 0.05; // share of a point's temperature headroom under which it is "near"
// A running session whose gateway posted nothing for this long is flagged as stalled.
const STALLED_AFTER_MS = 5 * 60 * 1000;
const SVG_NS = "http://www.w3.org/2000/svg";
const MINUS = "\u2212";

// The login page, with this page to come back to.
function toLogin() {
  const back = location.pathname + location.search;
  location.assign(`/login?next=${encodeURIComponent(back)}`);
}

// GET a JSON route; null for 204/404 (nothing there yet), an Error for anything else. Without a
// valid token (401) the page goes to the login.
async function getJson(path) {
  const response = await fetch(path, { cache: "no-store", headers: { accept: "application/json" } });
  if (response.status === 401) {
    toLogin();
    throw new Error("not logged in");
  }
  if (response.status === 204 || response.status === 404 || response.status === 409) return null;
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
  return response.json();
}

// Session routes may wrap their payload; accept a bare array or the first array property.
function listOf(body) {
  if (!body) return [];
  if (Array.isArray(body)) return body;
  for (const value of Object.values(body)) if (Array.isArray(value)) return value;
  return [];
}

// A session body carries the engine's status under "progress"; its own lifecycle "state"
// (which knows about pauses and cancels) wins over the engine's.
function statusOf(body) {
  if (!body) return null;
  const progress = body.progress && typeof body.progress === "object" ? body.progress : {};
  const merged = { ...progress, ...body };
  delete merged.progress;
  return merged;
}

function sessionId(item) {
  return item.session_id ?? item.id;
}

function isNumber(value) {
  return typeof value === "number" && Number.isFinite(value);
}

// A number with a true minus sign, so that "−0.8" reads the same on every page.
function signed(text) {
  return text.startsWith("-") ? MINUS + text.slice(1) : text;
}

function fmt(value, digits) {
  return isNumber(value) ? signed(value.toFixed(digits)) : "—";
}

// Seconds with their unit, or a dash alone when there is no value yet.
function seconds(value) {
  return isNumber(value) ? `${fmt(value, 3)} s` : "—";
}

function pct(value) {
  return isNumber(value) ? `${signed((100 * value).toFixed(1))} %` : "—";
}

function el(tag, attrs, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value !== undefined && value !== null) node.setAttribute(key, value);
  }
  for (const child of children) node.append(child instanceof Node ? child : String(child));
  return node;
}

function svg(tag, attrs, text) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [key, value] of Object.entries(attrs || {})) node.setAttribute(key, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

// ---- safety: one reading of a point's margin for every page ------------------------------

// The three safety states, each with its symbol and words; colour only repeats them.
const SAFETY = {
  over: { level: "over", symbol: "✖", words: "over limit" },
  near: { level: "near", symbol: "▲", words: "near limit" },
  ok: { level: "ok", symbol: "✔", words: "ok" },
};

// The safety state of a margin (share of a point's temperature headroom still unused).
function safetyOf(margin) {
  if (!isNumber(margin)) return null;
  if (margin < 0) return SAFETY.over;
  if (margin < NEAR_LIMIT) return SAFETY.near;
  return SAFETY.ok;
}

// Margin of point j from its scaled constraint c̃_j = (T_pred − T_max)/headroom: −c̃_j.
function marginsOf(constraints) {
  return (constraints || []).map((scaled) => (isNumber(scaled) ? -scaled : null));
}

// The one badge of a point's margin, the same on the cells page, the session page and the
// evaluation table: `✖ P1 −0.8 % over limit`, `▲ P2 3.4 % near limit`, `✔ P1 37.0 % ok`.
function safetyBadge(point, margin) {
  const state = safetyOf(margin);
  const name = `P${point + 1}`;
  if (!state) return el("span", { class: "safety" }, `${name} —`);
  return el("span", {
    class: `safety ${state.level}`,
    "data-safety": state.level,
    "aria-label": `point ${point + 1}: ${pct(margin)} of headroom left, ${state.words}`,
  }, `${state.symbol} ${name} ${pct(margin)} ${state.words}`);
}

// The worst state of a list of margins, for alerts and sorting.
function worstSafety(margins) {
  const states = margins.map(safetyOf).filter(Boolean);
  if (states.includes(SAFETY.over)) return SAFETY.over;
  if (states.includes(SAFETY.near)) return SAFETY.near;
  return states.length ? SAFETY.ok : null;
}

function marginList(constraints) {
  const list = el("ul", { class: "margins" });
  marginsOf(constraints).forEach((margin, point) => list.append(el("li", {}, safetyBadge(point, margin))));
  if (!list.childElementCount) list.append(el("li", {}, "—"));
  return list;
}

// Why a session ended, in words.
const STOP_WORDS = {
  converged: "converged: every motion is held by a limit",
  max_cycles: "cycle budget used up",
  outer_iterations_exhausted: "outer iterations used up",
  penalty_too_weak: "the penalty could not enforce the limits",
  infeasible_start: "no start within the limits was found",
  too_many_aborted_cycles: "too many aborted cycles",
  optimizer_failed: "the optimizer failed",
  no_improvement: "no further improvement beyond the noise",
  trust_region_exhausted: "the search step became too small",
};

function stopWords(reason) {
  if (!reason) return null;
  return STOP_WORDS[reason] || reason.replace(/_/g, " ");
}

function stateCell(state) {
  return el("td", { class: state ? `state-${state}` : "" }, state ? state.replace(/_/g, " ") : "no session");
}

function setUpdated(text) {
  document.getElementById("updated").textContent = text;
}

// ---- cells page -------------------------------------------------------------------------

// What needs an engineer's attention on a cell, most urgent first: a point over its limit, a
// failed session, a running session whose gateway has gone quiet.
function alertsOf(status, now) {
  if (!status) return [];
  const alerts = [];
  if (worstSafety(marginsOf(status.constraints)) === SAFETY.over) alerts.push("over limit");
  if (status.state === "failed") alerts.push("failed");
  const updated = Date.parse(status.updated_at);
  if (status.state === "running" && Number.isFinite(updated) && now - updated > STALLED_AFTER_MS) {
    alerts.push(`stalled gateway (${Math.round((now - updated) / 60000)} min)`);
  }
  return alerts;
}

// One row of the cells page from one entry of GET /v1/fleet.
function cellRow(cell, now) {
  const status = statusOf(cell.session);
  const alerts = alertsOf(status, now);
  const row = el("tr", { "data-cell": cell.cell_id, class: alerts.length ? "alert" : null });
  row.append(el("th", { scope: "row" }, cell.name ?? `cell ${cell.cell_id}`));
  const alertCell = el("td", { class: alerts.length ? "alerts" : "" }, alerts.length ? `⚠ ${alerts.join("; ")}` : "—");
  if (!status) {
    row.append(alertCell, el("td", {}, "—"), stateCell(null));
    for (let i = 0; i < 4; i += 1) row.append(el("td", { class: "num" }, "—"));
    row.append(el("td", {}, "—"));
    return row;
  }
  const id = sessionId(status);
  const budget = status.spec && status.spec.stop ? status.spec.stop.max_cycles : null;
  row.append(
    alertCell,
    el("td", {}, el("a", { href: `/sessions/${id}` }, `session ${id}`)),
    stateCell(status.state),
    el("td", { class: "num" }, `${status.cycles_used ?? "—"}${isNumber(budget) ? ` / ${budget}` : ""}`),
    el("td", { class: "num" }, fmt(status.current_cycle_time_s, 3)),
    el("td", { class: "num" }, fmt(status.best_cycle_time_s, 3)),
    el("td", { class: "num" }, pct(status.gain)),
    el("td", {}, marginList(status.constraints)),
  );
  return row;
}

// Sort keys of the cells page; within a page, as the fleet route pages by cell key.
const CELL_SORTS = {
  alerts: (cell, now) => [-alertsOf(statusOf(cell.session), now).length, -safetyRank(cell), cell.name || ""],
  name: (cell) => [(cell.name || "").toLowerCase()],
  state: (cell) => [cell.session ? cell.session.state : "~"],
  gain: (cell) => {
    const status = statusOf(cell.session);
    return [status && isNumber(status.gain) ? -status.gain : Infinity];
  },
  margin: (cell) => {
    const margins = marginsOf(statusOf(cell.session) && statusOf(cell.session).constraints).filter(isNumber);
    return [margins.length ? Math.min(...margins) : Infinity];
  },
};

function safetyRank(cell) {
  const status = statusOf(cell.session);
  const worst = status ? worstSafety(marginsOf(status.constraints)) : null;
  return worst === SAFETY.over ? 2 : worst === SAFETY.near ? 1 : 0;
}

function compareKeys(a, b) {
  for (let i = 0; i < a.length; i += 1) {
    if (a[i] < b[i]) return -1;
    if (a[i] > b[i]) return 1;
  }
  return 0;
}

// The cells page shows one page of the fleet: a page of cells after the key `after` of its
// address, filtered by its `q` (name) and `state`, as GET /v1/fleet answers them.
const PAGE_SIZES = [100, 250, 1000];
// The ETag of the fleet page shown: while the fleet is unchanged, the poll is answered 304
// without a body and nothing is redrawn.
let shownFleet = null;

function pageSize() {
  const asked = Number(new URLSearchParams(location.search).get("limit"));
  return PAGE_SIZES.includes(asked) ? asked : PAGE_SIZES[0];
}

function fleetPath() {
  const own = new URLSearchParams(location.search);
  const query = new URLSearchParams({ limit: String(pageSize()) });
  for (const name of ["after", "q", "state"]) {
    const value = own.get(name);
    if (value) query.set(name, value);
  }
  return `/v1/fleet?${query}`;
}

// Links to the first and the next page, keeping the filters.
function drawPager(cells) {
  const pager = document.getElementById("pager");
  if (!pager) return;
  const own = new URLSearchParams(location.search);
  const links = [];
  if (own.get("after")) {
    const first = new URLSearchParams(own);
    first.delete("after");
    links.push(el("a", { href: `/?${first}` }, "First page"));
  }
  if (cells.length === pageSize()) {
    const next = new URLSearchParams(own);
    next.set("after", String(cells[cells.length - 1].cell_id));
    links.push(el("a", { href: `/?${next}` }, `Next ${pageSize()} cells`));
  }
  pager.replaceChildren(...links);
}

// The filter form shows the filters of the address it was submitted with.
function fillFilters() {
  const form = document.getElementById("filters");
  if (!form) return;
  const own = new URLSearchParams(location.search);
  for (const name of ["q", "state", "sort", "limit"]) {
    const field = form.elements.namedItem(name);
    if (field && own.get(name)) field.value = own.get(name);
  }
  // Sorting needs no new request: the page sorts what it has.
  form.elements.namedItem("sort").addEventListener("change", () => {
    const params = new URLSearchParams(location.search);
    params.set("sort", form.elements.namedItem("sort").value);
    history.replaceState(null, "", `/?${params}`);
    if (lastFleet) drawCells(lastFleet);
  });
}

let lastFleet = null;
let lastDrawn = 0;

function drawCells(cells) {
  const now = Date.now();
  lastDrawn = now;
  const sort = CELL_SORTS[new URLSearchParams(location.search).get("sort")] || CELL_SORTS.alerts;
  const sorted = cells.map((cell) => ({ cell, key: sort(cell, now) }))
    .sort((a, b) => compareKeys(a.key, b.key) || a.cell.cell_id - b.cell.cell_id)
    .map((entry) => entry.cell);
  const rows = sorted.map((cell) => cellRow(cell, now));
  const body = document.getElementById("cells-body");
  if (!rows.length) rows.push(el("tr", {}, el("td", { colspan: 9 }, "No cell matches.")));
  body.replaceChildren(...rows);
  labelCells(document.getElementById("cells"));
  const alerting = cells.filter((cell) => alertsOf(statusOf(cell.session), now).length);
  const banner = document.getElementById("alerts");
  banner.hidden = !alerting.length;
  banner.textContent = alerting.length
    ? `⚠ ${alerting.length} cell${alerting.length > 1 ? "s on this page need" : " on this page needs"} attention: ${alerting.slice(0, 5).map((c) => c.name).join(", ")}${alerting.length > 5 ? ", …" : ""} (listed first when sorted by alerts)`
    : "";
  document.getElementById("count").textContent = `${cells.length} cell${cells.length === 1 ? "" : "s"} on this page`;
}

async function refreshCells() {
  const path = fleetPath();
  const headers = { accept: "application/json" };
  if (shownFleet && shownFleet.path === path) headers["if-none-match"] = shownFleet.etag;
  const response = await fetch(path, { cache: "no-store", headers });
  if (response.status === 401) {
    toLogin();
    throw new Error("not logged in");
  }
  if (response.status === 304) {
    // The data are unchanged, but a quiet gateway becomes stalled with time.
    if (lastFleet && Date.now() - lastDrawn > 30000) drawCells(lastFleet);
    return;
  }
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
  const fleet = await response.json();
  const etag = response.headers.get("etag");
  shownFleet = etag ? { path, etag } : null;
  lastFleet = fleet ? fleet.cells : [];
  drawCells(lastFleet);
  drawPager(lastFleet);
}

// Copies each column header onto its cells, so a phone can show rows as labelled cards.
function labelCells(table) {
  const heads = [...table.querySelectorAll("thead th")].map((th) => th.textContent);
  for (const row of table.querySelectorAll("tbody tr")) {
    [...row.children].forEach((cell, i) => {
      if (heads[i] && !cell.hasAttribute("colspan")) cell.setAttribute("data-label", heads[i]);
    });
  }
}

// ---- plots ------------------------------------------------------------------------------

const PLOT = { width: 560, height: 260, left: 56, right: 16, top: 22, bottom: 40 };
const COLOURS = 6; // .c-0 … .c-5 in dashboard.css, one per joint or thermal point

// Ticks at 1, 2 or 5 × 10^k covering [low, high], and the range they span; the labels carry
// as many decimals as the step needs, so an axis reads 27 / 30 / 33 °C, never 27.35.
function niceTicks(low, high, wanted) {
  if (!Number.isFinite(low) || !Number.isFinite(high)) return niceTicks(0, 1, wanted);
  if (high - low < 1e-9 * Math.max(1, Math.abs(high))) {
    const half = Math.max(0.5, Math.abs(high) * 0.01);
    return niceTicks(low - half, high + half, wanted);
  }
  const raw = (high - low) / Math.max(1, wanted);
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * magnitude).find((s) => s >= raw) || 10 * magnitude;
  const first = Math.floor(low / step + 1e-9) * step;
  const last = Math.ceil(high / step - 1e-9) * step;
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9) + (step / magnitude === 2.5 ? 1 : 0));
  const ticks = [];
  for (let t = first; t <= last + step / 2; t += step) ticks.push(t);
  return { low: first, high: last, ticks, label: (t) => signed(t.toFixed(decimals)) };
}

// series: [{ label, points: [[x, y, flag]], colour, dashed, step, cls, markers }]
// limits: [{ y, colour }] drawn as dashed lines, named in the legend beside the plot;
// bands: [{ x0, x1, label, cls }] shaded spans of the x axis, named at the top.
// integerX: evaluations; exactX: the x-axis spans the data exactly (time of a motion).
function drawPlot(container, { label, xLabel, yLabel, series, limits, bands, integerX, exactX }) {
  const xs = series.flatMap((s) => s.points.map((p) => p[0]));
  const ys = series.flatMap((s) => s.points.map((p) => p[1])).concat((limits || []).map((l) => l.y));
  let x;
  if (exactX && xs.length && Math.max(...xs) > Math.min(...xs)) {
    const ticks = niceTicks(Math.min(...xs), Math.max(...xs), 5);
    x = { ...ticks, low: Math.min(...xs), high: Math.max(...xs) };
    x.ticks = x.ticks.filter((t) => t >= x.low - 1e-9 && t <= x.high + 1e-9);
  } else if (integerX) {
    const high = Math.max(1, ...xs);
    const ticks = niceTicks(0, high, 6);
    const step = Math.max(1, Math.round(ticks.ticks[1] - ticks.ticks[0]));
    const list = [];
    for (let t = 0; t <= high + 0.5; t += step) list.push(t);
    x = { low: -0.5, high: high + 0.5, ticks: list, label: (t) => String(t) };
  } else {
    x = niceTicks(Math.min(...(xs.length ? xs : [0])), Math.max(...(xs.length ? xs : [1])), 5);
  }
  const y = niceTicks(Math.min(...(ys.length ? ys : [0])), Math.max(...(ys.length ? ys : [1])), 5);
  const innerW = PLOT.width - PLOT.left - PLOT.right;
  const innerH = PLOT.height - PLOT.top - PLOT.bottom;
  const sx = (v) => PLOT.left + ((v - x.low) / (x.high - x.low)) * innerW;
  const sy = (v) => PLOT.top + (1 - (v - y.low) / (y.high - y.low)) * innerH;
  const count = series.filter((s) => !s.derived).reduce((n, s) => n + s.points.length, 0);
  const root = svg("svg", {
    viewBox: `0 0 ${PLOT.width} ${PLOT.height}`,
    role: "img",
    "aria-label": `${label}: ${count} data points`,
    "data-points": count,
  });
  root.append(svg("title", {}, label));
  for (const band of bands || []) {
    const left = sx(band.x0 - 0.5);
    const width = Math.max(1, sx(band.x1 + 0.5) - left);
    root.append(svg("rect", { class: `band ${band.cls}`, x: left.toFixed(1), y: PLOT.top, width: width.toFixed(1), height: innerH, "data-phase": band.cls }));
    // The band's name goes above the plot area, never over the data; a narrow band keeps it
    // for the legend only.
    if (width > 7 * band.label.length) {
      root.append(svg("text", { class: "band-label", x: (left + width / 2).toFixed(1), y: PLOT.top - 6, "text-anchor": "middle" }, band.label));
    }
  }
  for (const t of y.ticks) {
    root.append(svg("line", { class: "grid", x1: PLOT.left, x2: PLOT.width - PLOT.right, y1: sy(t), y2: sy(t) }));
    root.append(svg("text", { x: PLOT.left - 4, y: sy(t) + 4, "text-anchor": "end" }, y.label(t)));
  }
  for (const t of x.ticks) {
    root.append(svg("line", { class: "axis", x1: sx(t), x2: sx(t), y1: PLOT.height - PLOT.bottom, y2: PLOT.height - PLOT.bottom + 4 }));
    root.append(svg("text", { x: sx(t), y: PLOT.height - PLOT.bottom + 15, "text-anchor": "middle" }, x.label(t)));
  }
  root.append(svg("line", { class: "axis", x1: PLOT.left, x2: PLOT.left, y1: PLOT.top, y2: PLOT.height - PLOT.bottom }));
  root.append(svg("line", { class: "axis", x1: PLOT.left, x2: PLOT.width - PLOT.right, y1: PLOT.height - PLOT.bottom, y2: PLOT.height - PLOT.bottom }));
  root.append(svg("text", { x: PLOT.left + innerW / 2, y: PLOT.height - 6, "text-anchor": "middle" }, xLabel));
  root.append(svg("text", { x: 12, y: PLOT.top + innerH / 2, transform: `rotate(-90 12 ${PLOT.top + innerH / 2})`, "text-anchor": "middle" }, yLabel));
  for (const limit of limits || []) {
    root.append(svg("line", { class: `limit ${limit.colour || ""}`, x1: PLOT.left, x2: PLOT.width - PLOT.right, y1: sy(limit.y), y2: sy(limit.y), "data-y": limit.y }));
  }
  for (const s of series) {
    if (!s.points.length) continue;
    const cls = `series ${s.cls || ""} ${s.colour || ""}${s.dashed ? " dashed" : ""}`;
    if (s.line !== false) {
      let d = "";
      s.points.forEach((p, i) => {
        const px = sx(p[0]).toFixed(1);
        const py = sy(p[1]).toFixed(1);
        if (!i) d += `M${px},${py}`;
        else if (s.step) d += `H${px}V${py}`;
        else d += `L${px},${py}`;
      });
      if (s.step) d += `H${sx(s.points[s.points.length - 1][0] + 0.5).toFixed(1)}`;
      const line = svg("path", { class: cls, d });
      if (s.values) line.setAttribute("data-values", JSON.stringify(s.values));
      line.append(svg("title", {}, s.label));
      root.append(line);
    }
    if (s.markers) {
      for (const p of s.points) {
        const infeasible = p[2] === false;
        const dot = svg("circle", { class: `point ${s.colour || ""}${infeasible ? " infeasible" : ""}`, cx: sx(p[0]).toFixed(1), cy: sy(p[1]).toFixed(1), r: 3.2 });
        dot.append(svg("title", {}, `${s.label}: evaluation ${p[0]}, ${signed(p[1].toPrecision(5))}${infeasible ? " (over the limit)" : ""}`));
        root.append(dot);
      }
    }
  }
  container.replaceChildren(root);
  container.setAttribute("data-points", count);
}

// A legend under a plot: [{ label, swatch: "line" | "dashed" | "dot" | "hollow" | "band", cls }].
function legend(entries) {
  const list = el("ul", { class: "legend" });
  for (const entry of entries) {
    list.append(el("li", { "data-legend": entry.key || entry.label }, el("span", { class: `swatch ${entry.swatch} ${entry.cls || ""}` }), entry.label));
  }
  return list;
}

// Velocity and torque of each motion, sampled by the service through the cell's dynamics
// (GET /v1/sessions/{id}/profiles): current cycle solid, best feasible cycle dashed, one colour
// per joint.
const PROFILE_KINDS = [
  { field: "velocity", name: "velocity", unit: "rad/s", limit: "velocity_limit" },
  { field: "torque", name: "torque", unit: "N·m", limit: "torque_limit" },
];
// A joint limit is drawn when the motion reaches this share of it; a far limit would flatten
// the curves.
const LIMIT_SHOWN_FROM = 0.5;

function traceSeries(trace, field, isBest) {
  if (!trace) return [];
  return trace[field].map((values, axis) => ({
    label: `${isBest ? "best " : ""}J${axis + 1}`,
    points: trace.time_s.map((t, i) => [t, values[i]]),
    dashed: isBest,
    colour: `c-${axis % COLOURS}`,
  }));
}

function peakSummary(trace) {
  if (!trace) return "";
  const joints = trace.peak_torque.map((peak, axis) => `J${axis + 1} ${fmt(peak, 1)} / ${fmt(trace.rms_torque[axis], 1)}`);
  return `peak / rms torque [N·m]: ${joints.join(", ")}`;
}

function jointLegend(axes) {
  const entries = [];
  for (let axis = 0; axis < axes; axis += 1) entries.push({ label: `J${axis + 1}`, swatch: "line", cls: `c-${axis % COLOURS}` });
  entries.push({ label: "current cycle", swatch: "line" }, { label: "best cycle", swatch: "dashed" });
  return legend(entries);
}

// Per sign, the one joint limit the motion comes closest to (as a share of that joint's
// limit): one line above and one below, named once under the plot.
function closestLimits(series, limits, unit) {
  const peaks = { up: [], down: [] };
  series.forEach((s) => {
    const axis = Number(s.colour.slice(2));
    for (const p of s.points) {
      peaks.up[axis] = Math.max(peaks.up[axis] || 0, p[1]);
      peaks.down[axis] = Math.max(peaks.down[axis] || 0, -p[1]);
    }
  });
  const lines = [];
  const words = [];
  for (const [sign, factor] of [["up", 1], ["down", -1]]) {
    let best = null;
    (limits || []).forEach((limit, axis) => {
      const share = (peaks[sign][axis] || 0) / limit;
      if (share >= LIMIT_SHOWN_FROM && (!best || share > best.share)) best = { axis, limit, share };
    });
    if (best) {
      lines.push({ y: factor * best.limit });
      words.push(`${factor > 0 ? "+" : MINUS}${fmt(best.limit, 1)} ${unit} (J${best.axis + 1}, reached to ${(100 * best.share).toFixed(0)} %)`);
    }
  }
  return { lines, text: words.length ? `Dashed red: the closest joint limit, ${words.join("; ")}` : "No joint limit within reach (under half of every limit)." };
}

function drawProfiles(profiles) {
  const host = document.getElementById("profiles");
  const current = profiles && profiles.current ? profiles.current.motions : [];
  const best = profiles && profiles.best ? profiles.best.motions : [];
  const count = Math.max(current.length, best.length);
  const figures = [];
  for (let index = 0; index < count; index += 1) {
    const figure = el("figure", { "data-motion": index + 1 }, el("figcaption", {}, `Motion M${index + 1}`));
    figure.append(jointLegend((profiles.torque_limit || []).length));
    for (const kind of PROFILE_KINDS) {
      const series = traceSeries(current[index], kind.field, false).concat(traceSeries(best[index], kind.field, true));
      const limits = closestLimits(series, profiles[kind.limit], kind.unit);
      const label = `Motion M${index + 1}: joint ${kind.name} [${kind.unit}] against time [s]`;
      const plot = el("div", { class: "plot", id: `${kind.field}-plot-${index + 1}`, "data-kind": kind.field });
      figure.append(el("p", { class: "hint" }, `Joint ${kind.name} [${kind.unit}]`), plot, el("p", { class: "hint limit-note" }, limits.text));
      drawPlot(plot, { label, xLabel: "time [s]", yLabel: `${kind.name} [${kind.unit}]`, series, limits: limits.lines, exactX: true });
    }
    const summary = peakSummary(current[index] || best[index]);
    if (summary) figure.append(el("p", { class: "hint" }, `${current[index] ? "Current" : "Best"} cycle, ${summary}`));
    figures.push(figure);
  }
  if (!figures.length) figures.push(el("p", { class: "hint" }, "No cycle requested yet."));
  host.replaceChildren(...figures);
}

// ---- session page -----------------------------------------------------------------------

/** What keeps one motion, or one setting, from running faster, in words. */
function describeBinding(binding) {
  if (!binding) return "—";
  switch (binding.kind) {
    case "thermal_limit": return `thermal point P${binding.point + 1} at its limit`;
    case "joint_limit": return `J${binding.joint + 1} ${binding.quantity} limit`;
    case "user_bound": return `${binding.bound === "max_scale" ? "upper" : "lower"} scale bound (${fmt(binding.scale, 2)} × nominal)`;
    default: return "nothing (could go faster)";
  }
}

/** The noise of one cycle's temperature prediction: told in K, or learnt relative to the rise. */
function describeNoise(noise) {
  if (!noise) return "—";
  if (noise.source === "told") return `told σ ${noise.told_k.map((k) => fmt(k, 2)).join(", ")} K`;
  if (noise.source === "learnt") {
    return `learnt ${noise.relative.map((r) => pct(r)).join(", ")} of the rise (${noise.degrees_of_freedom} dof)`;
  }
  return "not yet known";
}

/** Whether a hot motor reading holds the session on its safest cycle. */
function describeGuard(guard, cycles) {
  if (guard) {
    const readings = guard.readings_c ? guard.readings_c.map((t) => fmt(t, 1)).join(", ") : "no reading";
    return `holding evaluation ${guard.safe_evaluation} since cycle ${guard.since_cycle} (${readings} °C)`;
  }
  return cycles ? `idle (${cycles} guard cycles so far)` : "idle";
}

function summaryItem(term, value, attrs) {
  return el("div", attrs || {}, el("dt", {}, term), el("dd", {}, value));
}

function parameterLabels(count, motions) {
  if (motions && count === 3 * motions) {
    return Array.from({ length: count }, (_, i) => `M${Math.floor(i / 3) + 1} ${["accel", "velocity", "decel"][i % 3]}`);
  }
  return Array.from({ length: count }, (_, i) => `M${i + 1} budget`);
}

function drawParameters(current, best, motions) {
  const count = Math.max(current ? current.length : 0, best ? best.length : 0);
  const labels = parameterLabels(count, motions);
  const head = el("tr", {}, el("th", { scope: "col" }, "Cycle"), ...labels.map((l) => el("th", { scope: "col", class: "num" }, l)));
  document.getElementById("parameters-head").replaceChildren(head);
  const rows = [];
  for (const [name, values] of [["current", current], ["best", best]]) {
    if (!values) continue;
    rows.push(el("tr", {}, el("th", { scope: "row" }, name), ...values.map((v) => el("td", { class: "num" }, fmt(v, 3)))));
  }
  document.getElementById("parameters-body").replaceChildren(...rows);
}

// The phase of each history row, for the bands of the cycle-time plot and the table: the
// nominal's cycles, the search for a feasible start, the first 2n+1 evaluations of the
// derivative-free search (its model is built from them, so they explore on purpose and are
// often slower than nominal), the optimizer's search, confirmations on fresh cycles and the
// live guard's cycles.
const PHASES = {
  nominal: "nominal cycles",
  start: "feasible start",
  model: "model building",
  optimize: "optimizing",
  confirm: "confirming",
  guard: "guard",
};

function phasesOf(history, strategy) {
  const optimizeRows = history.filter((row) => row.purpose === "optimize");
  const n = optimizeRows.length ? optimizeRows[0].parameters.length : 0;
  const initialSet = strategy === "derivative_free" ? 2 * n + 1 : 0;
  let optimizeSeen = 0;
  let candidate = Infinity;
  return history.map((row) => {
    let phase = row.purpose === "retreat" ? "start" : row.purpose;
    if (row.purpose === "optimize") {
      optimizeSeen += 1;
      if (optimizeSeen <= initialSet) phase = "model";
    }
    // As the session counts its improving and exploring cycles: a start, retreat or optimizer
    // point improves when it is the fastest screened within the limits so far.
    let role = null;
    if (["start", "retreat", "optimize"].includes(row.purpose) && isNumber(row.cycle_time_s)) {
      role = row.feasible && row.cycle_time_s < candidate ? "improving" : "exploring";
      if (role === "improving") candidate = row.cycle_time_s;
    }
    return { phase: PHASES[phase] ? phase : "optimize", role };
  });
}

// Contiguous runs of one phase, as shaded bands.
function phaseBands(history, phases) {
  const bands = [];
  history.forEach((row, i) => {
    const phase = phases[i].phase;
    const last = bands[bands.length - 1];
    if (last && last.cls === phase && row.evaluation === last.x1 + 1) last.x1 = row.evaluation;
    else bands.push({ x0: row.evaluation, x1: row.evaluation, cls: phase, label: PHASES[phase] });
  });
  return bands;
}

// Step lines over the measured evaluations: per evaluation, the fastest cycle time so far of
// the rows that `counts` takes, from the first one.
function runningBest(measured, counts) {
  const points = [];
  let best = Infinity;
  for (const row of measured) {
    if (counts(row) && row.cycle_time_s < best) best = row.cycle_time_s;
    if (Number.isFinite(best)) points.push([row.evaluation, best]);
  }
  return points;
}

// The best so far as the session keeps it (its best cycle time and result): the nominal within
// the limits, then each cycle confirmed within the limits on fresh cycles.
function bestSoFar(measured) {
  return runningBest(measured, (row) => (row.purpose === "nominal" && row.feasible) || (row.purpose === "confirm" && row.confirmed === true));
}

// The fastest cycle screened within the limits, confirmed or not yet.
function screenedBest(measured) {
  return runningBest(measured, (row) => row.feasible && row.purpose !== "guard");
}

function drawCyclePlot(status, history, phases) {
  const measured = history.filter((row) => isNumber(row.cycle_time_s));
  const best = bestSoFar(measured);
  const nominal = isNumber(status.nominal_cycle_time_s) ? [{ y: status.nominal_cycle_time_s, colour: "nominal" }] : [];
  const bands = phaseBands(history, phases);
  drawPlot(document.getElementById("cycle-plot"), {
    label: "Measured cycle time per evaluation",
    xLabel: "evaluation",
    yLabel: "cycle time [s]",
    series: [
      { label: "cycle time", points: measured.map((row) => [row.evaluation, row.cycle_time_s, row.feasible]), markers: true, line: false },
      { label: "fastest screened within the limits, confirmed or not", points: screenedBest(measured), step: true, cls: "screened", derived: true },
      { label: "best so far, confirmed within the limits", points: best, step: true, cls: "best-so-far", derived: true, values: best.map((p) => p[1]) },
    ],
    limits: nominal,
    bands,
    integerX: true,
  });
  const present = [...new Set(bands.map((b) => b.cls))];
  const entries = [
    { label: "within the limits", swatch: "dot", key: "feasible" },
    { label: "over a limit", swatch: "hollow", key: "infeasible" },
    { label: "best so far (confirmed)", swatch: "line", cls: "best-so-far", key: "best-so-far" },
    { label: "fastest screened, awaiting confirmation", swatch: "dashed", cls: "screened", key: "screened" },
    { label: "nominal cycle time", swatch: "dashed", cls: "nominal", key: "nominal" },
    ...present.map((cls) => ({ label: PHASES[cls], swatch: "band", cls, key: `phase-${cls}` })),
  ];
  document.getElementById("cycle-legend").replaceChildren(legend(entries));
  const note = phases.some((p) => p.phase === "model")
    ? "Model building: the search first measures 2n+1 spread settings to fit its model; slower cycles there are expected, not a fault."
    : "";
  document.getElementById("cycle-note").textContent = note;
}

function drawTemperaturePlot(status, measured) {
  const limits = status.max_temperature_c || [];
  const series = limits.map((_, j) => ({
    label: `P${j + 1}`,
    colour: `c-${j % COLOURS}`,
    markers: true,
    points: measured.filter((row) => row.predicted_temperature_c && row.predicted_temperature_c.length > j)
      .map((row) => [row.evaluation, row.predicted_temperature_c[j], row.constraints[j] <= 0]),
  }));
  // Points sharing a limit share its line.
  const groups = [];
  limits.forEach((y, j) => {
    const same = groups.find((g) => Math.abs(g.y - y) < 1e-9 * Math.max(1, Math.abs(y)));
    if (same) same.points.push(j);
    else groups.push({ y, points: [j] });
  });
  drawPlot(document.getElementById("temperature-plot"), {
    label: "Predicted stabilized temperature per evaluation, with the limit of each point",
    xLabel: "evaluation",
    yLabel: "temperature [°C]",
    series,
    limits: groups.map((g) => ({ y: g.y, colour: groups.length > 1 ? `c-${g.points[0] % COLOURS}` : "" })),
    integerX: true,
  });
  const entries = series.map((s) => ({ label: s.label, swatch: "line", cls: s.colour }));
  for (const g of groups) {
    entries.push({ label: `limit ${g.points.map((j) => `P${j + 1}`).join(", ")}: ${fmt(g.y, 1)} °C`, swatch: "dashed", cls: groups.length > 1 ? `c-${g.points[0] % COLOURS}` : "limit" });
  }
  entries.push({ label: "over the limit", swatch: "hollow" });
  document.getElementById("temperature-legend").replaceChildren(legend(entries));
}

// The deploy panel: per motion of the best cycle, the settings as typed into the controller
// (% of the joint limits) and what holds each one.
function drawDeploy(result, status, history) {
  const host = document.getElementById("deploy");
  if (!result) {
    host.replaceChildren(el("p", { class: "hint" }, "Nothing to deploy yet: no cycle has been measured within the limits."));
    return;
  }
  const bindings = new Map((result.limited_by || []).map((b) => [b.motion, b]));
  const confirmed = isNumber(result.measurements) ? `, confirmed on ${result.measurements} fresh cycle${result.measurements === 1 ? "" : "s"}` : "";
  const heading = el("p", { class: "deploy-head" },
    `${result.is_final ? "Final result" : "Best so far (the session is still running)"}: evaluation ${result.evaluation}`
    + `${history.some((row) => row.evaluation === result.evaluation && row.purpose === "nominal") ? " (the nominal settings: no faster cycle confirmed yet)" : ""}, `
    + `cycle time ${fmt(result.cycle_time_s, 3)} s against ${fmt(result.nominal_cycle_time_s, 3)} s nominal (gain ${pct(result.gain)})${confirmed}.`);
  const head = el("tr", {},
    el("th", { scope: "col" }, "Motion"),
    el("th", { scope: "col", class: "num" }, "Acceleration [% of joint limits]"),
    el("th", { scope: "col", class: "num" }, "Velocity [% of joint limits]"),
    el("th", { scope: "col", class: "num" }, "Deceleration [% of joint limits]"),
    el("th", { scope: "col" }, "Held by"));
  const rows = (result.motions || []).map((motion) => {
    const binding = bindings.get(motion.motion);
    const row = el("tr", { "data-motion": motion.motion + 1 }, el("th", { scope: "row" }, `M${motion.motion + 1}`));
    const settings = motion.settings || {};
    if (settings.kind === "bang_zero_bang" && settings.percent_of_limits) {
      const own = binding && binding.settings ? binding.settings : {};
      for (const [field, name] of [["acceleration_pct", "acceleration"], ["velocity_pct", "velocity"], ["deceleration_pct", "deceleration"]]) {
        const value = settings.percent_of_limits[field];
        const held = own[name] && own[name].kind !== "none" ? el("span", { class: "held" }, describeBinding(own[name])) : "";
        row.append(el("td", { class: "num", "data-setting": name }, el("strong", {}, `${fmt(value, 1)} %`), held));
      }
    } else {
      row.append(el("td", { colspan: 3 }, `spline motion, thermal budget ${fmt(settings.budget_k_s, 1)} K·s (streamed by the gateway)`));
    }
    row.append(el("td", { class: binding && binding.binding.kind !== "none" ? "binding" : "" }, describeBinding(binding && binding.binding)));
    return row;
  });
  const table = el("table", { id: "deploy-table" }, el("thead", {}, head), el("tbody", {}, ...rows));
  const notes = [];
  if (status && status.best_predicted_temperature_c) {
    const margins = marginsOf(result.constraints);
    const list = el("span", { class: "margins inline" }, ...margins.map((m, j) => safetyBadge(j, m)));
    notes.push(el("p", { class: "hint" }, "Temperature margin at this cycle: ", list));
  }
  host.replaceChildren(heading, el("div", { class: "scroll" }, table), ...notes);
  labelCells(table);
}

// The evaluation table, newest first, and the same rows as a CSV file for a spreadsheet.
let csvUrl = null;

function csvCell(value) {
  const text = value === null || value === undefined ? "" : String(value);
  return /[",\n]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
}

function historyCsv(history, phases, motions) {
  const points = Math.max(0, ...history.map((row) => (row.predicted_temperature_c || []).length));
  const parameters = Math.max(0, ...history.map((row) => (row.parameters || []).length));
  const labels = parameterLabels(parameters, motions).map((l) => l.replace(/ /g, "_"));
  const header = ["evaluation", "purpose", "phase", "role", "cycles", "cycle_time_s", "within_limits", "failed", "confirmed"];
  for (let j = 0; j < points; j += 1) header.push(`P${j + 1}_predicted_c`, `P${j + 1}_margin_pct`);
  header.push(...labels);
  const lines = [header.join(",")];
  history.forEach((row, i) => {
    const cells = [row.evaluation, row.purpose, phases[i].phase, phases[i].role, (row.cycles || []).length,
      row.cycle_time_s, row.feasible, row.failed, row.confirmed];
    for (let j = 0; j < points; j += 1) {
      const scaled = (row.constraints || [])[j];
      cells.push((row.predicted_temperature_c || [])[j], isNumber(scaled) ? (-100 * scaled).toFixed(3) : null);
    }
    for (let k = 0; k < parameters; k += 1) cells.push((row.parameters || [])[k]);
    lines.push(cells.map(csvCell).join(","));
  });
  return `${lines.join("\n")}\n`;
}

function drawHistory(id, history, phases, motions) {
  const rows = history.map((row, i) => el("tr", { "data-evaluation": row.evaluation },
    el("th", { scope: "row", class: "num" }, row.evaluation),
    el("td", {}, `${PHASES[phases[i].phase]}${phases[i].role ? ` · ${phases[i].role}` : ""}`),
    el("td", { class: "num" }, (row.cycles || []).length),
    el("td", { class: "num" }, row.failed ? "failed" : fmt(row.cycle_time_s, 3)),
    el("td", {}, el("span", { class: "margins inline" }, ...marginsOf(row.constraints).map((m, j) => safetyBadge(j, m)))),
    el("td", {}, row.confirmed === true ? "confirmed" : row.confirmed === false ? "not confirmed" : "")));
  document.getElementById("history-body").replaceChildren(...rows.reverse());
  if (csvUrl) URL.revokeObjectURL(csvUrl);
  csvUrl = URL.createObjectURL(new Blob([historyCsv(history, phases, motions)], { type: "text/csv" }));
  const link = document.getElementById("history-csv");
  link.href = csvUrl;
  link.download = `cycletune-session-${id}-evaluations.csv`;
  link.dataset.rows = String(history.length);
  link.hidden = false;
  document.getElementById("history-count").textContent = `${history.length} evaluation${history.length === 1 ? "" : "s"}, newest first`;
}

let shownProfiles = null;

async function refreshSession(id) {
  // `next` may long-poll for a PLC gateway; a dashboard asks it not to wait.
  const [body, historyBody, next] = await Promise.all([
    getJson(`/v1/sessions/${id}`),
    getJson(`/v1/sessions/${id}/history`),
    getJson(`/v1/sessions/${id}/next?wait_s=0`),
  ]);
  const status = statusOf(body);
  // Before a cycle within the limits there is no result: not asking keeps the console clean.
  const result = status && isNumber(status.best_cycle_time_s) ? await getJson(`/v1/sessions/${id}/result`) : null;
  if (!status) {
    document.getElementById("title").textContent = `Session ${id} not found`;
    return;
  }
  const cellId = status.cell_id;
  let cellName = cellId !== undefined ? `cell ${cellId}` : "";
  if (cellId !== undefined) {
    const cell = await getJson(`/v1/cells/${cellId}`);
    if (cell && cell.name) cellName = cell.name;
  }
  document.getElementById("title").textContent = `Session ${id}${cellName ? ` · ${cellName}` : ""}`;
  document.title = `cycletune · session ${id}`;
  const history = historyBody && Array.isArray(historyBody.history) ? historyBody.history : listOf(historyBody);
  const phases = phasesOf(history, status.strategy);
  const budget = status.spec && status.spec.stop ? status.spec.stop.max_cycles : null;
  const margins = marginsOf(status.constraints);
  const worst = worstSafety(margins);
  const ended = status.state !== "running" && status.state !== "paused";
  document.getElementById("summary").replaceChildren(
    summaryItem("State", `${(status.state || "—").replace(/_/g, " ")}${status.stop_reason ? ` — ${stopWords(status.stop_reason)}` : ""}`, { "data-item": "state" }),
    summaryItem("Cycles used", isNumber(budget)
      ? `${status.cycles_used} of ${budget} (${Math.round((100 * status.cycles_used) / budget)} %)`
      : String(status.cycles_used ?? "—"), { "data-item": "cycles" }),
    summaryItem("Best cycle time", seconds(status.best_cycle_time_s)),
    summaryItem("Nominal cycle time", seconds(status.nominal_cycle_time_s)),
    summaryItem("Gain", pct(status.gain)),
    summaryItem(ended ? "Last cycle time" : "Current cycle time", seconds(status.current_cycle_time_s)),
    summaryItem("Last evaluation", worst ? `${worst.symbol} ${worst.words}` : "—", { class: worst ? `safety-box ${worst.level}` : "" }),
    summaryItem("Search cycles", `${status.improving_cycles ?? 0} improving, ${status.exploring_cycles ?? 0} exploring`),
  );
  const message = document.getElementById("message");
  message.hidden = !status.message;
  message.textContent = status.message || "";

  const points = (status.max_temperature_c || []).map((limit, j) => el("tr", {},
    el("th", { scope: "row" }, `P${j + 1}`),
    el("td", { class: "num" }, fmt((status.predicted_temperature_c || [])[j], 2)),
    el("td", { class: "num" }, fmt((status.best_predicted_temperature_c || [])[j], 2)),
    el("td", { class: "num" }, fmt(limit, 2)),
    el("td", {}, safetyBadge(j, margins[j]))));
  document.getElementById("points-body").replaceChildren(...points);

  const measured = history.filter((row) => isNumber(row.cycle_time_s));
  drawCyclePlot(status, history, phases);
  drawTemperaturePlot(status, measured);
  drawDeploy(result, status, history);
  const motionCount = ((next && next.motions) || (result && result.motions) || []).length;
  drawHistory(id, history, phases, motionCount);

  document.getElementById("details-list").replaceChildren(
    summaryItem("Strategy", status.strategy ? status.strategy.replace(/_/g, " ") : "—"),
    summaryItem("Phase", status.phase || "—"),
    summaryItem("Evaluations", status.evaluations ?? history.length),
    summaryItem("Retreats", status.retreats ?? "—"),
    summaryItem("Outer iteration", status.outer_iteration ?? "—"),
    summaryItem("Trust radius", fmt(status.trust_radius, 4)),
    summaryItem("Candidate cycle time", seconds(status.candidate_cycle_time_s)),
    summaryItem("Thermal noise", describeNoise(status.thermal_noise)),
    summaryItem("Live guard", describeGuard(status.guard, status.guard_cycles)),
  );
  const internals = (status.max_temperature_c || []).map((_, j) => el("tr", {},
    el("th", { scope: "row" }, `P${j + 1}`),
    el("td", { class: "num" }, fmt((status.multipliers || [])[j], 3)),
    el("td", { class: "num" }, fmt((status.penalties || [])[j], 3))));
  document.getElementById("internals-body").replaceChildren(...internals);

  // The profiles change only with the pending cycle and the best evaluation.
  const profilesKey = `${status.state}:${next ? next.cycle : "-"}:${result ? result.evaluation : "-"}`;
  if (profilesKey !== shownProfiles) {
    drawProfiles(await getJson(`/v1/sessions/${id}/profiles`));
    shownProfiles = profilesKey;
  }
  const lastRow = history.length ? history[history.length - 1] : null;
  drawParameters(next ? next.parameters : lastRow && lastRow.parameters, result && result.parameters, motionCount);
}

// ---- polling ----------------------------------------------------------------------------

function poll(refresh) {
  const tick = async () => {
    try {
      await refresh();
      setUpdated(`Updated ${new Date().toLocaleTimeString()}; refreshes every ${POLL_MS / 1000} s`);
    } catch (error) {
      setUpdated(`Update failed (${error.message}); retrying`);
    }
    setTimeout(tick, POLL_MS);
  };
  tick();
}

// A session page follows the session's server-sent events and refreshes on each one; a slow
// poll covers a stream that a proxy cut. Refreshes never overlap: a change during one runs the
// next right after it.
function follow(id, refresh) {
  if (!window.EventSource) {
    poll(refresh);
    return;
  }
  let running = false;
  let again = false;
  const run = async () => {
    if (running) {
      again = true;
      return;
    }
    running = true;
    try {
      await refresh();
      setUpdated(`Updated ${new Date().toLocaleTimeString()}; live`);
    } catch (error) {
      setUpdated(`Update failed (${error.message}); retrying`);
    }
    running = false;
    if (again) {
      again = false;
      run();
    }
  };
  const source = new EventSource(`/v1/sessions/${id}/events`);
  source.addEventListener("session", (event) => {
    const body = JSON.parse(event.data);
    // An ended session changes no more; closing stops the browser from reconnecting.
    if (body.state !== "running" && body.state !== "paused") source.close();
    run();
  });
  setInterval(run, FALLBACK_POLL_MS);
}

// ---- who is logged in --------------------------------------------------------------------

// Shows the caller in the header, with a log-out button for a token kept by the login.
async function showCaller() {
  const header = document.querySelector("header");
  if (!header) return;
  let me;
  try {
    me = await getJson("/v1/me");
  } catch (error) {
    return;
  }
  if (!me) return;
  const who = el("p", { class: "who", id: "who" }, `${me.name} · ${me.role}`);
  if (me.token_id !== null && me.token_id !== undefined) {
    const button = el("button", { type: "button", id: "logout" }, "Log out");
    button.addEventListener("click", async () => {
      await fetch("/v1/logout", { method: "POST" });
      toLogin();
    });
    who.append(" ", button);
  }
  header.append(who);
}

// Only a path of this service is a place to come back to after the login.
function nextPage() {
  const next = new URLSearchParams(location.search).get("next") || "/";
  return next.startsWith("/") && !next.startsWith("//") ? next : "/";
}

function login() {
  const form = document.getElementById("login");
  const message = document.getElementById("login-message");
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    message.hidden = true;
    const token = document.getElementById("token").value.trim();
    const response = await fetch("/v1/login", {
      method: "POST",
      headers: { "content-type": "application/json", accept: "application/json" },
      body: JSON.stringify({ token }),
    });
    if (response.ok) {
      location.assign(nextPage());
      return;
    }
    let detail = `HTTP ${response.status}`;
    try {
      detail = (await response.json()).detail || detail;
    } catch (error) {
      // Not a problem body: the status says enough.
    }
    message.textContent = `Not logged in: ${detail}`;
    message.hidden = false;
  });
}

document.addEventListener("DOMContentLoaded", () => {
  const page = document.body.dataset.page;
  if (page === "login") {
    login();
    return;
  }
  showCaller();
  if (page === "cells") {
    fillFilters();
    poll(refreshCells);
  }
  if (page === "session") {
    const id = encodeURIComponent(decodeURIComponent(location.pathname.split("/").filter(Boolean).pop() || ""));
    follow(id, () => refreshSession(id));
  }
});
