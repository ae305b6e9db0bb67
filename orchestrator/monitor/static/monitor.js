// The hrc monitor's page: reads the run from the websocket at ./ws and shows it.
//
// Messages (JSON text): "hello" (the tree, the mode, the cameras, the state the history starts
// from), "events" (a batch in order), "state" (the run ended, the server is closing); binary
// messages are the camera's JPEG frames. Every event is kept, so that the timeline can show the
// run at any event: node statuses are folded from the events (with a checkpoint every
// CHECKPOINT events), the blackboard is the latest snapshot before that event. Text from the
// run is only ever set as textContent, never parsed as HTML.
"use strict";
(() => {
  const CHECKPOINT = 1000;
  const SHOWN = 40; // decisions, rewards and skills listed
  const STATUS_TEXT = { INVALID: "idle", RUNNING: "running", SUCCESS: "success", FAILURE: "failure", HALTED: "halted" };
  const HEAD = new Set(["t", "tick", "episode", "event"]);
  const SKILL_FIELDS = new Set(["type", "path", "outcome", "reason", "message", "t_start", "duration_s"]);

  const $ = (id) => document.getElementById(id);
  const make = (tag, cls, text) => {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined && text !== null) e.textContent = String(text);
    return e;
  };
  const short = (value, limit = 160) => {
    const text = typeof value === "string" ? value : JSON.stringify(value);
    return text === undefined ? "" : text.length > limit ? text.slice(0, limit - 1) + "…" : text;
  };
  const num = (x, digits = 2) => (typeof x === "number" ? x.toFixed(digits) : "–");

  const state = {
    info: {}, events: [], from: 0, base: { statuses: {}, blackboard: null, episode: null },
    nodes: new Map(), checkpoints: [], tip: null, marks: null,
    position: 0, follow: true, playing: false, playT: 0, finished: false, closing: false,
    rendered: { decisions: -1, skills: -1, blackboard: -2 }, frameUrl: null, socket: null,
  };
  window.hrcMonitor = state; // for a look from the browser's console

  // -- folding events into node statuses --------------------------------------------------------
  const emptyFold = () => ({ statuses: new Map(Object.entries(state.base.statuses || {})) });
  const cloneFold = (fold) => ({ statuses: new Map(fold.statuses) });
  function fold(into, ev) {
    if (ev.event === "episode_start") into.statuses.clear();
    else if (ev.event === "status") into.statuses.set(ev.path, ev.to);
  }
  function foldAt(p) {
    if (p === state.events.length) return state.tip;
    const k = Math.floor(p / CHECKPOINT);
    const at = k === 0 ? emptyFold() : cloneFold(state.checkpoints[k - 1]);
    for (let i = k * CHECKPOINT; i < p; i++) fold(at, state.events[i]);
    return at;
  }
  const before = (list, p) => { // how many of the sorted indices in list are < p
    let lo = 0, hi = list.length;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (list[mid] < p) lo = mid + 1; else hi = mid; }
    return lo;
  };

  // -- the tree ----------------------------------------------------------------------------------
  function nodeRow(item, runtime) {
    const row = make("div", "node" + (runtime ? " runtime" : ""));
    row.dataset.path = item.path;
    row.dataset.kind = item.kind || "";
    row.dataset.status = "INVALID";
    row.dataset.seen = "";
    row.title = item.path + (item.doc ? "\n" + item.doc : "");
    row.append(make("span", "dot"), make("span", "type", item.type));
    if (item.name) row.append(make("span", "name", JSON.stringify(item.name)));
    const ports = Object.entries(item.ports || {}).map(([k, v]) => `${k}=${v}`).join(" ");
    if (ports) row.append(make("span", "ports", short(ports, 90)));
    row.append(make("span", "status", STATUS_TEXT.INVALID));
    return row;
  }
  function addNode(item, parentList, runtime) {
    const li = make("li");
    const row = nodeRow(item, runtime);
    li.append(row);
    const children = make("ul");
    li.append(children);
    parentList.append(li);
    state.nodes.set(item.path, { row, children, status: "INVALID", seen: [] });
    for (const child of item.children || []) addNode(child, children, runtime);
  }
  function ensureNode(path, type) {
    if (!path || state.nodes.has(path)) return;
    let parent = path.slice(0, path.lastIndexOf("/"));
    while (parent && !state.nodes.has(parent)) parent = parent.slice(0, parent.lastIndexOf("/"));
    const list = parent ? state.nodes.get(parent).children : $("tree");
    const label = path.slice(path.lastIndexOf("/") + 1);
    addNode({ path, type: type || label, name: null, ports: {}, children: [] }, list, Boolean(state.info.tree));
  }
  function buildTree() {
    const list = $("tree");
    list.replaceChildren();
    state.nodes.clear();
    const tree = state.info.tree;
    const note = $("tree-note");
    if (tree) {
      for (const root of tree.roots) addNode(root, list, false);
      note.hidden = true;
    } else {
      note.textContent = "No tree file: the tree is drawn from the node paths of the log, so nodes that never ran are missing (give --tree FILE).";
      note.hidden = false;
    }
  }

  // -- events arriving -------------------------------------------------------------------------
  function hello(msg) {
    state.info = msg;
    state.base = msg.base || state.base;
    state.from = msg.from || 0;
    state.events = [];
    state.checkpoints = [];
    state.marks = { decisions: [], skills: [], blackboard: [] };
    state.finished = Boolean(msg.finished);
    state.rendered = { decisions: -1, skills: -1, blackboard: -2 };
    buildTree();
    for (const path of Object.keys(state.base.statuses || {})) ensureNode(path);
    state.tip = emptyFold();
    document.title = `hrc monitor: ${msg.title || ""}`;
    $("title").textContent = msg.title || "hrc monitor";
    $("mode").textContent = msg.mode === "replay" ? `replay of ${msg.file}` : "live run";
    setupCamera();
    $("follow").parentElement.hidden = msg.mode === "replay"; // a replay opens at its end, to scrub back
    connection(msg.mode === "replay" ? "replay" : state.finished ? "ended" : "live");
    schedule();
  }
  function receive(msg) {
    const marks = state.marks;
    for (const ev of msg.events) {
      const index = state.events.length;
      state.events.push(ev);
      const kind = ev.event;
      if (kind === "status") {
        ensureNode(ev.path, ev.type);
        const node = state.nodes.get(ev.path);
        if (!node.seen.includes(ev.to)) { node.seen.push(ev.to); node.row.dataset.seen = node.seen.join(" "); }
      } else if (kind === "decision" || kind === "reward") marks.decisions.push(index);
      else if (kind === "skill") marks.skills.push(index);
      if (kind === "blackboard" || ev.blackboard) marks.blackboard.push(index);
      fold(state.tip, ev);
      if (state.events.length % CHECKPOINT === 0) state.checkpoints.push(cloneFold(state.tip));
    }
    if (state.follow) state.position = state.events.length;
    schedule();
  }

  // -- drawing -----------------------------------------------------------------------------------
  let pending = false;
  function schedule() { if (!pending) { pending = true; requestAnimationFrame(draw); } }
  function draw() {
    pending = false;
    const p = Math.min(state.position, state.events.length);
    const statuses = foldAt(p).statuses;
    for (const [path, node] of state.nodes) {
      const status = statuses.get(path) || "INVALID";
      if (status !== node.status) {
        node.status = status;
        node.row.dataset.status = status;
        node.row.querySelector(".status").textContent = STATUS_TEXT[status] || status;
        node.row.querySelector(".dot").dataset.status = status;
      }
    }
    const last = p > 0 ? state.events[p - 1] : null;
    $("where").textContent = last
      ? `episode ${last.episode} · t = ${num(last.t)} s · tick ${last.tick}` : "waiting for the first event";
    const slider = $("timeline");
    slider.max = String(state.events.length);
    slider.value = String(p);
    $("position").textContent = `event ${p} of ${state.events.length}` + (state.from ? ` (from ${state.from})` : "");
    drawBlackboard(p);
    drawList("decisions", p, drawDecision);
    drawSkills(p);
    if (state.playing) playStep();
  }
  function drawBlackboard(p) {
    const marks = state.marks.blackboard;
    const n = before(marks, p);
    if (n === state.rendered.blackboard) return;
    state.rendered.blackboard = n;
    const valuesOf = (i) => { const ev = state.events[marks[i]]; return ev.event === "blackboard" ? ev.values : ev.blackboard; };
    const values = n > 0 ? valuesOf(n - 1) : state.base.blackboard;
    const previous = n > 1 ? valuesOf(n - 2) : null;
    const body = $("blackboard").tBodies[0];
    body.replaceChildren();
    if (!values) { body.append(noteRow("no values yet", 2)); return; }
    for (const key of Object.keys(values).sort()) {
      const row = make("tr");
      if (previous && JSON.stringify(previous[key]) !== JSON.stringify(values[key])) row.className = "changed";
      row.append(make("td", null, key), make("td", null, short(values[key], 300)));
      body.append(row);
    }
    const ev = n > 0 ? state.events[marks[n - 1]] : null;
    $("blackboard-when").textContent = ev ? `at t = ${num(ev.t)} s (${ev.event === "blackboard" ? "snapshot" : ev.event})` : "";
  }
  function noteRow(text, span) {
    const row = make("tr");
    const cell = make("td", "note", text);
    cell.colSpan = span;
    row.append(cell);
    return row;
  }
  function drawList(id, p, drawOne) {
    const marks = state.marks[id];
    const n = before(marks, p);
    if (n === state.rendered[id]) return;
    state.rendered[id] = n;
    const list = $(id);
    list.replaceChildren();
    for (let i = n - 1; i >= Math.max(0, n - SHOWN); i--) list.append(drawOne(state.events[marks[i]]));
    if (n === 0) list.append(make("li", "note", "none yet"));
  }
  function drawDecision(ev) {
    const li = make("li");
    if (ev.event === "reward") {
      li.append(make("span", null, `t ${num(ev.t)} `), make("span", "reward", `reward ${short(ev.reward, 20)}`),
        make("span", null, ` → ${ev.policy} for ${short(ev.option, 40)}`));
      return li;
    }
    li.append(make("span", null, `t ${num(ev.t)} ${ev.policy}: `), make("span", "chosen", short(ev.option, 60)),
      make("span", null, ev.explored ? " (explored)" : ""));
    if (ev.values) {
      const values = Object.entries(ev.values).map(([k, v]) => `${k} ${typeof v === "number" ? v.toFixed(3) : v}`);
      li.append(make("div", "values", short(values.join(" · "), 300)));
    }
    li.title = (ev.path || "") + (ev.observation ? "\nobservation: " + short(ev.observation, 400) : "");
    return li;
  }
  function drawSkills(p) {
    const marks = state.marks.skills;
    const n = before(marks, p);
    if (n === state.rendered.skills) return;
    state.rendered.skills = n;
    const body = $("skills").tBodies[0];
    body.replaceChildren();
    for (let i = n - 1; i >= Math.max(0, n - SHOWN); i--) {
      const ev = state.events[marks[i]];
      const measured = Object.entries(ev).filter(([k]) => !HEAD.has(k) && !SKILL_FIELDS.has(k))
        .map(([k, v]) => `${k}=${short(v, 40)}`);
      if (ev.reason) measured.unshift(`reason=${ev.reason}`);
      const row = make("tr");
      row.title = ev.path + (ev.message ? "\n" + ev.message : "");
      row.append(make("td", null, num(ev.t_start)), make("td", null, ev.type),
        make("td", `outcome-${ev.outcome}`, ev.outcome), make("td", null, num(ev.duration_s)),
        make("td", null, short(measured.join(" "), 240)));
      body.append(row);
    }
    if (n === 0) body.append(noteRow("no skill has finished yet", 5));
  }

  // -- the camera ------------------------------------------------------------------------------
  function setupCamera() {
    const info = state.info;
    const choice = $("camera-choice");
    choice.replaceChildren();
    for (const name of info.cameras || []) {
      const option = make("option", null, name);
      option.value = name;
      option.selected = name === info.camera;
      choice.append(option);
    }
    choice.hidden = (info.cameras || []).length < 2;
    const note = $("camera-note");
    if (info.mode === "replay") note.textContent = "a replay has no camera image: the log holds none";
    else if (!(info.cameras || []).length) note.textContent = "this run's world has no camera (a tree without a scene)";
    else if (info.camera_error) note.textContent = info.camera_error;
    else note.textContent = "the first image comes with the next tick";
  }
  function frame(blob) {
    const img = $("camera");
    const url = URL.createObjectURL(blob);
    img.onload = () => { if (state.frameUrl && state.frameUrl !== url) URL.revokeObjectURL(state.frameUrl); state.frameUrl = url; };
    img.src = url;
    img.hidden = false;
    $("camera-note").hidden = true;
  }

  // -- the timeline ------------------------------------------------------------------------------
  function seek(p, follow) {
    state.position = Math.max(0, Math.min(p, state.events.length));
    state.follow = follow && state.position === state.events.length;
    $("follow").checked = state.follow;
    schedule();
  }
  let lastFrame = null;
  function playStep() {
    const now = performance.now();
    const dt = lastFrame === null ? 0 : (now - lastFrame) / 1000;
    lastFrame = now;
    const events = state.events;
    if (state.position >= events.length) { setPlaying(false); return; }
    state.playT += dt;
    let p = state.position;
    const episode = p > 0 ? events[p - 1].episode : events[0].episode;
    while (p < events.length && events[p].episode === episode && events[p].t <= state.playT) p++;
    if (p === state.position && p < events.length && events[p].episode !== episode) { p++; state.playT = events[p - 1].t; }
    state.position = p;
    schedule();
  }
  function setPlaying(on) {
    state.playing = on;
    lastFrame = null;
    $("play").textContent = on ? "❚❚" : "▶";
    if (on) {
      if (state.position >= state.events.length) state.position = 0;
      state.follow = false;
      $("follow").checked = false;
      state.playT = state.position > 0 ? state.events[state.position - 1].t : 0;
      schedule();
    }
  }

  // -- the connection ----------------------------------------------------------------------------
  function connection(what, text) {
    const badge = $("connection");
    badge.dataset.state = what;
    badge.textContent = text || { live: "live", replay: "replay", ended: "run ended", closed: "monitor stopped",
      error: "disconnected", connecting: "connecting…" }[what];
  }
  function connect() {
    const url = new URL("ws", location.href);
    url.protocol = location.protocol === "https:" ? "wss:" : "ws:";
    const socket = new WebSocket(url);
    socket.binaryType = "blob";
    state.socket = socket;
    socket.onmessage = (message) => {
      if (typeof message.data !== "string") { frame(message.data); return; }
      const msg = JSON.parse(message.data);
      if (msg.type === "hello") hello(msg);
      else if (msg.type === "events") receive(msg);
      else if (msg.type === "state") {
        if (msg.camera_error) { state.info.camera_error = msg.camera_error; setupCamera(); }
        if (msg.finished) state.finished = true;
        if (msg.closing) state.closing = true;
        if (state.info.mode !== "replay" && (msg.finished || msg.closing)) connection(state.closing ? "closed" : "ended");
      }
    };
    socket.onclose = (e) => {
      if (state.closing || e.code === 1001) connection("closed", state.finished ? "run ended · monitor stopped" : "monitor stopped");
      else connection("error", e.reason ? `refused: ${e.reason}` : "disconnected");
    };
  }

  $("timeline").addEventListener("input", (e) => { setPlaying(false); seek(Number(e.target.value), true); });
  $("follow").addEventListener("change", (e) => { if (e.target.checked) { setPlaying(false); seek(state.events.length, true); } else state.follow = false; });
  $("play").addEventListener("click", () => setPlaying(!state.playing));
  $("camera-choice").addEventListener("change", (e) => {
    if (state.socket && state.socket.readyState === WebSocket.OPEN) state.socket.send(JSON.stringify({ camera: e.target.value }));
  });
  connect();
})();
