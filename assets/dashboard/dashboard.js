// cycletune dashboard: reads the JSON routes of this service (same origin only) and draws
// tables and, on a session page, plots through uPlot (served by this service too); the cells
// page polls, a session page follows the session's server-sent events. No external request.
"use strict";

const POLL_MS = 1500;
const FALLBACK_POLL_MS = 15000; // session page: events say when to refresh, this is a safety net
const NEAR_LIMIT = 0.05; // share of a point's temperature headroom under which it is "near"
// A running session whose gateway posted nothing for this long is flagged as stalled.
const STALLED_AFTER_MS = 5 * 60 * 1000;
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

// The orders of the cells page: GET /v1/fleet sorts the whole fleet before paging, with the
// same keys (alerts first, name, state, gain, margin), ties broken by cell key.
const CELL_SORTS = ["alerts", "name", "state", "gain", "margin"];

function cellSort() {
  const asked = new URLSearchParams(location.search).get("sort");
  return CELL_SORTS.includes(asked) ? asked : CELL_SORTS[0];
}

// The cells page shows one page of the fleet: a page of cells after the cursor `after` of its
// address, filtered by its `q` (name) and `state`, in the order of its `sort`, as GET
// /v1/fleet answers them, with the counts of the whole filtered fleet.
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
  const query = new URLSearchParams({ limit: String(pageSize()), sort: cellSort() });
  for (const name of ["after", "q", "state"]) {
    const value = own.get(name);
    if (value) query.set(name, value);
  }
  return `/v1/fleet?${query}`;
}

