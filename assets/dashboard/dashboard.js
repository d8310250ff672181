// cycletune dashboard: reads the JSON routes of this service (same origin only) and draws
// tables and inline SVG plots; the cells page polls, a session page follows the session's
// server-sent events. No library, no external request.
"use strict";

const POLL_MS = 1500;
const FALLBACK_POLL_MS = 15000; // session page: events say when to refresh, this is a safety net
const NEAR_LIMIT = 0.05; // share of a point's temperature headroom under which it is "near"
const SVG_NS = "http://www.w3.org/2000/svg";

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

function fmt(value, digits) {
  return typeof value === "number" && Number.isFinite(value) ? value.toFixed(digits) : "—";
}

function pct(value) {
  return typeof value === "number" && Number.isFinite(value) ? `${(100 * value).toFixed(1)} %` : "—";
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

// Margin of point j: share of its headroom still unused, −c̃_j (c̃ = (T_pred − T_max)/headroom).
function marginList(constraints) {
  const list = el("ul", { class: "margins" });
  (constraints || []).forEach((scaled, point) => {
    const margin = -scaled;
    const near = margin < NEAR_LIMIT;
    const over = margin < 0;
    const mark = over ? "✖ over " : near ? "▲ " : "";
    const label = `point ${point + 1}: ${pct(margin)} of headroom left${over ? ", over the limit" : near ? ", near the limit" : ""}`;
    list.append(
      el("li", { class: `margin${near ? " near" : ""}${over ? " over" : ""}`, "aria-label": label },
        `${mark}P${point + 1} ${pct(margin)}`),
    );
  });
  if (!list.childElementCount) list.append(el("li", {}, "—"));
  return list;
}

function stateCell(state) {
  return el("td", { class: state ? `state-${state}` : "" }, state ? state.replace(/_/g, " ") : "no session");
}

function setUpdated(text) {
  document.getElementById("updated").textContent = text;
}

// ---- cells page -------------------------------------------------------------------------

// One row of the cells page from one entry of GET /v1/fleet.
function cellRow(cell) {
  const status = statusOf(cell.session);
  const row = el("tr", { "data-cell": cell.cell_id });
  row.append(el("th", { scope: "row" }, cell.name ?? `cell ${cell.cell_id}`));
  if (!status) {
    row.append(el("td", {}, "—"), stateCell(null));
    for (let i = 0; i < 4; i += 1) row.append(el("td", { class: "num" }, "—"));
    row.append(el("td", {}, "—"));
    return row;
  }
  const id = sessionId(status);
  row.append(
    el("td", {}, el("a", { href: `/sessions/${id}` }, `session ${id}`)),
    stateCell(status.state),
    el("td", { class: "num" }, status.cycles_used ?? "—"),
    el("td", { class: "num" }, fmt(status.current_cycle_time_s, 3)),
    el("td", { class: "num" }, fmt(status.best_cycle_time_s, 3)),
    el("td", { class: "num" }, pct(status.gain)),
    el("td", {}, marginList(status.constraints)),
  );
  return row;
}

// The cells page shows one page of the fleet: CELLS_PER_PAGE cells after the key `after` of
// its address, filtered by its `q` (name) and `state`, as GET /v1/fleet answers them.
const CELLS_PER_PAGE = 100;
// The ETag of the fleet page shown: while the fleet is unchanged, the poll is answered 304
// without a body and nothing is redrawn.
let shownFleet = null;

function fleetPath() {
  const own = new URLSearchParams(location.search);
  const query = new URLSearchParams({ limit: String(CELLS_PER_PAGE) });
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
  if (cells.length === CELLS_PER_PAGE) {
    const next = new URLSearchParams(own);
    next.set("after", String(cells[cells.length - 1].cell_id));
    links.push(el("a", { href: `/?${next}` }, `Next ${CELLS_PER_PAGE} cells`));
  }
  pager.replaceChildren(...links);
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
  if (response.status === 304) return;
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
  const fleet = await response.json();
  const etag = response.headers.get("etag");
  shownFleet = etag ? { path, etag } : null;
  const cells = fleet ? fleet.cells : [];
  const rows = cells.map(cellRow);
  const body = document.getElementById("cells-body");
  if (!rows.length) rows.push(el("tr", {}, el("td", { colspan: 8 }, "No cell registered yet.")));
  body.replaceChildren(...rows);
  labelCells(document.getElementById("cells"));
  drawPager(cells);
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

const PLOT = { width: 560, height: 260, left: 56, right: 16, top: 12, bottom: 40 };
const DASHES = ["", "6 3", "2 3", "10 3 2 3"];
const JOINT_COLOURS = 6; // .joint-0 … .joint-5 in dashboard.css

function niceRange(values) {
  let low = Math.min(...values);
  let high = Math.max(...values);
  if (!Number.isFinite(low) || !Number.isFinite(high)) return [0, 1];
  if (high - low < 1e-9 * Math.max(1, Math.abs(high))) {
    low -= 0.5;
    high += 0.5;
  }
  const pad = 0.06 * (high - low);
  return [low - pad, high + pad];
}

// series: [{ label, points: [[x, y, flag]], best }], limits: [{ y, label }]
// integerX: evaluations from 0; exactX: the x-axis spans the data exactly (time of a motion).
function drawPlot(container, { label, xLabel, yLabel, series, limits, markers, integerX, exactX, axisColours }) {
  const xs = series.flatMap((s) => s.points.map((p) => p[0]));
  const ys = series.flatMap((s) => s.points.map((p) => p[1])).concat((limits || []).map((l) => l.y));
  let [x0, x1] = integerX
    ? [Math.min(0, ...xs), Math.max(1, ...xs)]
    : niceRange(xs.length ? xs : [0, 1]);
  if (exactX && xs.length && Math.max(...xs) > Math.min(...xs)) [x0, x1] = [Math.min(...xs), Math.max(...xs)];
  const [y0, y1] = niceRange(ys.length ? ys : [0, 1]);
  const innerW = PLOT.width - PLOT.left - PLOT.right;
  const innerH = PLOT.height - PLOT.top - PLOT.bottom;
  const sx = (x) => PLOT.left + ((x - x0) / (x1 - x0)) * innerW;
  const sy = (y) => PLOT.top + (1 - (y - y0) / (y1 - y0)) * innerH;
  const count = series.reduce((n, s) => n + s.points.length, 0);
  const root = svg("svg", {
    viewBox: `0 0 ${PLOT.width} ${PLOT.height}`,
    role: "img",
    "aria-label": `${label}: ${count} data points`,
    "data-points": count,
  });
  root.append(svg("title", {}, label));
  for (let i = 0; i <= 4; i += 1) {
    const y = y0 + ((y1 - y0) * i) / 4;
    root.append(svg("line", { class: "grid", x1: PLOT.left, x2: PLOT.width - PLOT.right, y1: sy(y), y2: sy(y) }));
    root.append(svg("text", { x: PLOT.left - 4, y: sy(y) + 4, "text-anchor": "end" }, y.toPrecision(4)));
    const x = x0 + ((x1 - x0) * i) / 4;
    const xText = integerX ? String(Math.round(x)) : x.toPrecision(3);
    root.append(svg("text", { x: sx(integerX ? Math.round(x) : x), y: PLOT.height - PLOT.bottom + 14, "text-anchor": "middle" }, xText));
  }
  root.append(svg("line", { class: "axis", x1: PLOT.left, x2: PLOT.left, y1: PLOT.top, y2: PLOT.height - PLOT.bottom }));
  root.append(svg("line", { class: "axis", x1: PLOT.left, x2: PLOT.width - PLOT.right, y1: PLOT.height - PLOT.bottom, y2: PLOT.height - PLOT.bottom }));
  root.append(svg("text", { x: PLOT.left + innerW / 2, y: PLOT.height - 6, "text-anchor": "middle" }, xLabel));
  root.append(svg("text", { x: 12, y: PLOT.top + innerH / 2, transform: `rotate(-90 12 ${PLOT.top + innerH / 2})`, "text-anchor": "middle" }, yLabel));
  // Points sharing a limit share its line and its label.
  const merged = [];
  for (const limit of limits || []) {
    const same = merged.find((m) => Math.abs(m.y - limit.y) < 1e-9 * Math.max(1, Math.abs(limit.y)));
    if (same) same.label += `, ${limit.label.replace(/^limit /, "")}`;
    else merged.push({ ...limit });
  }
  for (const limit of merged) {
    root.append(svg("line", { class: "limit", x1: PLOT.left, x2: PLOT.width - PLOT.right, y1: sy(limit.y), y2: sy(limit.y) }));
    root.append(svg("text", { x: PLOT.width - PLOT.right - 2, y: sy(limit.y) - 3, "text-anchor": "end" }, limit.label));
  }
  series.forEach((s, index) => {
    if (!s.points.length) return;
    const path = s.points.map((p, i) => `${i ? "L" : "M"}${sx(p[0]).toFixed(1)},${sy(p[1]).toFixed(1)}`).join("");
    const colour = axisColours ? ` joint-${s.axis % JOINT_COLOURS}` : "";
    const line = svg("path", { class: `series${s.best ? " best" : ""}${colour}`, d: path });
    line.append(svg("title", {}, s.label));
    if (!axisColours && !s.best && DASHES[index % DASHES.length]) line.setAttribute("stroke-dasharray", DASHES[index % DASHES.length]);
    root.append(line);
    if (markers) {
      for (const p of s.points) {
        const dot = svg("circle", { class: `point${p[2] === false ? " infeasible" : ""}`, cx: sx(p[0]).toFixed(1), cy: sy(p[1]).toFixed(1), r: 3 });
        dot.append(svg("title", {}, `${s.label}: evaluation ${p[0]}, ${p[1].toPrecision(5)}${p[2] === false ? " (over the limit)" : ""}`));
        root.append(dot);
      }
    }
    const last = s.points[s.points.length - 1];
    if (series.length > 1 && markers) root.append(svg("text", { x: sx(last[0]) - 4, y: sy(last[1]) - 6, "text-anchor": "end" }, s.label));
  });
  container.replaceChildren(root);
  container.setAttribute("data-points", count);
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
    best: isBest,
    axis,
  }));
}

