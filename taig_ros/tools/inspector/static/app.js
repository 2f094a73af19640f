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
  el.textContent = `${n.service}: ${n.message}`;
  el.className = n.success ? "" : "bad";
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
  if (svg) { holder.append(svg); } else {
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
  highlight(lastHighlight.graph, lastHighlight.node);
}

function svgNode(graph, nodeIndex) {
  const panel = panels.get(graph);
  if (!panel) return null;
  const svg = panel.element.querySelector(":scope > div > svg");
  if (!svg) return null;
  for (const g of svg.querySelectorAll("g.node")) {
    const title = g.querySelector("title");
    if (title && title.textContent === `n${nodeIndex}`) return g;
  }
  return null;
}

let lastHighlight = {graph: null, node: null};
function highlight(graph, nodeIndex) {
  lastHighlight = {graph, node: nodeIndex};
  for (const g of document.querySelectorAll("#graphs g.node.current")) {
    g.classList.remove("current");
    g.classList.add("visited");
  }
  for (const d of document.querySelectorAll("#graphs details.active")) d.classList.remove("active");
  document.body.dataset.currentNode = graph === null ? "" : `${graph}#${nodeIndex}`;
  text($("current-node"), graph === null ? null : `${graph} #${nodeIndex}`);
  if (graph === null) return;
  const nested = document.querySelector(`#graphs details[data-graph="${CSS.escape(graph)}"]`);
  if (nested) {
    nested.classList.add("active");
    if (!nested.open) nested.open = true;   // loads it; the highlight follows on the next event
  }
  const g = svgNode(graph, nodeIndex);
  if (g) g.classList.add("current");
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
  if (!status) return;
  text($("status-state"), status.state);
  text($("status-graph"), status.graph || (status.last_graph ? `(last: ${status.last_graph})` : null));
  text($("status-robot"), status.robot);
  document.body.dataset.state = status.state;
  if (status.state !== "idle" && status.graph) showTopGraph(status.graph);
  if (history) renderHistory(history);
}

function renderHistory(history) {
  const body = $("history").querySelector("tbody");
  body.replaceChildren();
  for (const run of history) {
    const tr = document.createElement("tr");
    tr.dataset.runId = run.run_id;
    for (const [value, cls] of [[run.graph], [run.outcome, `outcome-${run.outcome}`], [run.steps],
      [run.duration], [run.error]]) {
      const td = document.createElement("td");
      text(td, value);
      if (cls) td.className = cls;
      tr.append(td);
    }
    body.append(tr);
  }
}

function resetMarks() {
  conditions = {};
  for (const label of document.querySelectorAll("#graphs text.cond-value")) label.remove();
  for (const g of document.querySelectorAll("#graphs g.node.visited, #graphs g.node.current")) {
    g.classList.remove("visited", "current");
  }
}

function onEvent(event) {
  if (event.kind === "graph_started" && event.depth === 0) {
    resetMarks();
    showTopGraph(event.graph);
  }
  if (event.kind === "node_started") highlight(event.graph, event.node_index);
  if (event.kind === "node_finished" && (event.node_type === "IF" || event.node_type === "WHILE")) {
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

function onMemory(memory) {
  if (!memory) return;
  text($("memory-source"), `${memory.memory} on ${memory.server} (#${memory.seq})${memory.truncated ? ", cut to size" : ""}`);
  const body = $("memory").querySelector("tbody");
  body.replaceChildren();
  for (const [key, value] of Object.entries(memory.values)) {
    const tr = document.createElement("tr");
    const k = document.createElement("td");
    const v = document.createElement("td");
    k.textContent = key;
    v.textContent = typeof value === "string" ? value : JSON.stringify(value, null, 1);
    tr.append(k, v);
    body.append(tr);
  }
}

let teachingShown = 0;   // the latest update wins over a slower fetch made before it
async function showTeaching(active) {
  const section = $("teaching");
  const mine = ++teachingShown;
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
    if (m.replay) showReplay(m.replay);
    resetMarks();
    onStatus(m.status, m.history);
    for (const line of m.transcript) addLine(line);
    for (const e of m.events) onEvent(e);
    conditions = {...(m.conditions || {}), ...conditions};
    applyConditions();
    onMemory(m.memory);
    showTeaching(m.teaching);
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
  banner(m) { showBanner(m.banner); },
  notice(m) { notice(m.notice); },
  skipped(m) { document.body.dataset.skipped = String(Number(document.body.dataset.skipped || 0) + m.count); },
  camera(m) {
    $("camera").src = `data:image/jpeg;base64,${m.jpeg}`;
    $("camera").hidden = false;
    $("camera-none").hidden = true;
  },
};

let replay = null;
function showReplay(r) {
  replay = r;
  $("replay").hidden = false;
  for (const id of ["run-button", "halt-button", "halt-subtask-button"]) $(id).disabled = true;
  $("say-text").disabled = true;
  const span = r.end - r.start;
  const slider = $("time-slider");
  slider.value = String(span > 0 ? Math.round(1000 * (r.t - r.start) / span) : 1000);
  text($("replay-time"), `${(r.t - r.start).toFixed(2)} s of ${span.toFixed(2)} s`);
  document.body.dataset.replayT = String(r.t - r.start);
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
  socket.onopen = () => { pill.textContent = "live"; pill.className = "pill up"; };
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

async function loadGraphNames() {
  const response = await fetch("/api/graphs");
  const data = await response.json();
  const select = $("graph-select");
  select.replaceChildren();
  for (const name of data.graphs) {
    const option = document.createElement("option");
    option.value = name;
    option.textContent = name;
    select.append(option);
  }
}

window.addEventListener("DOMContentLoaded", () => {
  $("run-button").addEventListener("click", () => send({op: "run", graph: $("graph-select").value}));
  $("halt-button").addEventListener("click", () => send({op: "halt"}));
  $("halt-subtask-button").addEventListener("click", () => send({op: "halt_subtask"}));
  $("time-slider").addEventListener("input", () => {
    if (!replay) return;
    const t = replay.start + (replay.end - replay.start) * Number($("time-slider").value) / 1000;
    send({op: "seek", t});
  });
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
