// The tree panel of the hrc monitor: the tree drawn top-down as Groot2 draws it, and the node picked.
//
// Built on window.hrcMonitor (monitor.js). Each node is a box in #graph: its type in bold, its name,
// its ports one a line; the header is coloured by the node's category as BehaviorTree.CPP tells
// them (item.category from orchestrator/export.py's to_json: control, decorator, action,
// condition, subtree) and the border by its status. Boxes carry class "node", data-path,
// data-status, data-category, data-seen (the statuses its events have gone to, in order) and a
// child .status with the status as a word. Edges are SVG paths under the boxes. The layout is a
// tidy tree: children left to right in order, each parent centred over its children, subtrees
// packed as close as their outlines allow; it is computed again only when nodes are added or a
// box is collapsed or expanded; a redraw ("draw" hook) only sets statuses.
//
// A box with children has a toggle (collapsed: how many nodes it hides, and a badge when one of
// them runs). #tree-search highlights the boxes whose type, name or path holds the text (opening
// what hides them); Enter goes to the next. A click on a box shows it in #node-details: its ports
// and their values at the moment shown, its last status changes, the ticks and simulated time it
// ran (counted from its status changes), and in a live run a button for a breakpoint on it. Text
// from the run is only ever set as textContent.
"use strict";
(() => {
  const mon = window.hrcMonitor;
  const { state, make, short, num } = mon;
  const $ = (id) => document.getElementById(id);
  const SVG = "http://www.w3.org/2000/svg";
  const STATUS_TEXT = { INVALID: "idle", RUNNING: "running", SUCCESS: "success", FAILURE: "failure", HALTED: "halted" };
  const KIND_CATEGORY = { leaf: "action", composite: "control", decorator: "decorator", subtree: "subtree" };
  const GAP_X = 16, GAP_Y = 46, MARGIN = 28; // px between siblings, between rows, around the drawing
  const PORTS_SHOWN = 4; // port lines on a box (all of them in its tooltip and the details)
  const CHANGES_SHOWN = 15; // status changes listed in the details
  const BIG = 120; // a tree of more nodes opens with its subtree instances below the root collapsed
  const ZOOM_MIN = 0.15, ZOOM_MAX = 2.5;

  const view = {
    boxes: new Map(), // path -> {el, edge, status, seen: [], seenCount, depth}
    collapsed: new Set(), placed: new Map(), size: { w: 0, h: 0 },
    dirty: true, zoom: 1, centred: false, p: 0, inside: new Set(),
    query: "", matches: [], matchAt: -1,
    selected: null, details: null, breakpoints: new Set(), pausedAt: null, typeCategory: new Map(),
  };

  // -- the panel's elements: #graph in a frame with the zoom buttons -------------------------------
  const graph = $("graph");
  const frame = make("div", "graph-frame");
  graph.before(frame);
  const tools = make("div", "graph-tools");
  tools.setAttribute("role", "group");
  tools.setAttribute("aria-label", "zoom");
  const tool = (id, text, title, fn) => {
    const button = make("button", null, text);
    button.type = "button"; button.id = id; button.title = title;
    button.addEventListener("click", fn);
    tools.append(button);
    return button;
  };
  tool("zoom-out", "−", "zoom out", () => zoomBy(1 / 1.25));
  const zoomLevel = tool("zoom-reset", "100%", "zoom to 100%", () => setZoom(1));
  tool("zoom-in", "+", "zoom in", () => zoomBy(1.25));
  tool("zoom-fit", "fit", "fit the tree in the view", fit);
  tool("expand-all", "expand all", "open every collapsed node", () => { view.collapsed.clear(); relayoutSoon(); });
  frame.append(graph, tools);
  const sizer = make("div", "graph-sizer");
  const canvas = make("div", "graph-canvas");
  const edges = document.createElementNS(SVG, "svg");
  edges.classList.add("graph-edges");
  edges.setAttribute("aria-hidden", "true");
  canvas.append(edges);
  sizer.append(canvas);
  graph.append(sizer);

  // -- the boxes ------------------------------------------------------------------------------------
  // a node built at run time has only its type: its category is that of the file's nodes of that type
  const categoryOf = (item) => item.category || KIND_CATEGORY[item.kind] || view.typeCategory.get(item.type) || "unknown";
  function learnCategories() {
    view.typeCategory = new Map();
    for (const node of state.nodes.values()) if (node.item.category) view.typeCategory.set(node.item.type, node.item.category);
  }
  function line(cls, text, title) {
    const e = make("div", cls, text);
    e.title = title || text;
    return e;
  }
  function portLine(name, value) {
    const e = make("div", "port");
    e.append(make("span", "port-name", name), make("span", "port-value", value));
    e.title = `${name} = ${value}`;
    return e;
  }
  function nameOf(node) { // a node known from its events only is named by its path's last label
    if (node.item.name || node.item.kind) return node.item.name;
    const label = node.path.slice(node.path.lastIndexOf("/") + 1).replace(/#\d+$/, "");
    return label !== node.item.type ? label : null;
  }
  function boxHead(item, category) {
    const dot = make("span", "dot");
    dot.dataset.status = "INVALID";
    const type = make("b", "type", item.type);
    type.title = item.type + (category === "subtree" ? " (a subtree)" : "");
    const head = make("div", "head");
    head.append(dot, type, make("span", "status", STATUS_TEXT.INVALID));
    return head;
  }
  function boxPorts(item) { // the first few, one a line; the others in the tooltip of a last line
    const ports = Object.entries(item.ports || {}).map(([port, value]) => [port, String(value)]);
    const lines = ports.slice(0, PORTS_SHOWN).map(([port, value]) => portLine(port, value));
    if (ports.length > PORTS_SHOWN) {
      const rest = ports.slice(PORTS_SHOWN).map(([port, value]) => `${port} = ${value}`).join("\n");
      lines.push(line("port more", `+${ports.length - PORTS_SHOWN} more ports`, rest));
    }
    return lines;
  }
  function makeBox(node) {
    const item = node.item;
    const category = categoryOf(item);
    const el = make("div", `node cat-${category}` + (node.runtime ? " runtime" : ""));
    Object.assign(el.dataset, { path: node.path, status: "INVALID", category, seen: "" });
    el.tabIndex = 0;
    el.title = [node.path, item.doc, node.runtime ? "(built while the run went, not in the file)" : ""].filter(Boolean).join("\n");
    el.append(boxHead(item, category));
    const name = nameOf(node);
    if (name) el.append(line("name", name));
    el.append(...boxPorts(item));
    const mark = make("span", "marker break-marker", "●");
    mark.title = "a breakpoint: the run pauses when this node starts";
    el.append(mark, make("span", "marker paused-marker", "paused here"), make("span", "marker inside-marker", "running inside"));
    canvas.append(el);
    return { el, edge: null, status: "INVALID", seen: [], seenCount: 0, toggle: null, note: null };
  }
  function setToggle(box, node, hidden) {
    if (!kidsOf(node.path).length) return;
    if (!box.toggle) {
      box.note = make("div", "hidden-count");
      box.toggle = make("button", "toggle");
      box.toggle.type = "button";
      box.el.append(box.note, box.toggle);
      box.el.classList.add("parent");
    }
    const collapsed = view.collapsed.has(node.path);
    box.el.classList.toggle("collapsed", collapsed);
    box.toggle.textContent = collapsed ? "+" : "−";
    box.toggle.title = collapsed ? `show the ${hidden} nodes below` : "collapse: hide the nodes below";
    box.toggle.setAttribute("aria-label", collapsed ? "expand" : "collapse");
    box.note.textContent = collapsed ? `${hidden} node${hidden === 1 ? "" : "s"} hidden` : "";
    box.note.hidden = !collapsed;
  }

  // -- the layout: a tidy tree --------------------------------------------------------------------
  // The tree as drawn: a node's parent is its nearest ancestor by path that the page holds (a node
  // built at run time, or read from a log without its tree file, can come before its parent: it goes
  // under it once that comes).
  function structure() {
    view.up = new Map();
    view.kids = new Map();
    for (const node of state.nodes.values()) {
      let parent = null;
      for (let p = node.path; !parent && p.lastIndexOf("/") > 0;) {
        p = p.slice(0, p.lastIndexOf("/"));
        if (state.nodes.has(p)) parent = p;
      }
      view.up.set(node.path, parent || (state.nodes.has(node.parent) ? node.parent : null));
    }
    for (const node of state.nodes.values()) { // the file's nodes come in its order, depth first
      const parent = view.up.get(node.path);
      if (!parent) continue;
      if (!view.kids.has(parent)) view.kids.set(parent, []);
      view.kids.get(parent).push(node.path);
    }
  }
  const parentOf = (path) => (view.up && view.up.get(path)) || null;
  const kidsOf = (path) => (view.kids && view.kids.get(path)) || [];
  const roots = () => [...state.nodes.values()].filter((n) => !parentOf(n.path));
  const shownChildren = (node) => (view.collapsed.has(node.path) ? [] : kidsOf(node.path));
  function descendants(node) {
    let n = 0;
    for (const c of kidsOf(node.path)) n += 1 + descendants(state.nodes.get(c));
    return n;
  }
  function syncBoxes() {
    for (const [path, box] of view.boxes) {
      if (!state.nodes.has(path)) { box.el.remove(); view.boxes.delete(path); }
    }
    for (const node of state.nodes.values()) if (!view.boxes.has(node.path)) view.boxes.set(node.path, makeBox(node));
  }
  function visible() { // the nodes shown, depth first, with their depths (writes: hides the others)
    const shown = [];
    const walk = (node, depth) => {
      shown.push(node);
      view.boxes.get(node.path).depth = depth;
      for (const c of shownChildren(node)) walk(state.nodes.get(c), depth + 1);
    };
    for (const root of roots()) walk(root, 0);
    const on = new Set(shown.map((n) => n.path));
    for (const [path, box] of view.boxes) box.el.hidden = !on.has(path);
    for (const node of shown) setToggle(view.boxes.get(node.path), node, view.collapsed.has(node.path) ? descendants(node) : 0);
    return shown;
  }
  // Outlines: per depth below a subtree's root, its leftmost and rightmost x (relative to the root).
  function pack(outlines) { // siblings side by side, each as close to the ones before as outlines allow
    const offsets = [];
    let left = [], right = [];
    for (const o of outlines) {
      let shift = 0;
      if (offsets.length) {
        shift = -Infinity;
        for (let d = 0; d < Math.min(right.length, o.left.length); d++) shift = Math.max(shift, right[d] - o.left[d] + GAP_X);
      }
      offsets.push(shift);
      for (let d = 0; d < o.left.length; d++) {
        if (d >= left.length) left.push(o.left[d] + shift);
        right[d] = o.right[d] + shift;
      }
    }
    const centre = offsets.length ? (offsets[0] + offsets[offsets.length - 1]) / 2 : 0;
    return { offsets: offsets.map((x) => x - centre), left: left.map((x) => x - centre), right: right.map((x) => x - centre) };
  }
  function outline(node, sizes, rel) {
    const w = sizes.get(node.path).w;
    const kids = shownChildren(node).map((c) => state.nodes.get(c));
    const packed = pack(kids.map((k) => outline(k, sizes, rel)));
    kids.forEach((k, i) => rel.set(k.path, packed.offsets[i]));
    return { left: [-w / 2, ...packed.left], right: [w / 2, ...packed.right] };
  }
  function layout(shown) { // path -> {x (centre), y (top), w, h}
    const sizes = new Map(shown.map((n) => { const el = view.boxes.get(n.path).el; return [n.path, { w: el.offsetWidth, h: el.offsetHeight }]; }));
    const rel = new Map();
    const top = roots();
    const packed = pack(top.map((r) => outline(r, sizes, rel)));
    top.forEach((r, i) => rel.set(r.path, packed.offsets[i]));
    const rows = [];
    for (const n of shown) { const d = view.boxes.get(n.path).depth; rows[d] = Math.max(rows[d] || 0, sizes.get(n.path).h); }
    const rowTop = [MARGIN];
    for (let d = 1; d < rows.length; d++) rowTop[d] = rowTop[d - 1] + rows[d - 1] + GAP_Y;
    const minX = Math.min(0, ...packed.left);
    const placed = new Map();
    const place = (node, x) => {
      const { w, h } = sizes.get(node.path);
      placed.set(node.path, { x, y: rowTop[view.boxes.get(node.path).depth], w, h });
      for (const c of shownChildren(node)) place(state.nodes.get(c), x + rel.get(c));
    };
    top.forEach((r) => place(r, MARGIN - minX + rel.get(r.path)));
    const width = Math.max(0, ...packed.right) - minX + 2 * MARGIN;
    const height = rows.length ? rowTop[rows.length - 1] + rows[rows.length - 1] + MARGIN : 0;
    return { placed, width, height };
  }
  function edgePath(from, to) {
    const x1 = from.x, y1 = from.y + from.h, x2 = to.x, y2 = to.y, mid = (y1 + y2) / 2;
    return `M${x1.toFixed(1)},${y1.toFixed(1)} C${x1.toFixed(1)},${mid.toFixed(1)} ${x2.toFixed(1)},${mid.toFixed(1)} ${x2.toFixed(1)},${y2.toFixed(1)}`;
  }
  function drawEdges(shown, placed) {
    edges.replaceChildren();
    for (const box of view.boxes.values()) box.edge = null;
    for (const node of shown) {
      const parent = parentOf(node.path);
      if (!parent || !placed.has(parent)) continue;
      const e = document.createElementNS(SVG, "path");
      e.setAttribute("d", edgePath(placed.get(parent), placed.get(node.path)));
      e.setAttribute("class", "edge" + (state.nodes.get(parent).item.kind === "subtree" ? " into-subtree" : ""));
      e.dataset.from = parent;
      e.dataset.to = node.path;
      const box = view.boxes.get(node.path);
      e.dataset.status = box.status;
      box.edge = e;
      edges.append(e);
    }
  }
  function relayout() {
    view.dirty = false;
    structure();
    syncBoxes();
    const shown = visible();
    const { placed, width, height } = layout(shown); // reads the sizes: one reflow
    for (const [path, at] of placed) {
      const el = view.boxes.get(path).el;
      el.style.left = `${(at.x - at.w / 2).toFixed(1)}px`;
      el.style.top = `${at.y.toFixed(1)}px`;
    }
    view.placed = placed;
    view.size = { w: width, h: height };
    edges.setAttribute("width", String(width));
    edges.setAttribute("height", String(height));
    drawEdges(shown, placed);
    applyZoom();
    if (!view.centred && shown.length) { view.centred = true; centreOn(shown[0].path, false); }
    markSearch();
    drawMarks();
  }
  function relayoutSoon() { view.dirty = true; relayout(); drawStatuses(view.p); }

  // -- statuses (each redraw) -----------------------------------------------------------------------
  function setStatus(box, status) {
    box.status = status;
    box.el.dataset.status = status;
    box.el.querySelector(".status").textContent = STATUS_TEXT[status] || status.toLowerCase();
    box.el.querySelector(".dot").dataset.status = status;
    if (box.edge) box.edge.dataset.status = status;
  }
  function noteSeen(node, box) { // the statuses the node's events went to, in the order first seen
    if (box.seenCount === node.changes.length) return;
    for (; box.seenCount < node.changes.length; box.seenCount++) {
      const to = state.events[node.changes[box.seenCount]].to;
      if (!box.seen.includes(to)) box.seen.push(to);
    }
    box.el.dataset.seen = box.seen.join(" ");
  }
  function drawInside(statuses) { // a collapsed box that hides a running node says so
    const inside = new Set();
    for (const [path, status] of statuses) {
      if (status !== "RUNNING" || !view.boxes.has(path) || !view.boxes.get(path).el.hidden) continue;
      let up = parentOf(path);
      while (up && view.boxes.has(up) && view.boxes.get(up).el.hidden) up = parentOf(up);
      if (up && view.boxes.has(up)) inside.add(up);
    }
    for (const path of view.inside) if (!inside.has(path) && view.boxes.has(path)) delete view.boxes.get(path).el.dataset.inside;
    for (const path of inside) view.boxes.get(path).el.dataset.inside = "RUNNING";
    view.inside = inside;
  }
  function drawStatuses(p) {
    const statuses = mon.statusesAt(p);
    for (const [path, box] of view.boxes) {
      const status = statuses.get(path) || "INVALID";
      if (status !== box.status) setStatus(box, status);
      noteSeen(state.nodes.get(path), box);
    }
    drawInside(statuses);
  }

  // -- zoom and scrolling -----------------------------------------------------------------------------
  function applyZoom() {
    const z = view.zoom;
    canvas.style.width = `${view.size.w}px`;
    canvas.style.height = `${view.size.h}px`;
    canvas.style.transform = `scale(${z})`;
    sizer.style.width = `${Math.ceil(view.size.w * z)}px`;
    sizer.style.height = `${Math.ceil(view.size.h * z)}px`;
    zoomLevel.textContent = `${Math.round(z * 100)}%`;
  }
  function setZoom(z, anchor) { // anchor: the point of the view that stays put ({x, y} in #graph)
    const old = view.zoom;
    const at = anchor || { x: graph.clientWidth / 2, y: graph.clientHeight / 2 };
    const cx = (graph.scrollLeft + at.x - sizer.offsetLeft) / old, cy = (graph.scrollTop + at.y - sizer.offsetTop) / old;
    view.zoom = Math.min(ZOOM_MAX, Math.max(ZOOM_MIN, z));
    applyZoom();
    graph.scrollLeft = cx * view.zoom + sizer.offsetLeft - at.x;
    graph.scrollTop = cy * view.zoom + sizer.offsetTop - at.y;
  }
  const zoomBy = (factor, anchor) => setZoom(view.zoom * factor, anchor);
  function fit() {
    if (!view.size.w) return;
    setZoom(Math.min(1.25, (graph.clientWidth - 4) / view.size.w, (graph.clientHeight - 4) / view.size.h));
    graph.scrollLeft = 0;
    graph.scrollTop = 0;
  }
  function centreOn(path, vertically) {
    const at = view.placed.get(path);
    if (!at) return;
    const z = view.zoom;
    graph.scrollLeft = sizer.offsetLeft + at.x * z - graph.clientWidth / 2;
    if (vertically) graph.scrollTop = sizer.offsetTop + (at.y + at.h / 2) * z - graph.clientHeight / 2;
  }
  graph.addEventListener("wheel", (e) => {
    if (!e.ctrlKey) return;
    e.preventDefault();
    const r = graph.getBoundingClientRect();
    zoomBy(e.deltaY < 0 ? 1.1 : 1 / 1.1, { x: e.clientX - r.left, y: e.clientY - r.top });
  }, { passive: false });
  let drag = null; // dragging the background scrolls
  graph.addEventListener("pointerdown", (e) => {
    const r = graph.getBoundingClientRect();
    const onScrollbar = e.clientX - r.left >= graph.clientWidth || e.clientY - r.top >= graph.clientHeight;
    if (e.button !== 0 || onScrollbar || e.target.closest(".node")) return;
    drag = { x: e.clientX, y: e.clientY, left: graph.scrollLeft, top: graph.scrollTop };
    graph.setPointerCapture(e.pointerId);
    graph.classList.add("dragging");
  });
  graph.addEventListener("pointermove", (e) => {
    if (!drag) return;
    graph.scrollLeft = drag.left - (e.clientX - drag.x);
    graph.scrollTop = drag.top - (e.clientY - drag.y);
  });
  const endDrag = () => { drag = null; graph.classList.remove("dragging"); };
  graph.addEventListener("pointerup", endDrag);
  graph.addEventListener("pointercancel", endDrag);

  // -- collapsing, picking --------------------------------------------------------------------------
  function toggle(path) {
    if (view.collapsed.has(path)) view.collapsed.delete(path);
    else view.collapsed.add(path);
    relayoutSoon();
  }
  graph.addEventListener("click", (e) => {
    const el = e.target.closest(".node");
    if (!el) return;
    if (e.target.closest(".toggle")) toggle(el.dataset.path);
    else select(el.dataset.path);
  });
  graph.addEventListener("keydown", (e) => {
    const el = e.target.closest(".node");
    if (el && !e.target.closest(".toggle") && (e.key === "Enter" || e.key === " ")) { e.preventDefault(); select(el.dataset.path); }
  });
  function collapseBig() { // a big tree opens with its subtree instances below the first levels closed
    if (state.nodes.size <= BIG) return;
    for (const node of state.nodes.values()) {
      let depth = 0;
      for (let up = parentOf(node.path); up; up = parentOf(up)) depth++;
      if (node.item.kind === "subtree" && depth >= 2 && kidsOf(node.path).length) view.collapsed.add(node.path);
    }
  }

  // -- search ---------------------------------------------------------------------------------------
  const search = $("tree-search");
  function matching(query) {
    const q = query.toLowerCase();
    const found = [];
    for (const node of state.nodes.values()) {
      const text = [node.item.type, nameOf(node) || "", node.path].join("\n").toLowerCase();
      if (text.includes(q)) found.push(node.path);
    }
    return found;
  }
  function openUpTo(path) { // expand every collapsed ancestor; true when one was
    let opened = false;
    for (let up = parentOf(path); up; up = parentOf(up)) {
      if (view.collapsed.delete(up)) opened = true;
    }
    return opened;
  }
  function runSearch() {
    view.query = search.value.trim();
    view.matches = view.query ? matching(view.query) : [];
    view.matchAt = -1;
    let opened = false;
    for (const path of view.matches) opened = openUpTo(path) || opened;
    if (opened) relayoutSoon();
    else markSearch();
  }
  function markSearch() {
    if (view.query) view.matches = matching(view.query);
    const on = new Set(view.matches);
    for (const [path, box] of view.boxes) {
      box.el.classList.toggle("match", on.has(path));
      box.el.classList.toggle("current-match", on.has(path) && view.matches[view.matchAt] === path);
    }
    $("tree-found").textContent = view.query ? `${view.matches.length} found` : "";
  }
  function nextMatch() {
    if (!view.matches.length) return;
    view.matchAt = (view.matchAt + 1) % view.matches.length;
    const path = view.matches[view.matchAt];
    if (openUpTo(path)) relayoutSoon();
    markSearch();
    centreOn(path, true);
  }
  search.addEventListener("input", runSearch);
  search.addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); nextMatch(); } });

  // -- breakpoints and the pause (the "monitor" hook) ----------------------------------------------
  function drawMarks() {
    for (const [path, box] of view.boxes) {
      box.el.classList.toggle("breakpoint", view.breakpoints.has(path));
      box.el.classList.toggle("paused-here", view.pausedAt === path);
      box.el.classList.toggle("selected", view.selected === path);
    }
    drawBreakButton();
  }
  mon.on("monitor", (msg) => {
    const debug = msg.debug || { paused: false, breakpoints: [] };
    view.breakpoints = new Set(debug.breakpoints || []);
    view.pausedAt = debug.paused && debug.at ? debug.at.path : null;
    if (view.pausedAt && view.boxes.has(view.pausedAt) && view.boxes.get(view.pausedAt).el.hidden) {
      if (openUpTo(view.pausedAt)) relayoutSoon();
    }
    drawMarks();
  });

  // -- the node picked: #node-details -------------------------------------------------------------
  const panel = $("node-details");
  function select(path) {
    view.selected = path;
    drawMarks();
    buildDetails(state.nodes.get(path));
    drawDetails(view.p);
  }
  function unselect() {
    view.selected = null;
    view.details = null;
    drawMarks();
    panel.replaceChildren();
    panel.hidden = true;
  }
  function section(title, extra) {
    const h = make("h3", null, title);
    if (extra) h.append(" ", extra);
    return h;
  }
  function buildDetails(node) {
    const item = node.item;
    const close = make("button", "close", "×");
    close.type = "button";
    close.title = "close";
    close.addEventListener("click", unselect);
    const head = make("h2");
    head.append(make("b", "type", item.type), make("span", "name", nameOf(node) || ""), make("span", `badge cat-${categoryOf(item)}`, categoryOf(item)), close);
    const where = make("p", "path", node.path);
    where.title = node.path;
    const parts = [head, where];
    if (item.doc) parts.push(make("p", "doc", item.doc));
    if (node.runtime) parts.push(make("p", "note", "built while the run went: not in the tree file"));
    const button = make("button", null, "");
    button.type = "button";
    button.id = "break-toggle";
    button.addEventListener("click", () => breakToggle(node.path));
    const breakNote = make("span", "note");
    const breakRow = make("p", "break-row");
    breakRow.append(button, " ", breakNote);
    breakRow.hidden = state.info.mode !== "live";
    const ports = make("table", "fixed");
    ports.id = "node-ports";
    ports.append(make("tbody"));
    const ticks = make("p", "ticks");
    ticks.id = "node-ticks";
    const count = make("small");
    const changes = make("ol", "changes log");
    parts.push(breakRow, section("Ports"), ports, section("Ticks and time"), ticks,
      make("p", "note", "Counted from its status changes: a parent that ticks it again while its status stays the same (a reactive one) adds no event, so those ticks are not counted."),
      section("Status changes", count), changes);
    panel.replaceChildren(...parts);
    panel.hidden = false;
    view.details = { path: node.path, button, breakNote, ports: ports.tBodies[0], ticks, count, changes };
    drawBreakButton();
  }
  function breakToggle(path) {
    const on = !view.breakpoints.has(path);
    const sent = mon.send({ type: "debug", do: "break", path, on });
    if (view.details) view.details.breakNote.textContent = sent ? "" : "not connected to the run";
  }
  function drawBreakButton() {
    const d = view.details;
    if (!d) return;
    const on = view.breakpoints.has(d.path);
    d.button.textContent = on ? "remove the breakpoint" : "● set a breakpoint";
    d.button.dataset.on = on ? "yes" : "no";
    d.button.disabled = state.finished;
    d.button.title = "the run pauses at the end of the tick in which this node starts";
    if (view.pausedAt === d.path) d.breakNote.textContent = "the run is paused here";
    else if (d.breakNote.textContent === "the run is paused here") d.breakNote.textContent = "";
  }

  // a port's key: the resolved one from to_json's item.keys, or the `{key}` it is written as
  const REF = /^\{([A-Za-z_][A-Za-z0-9_.]*)\}$/;
  function portRows(item) {
    const keys = item.keys || {};
    const rows = Object.entries(item.ports || {}).map(([name, text]) => {
      const ref = REF.exec(String(text));
      return { name, text: String(text), key: name in keys ? keys[name] : ref ? ref[1] : null };
    });
    for (const [name, key] of Object.entries(keys)) {
      if (!(name in (item.ports || {}))) rows.push({ name, text: "(default)", key });
    }
    return rows;
  }
  function valueOf(board, key) {
    if (!board) return { text: "no blackboard yet", missing: true };
    if (!Object.prototype.hasOwnProperty.call(board, key)) return { text: "not set", missing: true };
    return { text: short(board[key], 300), missing: false };
  }
  function portRow(row, board) {
    const tr = make("tr");
    tr.dataset.port = row.name;
    const value = make("td", "value");
    const from = make("td", "from");
    if (row.key === null) {
      value.textContent = row.text;
      from.textContent = "literal";
      tr.dataset.kind = "literal";
    } else if (typeof row.key === "string") {
      const v = valueOf(board, row.key);
      value.textContent = v.text;
      value.classList.toggle("missing", v.missing);
      from.textContent = `key ${row.key}`;
      tr.dataset.key = row.key;
      tr.dataset.kind = "key";
    } else { // a key mapping: each name's key and value
      const lines = Object.entries(row.key).map(([name, key]) => `${name}: ${valueOf(board, key).text}`);
      value.textContent = lines.join("\n") || "{}";
      from.textContent = Object.entries(row.key).map(([name, key]) => `${name} ← ${key}`).join("\n");
      tr.dataset.kind = "keys";
    }
    value.title = value.textContent;
    from.title = row.key === null ? "" : `written ${row.text}`;
    tr.append(make("td", "port", row.name), value, from);
    tr.firstChild.title = row.name;
    return tr;
  }
  function activity(node, p) { // ticks and simulated seconds spent running, from its status changes
    let ticks = 0, seconds = 0, runs = 0, open = null;
    for (const i of node.changes) {
      if (i >= p) break;
      const ev = state.events[i];
      if (open && (ev.from !== "RUNNING" || ev.episode !== open.episode)) open = null; // lost its end
      if (open && ev.to !== "RUNNING") {
        ticks += ev.tick - open.tick + 1; seconds += ev.t - open.t; runs++; open = null;
      } else if (!open && ev.from !== "RUNNING") {
        if (ev.to === "RUNNING") open = ev;
        else if (ev.to === "SUCCESS" || ev.to === "FAILURE") { ticks++; runs++; } // finished the tick it started
      }
    }
    if (open && p > 0) {
      const last = state.events[p - 1];
      ticks += last.tick - open.tick + 1; seconds += last.t - open.t; runs++;
    }
    return { ticks, seconds, runs, running: Boolean(open) };
  }
  function changeItem(ev) {
    const li = make("li");
    li.dataset.status = ev.to;
    li.append(make("span", "when", `t ${num(ev.t)} s · tick ${ev.tick} · episode ${ev.episode}`), " ",
      make("span", "from-to", `${ev.from} → ${ev.to}`));
    if (ev.reason) li.append(" ", make("span", "reason", ev.reason));
    if (ev.feedback) li.append(make("div", "feedback", short(ev.feedback, 200)));
    li.title = li.textContent;
    return li;
  }
  function drawDetails(p) {
    const d = view.details;
    if (!d) return;
    const node = state.nodes.get(d.path);
    if (!node) { unselect(); return; }
    const board = mon.blackboardAt(p);
    const rows = portRows(node.item);
    d.ports.replaceChildren(...rows.map((row) => portRow(row, board)));
    if (!rows.length) {
      const none = make("tr");
      none.append(make("td", "note", "no ports"));
      d.ports.append(none);
    }
    const a = activity(node, p);
    const last = p > 0 ? state.events[p - 1] : null;
    d.ticks.textContent = `${a.ticks} tick${a.ticks === 1 ? "" : "s"} running · ${num(a.seconds)} s of simulated time · ` +
      `${a.runs} run${a.runs === 1 ? "" : "s"}` + (a.running ? ` (running: counted up to the last event, tick ${last.tick})` : "");
    const n = node.changes.length ? countBefore(node.changes, p) : 0;
    d.count.textContent = n > CHANGES_SHOWN ? `the last ${CHANGES_SHOWN} of ${n}` : `${n}`;
    const items = [];
    for (let i = n - 1; i >= Math.max(0, n - CHANGES_SHOWN); i--) items.push(changeItem(state.events[node.changes[i]]));
    if (!n) items.push(make("li", "note", "no status change yet"));
    d.changes.replaceChildren(...items);
  }
  function countBefore(list, p) { // how many of the sorted indices are < p
    let lo = 0, hi = list.length;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (list[mid] < p) lo = mid + 1; else hi = mid; }
    return lo;
  }

  // -- the hooks --------------------------------------------------------------------------------------
  mon.on("hello", () => {
    for (const box of view.boxes.values()) box.el.remove();
    view.boxes.clear();
    view.inside = new Set();
    learnCategories();
    const first = !view.helloSeen;
    view.helloSeen = true;
    if (first) { structure(); collapseBig(); }
    view.dirty = true;
    if (view.selected && !state.nodes.has(view.selected)) unselect();
    else if (view.selected) buildDetails(state.nodes.get(view.selected));
  });
  mon.on("node", () => { view.dirty = true; });
  mon.on("draw", (p) => {
    view.p = p;
    if (view.dirty) relayout();
    drawStatuses(p);
    drawDetails(p);
  });
})();
