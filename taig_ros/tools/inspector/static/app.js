// The TAIG inspector page. Everything shown comes from the server as data and is put on the
// page with textContent (never innerHTML): graph names, utterances and memory values are user
// text. The only markup taken from the server is the graph SVG that Graphviz drew; it is
// parsed as SVG and stripped of scripts, event handlers and links before it is shown.
"use strict";

const $ = (id) => document.getElementById(id);
const SVG_NS = "http://www.w3.org/2000/svg";
const panels = new Map();      // graph name -> {element, info}
let topGraph = null;
let socket = null;
let conditions = {};           // "graph#node" -> last value

function text(el, value) { el.textContent = value === null || value === undefined ? "–" : String(value); }

function showBanner(banner) {
  const el = $("banner");
  if (!banner) { el.hidden = true; el.textContent = ""; el.className = ""; return; }
  el.hidden = false;
  el.className = banner.level;
  el.textContent = banner.text;
}

function notice(n) {
  const el = $("notice");
  const unheard = n.service === "say" && n.success && !$("dialogue-warning").hidden;
  // said, but nobody listens: say so where the user looks, not only in the Dialogue panel
  el.textContent = unheard ? `say: sent, but ${$("dialogue-warning").textContent}` :
    `${n.service}: ${n.message}`;
  el.className = n.success && !unheard ? "" : "bad";
}

// --- graphs ---------------------------------------------------------------------------------
function sanitizeSvg(source) {
  const doc = new DOMParser().parseFromString(source, "image/svg+xml");
  const svg = doc.documentElement;
  if (svg.nodeName !== "svg") return null;
  for (const bad of svg.querySelectorAll("script, foreignObject, iframe, a")) {
    if (bad.nodeName === "a") { bad.replaceWith(...bad.childNodes); } else { bad.remove(); }
  }
  for (const el of svg.querySelectorAll("*")) {
    for (const attr of Array.from(el.attributes)) {
      const name = attr.name.toLowerCase();
      if (name.startsWith("on") || name === "href" || name === "xlink:href" || name === "style") {
        el.removeAttribute(attr.name);
      }
    }
  }
  return document.importNode(svg, true);
}

async function fetchGraph(name) {
  const response = await fetch(`/api/graph/${encodeURIComponent(name)}`);
  return response.json();
}

function nodeList(info) {
  const list = document.createElement("ol");
  list.start = 0;
  for (const n of info.nodes) {
    const li = document.createElement("li");
    li.dataset.node = String(n.id);
    li.textContent = `${n.type} ${n.negate ? "NOT " : ""}${n.pid || ""} ${n.args.length ? JSON.stringify(n.args) : ""}`;
    list.append(li);
  }
  return list;
}

// --- zoom, pan and follow: one view per drawn graph ------------------------------------------
// The SVG keeps its natural size (Graphviz's points: labels at their real font size) and is
// moved with a CSS transform inside a fixed-size viewport: wheel or buttons zoom, dragging
// pans, and "follow" keeps the running node in the middle until the user pans.
const MIN_SCALE = 0.2;
const MAX_SCALE = 4;

