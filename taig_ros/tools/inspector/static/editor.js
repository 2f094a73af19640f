// The TAIG graph editor page (/editor). A graph is edited as the thesis's flat node list
// ({type, pid, args, negate} in order, plus a halt condition); the block kinds, their node
// forms and the primitives come from /api/editor/palette, so a block registered in the core
// needs no code here. Blocks stay balanced by construction: a block is added with its closing
// node, moved, duplicated and deleted as a whole (opening node to closing node), and its
// middle nodes (ELSE) are added inside it. Every change is one undo step. The server checks
// the graph with the core's validator and draws it as `taig render` does; saving sends the
// hash of the file as opened, so a file changed on disk meanwhile is not overwritten.
// Everything from the server is put on the page as text; the drawing's SVG is sanitised.
"use strict";

const $ = (id) => document.getElementById(id);
const SVG_NS = "http://www.w3.org/2000/svg";

const ed = {
  palette: null,       // the server's palette
  forms: new Map(),    // node type -> {form, block}
  prims: new Map(),    // pid -> primitive description
  graph: null,         // {name, nodes: [...], halt: {...} | null, description}
  file: null,          // {name, hash} of the file as opened (hash null: a new graph)
  selected: null,      // index of the selected row
  undo: [], redo: [],
  problems: [],        // the server's problems of the current graph
  checkSeq: 0,
  dirty: false,
};

function el(tag, props = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "class") node.className = v;
    else if (k === "dataset") Object.assign(node.dataset, v);
    else if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
    else if (k in node) node[k] = v;
    else node.setAttribute(k, v);
  }
  for (const c of children) if (c !== null && c !== undefined) node.append(c);
  return node;
}

function notice(text, bad = false) {
  const n = $("ed-notice");
  n.textContent = text;
  n.className = bad ? "bad" : "";
}

function banner(text) {
  const b = $("ed-banner");
  b.hidden = !text;
  b.textContent = text || "";
}

async function api(path, body) {
  const options = body === undefined ? {} : {
    method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)};
  const response = await fetch(path, options);
  let data;
  try { data = await response.json(); } catch (e) { data = {error: await response.text()}; }
  return {status: response.status, data};
}

// --- the registry: block kinds and their forms ------------------------------------------------
function formOf(type) { return ed.forms.get(type); }
function role(type) { return formOf(type).form.role; }
function opener(block) { return block.forms[0]; }
function closer(block) { return block.forms.find((f) => f.role === "close"); }

