// The hrc monitor's page: reads the run from the websocket at ./ws and shows it.
//
// Messages (JSON text): "hello" (the tree, the mode, the cameras, the state the history starts
// from), "events" (a batch in order), "state" (the run ended, the server is closing), "monitor"
// (the run's pace, the debugger, a question for the person: the whole of it each time); binary
// messages are the camera's JPEG frames. Every event is kept, so that the timeline can show the
// run at any event: node statuses and the blackboard are folded from the events (episode_start's
// values, then each blackboard_set), with a checkpoint every CHECKPOINT events. Text from the run
// is only ever set as textContent, never parsed as HTML.
//
// The other scripts of the page (graph.js: the tree; person.js: the person at the page) build on
// window.hrcMonitor:
//   state                   what the page holds (state.events, state.nodes: path -> node data)
//   on(name, fn)            "hello"(info), "node"(node) a node added, "draw"(p) after each redraw,
//                           "monitor"(msg) what the run thread tells (msg.debug, msg.pace, ...)
//   send(message)           a command to the server, e.g. {type: "debug", do: "break", path, on}
//   statusesAt(p), blackboardAt(p)   node statuses (a Map) and the blackboard after p events
//   seek(p)                 show the run after p events (the timeline follows)
// The page's address may ask for the camera's rate from the start: ?fps=0 (off), 1, 2, 4, 8, 15.
"use strict";
(() => {
  const CHECKPOINT = 1000;
  const SHOWN = 40; // decisions, rewards and skills listed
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
    nodes: new Map(), checkpoints: [], tip: null, marks: null, episodes: [],
    position: 0, follow: true, playing: false, playT: 0, finished: false, closing: false,
    monitor: {}, framesShown: 0, rendered: { decisions: -1, skills: -1, blackboard: -1, rewards: -1 }, frameUrl: null, socket: null,
  };
  const hooks = { hello: [], node: [], draw: [], monitor: [] };
  const call = (name, ...args) => {
    for (const fn of hooks[name]) {
      try { fn(...args); } catch (err) { console.error(`hrc monitor: a ${name} hook failed`, err); }
    }
  };
  const api = {
    state, make, short, num,
    on(name, fn) { hooks[name].push(fn); },
    send(message) {
      if (state.socket && state.socket.readyState === WebSocket.OPEN) { state.socket.send(JSON.stringify(message)); return true; }
      return false;
    },
    statusesAt: (p) => foldAt(p).statuses,
    blackboardAt: (p) => foldAt(p).blackboard,
    seek: (p) => { setPlaying(false); seek(p, false); },
  };
  window.hrcMonitor = api;

  // -- folding events into node statuses and the blackboard -------------------------------------
  const copyBoard = (board) => (board ? { ...board } : null);
  const emptyFold = () => ({ statuses: new Map(Object.entries(state.base.statuses || {})), blackboard: copyBoard(state.base.blackboard), set: null });
  const cloneFold = (f) => ({ statuses: new Map(f.statuses), blackboard: copyBoard(f.blackboard), set: f.set });
  function fold(into, ev) {
    const kind = ev.event;
    if (kind === "status") { into.statuses.set(ev.path, ev.to); return; }
    if (kind === "episode_start") { into.statuses.clear(); into.blackboard = copyBoard(ev.blackboard); into.set = null; }
    else if (kind === "blackboard_set") {
      const board = into.blackboard || (into.blackboard = {});
      Object.assign(board, ev.set || {});
      for (const key of ev.unset || []) delete board[key];
      into.set = new Set([...Object.keys(ev.set || {}), ...(ev.unset || [])]);
    } else if (kind === "episode_end" && ev.blackboard) { into.blackboard = copyBoard(ev.blackboard); }
    else if (kind === "blackboard" && ev.values) { into.blackboard = copyBoard(ev.values); }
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

  // -- the tree's nodes (graph.js draws them) ------------------------------------------------------
  function addNode(item, parent, runtime) {
    const node = { path: item.path, item, parent, runtime, children: [], changes: [] };
    state.nodes.set(item.path, node);
    if (parent) state.nodes.get(parent).children.push(item.path);
    for (const child of item.children || []) addNode(child, item.path, runtime);
    return node;
  }
  function ensureNode(path, type) {
    if (!path || state.nodes.has(path)) return;
    let parent = path.slice(0, path.lastIndexOf("/"));
    while (parent && !state.nodes.has(parent)) parent = parent.slice(0, parent.lastIndexOf("/"));
    const label = path.slice(path.lastIndexOf("/") + 1);
    const item = { path, type: type || label, kind: "", name: null, ports: {}, children: [] };
    call("node", addNode(item, parent || null, Boolean(state.info.tree)));
  }
  function buildTree() {
    state.nodes.clear();
    const tree = state.info.tree;
    for (const root of tree ? tree.roots : []) addNode(root, null, false);
    const note = $("tree-note");
    note.hidden = Boolean(tree);
    if (!tree) note.textContent = "No tree file: the tree is drawn from the node paths of the log, so nodes that never ran are missing (give --tree FILE).";
  }

  // -- events arriving -------------------------------------------------------------------------
  function hello(msg) {
    state.info = msg;
    state.base = msg.base || state.base;
    state.from = msg.from || 0;
    state.events = [];
    state.checkpoints = [];
    state.episodes = [];
    state.marks = { decisions: [], skills: [], rewards: [] };
    state.finished = Boolean(msg.finished);
    state.rendered = { decisions: -1, skills: -1, blackboard: -1, rewards: -1 };
    buildTree();
    for (const path of Object.keys(state.base.statuses || {})) ensureNode(path);
    state.tip = emptyFold();
    document.title = `hrc monitor: ${msg.title || ""}`;
    $("title").textContent = msg.title || "hrc monitor";
    $("mode").textContent = msg.mode === "replay" ? `replay of ${msg.file}` : "live run";
    $("debug").hidden = msg.mode === "replay";
    $("camera-rate").hidden = msg.mode === "replay" || !(msg.cameras || []).length;
    setupCamera();
    $("follow").parentElement.hidden = msg.mode === "replay"; // a replay opens at its end, to scrub back
    connection(msg.mode === "replay" ? "replay" : state.finished ? "ended" : "live");
    drawEpisodes();
    const asked = new URLSearchParams(location.search).get("fps"); // ?fps=0: the camera off from the start
    if (asked !== null && msg.mode !== "replay" && [...$("camera-rate").options].some((o) => o.value === asked)) {
      $("camera-rate").value = asked;
      cameraRate(Number(asked));
    }
    call("hello", msg);
    schedule();
  }
  function receive(msg) {
    const marks = state.marks;
    let newEpisode = false;
    for (const ev of msg.events) {
      const index = state.events.length;
      state.events.push(ev);
      const kind = ev.event;
      if (kind === "status") {
        ensureNode(ev.path, ev.type);
        state.nodes.get(ev.path).changes.push(index);
      } else if (kind === "decision") marks.decisions.push(index);
      else if (kind === "reward") { marks.decisions.push(index); marks.rewards.push(index); }
      else if (kind === "skill") marks.skills.push(index);
      else if (kind === "episode_start") { state.episodes.push({ episode: ev.episode, index }); newEpisode = true; }
      fold(state.tip, ev);
      if (state.events.length % CHECKPOINT === 0) state.checkpoints.push(cloneFold(state.tip));
    }
    if (newEpisode) drawEpisodes();
    if (state.follow) state.position = state.events.length;
    schedule();
  }

  // -- drawing -----------------------------------------------------------------------------------
  let pending = false;
  function schedule() { if (!pending) { pending = true; requestAnimationFrame(draw); } }
  function draw() {
    pending = false;
    const p = Math.min(state.position, state.events.length);
    const last = p > 0 ? state.events[p - 1] : null;
    $("where").textContent = last
      ? `episode ${last.episode} · t = ${num(last.t)} s · tick ${last.tick}` : "waiting for the first event";
    const slider = $("timeline");
    slider.max = String(state.events.length);
    slider.value = String(p);
    $("position").textContent = `event ${p} of ${state.events.length}` + (state.from ? ` (from ${state.from})` : "");
    const episode = $("episode");
    const shownEpisode = last ? String(last.episode) : episode.value;
    if (episode.value !== shownEpisode && [...episode.options].some((o) => o.value === shownEpisode)) episode.value = shownEpisode;
    drawBlackboard(p);
    drawList("decisions", p, drawDecision);
    drawSkills(p);
    drawRewards(p);
    call("draw", p);
    if (state.playing) playStep();
  }
  function drawEpisodes() {
    const select = $("episode");
    const keep = select.value;
    select.replaceChildren();
    for (const { episode } of state.episodes) {
      const option = make("option", null, `${episode}`);
      option.value = String(episode);
      select.append(option);
    }
    if (!state.episodes.length) select.append(make("option", null, "–"));
    if ([...select.options].some((o) => o.value === keep)) select.value = keep;
    select.disabled = state.episodes.length < 2;
  }
  function drawBlackboard(p) {
    const at = foldAt(p);
    const key = p;
    if (key === state.rendered.blackboard) return;
    state.rendered.blackboard = key;
    const values = at.blackboard;
    const body = $("blackboard").tBodies[0];
    body.replaceChildren();
    if (!values) { body.append(noteRow("no values yet", 2)); $("blackboard-when").textContent = ""; return; }
    const keys = Object.keys(values).sort();
    for (const name of keys) {
      const row = make("tr");
      if (at.set && at.set.has(name)) row.className = "changed";
      row.dataset.key = name;
      const cell = make("td", null, name.replace(/\//g, "/\u200b")); // a scoped key breaks at its slashes
      cell.title = name;
      row.append(cell, make("td", null, short(values[name], 300)));
      body.append(row);
    }
    if (!keys.length) body.append(noteRow("the blackboard is empty", 2));
    const last = p > 0 ? state.events[p - 1] : null;
    $("blackboard-when").textContent = last ? `after event ${p} (t = ${num(last.t)} s)` : "";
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
    for (let i = n - 1; i >= Math.max(0, n - SHOWN); i--) {
      const li = drawOne(state.events[marks[i]]);
      li.prepend(make("span", "number", `${i + 1}`));
      list.append(li);
    }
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
        make("td", "measured", short(measured.join(" "), 240)));
      body.append(row);
    }
    if (n === 0) body.append(noteRow("no skill has finished yet", 5));
  }

  // -- each policy's reward curve -------------------------------------------------------------------
  const SVG = "http://www.w3.org/2000/svg";
  const svg = (tag, attrs) => {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, String(v));
    return e;
  };
  function drawRewards(p) {
    const marks = state.marks.rewards;
    const n = before(marks, p);
    if (n === state.rendered.rewards) return;
    state.rendered.rewards = n;
    const byPolicy = new Map();
    for (let i = 0; i < n; i++) {
      const ev = state.events[marks[i]];
      if (typeof ev.reward !== "number") continue;
      if (!byPolicy.has(ev.policy)) byPolicy.set(ev.policy, []);
      byPolicy.get(ev.policy).push(ev.reward);
    }
    const box = $("rewards");
    box.replaceChildren();
    $("rewards-note").textContent = n ? `${n} reward${n > 1 ? "s" : ""} so far` : "";
    if (!byPolicy.size) { box.append(make("p", "note", "no policy has been rewarded yet")); return; }
    for (const [policy, rewards] of byPolicy) box.append(rewardCurve(policy, rewards));
  }
  function rewardCurve(policy, rewards) {
    const W = 420, H = 90, L = 34, R = 6, T = 8, B = 16;
    const figure = make("figure", "curve");
    figure.dataset.policy = policy;
    const lo = Math.min(0, ...rewards), hi = Math.max(0, ...rewards);
    const span = hi - lo || 1;
    const x = (i) => L + (rewards.length > 1 ? (i / (rewards.length - 1)) * (W - L - R) : (W - L - R) / 2);
    const y = (v) => T + (1 - (v - lo) / span) * (H - T - B);
    const chart = svg("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": `${policy}'s rewards` });
    chart.append(svg("line", { x1: L, x2: W - R, y1: y(0), y2: y(0), class: "axis" }));
    for (const v of [hi, lo]) {
      const label = svg("text", { x: L - 4, y: y(v) + 3, class: "tick", "text-anchor": "end" });
      label.textContent = Number(v.toPrecision(3)).toString();
      chart.append(label);
    }
    const width = Math.max(1, Math.round(rewards.length / 10)); // the running mean's window
    let sum = 0;
    const mean = rewards.map((v, i) => { sum += v - (i >= width ? rewards[i - width] : 0); return sum / Math.min(i + 1, width); });
    for (let i = 0; i < rewards.length; i++) chart.append(svg("circle", { cx: x(i), cy: y(rewards[i]), r: 1.8, class: "reward" }));
    chart.append(svg("polyline", { points: mean.map((v, i) => `${x(i).toFixed(1)},${y(v).toFixed(1)}`).join(" "), class: "mean" }));
    const last = svg("text", { x: W - R, y: H - 3, class: "tick", "text-anchor": "end" });
    last.textContent = `${rewards.length} reward${rewards.length > 1 ? "s" : ""} · mean of the last ${width}: ${mean[mean.length - 1].toFixed(3)}`;
    chart.append(last);
    figure.append(make("figcaption", null, policy), chart);
    return figure;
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
    state.framesShown += 1;
    const img = $("camera");
    const url = URL.createObjectURL(blob);
    img.onload = () => { if (state.frameUrl && state.frameUrl !== url) URL.revokeObjectURL(state.frameUrl); state.frameUrl = url; };
    img.src = url;
    img.hidden = Number($("camera-rate").value) === 0;
    $("camera-note").hidden = !img.hidden;
  }
  function cameraRate(fps) {
    const img = $("camera");
    img.hidden = fps === 0 || !img.src;
    const note = $("camera-note");
    note.hidden = !img.hidden;
    if (fps === 0) note.textContent = "the camera is off: the run renders no frames";
    api.send({ type: "camera", fps });
  }

  // -- what the run thread tells: the pace, the debugger -------------------------------------------
  function monitorState(msg) {
    state.monitor = msg;
    const pace = msg.pace;
    const badge = $("pace");
    const held = (msg.debug || {}).paused ? "paused" : msg.person && msg.person.question ? "waiting for the person" : null;
    if (held && state.info.mode !== "replay" && !state.finished) {
      badge.dataset.behind = "no"; // simulated time stands still: the pacing starts anew after
      badge.textContent = `held: ${held}`;
      badge.title = "simulated time stands still; the run does not rush to make up the wait";
      badge.hidden = false;
    } else if (pace && state.info.mode !== "replay" && !state.finished) {
      const rtf = typeof pace.rtf === "number" ? `${pace.rtf.toFixed(2)}x real time` : "";
      const behind = typeof pace.behind_s === "number" && pace.behind_s >= 0.25;
      badge.dataset.behind = behind ? "yes" : "no";
      badge.textContent = pace.speed ? (behind ? `behind by ${pace.behind_s.toFixed(1)} s · ${rtf} (asked ${pace.speed}x)` : `${rtf} (asked ${pace.speed}x)`) : `${rtf} (unpaced)`;
      badge.title = pace.frames ? `camera frames: ${pace.frames.rendered} shown, ${pace.frames.dropped} dropped to keep the pace` : "";
      badge.hidden = !rtf;
    }
    const debug = msg.debug || { paused: false, breakpoints: [] };
    $("pause").disabled = debug.paused || state.finished;
    $("resume").disabled = !debug.paused || state.finished;
    $("step").disabled = state.finished;
    const note = $("debug-note");
    note.textContent = debug.paused ? (debug.at ? `paused at breakpoint ${debug.at.path} (t = ${num(debug.at.t)} s)` : "paused")
      : debug.breakpoints.length ? `${debug.breakpoints.length} breakpoint${debug.breakpoints.length > 1 ? "s" : ""}` : "";
    document.body.dataset.paused = debug.paused ? "yes" : "no";
    if (typeof msg.camera_fps === "number") $("camera-rate").value = String(msg.camera_fps);
    call("monitor", msg);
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
  function ended() {
    $("pace").hidden = true;
    for (const id of ["pause", "step", "resume"]) $(id).disabled = true;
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
      else if (msg.type === "monitor") monitorState(msg);
      else if (msg.type === "state") {
        if (msg.camera_error) { state.info.camera_error = msg.camera_error; setupCamera(); }
        if (msg.finished) { state.finished = true; ended(); }
        if (msg.closing) state.closing = true;
        if (state.info.mode !== "replay" && (msg.finished || msg.closing)) connection(state.closing ? "closed" : "ended");
      }
    };
    socket.onclose = (e) => {
      ended();
      if (state.closing || e.code === 1001) connection("closed", state.finished ? "run ended · monitor stopped" : "monitor stopped");
      else connection("error", e.reason ? `refused: ${e.reason}` : "disconnected");
    };
  }

  $("timeline").addEventListener("input", (e) => { setPlaying(false); seek(Number(e.target.value), true); });
  $("follow").addEventListener("change", (e) => { if (e.target.checked) { setPlaying(false); seek(state.events.length, true); } else state.follow = false; });
  $("play").addEventListener("click", () => setPlaying(!state.playing));
  $("episode").addEventListener("change", (e) => {
    const found = state.episodes.find((x) => String(x.episode) === e.target.value);
    if (found) { setPlaying(false); seek(found.index + 1, false); }
  });
  $("camera-choice").addEventListener("change", (e) => api.send({ type: "camera", name: e.target.value }));
  $("camera-rate").addEventListener("change", (e) => cameraRate(Number(e.target.value)));
  for (const [id, doing] of [["pause", "pause"], ["step", "step"], ["resume", "resume"]]) {
    $(id).addEventListener("click", () => api.send({ type: "debug", do: doing }));
  }
  connect();
})();