function makeViewport(svg) {
  const box = document.createElement("div");
  box.className = "graph-view";
  const bar = document.createElement("div");
  bar.className = "view-bar";
  const viewport = document.createElement("div");
  viewport.className = "viewport";
  viewport.append(svg);
  const view = {scale: 1, x: 0, y: 0, follow: true, svg, viewport};
  viewport.view = view;
  const button = (label, title, action) => {
    const b = document.createElement("button");
    b.type = "button"; b.textContent = label; b.title = title;
    b.className = `view-${title.split(" ")[0].toLowerCase()}`;
    b.addEventListener("click", action);
    bar.append(b);
  };
  button("+", "Zoom in", () => zoomAt(view, 1.25));
  button("−", "Zoom out", () => zoomAt(view, 0.8));
  button("fit", "Fit the graph", () => fitView(view));
  button("1:1", "Actual size", () => { view.scale = 1; applyView(view); });
  const label = document.createElement("label");
  const follow = document.createElement("input");
  follow.type = "checkbox"; follow.checked = true; follow.className = "view-follow";
  follow.addEventListener("change", () => { view.follow = follow.checked; if (view.follow) followCurrent(view); });
  label.append(follow, " follow the running node");
  bar.append(label);
  view.followBox = follow;
  viewport.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = viewport.getBoundingClientRect();
    zoomAt(view, e.deltaY < 0 ? 1.15 : 1 / 1.15, e.clientX - r.left, e.clientY - r.top);
  }, {passive: false});
  let drag = null;
  viewport.addEventListener("pointerdown", (e) => {
    if (e.button !== 0) return;
    drag = {x: e.clientX, y: e.clientY, moved: false};
    viewport.setPointerCapture(e.pointerId);
  });
  viewport.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (!drag.moved && Math.abs(dx) + Math.abs(dy) < 3) return;
    drag.moved = true;
    drag.x = e.clientX; drag.y = e.clientY;
    view.x += dx; view.y += dy;
    setFollow(view, false);   // the user looks somewhere: stop moving the picture
    applyView(view);
    viewport.classList.add("dragging");
  });
  const stop = () => { drag = null; viewport.classList.remove("dragging"); };
  viewport.addEventListener("pointerup", stop);
  viewport.addEventListener("pointercancel", stop);
  box.append(bar, viewport);
  requestAnimationFrame(() => { sizeViewport(view); applyView(view); });
  return box;
}

function naturalSize(view) {
  const w = view.svg.width.baseVal.value || view.svg.getBoundingClientRect().width / view.scale;
  const h = view.svg.height.baseVal.value || view.svg.getBoundingClientRect().height / view.scale;
  return {w, h};
}

function sizeViewport(view) {
  const {h} = naturalSize(view);
  view.viewport.style.height = `${Math.max(120, Math.min(h + 8, window.innerHeight * 0.7))}px`;
}

function applyView(view) {
  view.svg.style.transform = `translate(${view.x}px, ${view.y}px) scale(${view.scale})`;
  const vp = view.viewport;
  vp.dataset.scale = String(Math.round(view.scale * 1000) / 1000);
  vp.dataset.follow = String(view.follow);
  vp.dataset.x = String(Math.round(view.x));
  vp.dataset.y = String(Math.round(view.y));
}

function zoomAt(view, factor, cx, cy) {
  const vp = view.viewport;
  if (cx === undefined) { cx = vp.clientWidth / 2; cy = vp.clientHeight / 2; }
  const scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, view.scale * factor));
  const k = scale / view.scale;
  view.x = cx - (cx - view.x) * k;
  view.y = cy - (cy - view.y) * k;
  view.scale = scale;
  applyView(view);
  if (view.follow) followCurrent(view);
}

function fitView(view) {
  const {w, h} = naturalSize(view);
  const vp = view.viewport;
  view.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, Math.min(vp.clientWidth / w, vp.clientHeight / h)));
  view.x = (vp.clientWidth - w * view.scale) / 2;
  view.y = (vp.clientHeight - h * view.scale) / 2;
  setFollow(view, false);
  applyView(view);
}

function setFollow(view, on) {
  view.follow = on;
  view.followBox.checked = on;
  view.viewport.dataset.follow = String(on);
}

function followCurrent(view) {
  const g = view.svg.querySelector("g.node.current");
  if (!g) return;
  const vp = view.viewport.getBoundingClientRect();
  const r = g.getBoundingClientRect();
  if (!vp.width || !r.width) return;
  view.x += (vp.left + vp.width / 2) - (r.left + r.width / 2);
  view.y += (vp.top + vp.height / 2) - (r.top + r.height / 2);
  applyView(view);
}

