// The person at the page (hrc run TREE --participant web): the run's questions and the joystick,
// in the panel #person of the side column.
//
// The run thread tells the page msg.person (the hub's state "person"; orchestrator/monitor/person.py):
//   {answered, question: {id, kind, title, text, details, options | input, cards, empty, error, tries},
//    joystick: {step, seen, since}}
// The page answers {type: "person", id, answer} and moves the stick with {type: "person", stick}
// (-100 to 100, at most STICK_PER_S messages a second). Keyboard: the number keys pick an option,
// Enter sends it (or the text typed); the arrow keys push the focused stick. The stick follows the
// pointer while it is held on it and springs back to 0 when released, or follows a gamepad's
// axis 0 (the browser's Gamepad API). Text from the run is only ever set as textContent.
"use strict";
(() => {
  const mon = window.hrcMonitor;
  const panel = document.getElementById("person");
  if (!mon || !panel) return;
  const make = mon.make;
  const STICK_PER_S = 60;
  const DEADZONE = 0.05; // of a gamepad's axis: a pad at rest reads 0
  const TITLE_MARK = "(?) ";

  // -- the panel, built once ----------------------------------------------------------------------
  const head = make("h2", "person-title", "You");
  const status = make("p", "person-status", "");
  const box = make("div", "person-box");
  const stickBox = make("div", "person-stick-box");
  stickBox.hidden = true;
  panel.append(head, status, box, stickBox);

  const view = { key: null, question: null, picked: -1, sent: false, ended: false };

  function setStatus(text) { status.textContent = text; }

  // -- a question ---------------------------------------------------------------------------------
  function showQuestion(q) {
    const key = q ? `${q.id}:${q.tries}` : null;
    if (key === view.key) return; // the same question as shown (a pace update, say): keep what was typed
    const typed = q && view.question && view.question.id === q.id ? textValue() : "";
    view.key = key;
    view.question = q || null;
    view.picked = -1;
    view.sent = false;
    box.replaceChildren();
    panel.dataset.open = q ? "yes" : "no";
    if (!q) {
      head.textContent = "You";
      setStatus(view.ended ? "The run has ended. Thank you!" : "Nothing to answer now: watch the robot. Questions appear here.");
      return;
    }
    head.textContent = q.title || "A question for you";
    setStatus(q.options ? "Pick one (click it, or press its number and Enter)." : "Type your answer and press Enter.");
    const text = make("p", "person-question", q.text);
    text.id = "person-question";
    box.append(text);
    if (Array.isArray(q.details) && q.details.length) {
      const list = make("ul", "person-details");
      for (const line of q.details) list.append(make("li", null, line));
      box.append(list);
    }
    if (Array.isArray(q.options)) box.append(optionButtons(q));
    else box.append(...textInput(q, typed));
    const error = make("p", "person-error", q.error || "");
    error.id = "person-error";
    error.setAttribute("role", "alert");
    error.hidden = !q.error;
    box.append(error);
    if (!Array.isArray(q.options)) document.getElementById("person-text").focus();
    panel.scrollIntoView({ block: "nearest" });
  }
  function optionButtons(q) {
    const list = make("div", q.cards ? "person-cards" : "person-options");
    q.options.forEach((option, i) => {
      const button = make("button", "person-option" + (q.cards ? " person-card" : ""));
      button.type = "button";
      button.dataset.value = option;
      if (i < 9) button.append(make("kbd", null, String(i + 1)));
      if (q.cards) button.append(make("span", "card-name", `[ ${option} ]`), make("span", "card-do", "Execute"));
      else button.append(make("span", "option-name", option));
      button.addEventListener("click", () => send(option));
      list.append(button);
    });
    return list;
  }
  function textInput(q, typed) {
    const row = make("div", "person-input");
    const input = make("input");
    input.id = "person-text";
    input.type = "text";
    input.autocomplete = "off";
    input.maxLength = 500;
    input.value = typed;
    input.placeholder = q.input === "letter" ? "one letter" : q.input === "letters" ? "letters, e.g. ROBOT" : "type here";
    input.addEventListener("keydown", (e) => {
      if (e.key === "Enter") { e.preventDefault(); send(input.value); }
    });
    const button = make("button", null, "Send");
    button.id = "person-send";
    button.type = "button";
    button.addEventListener("click", () => send(input.value));
    row.append(input, button);
    const out = [row];
    if (q.empty) out.push(make("p", "note", `An empty answer means: ${q.empty}.`));
    return out;
  }
  function textValue() {
    const input = document.getElementById("person-text");
    return input ? input.value : "";
  }
  function send(answer) {
    const q = view.question;
    if (!q || view.sent) return;
    if (!mon.send({ type: "person", id: q.id, answer })) {
      setStatus("Not connected: your answer was not sent. Wait until the page is live again.");
      return;
    }
    view.sent = true;
    for (const el of box.querySelectorAll("button, input")) el.disabled = true;
    setStatus("Sent: the robot goes on…");
  }
  function pick(i) {
    const buttons = box.querySelectorAll(".person-option");
    if (i < 0 || i >= buttons.length) return;
    view.picked = i;
    buttons.forEach((b, j) => { b.classList.toggle("picked", j === i); b.setAttribute("aria-pressed", String(j === i)); });
    buttons[i].focus();
  }
  document.addEventListener("keydown", (e) => {
    const q = view.question;
    if (!q || view.sent || !Array.isArray(q.options) || e.ctrlKey || e.metaKey || e.altKey) return;
    const target = e.target;
    if (target instanceof HTMLElement && target.matches("input, textarea, select")) return;
    if (/^[1-9]$/.test(e.key)) { e.preventDefault(); pick(Number(e.key) - 1); }
    else if (e.key === "Enter" && view.picked >= 0) { e.preventDefault(); send(q.options[view.picked]); }
  });
  function markTitle(open) {
    const base = document.title.startsWith(TITLE_MARK) ? document.title.slice(TITLE_MARK.length) : document.title;
    document.title = open ? TITLE_MARK + base : base;
  }

  // -- the joystick -------------------------------------------------------------------------------
  const stick = make("div", "person-stick");
  stick.id = "person-stick";
  stick.tabIndex = 0;
  stick.setAttribute("role", "slider");
  stick.setAttribute("aria-label", "joystick: left, the robot is wrong; right, it is right");
  stick.setAttribute("aria-valuemin", "-100");
  stick.setAttribute("aria-valuemax", "100");
  stick.setAttribute("aria-valuenow", "0");
  stick.dataset.value = "0";
  const knob = make("div", "person-knob");
  stick.append(make("div", "person-zero"), knob);
  const stickTitle = make("p", "person-stick-step", "");
  const stickScale = make("div", "person-stick-scale");
  stickScale.append(make("span", null, "-100 wrong"), make("span", "person-stick-value", "0"), make("span", null, "right 100"));
  const stickNote = make("p", "note", "Hold the knob and drag it, use a gamepad's stick, or the arrow keys; it springs back to 0 when let go.");
  stickBox.append(make("h3", null, "Joystick"), stickTitle, stick, stickScale, stickNote);

  const joy = { value: 0, sent: 0, lastSend: -Infinity, timer: null, dragging: false, key: 0, pad: null, polling: false, on: false };
  function setStick(raw) {
    const v = Math.max(-100, Math.min(100, Math.round(raw)));
    if (v === joy.value) return;
    joy.value = v;
    knob.style.left = `${50 + v / 2}%`;
    stick.setAttribute("aria-valuenow", String(v));
    stickScale.querySelector(".person-stick-value").textContent = String(v);
    flushStick();
  }
  function flushStick() {
    if (joy.value === joy.sent) return;
    const now = performance.now();
    const wait = joy.lastSend + 1000 / STICK_PER_S - now;
    if (wait > 0) {
      if (joy.timer === null) joy.timer = setTimeout(() => { joy.timer = null; flushStick(); }, wait);
      return;
    }
    if (mon.send({ type: "person", stick: joy.value })) {
      joy.sent = joy.value;
      joy.lastSend = now;
      stick.dataset.value = String(joy.value);
    }
  }
  const resting = () => (joy.pad !== null ? joy.pad : 0); // where the stick goes when let go
  function fromPointer(e) {
    const rect = stick.getBoundingClientRect();
    const half = rect.width / 2;
    if (half > 0) setStick(((e.clientX - rect.left - half) / half) * 100);
  }
  stick.addEventListener("pointerdown", (e) => {
    e.preventDefault();
    joy.dragging = true;
    stick.setPointerCapture(e.pointerId);
    stick.focus();
    fromPointer(e);
  });
  stick.addEventListener("pointermove", (e) => { if (joy.dragging) fromPointer(e); });
  const letGo = () => { if (!joy.dragging) return; joy.dragging = false; setStick(resting()); };
  for (const name of ["pointerup", "pointercancel", "lostpointercapture"]) stick.addEventListener(name, letGo);
  stick.addEventListener("keydown", (e) => {
    const push = { ArrowLeft: -100, ArrowRight: 100 }[e.key];
    if (push === undefined) return;
    e.preventDefault();
    joy.key = push;
    setStick(push);
  });
  stick.addEventListener("keyup", (e) => {
    if (e.key !== "ArrowLeft" && e.key !== "ArrowRight") return;
    joy.key = 0;
    if (!joy.dragging) setStick(resting());
  });
  function pollPad() {
    if (!joy.on) { joy.polling = false; return; }
    const pads = navigator.getGamepads ? Array.from(navigator.getGamepads() || []) : [];
    const pad = pads.find((p) => p && p.axes && p.axes.length > 0);
    if (pad) {
      const a = Number(pad.axes[0]) || 0;
      joy.pad = Math.abs(a) < DEADZONE ? 0 : a * 100;
      if (!joy.dragging && joy.key === 0) setStick(joy.pad);
    } else if (joy.pad !== null) {
      joy.pad = null;
      if (!joy.dragging && joy.key === 0) setStick(0);
    }
    requestAnimationFrame(pollPad);
  }
  function showJoystick(j) {
    joy.on = Boolean(j);
    stickBox.hidden = !j;
    if (!j) return;
    const seen = j.seen || {};
    const shows = Object.entries(seen).filter(([, v]) => v !== null && v !== undefined).map(([k, v]) => `${k}: ${v}`);
    const step = j.step === null || j.step === undefined ? "" : `Step ${j.step} · `;
    stickTitle.textContent = step + (shows.length ? `the robot shows ${shows.join(", ")}` : "the robot shows nothing yet");
    if (!joy.polling) { joy.polling = true; requestAnimationFrame(pollPad); }
  }
  window.addEventListener("pagehide", () => { if (joy.sent !== 0) mon.send({ type: "person", stick: 0 }); });

  // -- what the run tells -------------------------------------------------------------------------
  function ended() {
    if (view.ended) return;
    view.ended = true;
    joy.on = false;
    if (!view.question) setStatus("The run has ended. Thank you!");
  }
  mon.on("monitor", (msg) => {
    const person = msg.person;
    if (!person) { panel.hidden = true; showQuestion(null); showJoystick(null); markTitle(false); return; }
    panel.hidden = false;
    showQuestion(person.question || null);
    showJoystick(person.joystick || null);
    markTitle(Boolean(view.question)); // each time: a new hello sets the page's title anew
    if (mon.state.finished) ended();
  });
  const connection = document.getElementById("connection");
  if (connection) {
    new MutationObserver(() => {
      if (!panel.hidden && ["ended", "closed"].includes(connection.dataset.state)) ended();
    }).observe(connection, { attributes: true, attributeFilter: ["data-state"] });
  }
})();