// --- values: what a typed argument means --------------------------------------------------------
// As in the YAML files: a number, true/false/null, a JSON list, map or "quoted string" is that
// value; anything else is text.
function parseValue(text) {
  const t = text.trim();
  if (/^(-?\d+(\.\d+)?([eE][-+]?\d+)?|true|false|null)$/.test(t) || /^[[{"]/.test(t)) {
    try { return {value: JSON.parse(t)}; } catch (e) {
      if (/^[[{"]/.test(t)) return {error: `not valid JSON: ${e.message}`};
    }
  }
  return {value: text};
}

function showValue(value) {
  return typeof value === "string" && parseValue(value).value === value ? value : JSON.stringify(value);
}

function arityText(p) {
  if (p.max_args === null) return `at least ${p.min_args}`;
  return p.min_args === p.max_args ? String(p.min_args) : `${p.min_args} to ${p.max_args}`;
}

// The client's own checks of one node (the server's validator has the last word).
function nodeProblems(node) {
  const {form} = formOf(node.type);
  const out = [];
  if (form.primitive) {
    const p = ed.prims.get(node.pid);
    if (!p) out.push(`unknown primitive '${node.pid}'`);
    else {
      if (p.kind !== form.primitive) out.push(`'${node.pid}' is an ${p.kind}, a ${form.name} needs a ${form.primitive}`);
      const n = node.args.length;
      if (n < p.min_args || (p.max_args !== null && n > p.max_args)) {
        out.push(`'${node.pid}' takes ${arityText(p)} argument(s), given ${n}`);
      }
      if (p.runs_graph && n === 1 && !ed.palette.graphs.includes(String(node.args[0]))) {
        out.push(`no graph '${node.args[0]}' in the graph directory`);
      }
    }
  }
  return out;
}

// --- the node list's structure -------------------------------------------------------------------
// depth of each row, and the span [start, end] of the block a row belongs to
function structure(nodes) {
  const depth = [], stack = [], match = new Map();
  nodes.forEach((n, i) => {
    const r = role(n.type);
    if (r === "close" || r === "middle") {
      const open = stack.length ? stack[stack.length - 1] : null;
      depth.push(Math.max(0, stack.length - 1));
      if (open !== null) {
        if (r === "close") { stack.pop(); match.set(open, i); match.set(i, open); }
        else match.set(i, open);
      }
    } else {
      depth.push(stack.length);
      if (r === "open") stack.push(i);
    }
  });
  return {depth, match};
}

function span(i) {
  const nodes = ed.graph.nodes;
  const {match} = structure(nodes);
  const r = role(nodes[i].type);
  if (r === "open") return [i, match.get(i) ?? i];
  if (r === "close") return [match.get(i) ?? i, i];
  return [i, i];  // a leaf, or a middle node (ELSE) on its own
}

// --- edits (each one undoable) -------------------------------------------------------------------
function snapshot() { return JSON.stringify({graph: ed.graph, selected: ed.selected}); }

function change(fn, what) {
  const before = snapshot();
  fn();
  ed.undo.push(before);
  if (ed.undo.length > 200) ed.undo.shift();
  ed.redo = [];
  ed.dirty = true;
  if (what) notice(what);
  refresh();
}

function restore(text) {
  const s = JSON.parse(text);
  ed.graph = s.graph;
  ed.selected = s.selected;
  ed.dirty = true;
  refresh();
}

function undo() {
  if (!ed.undo.length) { notice("nothing to undo"); return; }
  ed.redo.push(snapshot());
  restore(ed.undo.pop());
  notice("undone");
}

function redo() {
  if (!ed.redo.length) { notice("nothing to redo"); return; }
  ed.undo.push(snapshot());
  restore(ed.redo.pop());
  notice("redone");
}

function insertAt() { return ed.selected === null ? ed.graph.nodes.length : ed.selected + 1; }

function newNode(form, pid = null, args = []) {
  const node = {type: form.name, args: []};
  if (form.primitive) { node.pid = pid; node.args = args; }
  else if (form.carries_args) node.args = args;
  if (form.negatable) node.negate = false;
  return node;
}

function firstPrimitive(kind) {
  const p = ed.palette.library && ed.palette.library.primitives.find((q) => q.kind === kind && !q.runs_graph);
  return p ? p.pid : null;
}

function addBlock(block) {
  if (!ed.graph) { notice("open or create a graph first", true); return; }
  const open = opener(block);
  if (block.leaf && open.primitive === "action") {
    const pid = firstPrimitive("action");
    if (pid) addAction(pid);
    return;
  }
  const pid = open.primitive ? firstPrimitive(open.primitive) : null;
  change(() => {
    const at = insertAt();
    const nodes = [newNode(open, pid)];
    if (!block.leaf) nodes.push(newNode(closer(block)));
    ed.graph.nodes.splice(at, 0, ...nodes);
    ed.selected = at;
  }, `added ${open.name}`);
}

function addAction(pid, args) {
  if (!ed.graph) { notice("open or create a graph first", true); return; }
  const actionBlock = ed.palette.blocks.find((b) => b.leaf && opener(b).primitive === "action");
  change(() => {
    const at = insertAt();
    ed.graph.nodes.splice(at, 0, newNode(opener(actionBlock), pid, args || []));
    ed.selected = at;
  }, `added ${pid}`);
}

function useCondition(pid) {
  if (!ed.graph) { notice("open or create a graph first", true); return; }
  const i = ed.selected;
  const node = i === null ? null : ed.graph.nodes[i];
  let target = null;
  if (node) {
    const [start] = span(i);
    const head = ed.graph.nodes[start];
    if (formOf(head.type).form.primitive === "condition") target = start;
  }
  if (target === null && ed.graph.halt) {
    change(() => { ed.graph.halt.pid = pid; ed.graph.halt.args = []; }, `halt condition ${pid}`);
    return;
  }
  if (target === null) {
    notice("select an IF or WHILE row first (or tick the halt condition)", true);
    return;
  }
  change(() => { const n = ed.graph.nodes[target]; n.pid = pid; n.args = []; ed.selected = target; },
    `condition ${pid}`);
}

function addMiddle(i, form) {
  change(() => {
    const [, end] = span(i);
    ed.graph.nodes.splice(end, 0, newNode(form));
    ed.selected = end;
  }, `added ${form.name}`);
}

function removeRow(i) {
  if (i === null || !ed.graph) return;
  const [start, end] = span(i);
  change(() => {
    ed.graph.nodes.splice(start, end - start + 1);
    ed.selected = ed.graph.nodes.length ? Math.min(start, ed.graph.nodes.length - 1) : null;
  }, start === end ? "deleted a node" : `deleted a block of ${end - start + 1} nodes`);
}

function duplicateRow(i) {
  if (i === null || !ed.graph) return;
  const [start, end] = span(i);
  if (role(ed.graph.nodes[start].type) === "middle") { notice("a block has one ELSE; duplicate the whole block", true); return; }
  change(() => {
    const copy = JSON.parse(JSON.stringify(ed.graph.nodes.slice(start, end + 1)));
    ed.graph.nodes.splice(end + 1, 0, ...copy);
    ed.selected = end + 1;
  }, "duplicated");
}

// Move the block of row i so that it stands before row `target` (0..n, in today's indices).
function moveRow(i, target) {
  const [start, end] = span(i);
  if (role(ed.graph.nodes[start].type) === "middle") { notice("ELSE stays in its block: move the nodes around it", true); return false; }
  if (target >= start && target <= end + 1) return false;
  change(() => {
    const moved = ed.graph.nodes.splice(start, end - start + 1);
    const at = target > end ? target - moved.length : target;
    ed.graph.nodes.splice(at, 0, ...moved);
    ed.selected = at;
  }, "moved");
  return true;
}

// Alt+Up / Alt+Down: step the selected block over its neighbouring row (into or out of blocks)
function nudge(i, down) {
  const [start, end] = span(i);
  if (down) { if (end + 1 < ed.graph.nodes.length) moveRow(i, end + 2); }
  else if (start > 0) moveRow(i, start - 1);
}

function setField(i, fn, what) { change(() => fn(i === -1 ? ed.graph.halt : ed.graph.nodes[i]), what); }

// --- drawing the list ------------------------------------------------------------------------------
function refresh() {
  renderTitle();
  renderRows();
  renderNode();
  renderHalt();
  scheduleCheck();
  $("ed-undo").disabled = !ed.undo.length;
  $("ed-redo").disabled = !ed.redo.length;
  document.body.dataset.nodes = ed.graph ? String(ed.graph.nodes.length) : "";
  document.body.dataset.dirty = String(ed.dirty);
}

function renderTitle() {
  const t = $("ed-title");
  if (!ed.graph) { t.textContent = ""; return; }
  t.textContent = `${ed.file.name}${ed.file.hash === null ? " (new)" : ""}${ed.dirty ? " •" : ""}`;
}

function words(node) {
  const {form} = formOf(node.type);
  const parts = [form.name];
  if (node.negate) parts.push("NOT");
  if (form.primitive) parts.push(node.pid || "?");
  if (node.args && node.args.length) parts.push(node.args.map(showValue).join(", "));
  return parts.join(" ");
}

function renderRows() {
  const list = $("ed-rows");
  list.replaceChildren();
  $("ed-empty").hidden = !!ed.graph;
  if (!ed.graph) return;
  const {depth} = structure(ed.graph.nodes);
  ed.graph.nodes.forEach((node, i) => {
    const r = role(node.type);
    const row = el("li", {class: `ed-row role-${r}`, dataset: {index: String(i), type: node.type}},
      el("span", {class: "ed-handle", title: "drag to move (the whole block)", textContent: "⠿"}),
      el("span", {class: "ed-index", textContent: `#${i}`}),
      el("span", {class: "ed-words", textContent: words(node)}));
    row.style.paddingLeft = `${0.4 + depth[i] * 1.6}em`;
    if (i === ed.selected) row.classList.add("selected");
    row.addEventListener("click", () => { select(i); });
    row.querySelector(".ed-handle").addEventListener("pointerdown", (e) => startDrag(e, i));
    list.append(row);
  });
  markRows();
}

// the client's and the server's problems on the rows, without rebuilding them (a drag may be on)
function markRows() {
  if (!ed.graph) return;
  for (const row of $("ed-rows").querySelectorAll(".ed-row")) {
    const i = Number(row.dataset.index);
    const node = ed.graph.nodes[i];
    if (!node) continue;
    const why = nodeProblems(node).concat(ed.problems.filter((p) => p.node_index === i).map((p) => p.message));
    row.classList.toggle("bad", why.length > 0);
    row.title = why.join("\n");
  }
}

function select(i) {
  ed.selected = i;
  for (const row of $("ed-rows").children) row.classList.toggle("selected", Number(row.dataset.index) === i);
  renderNode();
  markDrawing();
}

// --- dragging a row ---------------------------------------------------------------------------------
let drag = null;

function dropTarget(y) {
  const rows = Array.from($("ed-rows").children);
  for (const row of rows) {
    const r = row.getBoundingClientRect();
    if (y < r.top + r.height / 2) return Number(row.dataset.index);
  }
  return rows.length;
}

function startDrag(e, i) {
  if (e.button !== 0) return;
  e.preventDefault();
  const [start, end] = span(i);
  drag = {i, start, end, target: null, line: el("li", {class: "ed-drop"})};
  for (const row of $("ed-rows").children) {
    const k = Number(row.dataset.index);
    row.classList.toggle("dragged", k >= start && k <= end);
  }
  document.body.classList.add("ed-dragging");
  e.target.setPointerCapture(e.pointerId);
  e.target.addEventListener("pointermove", onDrag);
  e.target.addEventListener("pointerup", endDrag, {once: true});
  e.target.addEventListener("pointercancel", cancelDrag, {once: true});
}

function onDrag(e) {
  if (!drag) return;
  const target = dropTarget(e.clientY);
  if (target === drag.target) return;
  drag.target = target;
  const rows = $("ed-rows");
  drag.line.remove();
  if (target >= drag.start && target <= drag.end + 1) return;
  const before = Array.from(rows.children).find((r) => Number(r.dataset.index) === target);
  rows.insertBefore(drag.line, before || null);
}

function endDrag(e) {
  e.target.removeEventListener("pointermove", onDrag);
  if (!drag) return;
  const {i, target} = drag;
  cancelDrag();
  if (target !== null && !moveRow(i, target)) renderRows();
}

function cancelDrag() {
  if (drag) drag.line.remove();
  drag = null;
  document.body.classList.remove("ed-dragging");
  for (const row of $("ed-rows").children) row.classList.remove("dragged");
}

// --- the selected node's fields ---------------------------------------------------------------------
function primitiveSelect(kind, value, onchange) {
  const sel = el("select", {class: "ed-pid", onchange: () => onchange(sel.value)});
  const prims = ed.palette.library ? ed.palette.library.primitives.filter((p) => p.kind === kind) : [];
  if (!prims.some((p) => p.pid === value)) sel.append(el("option", {value: value || "", textContent: `${value || "?"} (not in the library)`}));
  for (const p of prims) sel.append(el("option", {value: p.pid, textContent: `${p.pid} — ${p.name}`}));
  sel.value = value || "";
  return sel;
}

// One field per argument, named and checked after the primitive's description.
function argFields(index, node, prim) {
  const box = el("div", {class: "ed-args"});
  const names = prim ? prim.names : [];
  const count = Math.max(node.args.length, prim ? prim.min_args : 0);
  const max = prim ? prim.max_args : null;
  if (prim) {
    box.append(el("p", {class: "muted ed-hint", textContent:
      `${prim.description || prim.name} — takes ${arityText(prim)} argument(s)${names.length ? ": " + names.join(", ") : ""}`}));
  }
  for (let k = 0; k < count; k++) {
    const has = k < node.args.length;
    const input = el("input", {type: "text", class: "ed-arg", value: has ? showValue(node.args[k]) : "",
                               placeholder: names[k] || `argument ${k + 1}`, dataset: {arg: String(k)}});
    if (prim && prim.runs_graph) input.setAttribute("list", "ed-graph-names");
    const error = el("span", {class: "ed-arg-error"});
    const check = () => {
      const parsed = parseValue(input.value);
      let why = parsed.error || "";
      if (!why && input.value.trim() === "" && k < (prim ? prim.min_args : 0)) why = `give ${names[k] || "a value"}`;
      error.textContent = why;
      input.classList.toggle("bad", !!why);
      return parsed;
    };
    input.addEventListener("input", check);
    input.addEventListener("change", () => {
      const parsed = check();
      if (parsed.error) return;
      setField(index, (n) => {
        while (n.args.length < k) n.args.push("");
        n.args[k] = parsed.value;
      }, `argument ${names[k] || k + 1} set`);
    });
    const remove = el("button", {type: "button", class: "ed-arg-remove", textContent: "×", title: "remove this argument",
      onclick: () => setField(index, (n) => n.args.splice(k, 1), "argument removed")});
    box.append(el("label", {class: "ed-arg-row"}, el("span", {textContent: names[k] || `#${k + 1}`}), input, remove, error));
    check();
  }
  if (max === null || count < max) {
    box.append(el("button", {type: "button", class: "ed-arg-add", textContent: "+ argument",
      onclick: () => setField(index, (n) => n.args.push(""), "argument added")}));
  }
  return box;
}

function nodeFields(index, node) {
  const {form, block} = index === -1 ? {form: {primitive: "condition", negatable: true, carries_args: true, name: "halt"}, block: null} : formOf(node.type);
  const box = el("div", {class: "ed-fields"});
  if (form.primitive) {
    const prim = ed.prims.get(node.pid);
    box.append(el("label", {}, el("span", {textContent: form.primitive === "condition" ? "condition " : "action "}),
      primitiveSelect(form.primitive, node.pid, (pid) => setField(index, (n) => {
        n.pid = pid;
        const p = ed.prims.get(pid);
        n.args = n.args.slice(0, p && p.max_args !== null ? p.max_args : n.args.length);
      }, `primitive ${pid}`))));
    if (form.negatable) {
      const neg = el("input", {type: "checkbox", class: "ed-negate", checked: !!node.negate,
        onchange: () => setField(index, (n) => { n.negate = neg.checked; }, neg.checked ? "negated" : "not negated")});
      box.append(el("label", {}, neg, " NOT (negate the condition)"));
    }
    box.append(argFields(index, node, prim));
  } else if (form.carries_args) {
    box.append(argFields(index, node, null));
  }
  if (index >= 0) {
    const mine = nodeProblems(node);
    for (const m of mine) box.append(el("p", {class: "bad", textContent: m}));
    const tools = el("div", {class: "ed-tools"});
    if (form.role === "open") {
      const [, end] = span(index);
      for (const middle of block.forms.filter((f) => f.role === "middle")) {
        const present = ed.graph.nodes.slice(index, end).some((n, k) => n.type === middle.name && structure(ed.graph.nodes).match.get(index + k) === index);
        if (!present) tools.append(el("button", {type: "button", class: "ed-add-middle", textContent: `add ${middle.name}`, onclick: () => addMiddle(index, middle)}));
      }
    }
    tools.append(
      el("button", {type: "button", class: "ed-dup", textContent: "Duplicate", title: "Ctrl+D", onclick: () => duplicateRow(index)}),
      el("button", {type: "button", class: "ed-up", textContent: "Move up", title: "Alt+↑", onclick: () => nudge(index, false)}),
      el("button", {type: "button", class: "ed-down", textContent: "Move down", title: "Alt+↓", onclick: () => nudge(index, true)}),
      el("button", {type: "button", class: "ed-delete danger", textContent: "Delete", title: "Delete", onclick: () => removeRow(index)}));
    box.append(tools);
  }
  return box;
}

function renderNode() {
  const holder = $("ed-node-fields");
  holder.replaceChildren();
  if (!ed.graph || ed.selected === null || ed.selected >= ed.graph.nodes.length) {
    holder.append(el("p", {class: "muted", textContent: "Select a row."}));
    return;
  }
  const node = ed.graph.nodes[ed.selected];
  const {form, block} = formOf(node.type);
  let head = `#${ed.selected} ${form.name}`;
  if (form.role === "close" || form.role === "middle") {
    const [start] = span(ed.selected);
    head += ` — part of the ${block.kind} at #${start}; new nodes go after it`;
  }
  holder.append(el("h3", {textContent: head}));
  if (block.doc) holder.append(el("p", {class: "muted", textContent: block.doc}));
  holder.append(nodeFields(ed.selected, node));
}

function renderHalt() {
  const on = $("ed-halt-on");
  const holder = $("ed-halt-fields");
  holder.replaceChildren();
  on.disabled = !ed.graph;
  on.checked = !!(ed.graph && ed.graph.halt);
  if (ed.graph && ed.graph.halt) holder.append(nodeFields(-1, ed.graph.halt));
}

// --- palette ------------------------------------------------------------------------------------------
function renderPalette() {
  const p = ed.palette;
  const lib = p.library;
  $("ed-library").textContent = lib ? `library: ${lib.name}` : "library: none";
  banner(lib ? "" : `No library description: ${p.source || "none given"}. Graphs can be edited but not checked or saved.`);
  const blocks = $("ed-blocks");
  blocks.replaceChildren();
  for (const b of p.blocks) {
    if (b.leaf && opener(b).primitive === "action") continue;  // actions are listed below
    const label = b.forms.map((f) => f.name).join(" … ");
    blocks.append(el("button", {type: "button", class: "ed-block", dataset: {kind: b.kind}, textContent: b.kind,
      title: `${b.doc}\n(${label})`, onclick: () => addBlock(b)}));
  }
  const filter = $("ed-filter").value.trim().toLowerCase();
  for (const [kind, holder] of [["action", $("ed-actions")], ["condition", $("ed-conditions")]]) {
    holder.replaceChildren();
    for (const prim of lib ? lib.primitives : []) {
      if (prim.kind !== kind || prim.runs_graph) continue;
      const text = `${prim.pid} ${prim.name} ${prim.description}`.toLowerCase();
      if (filter && !text.includes(filter)) continue;
      const hint = prim.names.length ? `(${prim.names.join(", ")})` : (prim.max_args === 0 ? "()" : `(${arityText(prim)} args)`);
      const item = el("button", {type: "button", class: `ed-prim ed-${kind}`, dataset: {pid: prim.pid},
        title: prim.description, onclick: () => kind === "action" ? addAction(prim.pid) : useCondition(prim.pid)},
        el("span", {class: "ed-prim-pid", textContent: `${prim.pid} ${hint}`}),
        el("span", {class: "ed-prim-desc", textContent: prim.description || prim.name}));
      holder.append(item);
    }
  }
  const graphs = $("ed-graphs");
  graphs.replaceChildren();
  const runIg = lib ? lib.run_ig_name : "run_ig";
  const names = el("datalist", {id: "ed-graph-names"});
  for (const g of p.graphs) {
    graphs.append(el("button", {type: "button", class: "ed-graph", dataset: {graph: g}, textContent: g,
      title: `${runIg} ${g}: run this graph as a step`, onclick: () => addAction(runIg, [g])}));
    names.append(el("option", {value: g}));
  }
  graphs.append(names);
  const open = $("ed-open");
  const current = open.value;
  open.replaceChildren(el("option", {value: "", textContent: "(pick a graph)"}));
  for (const g of p.graphs) open.append(el("option", {value: g, textContent: g}));
  open.value = p.graphs.includes(current) ? current : "";
}

async function loadPalette() {
  const {status, data} = await api("/api/editor/palette");
  if (status !== 200) { banner(`cannot load the palette: ${data.error || status}`); return; }
  ed.palette = data;
  ed.forms = new Map();
  for (const block of data.blocks) for (const form of block.forms) ed.forms.set(form.name, {form, block});
  ed.prims = new Map((data.library ? data.library.primitives : []).map((q) => [q.pid, q]));
  renderPalette();
  document.body.dataset.palette = "ready";
}

// --- open, new, save --------------------------------------------------------------------------------
function fromFile(doc) {
  return {name: doc.name, description: doc.description || "", halt: doc.halt_condition || null,
          nodes: doc.nodes.map((n) => ({...n, args: n.args || []}))};
}

function toFile(graph) {
  const doc = {taig_graph: 1, name: graph.name,
               nodes: graph.nodes.map((n) => {
                 const {form} = formOf(n.type);
                 const out = {type: n.type};
                 if (form.primitive) out.pid = n.pid;
                 if (form.carries_args) out.args = n.args;
                 if (form.negatable) out.negate = !!n.negate;
                 return out;
               })};
  if (graph.description) doc.description = graph.description;
  if (graph.halt) doc.halt_condition = {pid: graph.halt.pid, args: graph.halt.args, negate: !!graph.halt.negate};
  return doc;
}

function leave() {
  return !ed.dirty || window.confirm("The open graph has unsaved changes. Drop them?");
}

async function openGraph(name) {
  if (!name || !leave()) return;
  const {status, data} = await api(`/api/editor/graph/${encodeURIComponent(name)}`);
  if (status !== 200) { notice(`cannot open ${name}: ${data.error}`, true); return; }
  ed.graph = fromFile(data.graph);
  ed.file = {name: data.name, hash: data.hash};
  ed.selected = null; ed.undo = []; ed.redo = []; ed.dirty = false; ed.problems = [];
  notice(`opened ${data.file}`);
  refresh();
}

function newGraph(name) {
  name = name.trim();
  if (!name) { notice("type a name for the new graph", true); return; }
  if (ed.palette.graphs.includes(name)) { notice(`a graph named '${name}' exists: open it instead`, true); return; }
  if (!leave()) return;
  ed.graph = {name, description: "", halt: null, nodes: []};
  ed.file = {name, hash: null};
  ed.selected = null; ed.undo = []; ed.redo = []; ed.dirty = true; ed.problems = [];
  $("ed-open").value = "";
  notice(`new graph '${name}': add blocks and actions from the palette`);
  refresh();
}

async function save() {
  if (!ed.graph) { notice("nothing to save", true); return; }
  notice("saving…");
  const {status, data} = await api("/api/editor/save", {name: ed.file.name, graph: toFile(ed.graph), hash: ed.file.hash});
  if (status === 200) {
    ed.file.hash = data.hash;
    ed.dirty = false;
    notice(`saved ${data.file} (${data.nodes} nodes)`);
    document.body.dataset.saved = data.file;
    await loadPalette();
    $("ed-open").value = ed.file.name;
    refresh();
    return;
  }
  if (data.problems) ed.problems = data.problems;
  notice(data.error || `not saved (${status})`, true);
  document.body.dataset.refused = String(status);
  markRows(); renderProblems();
}

// --- checking and drawing -------------------------------------------------------------------------
let checkTimer = null;

function scheduleCheck() {
  clearTimeout(checkTimer);
  if (!ed.graph) { ed.problems = []; renderProblems(); $("ed-drawing").replaceChildren(); return; }
  checkTimer = setTimeout(check, 150);
}

async function check() {
  const seq = ++ed.checkSeq;
  const {status, data} = await api("/api/editor/check", {graph: toFile(ed.graph)});
  if (seq !== ed.checkSeq) return;  // a newer edit is being checked
  if (status !== 200) {
    ed.problems = [{code: "format", message: data.error || String(status), node_index: null}];
    renderProblems(); markRows();
    return;
  }
  ed.problems = data.problems;
  renderProblems();
  markRows();
  drawing(data.drawing);
  document.body.dataset.checked = String(seq);
}

function renderProblems() {
  const list = $("ed-problems");
  list.replaceChildren();
  if (!ed.problems.length) { list.append(el("li", {class: "muted", textContent: ed.graph ? "none: the library accepts this graph" : "none"})); return; }
  for (const p of ed.problems) {
    const li = el("li", {class: "bad", textContent: p.message});
    if (p.node_index !== null && p.node_index !== undefined) li.addEventListener("click", () => select(p.node_index));
    list.append(li);
  }
}

// as the live view's app.js does: no scripts, handlers, links or inline styles from the SVG
function sanitizeSvg(source) {
  const doc = new DOMParser().parseFromString(source, "image/svg+xml");
  const svg = doc.documentElement;
  if (svg.nodeName !== "svg") return null;
  for (const bad of svg.querySelectorAll("script, foreignObject, iframe, a")) {
    if (bad.nodeName === "a") bad.replaceWith(...bad.childNodes); else bad.remove();
  }
  for (const node of svg.querySelectorAll("*")) {
    for (const attr of Array.from(node.attributes)) {
      const name = attr.name.toLowerCase();
      if (name.startsWith("on") || name === "href" || name === "xlink:href" || name === "style") node.removeAttribute(attr.name);
    }
  }
  return document.importNode(svg, true);
}

function drawing(info) {
  const holder = $("ed-drawing");
  holder.replaceChildren();
  if (!info || info.error) { holder.append(el("p", {class: "muted", textContent: info ? info.error : ""})); return; }
  if (info.svg) {
    const svg = sanitizeSvg(info.svg);
    if (svg) {
      for (const g of svg.querySelectorAll("g.node")) {
        const title = g.querySelector("title");
        const m = title && /^n(\d+)$/.exec(title.textContent);
        if (m) g.addEventListener("click", () => select(Number(m[1])));
      }
      holder.append(svg);
      markDrawing();
      return;
    }
  }
  holder.append(el("p", {class: "muted", textContent: info.problem || "no drawing"}));
  holder.append(el("pre", {textContent: info.dot || ""}));
}

function markDrawing() {
  for (const g of $("ed-drawing").querySelectorAll("g.node")) {
    const title = g.querySelector("title");
    g.classList.toggle("selected", !!title && title.textContent === `n${ed.selected}`);
  }
}

// --- keys ---------------------------------------------------------------------------------------------
function onKey(e) {
  const typing = e.target.matches("input, select, textarea");
  const ctrl = e.ctrlKey || e.metaKey;
  const key = e.key.toLowerCase();
  if (ctrl && key === "s") { e.preventDefault(); save(); return; }
  if (typing) return;
  if (ctrl && key === "z" && !e.shiftKey) { e.preventDefault(); undo(); return; }
  if (ctrl && (key === "y" || (key === "z" && e.shiftKey))) { e.preventDefault(); redo(); return; }
  if (!ed.graph) return;
  const n = ed.graph.nodes.length;
  if (ctrl && key === "d") { e.preventDefault(); duplicateRow(ed.selected); return; }
  if (e.key === "Delete" || e.key === "Backspace") { e.preventDefault(); removeRow(ed.selected); return; }
  if (e.key === "ArrowUp" || e.key === "ArrowDown") {
    e.preventDefault();
    const down = e.key === "ArrowDown";
    if (e.altKey) { if (ed.selected !== null) nudge(ed.selected, down); return; }
    if (!n) return;
    const next = ed.selected === null ? (down ? 0 : n - 1) : Math.max(0, Math.min(n - 1, ed.selected + (down ? 1 : -1)));
    select(next);
  }
  if (e.key === "Escape") select(null);
}

// --- start --------------------------------------------------------------------------------------------
function start() {
  $("ed-open").addEventListener("change", (e) => openGraph(e.target.value));
  $("ed-new-form").addEventListener("submit", (e) => { e.preventDefault(); newGraph($("ed-new-name").value); });
  $("ed-undo").addEventListener("click", undo);
  $("ed-redo").addEventListener("click", redo);
  $("ed-save").addEventListener("click", save);
  $("ed-filter").addEventListener("input", renderPalette);
  $("ed-halt-on").addEventListener("change", (e) => {
    if (!ed.graph) return;
    change(() => { ed.graph.halt = e.target.checked ? {pid: firstPrimitive("condition"), args: [], negate: false} : null; },
      e.target.checked ? "halt condition set" : "halt condition removed");
  });
  document.addEventListener("keydown", onKey);
  window.addEventListener("beforeunload", (e) => { if (ed.dirty) { e.preventDefault(); e.returnValue = ""; } });
  loadPalette().then(() => {
    const wanted = new URLSearchParams(location.search).get("graph");
    if (wanted) openGraph(wanted);
    refresh();
  });
}

start();