function panelSvg(element) {
  return element.querySelector(":scope > div > .graph-view > .viewport > svg");
}

function fillPanel(holder, info) {
  holder.replaceChildren();
  if (info.error) {
    const p = document.createElement("p");
    p.className = "muted";
    p.textContent = `cannot draw '${info.name}': ${info.error}`;
    holder.append(p);
    return;
  }
  const svg = info.svg ? sanitizeSvg(info.svg) : null;
  if (svg) { holder.append(makeViewport(svg)); } else {
    const p = document.createElement("p");
    p.className = "muted";
    p.textContent = info.problem || "no drawing";
    holder.append(p, nodeList(info));
  }
  for (const child of info.nested) holder.append(nestedPanel(child));
}

function nestedPanel(name) {
  const details = document.createElement("details");
  details.className = "nested graph-panel";
  details.dataset.graph = name;
  const summary = document.createElement("summary");
  summary.textContent = `run_ig ${name}`;
  const holder = document.createElement("div");
  details.append(summary, holder);
  let loaded = false;
  details.addEventListener("toggle", async () => {
    if (!details.open || loaded) return;
    loaded = true;
    const info = await fetchGraph(name);
    fillPanel(holder, info);
    panels.set(name, {element: details, info});
    applyConditions();
    renderHighlight();   // the nested graph's node may run for long: light it now, not later
  });
  return details;
}

async function showTopGraph(name) {
  if (topGraph === name) return;
  topGraph = name;
  const graphs = $("graphs");
  panels.clear();
  const panel = document.createElement("div");
  panel.className = "graph-panel top";
  panel.dataset.graph = name;
  const title = document.createElement("h3");
  title.textContent = name;
  const holder = document.createElement("div");
  panel.append(title, holder);
  graphs.replaceChildren(panel);
  if (name === "inline") {
    holder.textContent = "an inline graph (sent as text, not in graph_dir): no drawing";
    return;
  }
  const info = await fetchGraph(name);
  if (topGraph !== name) return;
  fillPanel(holder, info);
  panels.set(name, {element: panel, info});
  const halt = $("halt-condition");
  halt.hidden = !info.halt;
  halt.textContent = info.halt ? `Halt condition (checked before every node): ${info.halt}` : "";
  applyConditions();
  renderHighlight();
}

function svgNode(graph, nodeIndex) {
  const panel = panels.get(graph);
  if (!panel) return null;
  const svg = panelSvg(panel.element);
  if (!svg) return null;
  for (const g of svg.querySelectorAll("g.node")) {
    const title = g.querySelector("title");
    if (title && title.textContent === `n${nodeIndex}`) return g;
  }
  return null;
}

// The running node of each depth: the top graph's run_ig node stays lit while its nested
// graph runs, and the innermost node is "the" current node.
let running = [];   // index = depth: {graph, node}
function highlight(graph, nodeIndex, depth = 0) {
  running = running.slice(0, depth);
  running[depth] = {graph, node: nodeIndex};
  renderHighlight();
}

function graphFinished(depth) {
  if (depth > 0 && running.length > depth) {
    running = running.slice(0, depth);
    renderHighlight();
  }
}

function renderHighlight() {
  const lit = new Set();
  for (const {graph, node} of running) {
    const nested = document.querySelector(`#graphs details[data-graph="${CSS.escape(graph)}"]`);
    if (nested && !nested.open) nested.open = true;   // loads it; renderHighlight runs again then
    const g = svgNode(graph, node);
    if (g) lit.add(g);
  }
  for (const g of document.querySelectorAll("#graphs g.node.current")) {
    if (!lit.has(g)) { g.classList.remove("current"); g.classList.add("visited"); }
  }
  const inner = running[running.length - 1];
  for (const d of document.querySelectorAll("#graphs details.active")) {
    if (!inner || d.dataset.graph !== inner.graph) d.classList.remove("active");
  }
  document.body.dataset.currentNode = inner ? `${inner.graph}#${inner.node}` : "";
  text($("current-node"), inner ? `${inner.graph} #${inner.node}` : null);
  if (inner) {
    const nested = document.querySelector(`#graphs details[data-graph="${CSS.escape(inner.graph)}"]`);
    if (nested) nested.classList.add("active");
  }
  const moved = new Set();
  for (const g of lit) {
    g.classList.add("current");
    const viewport = g.closest(".viewport");
    if (viewport && viewport.view.follow && !moved.has(viewport)) {
      moved.add(viewport);
      followCurrent(viewport.view);
    }
  }
}