// Links to the first and the next page, keeping the filters and the order.
function drawPager(fleet) {
  const pager = document.getElementById("pager");
  if (!pager) return;
  const own = new URLSearchParams(location.search);
  const links = [];
  if (own.get("after")) {
    const first = new URLSearchParams(own);
    first.delete("after");
    links.push(el("a", { href: `/?${first}` }, "First page"));
  }
  if (fleet.next_after) {
    const next = new URLSearchParams(own);
    next.set("sort", cellSort());
    next.set("after", fleet.next_after);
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
  // Another order is another walk through the fleet: from its first page, asked at once.
  form.elements.namedItem("sort").addEventListener("change", () => {
    const params = new URLSearchParams(location.search);
    params.set("sort", form.elements.namedItem("sort").value);
    params.delete("after");
    history.replaceState(null, "", `/?${params}`);
    refreshCells().catch((error) => setUpdated(`Update failed (${error.message}); retrying`));
  });
}

let lastFleet = null;
let lastDrawn = 0;

// Words of the fleet-wide alert counts of GET /v1/fleet's summary.
const ALERT_WORDS = { over_limit: "over limit", failed: "failed", stalled: "stalled gateway" };

function drawBanner(summary) {
  const banner = document.getElementById("alerts");
  const count = summary ? summary.attention : 0;
  banner.hidden = !count;
  if (!count) {
    banner.replaceChildren();
    return;
  }
  const kinds = Object.entries(ALERT_WORDS)
    .filter(([field]) => summary[field])
    .map(([field, words]) => `${summary[field]} ${words}`);
  const names = (summary.first_attention || []).map((c) => c.name);
  const parts = [
    `⚠ ${count} cell${count > 1 ? "s need" : " needs"} attention across the fleet (${kinds.join(", ")}): `
      + `${names.join(", ")}${count > names.length ? ", …" : ""}`,
  ];
  if (cellSort() !== "alerts" || new URLSearchParams(location.search).get("after")) {
    const first = new URLSearchParams(location.search);
    first.set("sort", "alerts");
    first.delete("after");
    parts.push(" ", el("a", { href: `/?${first}` }, "List them first"));
  } else {
    parts.push(" (listed first)");
  }
  banner.replaceChildren(...parts);
}

function drawCells(fleet) {
  const now = Date.now();
  lastDrawn = now;
  const cells = fleet.cells || [];
  // In the server's order: it sorted the whole fleet.
  const rows = cells.map((cell) => cellRow(cell, now));
  const body = document.getElementById("cells-body");
  if (!rows.length) rows.push(el("tr", {}, el("td", { colspan: 9 }, "No cell matches.")));
  body.replaceChildren(...rows);
  labelCells(document.getElementById("cells"));
  drawBanner(fleet.summary);
  const total = fleet.summary ? fleet.summary.cells : cells.length;
  document.getElementById("count").textContent =
    `${cells.length} cell${cells.length === 1 ? "" : "s"} on this page, ${total} in all`;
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
  lastFleet = fleet || { cells: [] };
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

// The plots are uPlot charts (assets/dashboard/vendor/uplot-1.6.32, served by this service):
// the cursor's legend shows the values under it, a drag along x zooms and a double click
// resets. Each chart is kept on its element (`element.uplot`) and given new data on each
// refresh, so that a zoom survives the live updates.
const COLOURS = 6; // --joint-0 … --joint-5 in dashboard.css, one per joint or thermal point
const PLOT_HEIGHT = { min: 180, max: 300, ratio: 0.46 };
const DASH = { nominal: [5, 4], limit: [5, 4], best: [6, 3], screened: [2, 3] };

// A colour of the stylesheet (light or dark scheme), for the canvas.
function cssColour(name) {
  return getComputedStyle(document.documentElement).getPropertyValue(`--${name}`).trim() || "#000";
}

function jointColour(index) {
  return cssColour(`joint-${index % COLOURS}`);
}

// Decimals that a tick step needs: 0.25 → 2, 5 → 0.
function stepDecimals(step) {
  for (let digits = 0; digits < 12; digits += 1) {
    const scaled = step * 10 ** digits;
    if (Math.abs(scaled - Math.round(scaled)) < 1e-6 * Math.max(1, scaled)) return digits;
  }
  return 12;
}

// Tick labels with as many decimals as the step (27 / 30 / 33 °C), and a true minus sign.
function tickValues(u, splits, axisIdx, space, step) {
  const digits = stepDecimals(step);
  return splits.map((v) => signed(v.toFixed(digits)));
}

// Evaluations are integers: ticks at whole steps, half an evaluation of room at each end.
const EVALUATION_STEPS = [1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000];

// uPlot asks this range of a zoom too: only the whole data get the room, a zoom is kept as it is.
// A single evaluation spans one evaluation (uPlot would widen it to a hundred first).
function evaluationRange(u, min, max) {
  const xs = u.data[0];
  if (xs.length && xs[0] === xs[xs.length - 1]) return [xs[0] - 0.5, xs[0] + 0.5];
  if (!isNumber(min) || !isNumber(max)) return [-0.5, 0.5];
  const whole = xs.length && min === xs[0] && max === xs[xs.length - 1];
  return whole ? [min - 0.5, max + 0.5] : [min, max];
}

// Round steps around the data, 10 % of room; a flat series gets ±1 % (at least ±0.5) rather
// than a span from zero.
function valueRange(u, min, max) {
  if (!isNumber(min) || !isNumber(max)) return [0, 1];
  if (max - min < 1e-9 * Math.max(1, Math.abs(max))) {
    const half = Math.max(0.5, Math.abs(max) * 0.01);
    return uPlot.rangeNum(min - half, max + half, 0.1, true);
  }
  return uPlot.rangeNum(min, max, 0.1, true);
}

function exactRange(u, min, max) {
  if (!isNumber(min) || !isNumber(max)) return [0, 1];
  return max > min ? [min, max] : [min - 0.5, max + 0.5];
}

// The x range a chart shows when not zoomed.
function fullRange(u) {
  const xs = u.data[0];
  return u.fullRange(u, xs.length ? xs[0] : null, xs.length ? xs[xs.length - 1] : null);
}

function isZoomed(u) {
  const [min, max] = fullRange(u);
  const tolerance = 1e-9 * Math.max(1, Math.abs(max - min));
  return u.scales.x.min > min + tolerance || u.scales.x.max < max - tolerance;
}

// The points of a series: filled in the series' colour, hollow in red for over a limit, or none.
function pointStyle(kind, colour) {
  if (kind === "filled") return { show: true, size: 6, width: 1, stroke: colour, fill: colour };
  if (kind === "hollow") return { show: true, size: 8, width: 1.75, stroke: cssColour("bad-fg"), fill: cssColour("bg") };
  return { show: false };
}

// The legend's swatch of a series: its line (solid or dashed), or its point.
function markerOf(s, colour) {
  if (s.points === "hollow") return { width: 2, stroke: cssColour("bad-fg"), fill: cssColour("bg"), dash: "solid" };
  if (s.points === "filled" && s.line === false) return { width: 0, stroke: colour, fill: colour, dash: "solid" };
  return { width: 2, stroke: colour, fill: "transparent", dash: s.dash ? (s.dash[0] < 3 ? "dotted" : "dashed") : "solid" };
}

// spec.series: [{ key, label, values, colour, width, dash, step, line, points, only, unit,
// digits, spanGaps }] over spec.x; values null where a series has none; `only`: the indices
// at which its points are drawn (all by default).
function seriesOptions(s) {
  const colour = s.colour || cssColour("accent");
  const options = {
    key: s.key,
    label: s.label,
    // One class token (uPlot adds it to the legend's row): the swatch's kind and the key.
    class: `${s.line === false ? "dot" : "line"}--${s.key}`,
    stroke: colour,
    width: s.line === false ? 0 : s.width || 1.5,
    points: pointStyle(s.points, colour),
    spanGaps: Boolean(s.spanGaps),
    marker: markerOf(s, colour),
    value: (u, v) => (isNumber(v) ? `${fmt(v, s.digits)}${s.unit ? ` ${s.unit}` : ""}` : "—"),
  };
  if (s.dash) options.dash = s.dash;
  if (s.line === false) options.paths = () => null;
  else if (s.step) options.paths = uPlot.paths.stepped({ align: 1, extend: true });
  // Read from the chart, so that new data bring their own indices.
  if (s.only) options.points.filter = (self, index) => self.pointsOnly[index - 1];
  return options;
}

// The shaded phases of the cycle-time plot: one element per band under the canvas, named
// above the plot area, placed again after every draw (zoom, resize, new data).
function placeBands(u) {
  const bands = u.phaseBands || [];
  if (!u.bandLayer) {
    u.bandLayer = el("div", { class: "bands" });
    u.under.append(u.bandLayer);
    u.bandLabels = el("div", { class: "band-labels", "aria-hidden": "true" });
    u.over.parentNode.append(u.bandLabels);
  }
  const width = u.over.clientWidth;
  const rects = [];
  const labels = [];
  for (const band of bands) {
    const left = Math.max(0, u.valToPos(band.x0 - 0.5, "x"));
    const right = Math.min(width, u.valToPos(band.x1 + 0.5, "x"));
    if (!(right > left)) continue;
    const rect = el("div", { class: `band ${band.cls}`, "data-phase": band.cls, "data-from": band.x0, "data-to": band.x1 });
    rect.style.left = `${left}px`;
    rect.style.width = `${right - left}px`;
    rects.push(rect);
    // A narrow band keeps its name for the legend only.
    if (right - left > 7 * band.label.length) {
      const label = el("span", { class: "band-label" }, band.label);
      label.style.left = `${u.over.offsetLeft + (left + right) / 2}px`;
      labels.push(label);
    }
  }
  u.bandLayer.replaceChildren(...rects);
  u.bandLabels.replaceChildren(...labels);
}

function showLatest(u) {
  const latest = u.latestIdx ?? u.data[0].length - 1;
  if (u.cursor.idx == null && latest >= 0 && u.legend.idx !== latest) u.setLegend({ idx: latest }, false);
}

function plotHeight(width) {
  return Math.round(Math.min(PLOT_HEIGHT.max, Math.max(PLOT_HEIGHT.min, width * PLOT_HEIGHT.ratio)));
}

// Draws spec on host, or gives the chart already there its new data when its series are the
// same; a zoomed chart keeps its x range.
// spec: { label, xLabel, xUnit, xDigits, yLabel, x, series, bands, evaluations, latest }:
// `latest`, the index the legend shows away from the pointer (an evaluation plot's last
// measured one).
function drawChart(host, spec) {
  const count = spec.series.filter((s) => !s.derived)
    .reduce((n, s) => n + s.values.filter(isNumber).length, 0);
  host.setAttribute("data-points", count);
  if (typeof uPlot === "undefined") {
    host.replaceChildren(el("p", { class: "hint" }, "The plotting script did not load: reload the page."));
    return;
  }
  const data = [spec.x, ...spec.series.map((s) => s.values)];
  const shape = JSON.stringify([spec.xLabel, spec.yLabel, cssColour("bg"),
    spec.series.map((s) => [s.key, s.label, s.colour, s.dash, s.points, s.line, s.step, Boolean(s.only)])]);
  const only = spec.series.map((s) => s.only || null);
  let u = host.uplot;
  if (u && host.dataset.shape === shape) {
    u.phaseBands = spec.bands || null;
    u.pointsOnly = only;
    u.latestIdx = spec.latest;
    if (isZoomed(u)) {
      const { min, max } = u.scales.x;
      u.setData(data, false);
      // Ranges y again over the zoomed window with the new data.
      u.setScale("x", { min, max });
    } else {
      u.setData(data);
    }
  } else {
    if (u) u.destroy();
    host.replaceChildren();
    const width = Math.max(200, host.clientWidth);
    const axis = (label) => ({
      label,
      stroke: cssColour("fg"),
      font: "11px system-ui, sans-serif",
      labelFont: "12px system-ui, sans-serif",
      grid: { stroke: cssColour("line"), width: 0.5 },
      ticks: { stroke: cssColour("muted"), width: 1, size: 4 },
      values: tickValues,
    });
    const xAxis = { ...axis(spec.xLabel), size: 32, labelSize: 18, labelGap: 0 };
    if (spec.evaluations) {
      xAxis.incrs = EVALUATION_STEPS;
      xAxis.space = 40;
    }
    const yAxis = { ...axis(spec.yLabel), size: 56 };
    const range = spec.evaluations ? evaluationRange : exactRange;
    u = new uPlot({
      width,
      height: plotHeight(width),
      // Room above the plot area for the names of the phases.
      padding: [spec.bands ? 18 : 10, 12, 0, 0],
      scales: { x: { time: false, range }, y: { auto: true, range: valueRange } },
      axes: [xAxis, yAxis],
      series: [
        {
          label: spec.xLabel,
          value: (self, v) => (isNumber(v) ? `${fmt(v, spec.xDigits)}${spec.xUnit ? ` ${spec.xUnit}` : ""}` : "—"),
        },
        ...spec.series.map(seriesOptions),
      ],
      cursor: { drag: { x: true, y: false, setScale: true }, points: { size: 9 } },
      legend: {
        live: true,
        markers: {
          width: (self, i) => self.series[i].marker.width,
          stroke: (self, i) => self.series[i].marker.stroke,
          fill: (self, i) => self.series[i].marker.fill,
          dash: (self, i) => self.series[i].marker.dash,
        },
      },
      hooks: {
        init: [(self) => {
          self.fullRange = range;
          self.phaseBands = spec.bands || null;
          self.pointsOnly = only;
          self.latestIdx = spec.latest;
        }],
        draw: [(self) => {
          if (self.phaseBands) placeBands(self);
        }],
        // Away from the pointer, an evaluation plot's legend shows the latest evaluation.
        setLegend: [(self) => {
          if (spec.evaluations) showLatest(self);
        }],
        setScale: [(self, key) => {
          if (key === "x") host.dataset.zoomed = String(isZoomed(self));
        }],
      },
    }, data, host);
    host.uplot = u;
    host.dataset.shape = shape;
    // The canvas is the image; its legend stays readable text beside it.
    u.ctx.canvas.setAttribute("role", "img");
    if (!host.resizing) {
      // Resized in the next frame, out of the observer's own pass, so that the chart's new
      // height never re-enters it.
      host.resizing = new ResizeObserver(() => requestAnimationFrame(() => {
        const chart = host.uplot;
        const size = Math.max(200, host.clientWidth);
        if (chart && Math.abs(chart.width - size) > 1) chart.setSize({ width: size, height: plotHeight(size) });
      }));
      host.resizing.observe(host);
    }
  }
  if (spec.evaluations) showLatest(u);
  u.ctx.canvas.setAttribute("aria-label", `${spec.label}: ${count} data points`);
  // The page above the plot grows with its tables: the cursor needs the plot's new place.
  u.syncRect();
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
function closestLimits(traces, field, limits, unit) {
  const peaks = { up: [], down: [] };
  for (const trace of traces) {
    trace[field].forEach((values, axis) => {
      for (const v of values) {
        peaks.up[axis] = Math.max(peaks.up[axis] || 0, v);
        peaks.down[axis] = Math.max(peaks.down[axis] || 0, -v);
      }
    });
  }
  const lines = [];
  const words = [];
  for (const [sign, factor] of [["up", 1], ["down", -1]]) {
    let best = null;
    (limits || []).forEach((limit, axis) => {
      const share = (peaks[sign][axis] || 0) / limit;
      if (share >= LIMIT_SHOWN_FROM && (!best || share > best.share)) best = { axis, limit, share };
    });
    if (best) {
      const text = `${factor > 0 ? "+" : MINUS}${fmt(best.limit, 1)} ${unit} (J${best.axis + 1}, reached to ${(100 * best.share).toFixed(0)} %)`;
      lines.push({ key: `limit-${sign}`, y: factor * best.limit, label: `limit ${text}` });
      words.push(text);
    }
  }
  return { lines, text: words.length ? `Dashed red: the closest joint limit, ${words.join("; ")}` : "No joint limit within reach (under half of every limit)." };
}

// One motion's joint `field` for the current and the best cycle, on the union of their sample
// times (each curve has values at its own times only and is drawn across the others').
function profileSpec(index, kind, current, best, limits) {
  const traces = [["current", current], ["best", best]].filter(([, trace]) => trace);
  const times = [...new Set(traces.flatMap(([, trace]) => trace.time_s))].sort((a, b) => a - b);
  const at = new Map(times.map((t, i) => [t, i]));
  const series = [];
  for (const [which, trace] of traces) {
    trace[kind.field].forEach((values, axis) => {
      const aligned = new Array(times.length).fill(null);
      trace.time_s.forEach((t, i) => { aligned[at.get(t)] = values[i]; });
      series.push({
        key: `${which}-J${axis + 1}`,
        label: `${which === "best" ? "best " : ""}J${axis + 1}`,
        values: aligned,
        colour: jointColour(axis),
        width: 1.5,
        dash: which === "best" ? DASH.best : undefined,
        spanGaps: true,
        unit: kind.unit,
        digits: 3,
      });
    });
  }
  for (const line of limits.lines) {
    series.push({
      key: line.key,
      label: line.label,
      values: times.map(() => line.y),
      colour: cssColour("bad-fg"),
      dash: DASH.limit,
      derived: true,
      unit: kind.unit,
      digits: 1,
    });
  }
  return {
    label: `Motion M${index + 1}: joint ${kind.name} [${kind.unit}] against time [s]`,
    xLabel: "time [s]",
    xUnit: "s",
    xDigits: 3,
    yLabel: `${kind.name} [${kind.unit}]`,
    x: times,
    series,
  };
}

function drawProfiles(profiles) {
  const host = document.getElementById("profiles");
  const current = profiles && profiles.current ? profiles.current.motions : [];
  const best = profiles && profiles.best ? profiles.best.motions : [];
  const count = Math.max(current.length, best.length);
  for (const plot of host.querySelectorAll(".plot")) {
    if (plot.uplot) plot.uplot.destroy();
    if (plot.resizing) plot.resizing.disconnect();
  }
  const figures = [];
  const pending = [];
  for (let index = 0; index < count; index += 1) {
    const figure = el("figure", { "data-motion": index + 1 }, el("figcaption", {}, `Motion M${index + 1}`));
    figure.append(jointLegend((profiles.torque_limit || []).length));
    for (const kind of PROFILE_KINDS) {
      const traces = [current[index], best[index]].filter(Boolean);
      const limits = closestLimits(traces, kind.field, profiles[kind.limit], kind.unit);
      const plot = el("div", { class: "plot", id: `${kind.field}-plot-${index + 1}`, "data-kind": kind.field });
      figure.append(el("p", { class: "hint" }, `Joint ${kind.name} [${kind.unit}]`), plot, el("p", { class: "hint limit-note" }, limits.text));
      pending.push([plot, profileSpec(index, kind, current[index], best[index], limits)]);
    }
    const summary = peakSummary(current[index] || best[index]);
    if (summary) figure.append(el("p", { class: "hint" }, `${current[index] ? "Current" : "Best"} cycle, ${summary}`));
    figures.push(figure);
  }
  if (!figures.length) figures.push(el("p", { class: "hint" }, "No cycle requested yet."));
  host.replaceChildren(...figures);
  // Drawn once in the page, where each plot has its width.
  for (const [plot, spec] of pending) drawChart(plot, spec);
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

// Step lines over the evaluations: per evaluation, the fastest measured cycle time so far of
// the rows that `counts` takes, null before the first one.
function runningBest(history, counts) {
  let best = Infinity;
  return history.map((row) => {
    if (isNumber(row.cycle_time_s) && counts(row) && row.cycle_time_s < best) best = row.cycle_time_s;
    return Number.isFinite(best) ? best : null;
  });
}

// The best so far as the session keeps it (its best cycle time and result): the nominal within
// the limits, then each cycle confirmed within the limits on fresh cycles.
function bestSoFar(history) {
  return runningBest(history, (row) => (row.purpose === "nominal" && row.feasible) || (row.purpose === "confirm" && row.confirmed === true));
}

// The fastest cycle screened within the limits, confirmed or not yet.
function screenedBest(history) {
  return runningBest(history, (row) => row.feasible && row.purpose !== "guard");
}

function lastIndex(list, test) {
  for (let i = list.length - 1; i >= 0; i -= 1) if (test(list[i])) return i;
  return -1;
}

// One x per evaluation of the history, measured or not yet (a failed cycle, the pending one),
// as the phases and the table have them; both convergence plots share it.
function drawCyclePlot(status, history, phases) {
  const nominal = status.nominal_cycle_time_s;
  const measured = (row) => isNumber(row.cycle_time_s);
  const bands = phaseBands(history, phases);
  const seconds = { unit: "s", digits: 3 };
  drawChart(document.getElementById("cycle-plot"), {
    label: "Measured cycle time per evaluation",
    xLabel: "evaluation",
    xDigits: 0,
    yLabel: "cycle time [s]",
    evaluations: true,
    x: history.map((row) => row.evaluation),
    latest: lastIndex(history, measured),
    // Lines first, points over them; a level line reaches both edges of the plot.
    series: [
      { key: "best-so-far", label: "best so far (confirmed)", values: bestSoFar(history), colour: cssColour("best"), width: 2.5, step: true, derived: true, ...seconds },
      { key: "screened", label: "fastest screened, awaiting confirmation", values: screenedBest(history), colour: cssColour("best"), width: 1.25, dash: DASH.screened, step: true, derived: true, ...seconds },
      { key: "nominal", label: "nominal cycle time", values: history.map(() => (isNumber(nominal) ? nominal : null)), colour: cssColour("muted"), dash: DASH.nominal, step: true, derived: true, ...seconds },
      { key: "feasible", label: "within the limits", values: history.map((row) => (measured(row) && row.feasible ? row.cycle_time_s : null)), line: false, points: "filled", ...seconds },
      { key: "infeasible", label: "over a limit", values: history.map((row) => (measured(row) && !row.feasible ? row.cycle_time_s : null)), line: false, points: "hollow", ...seconds },
    ],
    bands,
  });
  const present = [...new Set(bands.map((b) => b.cls))];
  document.getElementById("cycle-legend").replaceChildren(legend(
    present.map((cls) => ({ label: PHASES[cls], swatch: "band", cls, key: `phase-${cls}` }))));
  const note = phases.some((p) => p.phase === "model")
    ? "Model building: the search first measures 2n+1 spread settings to fit its model; slower cycles there are expected, not a fault."
    : "";
  document.getElementById("cycle-note").textContent = note;
}

function drawTemperaturePlot(status, rows) {
  const limits = status.max_temperature_c || [];
  const value = (row, j) => (row.predicted_temperature_c && isNumber(row.predicted_temperature_c[j]) ? row.predicted_temperature_c[j] : null);
  const over = (row, j) => isNumber((row.constraints || [])[j]) && row.constraints[j] > 0;
  const celsius = { unit: "°C", digits: 2 };
  const series = limits.map((_, j) => {
    const within = rows.map((row, i) => (over(row, j) || value(row, j) === null ? null : i)).filter((i) => i !== null);
    return { key: `P${j + 1}`, label: `P${j + 1}`, values: rows.map((row) => value(row, j)), colour: jointColour(j), width: 1, points: "filled", only: within, ...celsius };
  });
  // Points sharing a limit share its line.
  const groups = [];
  limits.forEach((y, j) => {
    const same = groups.find((g) => Math.abs(g.y - y) < 1e-9 * Math.max(1, Math.abs(y)));
    if (same) same.points.push(j);
    else groups.push({ y, points: [j] });
  });
  for (const g of groups) {
    series.push({
      key: `limit-${g.points.map((j) => `P${j + 1}`).join("-")}`,
      label: `limit ${g.points.map((j) => `P${j + 1}`).join(", ")} (${fmt(g.y, 1)} °C)`,
      values: rows.map(() => g.y),
      colour: groups.length > 1 ? jointColour(g.points[0]) : cssColour("bad-fg"),
      dash: DASH.limit,
      step: true,
      derived: true,
      ...celsius,
    });
  }
  // Evaluations over a point's limit, hollow and red, for the points that had any.
  limits.forEach((_, j) => {
    if (!rows.some((row) => over(row, j))) return;
    series.push({ key: `over-P${j + 1}`, label: `P${j + 1} over its limit`, values: rows.map((row) => (over(row, j) ? value(row, j) : null)), line: false, points: "hollow", derived: true, ...celsius });
  });
  drawChart(document.getElementById("temperature-plot"), {
    latest: lastIndex(rows, (row) => value(row, 0) !== null),
    label: "Predicted stabilized temperature per evaluation, with the limit of each point",
    xLabel: "evaluation",
    xDigits: 0,
    yLabel: "temperature [°C]",
    evaluations: true,
    x: rows.map((row) => row.evaluation),
    series,
  });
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
      const law = settings.kind === "convex" ? "convex grid motion" : "spline motion";
      row.append(el("td", { colspan: 3 }, `${law}, thermal budget ${fmt(settings.budget_k_s, 1)} K·s (streamed by the gateway)`));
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

  drawCyclePlot(status, history, phases);
  drawTemperaturePlot(status, history);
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
