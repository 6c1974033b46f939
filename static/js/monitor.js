// The experimenter's live monitor (overview and one session). Plain JS, no libraries.
// Overview: /ws/monitor/ sends status/turn/start/end events of every session.
// Session: /ws/monitor/<id>/ replays the stored events, then streams new ones; controls are sent
// as {"type": "control", "op": ...} and the consumer checks the role again.
(function () {
  "use strict";
  const wsBase = (location.protocol === "https:" ? "wss://" : "ws://") + location.host;

  function socket(path, onMessage, onState) {
    let lastSeq = 0, retry = 0, ws = null;
    function open() {
      ws = new WebSocket(wsBase + path);
      ws.onopen = () => { retry = 0; onState("live"); ws.send(JSON.stringify({ type: "sync", last_seq: lastSeq })); };
      ws.onmessage = (e) => {
        const msg = JSON.parse(e.data);
        if (msg.type === "event") { if (msg.seq <= lastSeq && !msg.session_id) return; lastSeq = Math.max(lastSeq, msg.seq); }
        onMessage(msg);
      };
      ws.onclose = (e) => {
        onState(e.code === 4403 ? "not allowed" : "disconnected, reconnecting…");
        if (e.code !== 4403) setTimeout(open, Math.min(10000, 500 * Math.pow(2, retry++)));
      };
    }
    open();
    return { send: (obj) => ws && ws.readyState === WebSocket.OPEN && ws.send(JSON.stringify(obj)) };
  }

  // --- overview ---------------------------------------------------------------------------
  const overview = document.getElementById("monitor-overview");
  if (overview) {
    const conn = document.getElementById("monitor-conn");
    socket(overview.dataset.wsPath, (msg) => {
      if (msg.type !== "event") return;
      const row = overview.querySelector(`tr[data-session="${msg.session_id}"]`);
      if (!row) { if (msg.kind === "start" || msg.kind === "status") setTimeout(() => location.reload(), 500); return; }
      if (msg.kind === "status") row.querySelector(".status").textContent = msg.payload.status +
        (msg.payload.reason ? ` (${msg.payload.reason})` : "");
      if (msg.kind === "turn") row.querySelector(".turn").textContent = msg.payload.turn;
    }, (s) => { conn.textContent = s; });
    return;
  }

  // --- one session ------------------------------------------------------------------------
  const root = document.getElementById("monitor-session");
  if (!root) return;
  const el = (id) => document.getElementById(id);
  const canAct = root.dataset.canAct === "1";
  const series = { C: [], E: [], A: [], eC: [], eE: [], eA: [] };
  let threshold = null, tMax = 10, viewerLoaded = false;
  const COLORS = { C: "#1f77b4", E: "#d62728", A: "#2ca02c" };

  const boardEl = el("m-board");
  const boardCells = [];
  for (let i = 0; i < 9; i++) { const d = document.createElement("div"); boardEl.appendChild(d); boardCells.push(d); }
  function setBoard(text) {
    if (!text) return;
    const flat = text.replace(/\//g, "");
    for (let i = 0; i < 9; i++) boardCells[i].className = flat[i] === "." ? "" : flat[i];
  }

  function addComfort(t, comfort, expected) {
    if (!comfort) return;
    tMax = Math.max(tMax, t);
    for (const k of ["C", "E", "A"]) if (typeof comfort[k] === "number") series[k].push([t, comfort[k]]);
    if (expected) for (const k of ["C", "E", "A"]) if (typeof expected[k] === "number") series["e" + k].push([t, expected[k]]);
    draw();
  }
  let drawPending = false;
  function draw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      const c = el("m-comfort"), g = c.getContext("2d"), W = c.width, H = c.height, pad = 30;
      const all = [].concat(...Object.values(series).map((s) => s.map((p) => p[1])));
      if (threshold !== null) all.push(threshold, -threshold);
      let lo = Math.min(-1, ...all), hi = Math.max(1, ...all);
      const x = (t) => pad + (W - 2 * pad) * (t / tMax), y = (v) => H - pad - (H - 2 * pad) * ((v - lo) / (hi - lo));
      g.clearRect(0, 0, W, H);
      g.strokeStyle = "#ccc"; g.lineWidth = 1; g.strokeRect(pad, pad, W - 2 * pad, H - 2 * pad);
      g.fillStyle = "#555"; g.font = "11px sans-serif";
      g.fillText(hi.toFixed(1), 2, pad + 4); g.fillText(lo.toFixed(1), 2, H - pad); g.fillText(`${tMax.toFixed(0)} s`, W - pad - 20, H - 8);
      if (threshold !== null) {
        g.strokeStyle = "#999"; g.setLineDash([2, 3]);
        for (const v of [threshold, -threshold]) { g.beginPath(); g.moveTo(pad, y(v)); g.lineTo(W - pad, y(v)); g.stroke(); }
      }
      for (const k of ["C", "E", "A"]) {
        for (const [name, dash] of [[k, []], ["e" + k, [6, 4]]]) {
          const pts = series[name];
          if (!pts.length) continue;
          g.strokeStyle = COLORS[k]; g.setLineDash(dash); g.lineWidth = name === k ? 2 : 1;
          g.beginPath();
          pts.forEach(([t, v], i) => (i ? g.lineTo(x(t), y(v)) : g.moveTo(x(t), y(v))));
          g.stroke();
        }
      }
      g.setLineDash([]);
    });
  }

  function describe(kind, p) {
    switch (kind) {
      case "action": return `${p.action} (${p.role}${p.pole ? ", " + p.pole : ""})${p.cell !== null ? " → cell " + p.cell : ""}${p.ok ? "" : " FAILED"}`;
      case "path": return `${p.action}: end-effector path, ${p.points.length} points at ${p.hz} Hz`;
      case "plan": return `[${p.engine}, ${p.solve_ms} ms, ${p.reason}] ${p.steps.join(" → ")}`;
      case "perception": return `${p.emotion}, ${p.attention} (${p.source})`;
      case "human_move": return `cell ${p.cell} ${p.valid ? "ok" : "wrong: " + p.reason}`;
      case "sentence": return p.sentence ? `“${p.sentence}”` : `(no sentence for ${p.action})`;
      case "speech": return `speaks (vol ${p.volume}, rate ${p.rate})`;
      case "memory": return `${p.action}: expected ${p.expected}, saw ${p.observed}, reward ${p.reward}`;
      case "status": return `${p.status}${p.reason ? " — " + p.reason : ""} (by ${p.by})`;
      case "start": return `attempt ${p.attempt}, seed ${p.seed}, ${p.personality}, ${p.condition}${p.resumed ? ", resumed" : ""}, pole rule ${p.pole_rule}, memory ${p.memory_from ? "from session " + p.memory_from : "initial"}`;
      case "turn": return `${p.turn}'s turn, board ${p.board}`;
      case "sound": return `turn chime (volume ${p.volume})`;
      case "correction": return `fixes ${p.colour} block ${p.source_cell} → ${p.target_cell}: ${p.reason}`;
      case "reminder": return `participant reminded after ${p.waited_s} s`;
      case "wizard": return p.emotion ? `wizard ${p.by}: ${p.emotion}, ${p.attention}` : `wizard ${p.by} released`;
      case "error": return `${p.fatal ? "FATAL: " : ""}${p.message}`;
      case "end": return `board ${p.board}, ${p.valid ? "valid" : "INVALID"}, ${p.n_actions} actions, ${p.n_plans} plans`;
      default: return JSON.stringify(p);
    }
  }
  const log = el("m-log");
  function logRow(ev) {
    const tr = document.createElement("tr");
    for (const v of [ev.seq, ev.t.toFixed(1), ev.kind, describe(ev.kind, ev.payload)]) {
      const td = document.createElement("td"); td.textContent = String(v); tr.appendChild(td);
    }
    log.insertBefore(tr, log.firstChild);
  }

  let tOffset = 0, lastT = 0;
  function onEvent(ev) {
    const p = ev.payload;
    if (ev.kind === "start") { tOffset = lastT; threshold = p.threshold; el("m-attempt").textContent = p.attempt; }
    const t = tOffset + ev.t; lastT = Math.max(lastT, t);
    logRow(ev);
    switch (ev.kind) {
      case "start": addComfort(t, p.comfort); el("m-robot").textContent = ""; break;
      case "action": addComfort(t, p.comfort, p.expected_comfort); break;
      case "perception": addComfort(t, p.comfort); setBoard(p.board); el("m-user").textContent = describe("perception", p); break;
      case "memory": addComfort(t, p.comfort); break;
      case "plan": {
        const ol = el("m-plan"); ol.textContent = "";
        for (const s of p.steps) { const li = document.createElement("li"); li.textContent = s; ol.appendChild(li); }
        el("m-plan-meta").textContent = `${p.engine}, ${p.solve_ms} ms, because: ${p.reason}`;
        break;
      }
      case "turn": el("m-turn").textContent = p.turn; setBoard(p.board); break;
      case "human_move": setBoard(p.board); break;
      case "end": setBoard(p.board); el("m-turn").textContent = "game over"; break;
      case "wizard": el("m-user").textContent = p.emotion ? `${p.emotion}, ${p.attention} (wizard ${p.by})` : "wizard released"; break;
      case "status":
        el("m-status").textContent = p.status;
        if ((p.status === "running" || p.status === "paused") && !viewerLoaded) { viewerLoaded = true; setTimeout(() => { el("m-viewer").src = root.dataset.viewerPath; }, 4000); }
        break;
      default: break;
    }
  }
  const conn = socket(root.dataset.wsPath, (msg) => {
    if (msg.type === "event") onEvent(msg);
    else if (msg.type === "hello") {
      el("m-status").textContent = msg.session.status;
      if ((msg.session.status === "running" || msg.session.status === "paused") && !viewerLoaded) { viewerLoaded = true; el("m-viewer").src = root.dataset.viewerPath; }
    } else if (msg.type === "notice" && msg.kind === "board") setBoard(msg.board);
    else if (msg.type === "notice" && msg.kind === "robot_getting_ready") {
      const left = msg.eta_s ? `, about ${Math.max(1, Math.round(msg.eta_s / 60))} min left` : "";
      el("m-robot").textContent = ` · waiting for the robot's Personality Generator to be trained (${Math.round(100 * (msg.fraction || 0))} %${left}); the game starts by itself`;
    } else if (msg.type === "notice" && msg.kind === "robot_unavailable") {
      el("m-robot").textContent = " · the robot's Personality Generator is not available: see the banner above";
    }
    else if (msg.type === "error") el("m-feedback") && (el("m-feedback").textContent = msg.message);
    else if (msg.type === "ack" && el("m-feedback")) el("m-feedback").textContent = `${msg.what}: done`;
  }, (s) => { el("m-conn").textContent = s; });

  if (canAct) {
    el("m-controls").addEventListener("click", (e) => {
      const op = e.target.dataset && e.target.dataset.op;
      if (!op) return;
      const msg = { type: "control", op: op };
      if (op === "abort") {
        msg.reason = el("m-abort-reason").value.trim();
        if (!msg.reason) { el("m-feedback").textContent = "Please give a reason for aborting."; return; }
        if (!confirm("Abort this session for good?")) return;
      }
      if (op === "wizard") { msg.emotion = el("m-emotion").value; msg.attention = el("m-attention").value; }
      conn.send(msg);
    });
  }
})();