function setCondition(key, value) {
  conditions[key] = value;
  const [graph, node] = key.split("#");
  const g = svgNode(graph, node);
  if (!g) return;
  let label = g.querySelector("text.cond-value");
  if (!label) {
    const box = g.getBBox();
    label = document.createElementNS(SVG_NS, "text");
    label.setAttribute("class", "cond-value");
    label.setAttribute("x", String(box.x + box.width + 4));
    label.setAttribute("y", String(box.y + box.height / 2));
    g.append(label);
  }
  label.textContent = `= ${value}`;
  label.classList.toggle("true", value === true);
  label.classList.toggle("false", value === false);
}

function applyConditions() {
  for (const [key, value] of Object.entries(conditions)) setCondition(key, value);
}

// --- feed -----------------------------------------------------------------------------------
function onStatus(status, history) {
  if (!status) {   // none (yet): a replay shown before the executor's first status
    text($("status-state"), "unknown");
    for (const id of ["status-graph", "status-robot"]) text($(id), null);
    if (history) renderHistory(history);
    return;
  }
  text($("status-state"), status.state);
  text($("status-graph"), status.graph || (status.last_graph ? `(last: ${status.last_graph})` : null));
  text($("status-robot"), status.robot);
  document.body.dataset.state = status.state;
  if (status.state !== "idle" && status.graph) showTopGraph(status.graph);
  if (history) renderHistory(history);
  const known = new Set(Array.from($("graph-select").options, (o) => o.value));
  for (const name of [status.graph, status.last_graph]) {
    if (name && name !== "inline" && !known.has(name) && graphNamesLoaded && !askedFor.has(name)) {
      askedFor.add(name);   // once per name: an inline or unsaved graph never joins the list
      refreshGraphNames();
    }
  }
}

const askedFor = new Set();
function seconds(value) {
  if (value === null || value === undefined) return null;
  return value < 10 ? value.toFixed(2) : value < 100 ? value.toFixed(1) : value.toFixed(0);
}

const expandedRuns = new Set();
function renderHistory(history) {
  const body = $("history").querySelector("tbody");
  body.replaceChildren();
  for (const run of history) {
    const tr = document.createElement("tr");
    tr.dataset.runId = run.run_id;
    // one line per run, cut with an ellipsis (the full text on hover); a click opens the row
    for (const [value, cls, full] of [[run.graph, "run-graph"],
      [run.outcome, `outcome-${run.outcome}`], [run.steps, "run-steps"],
      [seconds(run.duration), "run-duration", run.duration === null ? null : `${run.duration} s`],
      [run.error, "run-error", run.detail ? `${run.error}\n\n${run.detail}` : run.error]]) {
      const td = document.createElement("td");
      text(td, value);
      td.className = cls;
      td.title = full === null || full === undefined ? td.textContent : String(full);
      tr.append(td);
    }
    if (expandedRuns.has(run.run_id)) tr.classList.add("expanded");
    tr.addEventListener("click", () => {
      if (tr.classList.toggle("expanded")) expandedRuns.add(run.run_id); else expandedRuns.delete(run.run_id);
    });
    body.append(tr);
  }
}

function resetMarks() {
  conditions = {};
  running = [];
  for (const label of document.querySelectorAll("#graphs text.cond-value")) label.remove();
  for (const g of document.querySelectorAll("#graphs g.node.visited, #graphs g.node.current")) {
    g.classList.remove("visited", "current");
  }
  renderHighlight();   // no node runs now: the "node" field and the page's mark say so too
}