function peakSummary(trace) {
  if (!trace) return "";
  const joints = trace.peak_torque.map((peak, axis) => `J${axis + 1} ${fmt(peak, 1)} / ${fmt(trace.rms_torque[axis], 1)}`);
  return `peak / rms torque [N·m]: ${joints.join(", ")}`;
}

function jointLegend(axes) {
  const list = el("ul", { class: "legend" });
  for (let axis = 0; axis < axes; axis += 1) {
    list.append(el("li", {}, el("span", { class: `swatch joint-${axis % JOINT_COLOURS}` }), `J${axis + 1}`));
  }
  list.append(el("li", {}, el("span", { class: "swatch" }), "current cycle"), el("li", {}, el("span", { class: "swatch dashed" }), "best cycle"));
  return list;
}

function drawProfiles(profiles) {
  const host = document.getElementById("profiles");
  const current = profiles && profiles.current ? profiles.current.motions : [];
  const best = profiles && profiles.best ? profiles.best.motions : [];
  const count = Math.max(current.length, best.length);
  const figures = [];
  for (let index = 0; index < count; index += 1) {
    const figure = el("figure", { "data-motion": index + 1 }, el("figcaption", {}, `Motion ${index + 1}`));
    figure.append(jointLegend((profiles.torque_limit || []).length));
    for (const kind of PROFILE_KINDS) {
      const series = traceSeries(current[index], kind.field, false).concat(traceSeries(best[index], kind.field, true));
      const peak = Math.max(0, ...series.flatMap((s) => s.points.map((p) => Math.abs(p[1]))));
      const limits = (profiles[kind.limit] || []).flatMap((limit, axis) =>
        peak >= LIMIT_SHOWN_FROM * limit ? [{ y: limit, label: `limit J${axis + 1}` }, { y: -limit, label: `limit J${axis + 1}` }] : []);
      const label = `Motion ${index + 1}: joint ${kind.name} [${kind.unit}] against time [s]`;
      const plot = el("div", { class: "plot", id: `${kind.field}-plot-${index + 1}`, "data-kind": kind.field });
      figure.append(el("p", { class: "hint" }, `Joint ${kind.name} [${kind.unit}]`), plot);
      drawPlot(plot, { label, xLabel: "time [s]", yLabel: `${kind.name} [${kind.unit}]`, series, limits, markers: false, exactX: true, axisColours: true });
    }
    const summary = peakSummary(current[index] || best[index]);
    if (summary) figure.append(el("p", { class: "hint" }, `${current[index] ? "Current" : "Best"} cycle, ${summary}`));
    figures.push(figure);
  }
  if (!figures.length) figures.push(el("p", { class: "hint" }, "No cycle requested yet."));
  host.replaceChildren(...figures);
}