function onEvent(event) {
  if (event.kind === "graph_started" && event.depth === 0) {
    resetMarks();
    showTopGraph(event.graph);
  }
  if (event.kind === "node_started") highlight(event.graph, event.node_index, event.depth || 0);
  if (event.kind === "graph_finished") graphFinished(event.depth || 0);
  // which nodes carry a value (a block's opener: IF, WHILE, a registered block) is the
  // server's word, from the block registry
  if (event.kind === "node_finished" && event.value_shown) {
    setCondition(`${event.graph}#${event.node_index}`, event.result);
  }
  if (event.kind === "graph_finished" && event.depth === 0) {
    document.body.dataset.lastOutcome = String(event.result);
  }
}

function addLine(line) {
  const li = document.createElement("li");
  li.className = line.who;
  li.textContent = line.text;
  const list = $("transcript");
  list.append(li);
  while (list.children.length > 200) list.firstElementChild.remove();
  list.scrollTop = list.scrollHeight;
}

// --- memory values: readable summaries --------------------------------------------------------
const OBJECT_REPR = /^<(?:[\w.]+\.)?(\w+) object at 0x[0-9a-fA-F]+>$/;
const ROBOT_CUT = /\.\.\. \((\d+) chars\)$/;
const LONG_VALUE = 120;

function formatNumber(v) {
  if (Number.isInteger(v)) return String(v);
  if (Math.abs(v) < 1e-9) return "0";          // float noise (9.36e-21) reads as zero
  if (Math.abs(v) >= 1e15) return v.toExponential(3);
  if (Math.abs(v) >= 1e6) return String(Math.round(v));
  return String(Number(v.toPrecision(Math.abs(v) < 1e-3 ? 3 : 6)));   // 0.000123, 1.23e-7
}

function readable(value) {
  // a value with its numbers rounded and Python object reprs named plainly (for JSON text)
  if (typeof value === "number") return formatNumber(value);
  if (typeof value === "string") {
    const obj = OBJECT_REPR.exec(value);
    return obj ? `<${obj[1]} object>` : value;
  }
  return value;
}

// An object the robot summarised as its class and public attributes (memory_snapshot.py's
// OBJECT_KEY) reads "Card {rank: 7, face_up: false}"; mappings and lists read as JSON, each
// item on its own line when the whole does not fit on one.
const OBJECT_KEY = "__object__";
const LINE = 100;

function pretty(value, indent = "") {
  if (value === null || typeof value !== "object") {
    return typeof value === "string" ? JSON.stringify(readable(value)) : String(readable(value));
  }
  const isObject = !Array.isArray(value) && typeof value[OBJECT_KEY] === "string";
  const entries = Array.isArray(value) ? value.map((v) => [null, v]) :
    Object.entries(value).filter(([k]) => !(isObject && k === OBJECT_KEY));
  const inner = indent + "  ";
  const parts = entries.map(([k, v]) => {
    const shown = pretty(v, inner);
    return k === null ? shown : isObject ? `${k}: ${shown}` : `${JSON.stringify(k)}: ${shown}`;
  });
  const [open, close] = Array.isArray(value) ? ["[", "]"] : ["{", "}"];
  const head = isObject ? `${value[OBJECT_KEY]} ` : "";
  const flat = `${head}${open}${parts.join(", ")}${close}`;
  if (flat.length + indent.length <= LINE && !flat.includes("\n")) return flat;
  return `${head}${open}\n${parts.map((part) => inner + part).join(",\n")}\n${indent}${close}`;
}

function valueText(value) {
  if (value === null || typeof value !== "object") return String(readable(value));
  return pretty(value);
}

function valueSummary(value, full) {
  if (Array.isArray(value)) return `[${value.length} item${value.length === 1 ? "" : "s"}] ${full.replace(/\s+/g, " ").slice(0, 60)}…`;
  if (value && typeof value === "object") {
    const keys = Object.keys(value).filter((k) => k !== OBJECT_KEY);
    const n = keys.length;
    const what = typeof value[OBJECT_KEY] === "string" ? `${value[OBJECT_KEY]} {${n} attribute${n === 1 ? "" : "s"}` :
      `{${n} key${n === 1 ? "" : "s"}`;
    return `${what}: ${keys.slice(0, 4).join(", ")}${n > 4 ? ", …" : ""}}`;
  }
  return `${full.slice(0, LONG_VALUE - 20)}…`;
}

function memoryCell(value) {
  const td = document.createElement("td");
  const full = valueText(value);
  const cut = typeof value === "string" ? ROBOT_CUT.exec(value) : null;
  if (full.length <= LONG_VALUE && !full.includes("\n")) {
    td.textContent = full;
  } else {
    // long: a one-line summary that opens to the whole value
    const details = document.createElement("details");
    details.className = "long-value";
    const summary = document.createElement("summary");
    summary.textContent = valueSummary(value, full);
    const pre = document.createElement("div");
    pre.className = "full-value";
    pre.textContent = full;
    details.append(summary, pre);
    td.append(details);
  }
  if (cut) {
    const note = document.createElement("div");
    note.className = "muted cut-note";
    note.textContent = `(the robot sends the first ${value.length - cut[0].length} of ${cut[1]} characters)`;
    td.append(note);
  }
  if (typeof value === "number" && !Number.isInteger(value)) td.title = String(value);
  return td;
}

function onMemory(memory) {
  if (!memory) {   // none (yet): a replay shown before the first snapshot
    text($("memory-source"), "no snapshot yet");
    $("memory").querySelector("tbody").replaceChildren();
    return;
  }
  text($("memory-source"), `${memory.memory} on ${memory.server} (#${memory.seq})${memory.truncated ? ", cut to size" : ""}`);
  const body = $("memory").querySelector("tbody");
  const open = new Set(Array.from(body.querySelectorAll("details[open]"), (d) => d.closest("tr").dataset.key));
  body.replaceChildren();
  for (const [key, value] of Object.entries(memory.values)) {
    const tr = document.createElement("tr");
    tr.dataset.key = key;
    const k = document.createElement("td");
    k.textContent = key;
    const v = memoryCell(value);
    const details = v.querySelector("details");
    if (details && open.has(key)) details.open = true;
    tr.append(k, v);
    body.append(tr);
  }
}

function showDialogueWarning(warning) {
  const el = $("dialogue-warning");
  el.hidden = !warning;
  el.textContent = warning || "";
}

let teachingShown = 0;   // the latest update wins over a slower fetch made before it
async function showTeaching(active) {
  const section = $("teaching");
  const mine = ++teachingShown;
  refreshGraphNames();   // a graph taught and saved joins the list at once
  if (!active) { section.hidden = true; document.body.dataset.teaching = ""; return; }
  const info = await (await fetch("/api/teaching")).json();
  if (mine !== teachingShown) return;
  if (!info.active) { section.hidden = true; return; }
  section.hidden = false;
  text($("teaching-name"), info.name);
  text($("teaching-note"), `${info.taught_nodes} node(s) so far` +
       (info.open_blocks ? `, ${info.open_blocks} block(s) still open (closed in the drawing)` : ""));
  fillPanel($("teaching-graph"), {...info, nested: []});
  document.body.dataset.teaching = `${info.name}:${info.taught_nodes}`;
}