// ---- session page -----------------------------------------------------------------------

/** What keeps one motion from running faster, in words. */
function describeBinding(binding) {
  if (!binding) return "—";
  switch (binding.kind) {
    case "thermal_limit": return `thermal limit P${binding.point + 1}`;
    case "joint_limit": return `joint ${binding.joint + 1} ${binding.quantity} limit`;
    case "user_bound": return `${binding.bound} ${fmt(binding.scale, 2)}`;
    default: return "nothing (could go faster)";
  }
}

/** Per motion of the best cycle, what binds it. */
function describeBindings(bindings) {
  if (!Array.isArray(bindings) || bindings.length === 0) return "—";
  return bindings.map((m) => `M${m.motion + 1}: ${describeBinding(m.binding)}`).join("; ");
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

function summaryItem(term, value) {
  return el("div", {}, el("dt", {}, term), el("dd", {}, value));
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
  const head = el("tr", {}, el("th", { scope: "col" }, "Point"), ...labels.map((l) => el("th", { scope: "col", class: "num" }, l)));
  document.getElementById("parameters-head").replaceChildren(head);
  const rows = [];
  for (const [name, values] of [["current", current], ["best", best]]) {
    if (!values) continue;
    rows.push(el("tr", {}, el("th", { scope: "row" }, name), ...values.map((v) => el("td", { class: "num" }, fmt(v, 3)))));
  }
  document.getElementById("parameters-body").replaceChildren(...rows);
}

let shownProfiles = null;

async function refreshSession(id) {
  // `next` may long-poll for a PLC gateway; a dashboard asks it not to wait.
  const [body, historyBody, result, next] = await Promise.all([
    getJson(`/v1/sessions/${id}`),
    getJson(`/v1/sessions/${id}/history`),
    getJson(`/v1/sessions/${id}/result`),
    getJson(`/v1/sessions/${id}/next?wait_s=0`),
  ]);
  const status = statusOf(body);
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
  const history = listOf(historyBody);
  document.getElementById("summary").replaceChildren(
    summaryItem("State", `${(status.state || "—").replace(/_/g, " ")}${status.stop_reason ? ` (${status.stop_reason.replace(/_/g, " ")})` : ""}`),
    summaryItem("Phase", status.phase || "—"),
    summaryItem("Cycles used", status.cycles_used ?? "—"),
    summaryItem("Evaluations", status.evaluations ?? history.length),
    summaryItem("Nominal tc [s]", fmt(status.nominal_cycle_time_s, 3)),
    summaryItem("Current tc [s]", fmt(status.current_cycle_time_s, 3)),
    summaryItem("Best tc [s]", fmt(status.best_cycle_time_s, 3)),
    summaryItem("Gain", pct(status.gain)),
    summaryItem("Candidate tc [s]", fmt(status.candidate_cycle_time_s, 3)),
    summaryItem("Thermal noise", describeNoise(status.thermal_noise)),
    summaryItem("Live guard", describeGuard(status.guard, status.guard_cycles)),
    summaryItem("Limited by", describeBindings(status.best_limited_by)),
    summaryItem("Outer iteration", status.outer_iteration ?? "—"),
    summaryItem("Trust radius", fmt(status.trust_radius, 4)),
  );
  const message = document.getElementById("message");
  message.hidden = !status.message;
  message.textContent = status.message || "";

  const points = (status.max_temperature_c || []).map((limit, j) => {
    const margin = status.constraints && status.constraints[j] !== undefined ? -status.constraints[j] : null;
    const near = margin !== null && margin < NEAR_LIMIT;
    return el("tr", {},
      el("th", { scope: "row" }, `P${j + 1}`),
      el("td", { class: "num" }, fmt((status.predicted_temperature_c || [])[j], 2)),
      el("td", { class: "num" }, fmt((status.best_predicted_temperature_c || [])[j], 2)),
      el("td", { class: "num" }, fmt(limit, 2)),
      el("td", {}, el("span", { class: near ? "near" : "" }, `${near ? "▲ " : ""}${pct(margin)}${near ? " near limit" : ""}`)),
      el("td", { class: "num" }, fmt((status.multipliers || [])[j], 3)),
      el("td", { class: "num" }, fmt((status.penalties || [])[j], 3)));
  });
  document.getElementById("points-body").replaceChildren(...points);

  const measured = history.filter((row) => typeof row.cycle_time_s === "number");
  drawPlot(document.getElementById("cycle-plot"), {
    label: "Measured cycle time per evaluation",
    xLabel: "evaluation",
    yLabel: "cycle time [s]",
    series: [{ label: "cycle time", points: measured.map((row) => [row.evaluation, row.cycle_time_s, row.feasible]) }],
    limits: typeof status.nominal_cycle_time_s === "number" ? [{ y: status.nominal_cycle_time_s, label: "nominal" }] : [],
    markers: true,
    integerX: true,
  });
  const pointCount = (status.max_temperature_c || []).length;
  drawPlot(document.getElementById("temperature-plot"), {
    label: "Predicted stabilized temperature per evaluation, with the limit of each point",
    xLabel: "evaluation",
    yLabel: "temperature [°C]",
    series: Array.from({ length: pointCount }, (_, j) => ({
      label: `P${j + 1}`,
      points: measured.filter((row) => row.predicted_temperature_c && row.predicted_temperature_c.length > j)
        .map((row) => [row.evaluation, row.predicted_temperature_c[j], row.constraints[j] <= 0]),
    })),
    limits: (status.max_temperature_c || []).map((y, j) => ({ y, label: `limit P${j + 1}` })),
    markers: true,
    integerX: true,
  });

  // The profiles change only with the pending cycle and the best evaluation.
  const profilesKey = `${status.state}:${next ? next.cycle : "-"}:${result ? result.evaluation : "-"}`;
  if (profilesKey !== shownProfiles) {
    drawProfiles(await getJson(`/v1/sessions/${id}/profiles`));
    shownProfiles = profilesKey;
  }
  const lastRow = history.length ? history[history.length - 1] : null;
  const motionCount = ((next && next.motions) || (result && result.motions) || []).length;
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
  if (page === "cells") poll(refreshCells);
  if (page === "session") {
    const id = encodeURIComponent(decodeURIComponent(location.pathname.split("/").filter(Boolean).pop() || ""));
    follow(id, () => refreshSession(id));
  }
});