const handlers = {
  hello(m) {
    text($("target"), `executor ${m.executor_ns || "/"} · dialogue ${m.manager_ns || "/"}`);
    $("transcript").replaceChildren();
    if (m.replay) showReplay(m);
    resetMarks();
    onStatus(m.status, m.history);
    for (const line of m.transcript) addLine(line);
    for (const e of m.events) onEvent(e);
    conditions = {...(m.conditions || {}), ...conditions};
    applyConditions();
    onMemory(m.memory);
    showTeaching(m.teaching);
    showDialogueWarning(m.dialogue_warning);
    showBanner(m.banner);
  },
  batch(m) { for (const u of m.updates) dispatch(u); },
  status(m) { onStatus(m.status, m.history); },
  event(m) { onEvent(m.event); },
  answer(m) {
    const a = m.answer;
    notice({service: "run", success: a.accepted,
            message: a.accepted ? `'${a.graph}' accepted` : `'${a.graph}' refused: ${a.reason}`});
  },
  dialogue(m) { addLine(m.line); },
  memory(m) { onMemory(m.memory); },
  teaching(m) { showTeaching(m.active); },
  dialogue_warning(m) { showDialogueWarning(m.warning); },
  banner(m) { showBanner(m.banner); },
  notice(m) { notice(m.notice); },
  skipped(m) { document.body.dataset.skipped = String(Number(document.body.dataset.skipped || 0) + m.count); },
  camera(m) { showCamera(m.jpeg); },
};

function showCamera(jpeg, none) {
  const img = $("camera");
  if (jpeg) { img.src = `data:image/jpeg;base64,${jpeg}`; } else { img.removeAttribute("src"); }
  img.hidden = !jpeg;
  $("camera-none").hidden = Boolean(jpeg);
  if (none) $("camera-none").textContent = none;
}

// --- replay: a recording played like a video -----------------------------------------------
// The server holds the recording and answers each seek with the view at that time; the page
// keeps the clock. Playing asks for the next moment only once the last answer came, so a slow
// machine plays slower rather than queueing seeks.
let replay = null;             // {start, end, t, steps, graph, graphs_from, images}
const player = {playing: false, since: 0, from: 0, pending: false, timer: null};

function showReplay(m) {
  const r = m.replay;
  replay = r;
  player.pending = false;
  $("replay").hidden = false;
  const pill = $("connection");
  pill.textContent = "replay"; pill.className = "pill replay";
  for (const id of ["run-button", "halt-button", "halt-subtask-button"]) $(id).disabled = true;
  $("say-text").disabled = true;
  const span = r.end - r.start;
  const at = r.t - r.start;
  const slider = $("time-slider");
  if (!slider.matches(":active")) slider.value = String(span > 0 ? Math.round(1000 * at / span) : 0);
  text($("replay-time"), `${at.toFixed(2)} s of ${span.toFixed(2)} s`);
  document.body.dataset.replayT = String(at);
  if (r.graph && !(m.status && m.status.state !== "idle" && m.status.graph)) showTopGraph(r.graph);
  showCamera(m.camera, r.images ? "no camera image yet at this time" :
    "no camera image (the recording holds none)");
  if (player.playing && r.t >= r.end) pause();
}

function replayAt() { return replay ? replay.t - replay.start : 0; }

function seekTo(seconds) {
  if (!replay) return;
  const span = replay.end - replay.start;
  player.pending = true;
  send({op: "seek", t: replay.start + Math.min(Math.max(seconds, 0), span)});
}

function play() {
  if (!replay) return;
  if (replay.t >= replay.end) seekTo(0);   // at the end: play from the start
  player.playing = true;
  player.since = performance.now();
  player.from = replay.t >= replay.end ? 0 : replayAt();
  $("replay-play").textContent = "‖ Pause"; $("replay-play").title = "Pause";
  document.body.dataset.playing = "true";
  clearInterval(player.timer);
  player.timer = setInterval(() => {
    if (player.pending) return;
    const speed = Number($("replay-speed").value) || 1;
    seekTo(player.from + (performance.now() - player.since) / 1000 * speed);
  }, 100);
}

function pause() {
  player.playing = false;
  clearInterval(player.timer);
  $("replay-play").textContent = "▶ Play"; $("replay-play").title = "Play";
  document.body.dataset.playing = "false";
}

function restartClock() {   // the speed changed, or the user moved: play on from here
  player.since = performance.now();
  player.from = replayAt();
}

function step(direction) {
  if (!replay) return;
  pause();
  const now = replayAt();
  const eps = 1e-6;
  const steps = replay.steps;
  const next = direction > 0 ? steps.find((s) => s > now + eps) :
    [...steps].reverse().find((s) => s < now - eps);
  seekTo(next === undefined ? (direction > 0 ? replay.end - replay.start : 0) : next);
}

function dispatch(message) {
  const handler = handlers[message.type];
  if (!handler) {
    showBanner({level: "warning", text: `the server sent a message this page does not know: ${String(message.type)}`});
    return;
  }
  handler(message);
}

function connect() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  socket = new WebSocket(`${scheme}://${location.host}/ws`);
  const pill = $("connection");
  socket.onopen = () => {
    if (replay) return;   // a recording: its hello already said "replay"
    pill.textContent = "live"; pill.className = "pill up";
  };
  socket.onmessage = (msg) => {
    let data;
    try { data = JSON.parse(msg.data); } catch (err) {
      showBanner({level: "warning", text: "a malformed message from the inspector server was ignored"});
      return;
    }
    dispatch(data);
  };
  socket.onclose = () => {
    pill.textContent = "disconnected"; pill.className = "pill down";
    showBanner({level: "error", text: "lost the connection to the inspector server; retrying…"});
    setTimeout(connect, 1000);
  };
}

function send(command) {
  if (!socket || socket.readyState !== WebSocket.OPEN) {
    notice({service: command.op, success: false, message: "not connected"});
    return;
  }
  socket.send(JSON.stringify(command));
}

let graphNamesLoaded = false;
async function loadGraphNames() {
  const response = await fetch("/api/graphs");
  const data = await response.json();
  const select = $("graph-select");
  const chosen = select.value;
  select.replaceChildren();
  for (const name of data.graphs) {
    const option = document.createElement("option");
    option.value = name;
    option.textContent = name;
    select.append(option);
  }
  if (data.graphs.includes(chosen)) select.value = chosen;
  graphNamesLoaded = true;
  document.body.dataset.graphCount = String(data.graphs.length);
}

let refreshTimer = null;
function refreshGraphNames() {
  // now and once more a little later: the file may be written just after the message
  const load = () => loadGraphNames().catch((err) => showBanner({level: "warning", text: `cannot list graphs: ${err}`}));
  load();
  clearTimeout(refreshTimer);
  refreshTimer = setTimeout(load, 1500);
}

window.addEventListener("DOMContentLoaded", () => {
  $("run-button").addEventListener("click", () => send({op: "run", graph: $("graph-select").value}));
  $("halt-button").addEventListener("click", () => send({op: "halt"}));
  $("halt-subtask-button").addEventListener("click", () => send({op: "halt_subtask"}));
  $("time-slider").addEventListener("input", () => {
    if (!replay) return;
    seekTo((replay.end - replay.start) * Number($("time-slider").value) / 1000);
    if (player.playing) { player.since = performance.now(); player.from = (replay.end - replay.start) * Number($("time-slider").value) / 1000; }
  });
  $("replay-play").addEventListener("click", () => (player.playing ? pause() : play()));
  $("replay-step").addEventListener("click", () => step(1));
  $("replay-back").addEventListener("click", () => step(-1));
  $("replay-speed").addEventListener("change", () => { if (player.playing) restartClock(); });
  $("say-form").addEventListener("submit", (e) => {
    e.preventDefault();
    const input = $("say-text");
    if (!input.value.trim()) return;
    send({op: "say", text: input.value});
    input.value = "";
  });
  loadGraphNames().catch((err) => showBanner({level: "warning", text: `cannot list graphs: ${err}`}));
  connect();
});
