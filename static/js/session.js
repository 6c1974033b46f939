// The participant's live game: 3D view, clickable board on their turn, the robot's voice and sounds.
// One websocket (/ws/p/<token>/session/) carries stored events in and clicks, frames and acks out.
// Reconnecting asks for every event after the last seen seq, so nothing is lost; speech is only
// spoken for live events, never for replayed ones. The server sends only what a person at the table
// perceives (studyapp/live/projection.py): turns, the board, speech, sounds, reminders, the status.
// No external libraries.
(function () {
  "use strict";
  const root = document.getElementById("live-session");
  if (!root) return;
  const $ = (sel) => root.querySelector(sel);
  const T = {};
  document.querySelectorAll("#live-texts [data-k]").forEach((el) => { T[el.dataset.k] = el.textContent; });
  const wsUrl = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + root.dataset.wsPath;
  const viewerSrc = root.dataset.viewerPath;
  const wavBase = root.dataset.wavPath;
  const state = {
    lastSeq: 0, replaying: true, ws: null, retry: 0, status: "", turn: "robot",
    board: ".........", webcam: false, lang: root.dataset.lang || "en", timer: null, camera: null,
    viewerLoaded: false, attempt: 0, gettingReady: "", unavailable: false,
  };

  // --- rendering ------------------------------------------------------------------------------
  // The board is an ARIA grid (3 rows of 3 gridcells): one cell is in the Tab order at a time (roving
  // tabindex), the arrow keys, Home and End move between cells, Enter or Space places the block.
  // Cells stay focusable when they cannot be chosen (aria-disabled), so a screen reader can read
  // the board on the robot's turn too; each cell's name says what is on it.
  const cells = [];
  const boardEl = $("#live-board");
  let focusCell = 4;
  for (let r = 0; r < 3; r++) {
    const row = document.createElement("div");
    row.setAttribute("role", "row"); row.className = "row";
    for (let c = 0; c < 3; c++) {
      const i = r * 3 + c;
      const cell = document.createElement("div");
      cell.setAttribute("role", "gridcell"); cell.className = "cell"; cell.dataset.cell = String(i);
      cell.addEventListener("click", () => { focusCell = i; move(i); });
      row.appendChild(cell); cells.push(cell);
    }
    boardEl.appendChild(row);
  }
  boardEl.addEventListener("keydown", (e) => {
    const i = cells.indexOf(document.activeElement);
    if (i < 0) return;
    const r = Math.floor(i / 3), c = i % 3;
    const to = { ArrowLeft: r * 3 + Math.max(0, c - 1), ArrowRight: r * 3 + Math.min(2, c + 1),
      ArrowUp: Math.max(0, r - 1) * 3 + c, ArrowDown: Math.min(2, r + 1) * 3 + c,
      Home: r * 3, End: r * 3 + 2 }[e.key];
    if (to !== undefined) { e.preventDefault(); focusCell = to; renderBoard(); cells[to].focus(); }
    else if (e.key === "Enter" || e.key === " ") { e.preventDefault(); move(i); }
  });
  function setBoard(text) {
    if (!text) return;
    const flat = text.replace(/\//g, "");
    if (flat.length !== 9) return;
    state.board = flat;
    renderBoard();
  }
  function renderBoard() {
    const mine = state.turn === "human" && state.status === "running";
    for (let i = 0; i < 9; i++) {
      const c = state.board[i];
      const cell = cells[i];
      cell.classList.toggle("red", c === "R");
      cell.classList.toggle("blue", c === "B");
      cell.setAttribute("aria-disabled", String(!mine || c !== "."));
      cell.tabIndex = i === focusCell ? 0 : -1;
      const what = c === "R" ? T.cell_red : c === "B" ? T.cell_blue : T.cell_free;
      cell.setAttribute("aria-label", T.cell.replace("{n}", String(i + 1)) + ": " + what);
    }
    boardEl.classList.toggle("active", mine);
    $("#live-turn").textContent = state.status !== "running" ? "" : (mine ? T.your_turn : T.robot_turn);
  }
  function banner(text, kind) {
    const el = $("#live-banner");
    el.textContent = text || "";
    el.className = "live-banner " + (kind || "");
    el.hidden = !text;
  }
  function showStatus() {
    const s = state.status;
    $("#live-start").hidden = s !== "scheduled";
    if (s === "paused") banner(T.paused, "warn");
    else if (s === "interrupted") banner(state.unavailable ? T.robot_unavailable : T.interrupted, "warn");
    else if (s === "running" && state.gettingReady) banner(state.gettingReady, "info");
    else if (s === "aborted") banner(T.aborted, "warn");
    else if (s === "questionnaire" || s === "completed") banner(T.done, "ok");
    else if (s === "scheduled") banner(T.ready, "");
    else banner("", "");
    if ((s === "running" || s === "paused") && !state.viewerLoaded) loadViewer();
    renderBoard();
  }
  function loadViewer() {
    state.viewerLoaded = true;
    const frame = $("#live-viewer");
    // The worker starts the viewer a few seconds after the game starts: retry until it answers.
    const attempt = () => fetch(viewerSrc, { method: "HEAD", credentials: "same-origin" }).then((r) => {
      if (r.ok) { frame.src = viewerSrc; $("#live-viewer-wait").hidden = true; }
      else setTimeout(attempt, 2000);
    }).catch(() => setTimeout(attempt, 2000));
    attempt();
  }

  // --- voice and sound ------------------------------------------------------------------------
  function speak(p, seq) {
    $("#live-sentence").textContent = p.text;
    if (state.replaying) return;
    const synth = window.speechSynthesis;
    const voices = synth ? synth.getVoices() : [];
    const base = (p.lang || state.lang).slice(0, 2);
    const voice = voices.find((v) => v.lang === p.lang) || voices.find((v) => v.lang.slice(0, 2) === base);
    if (synth && voice) {
      const u = new SpeechSynthesisUtterance(p.text);
      u.lang = p.lang; u.voice = voice;
      u.volume = p.volume; u.rate = p.rate; u.pitch = p.pitch;
      synth.speak(u); // queued: a sentence never cuts the previous one off
    } else {
      const audio = new Audio(wavBase.replace("0.wav", String(seq) + ".wav"));
      audio.volume = Math.max(0, Math.min(1, p.volume));
      audio.play().catch(() => {});
    }
  }
  let audioCtx = null;
  function chime(p) {
    if (state.replaying) return;
    try {
      audioCtx = audioCtx || new (window.AudioContext || window.webkitAudioContext)();
      let t = audioCtx.currentTime + 0.02;
      for (const f of p.notes_hz) {
        const osc = audioCtx.createOscillator(), gain = audioCtx.createGain();
        osc.frequency.value = f; osc.type = "sine";
        gain.gain.setValueAtTime(0, t);
        gain.gain.linearRampToValueAtTime(0.8 * p.volume, t + 0.02);
        gain.gain.linearRampToValueAtTime(0, t + p.note_s);
        osc.connect(gain).connect(audioCtx.destination);
        osc.start(t); osc.stop(t + p.note_s + 0.01);
        t += p.note_s + p.gap_s;
      }
    } catch (e) { /* no audio output: the turn text still shows */ }
  }

  // --- events ---------------------------------------------------------------------------------
  function onEvent(ev) {
    if (ev.seq <= state.lastSeq) return; // already seen (replay overlap)
    state.lastSeq = ev.seq;
    const p = ev.payload || {};
    switch (ev.kind) {
      case "start": if (state.gettingReady) { state.gettingReady = ""; banner("", ""); } // the robot is ready
        state.unavailable = false; state.attempt = ev.attempt; state.board = "........."; state.turn = "robot";
        renderBoard(); break;
      case "status": state.status = p.status; showStatus();
        if (p.status === "questionnaire" && !state.replaying) setTimeout(() => location.reload(), 1500);
        break;
      case "turn": state.turn = p.turn; state.humanTurnOpen = p.turn === "human"; setBoard(p.board); break;
      case "human_move": setBoard(p.board); state.turn = "robot"; state.humanTurnOpen = false; renderBoard(); break;
      case "board": setBoard(p.board); break;
      case "speech": speak(p, ev.seq); break;
      case "sound": chime(p); break;
      case "reminder": if (!state.replaying) banner(T.reminder, "info"); break;
      case "end": setBoard(p.board); state.turn = "robot"; renderBoard(); break;
      default: break;
    }
  }
  function onMessage(msg) {
    if (msg.type === "event") onEvent(msg);
    else if (msg.type === "hello") {
      const s = msg.session;
      state.status = s.status; state.webcam = !!s.webcam; state.lang = s.language || state.lang;
      $("#live-webcam").hidden = !state.webcam;
      showStatus();
    } else if (msg.type === "synced") { state.replaying = false; }
    else if (msg.type === "notice") {
      if (msg.kind === "move_refused") {
        banner(msg.message, "warn"); setTimeout(showStatus, 3000);
        if (state.humanTurnOpen) { state.turn = "human"; renderBoard(); } // the turn is still theirs
      }
      else if (msg.kind === "board") setBoard(msg.board);
      else if (msg.kind === "robot_getting_ready") {
        // The robot's Personality Generator is still training (first start): the game starts by itself.
        state.gettingReady = T.robot_getting_ready.replace("{percent}", String(Math.round(100 * (msg.fraction || 0))));
        $("#live-start").hidden = true;
        banner(state.gettingReady, "info");
      } else if (msg.kind === "robot_unavailable") { state.unavailable = true; banner(T.robot_unavailable, "warn"); }
    } else if (msg.type === "ack" && msg.what === "move") { state.turn = "robot"; renderBoard(); }
    else if (msg.type === "error") banner(msg.message, "warn");
    else if (msg.type === "waiting") {
      // The waiting room: show the place, ask again in a while (the place moves up; the game
      // starts by itself when a slot frees and its status event arrives).
      const minutes = Math.max(1, Math.round(msg.expected_wait_s / 60));
      banner(T.waiting.replace("{place}", String(msg.place)).replace("{minutes}", String(minutes)), "");
      $("#live-start").hidden = true;
      setTimeout(() => { if (state.status === "scheduled" || state.status === "") send({ type: "start" }); }, 5000);
    }
  }

  // --- the socket, with automatic reconnection ------------------------------------------------
  function connect() {
    const ws = new WebSocket(wsUrl);
    state.ws = ws;
    ws.onopen = () => {
      state.retry = 0; state.replaying = true;
      ws.send(JSON.stringify({ type: "sync", last_seq: state.lastSeq }));
      if (state.status !== "paused") banner("", "");
    };
    ws.onmessage = (e) => { try { onMessage(JSON.parse(e.data)); } catch (err) { /* ignore */ } };
    ws.onclose = (e) => {
      state.ws = null;
      if (e.code === 4403 || e.code === 4404) { banner(T.no_game, "warn"); return; }
      banner(T.disconnected, "warn");
      const delay = Math.min(10000, 500 * Math.pow(2, state.retry++));
      setTimeout(connect, delay);
    };
  }
  function send(obj) {
    if (state.ws && state.ws.readyState === WebSocket.OPEN) { state.ws.send(JSON.stringify(obj)); return true; }
    banner(T.disconnected, "warn");
    return false;
  }
  function move(cell) {
    if (state.turn !== "human" || state.board[cell] !== ".") return;
    send({ type: "move", cell: cell });
  }
  $("#live-start").addEventListener("click", () => {
    // Speech needs a user gesture in some browsers: prime it with the start click.
    if (window.speechSynthesis) window.speechSynthesis.getVoices();
    try { audioCtx = audioCtx || new (window.AudioContext || window.webkitAudioContext)(); } catch (e) { /* none */ }
    send({ type: "start" });
  });

  // --- webcam (only with consent, only if the study uses it; frames are never stored) --------
  $("#live-webcam-consent").addEventListener("change", async (e) => {
    if (!e.target.checked) { stopCamera(); return; }
    try {
      const stream = await navigator.mediaDevices.getUserMedia({ video: { width: 320, height: 240 }, audio: false });
      const video = document.createElement("video");
      video.muted = true; video.playsInline = true; video.srcObject = stream; await video.play();
      const canvas = document.createElement("canvas"); canvas.width = 320; canvas.height = 240;
      const ctx = canvas.getContext("2d");
      state.camera = { stream: stream, timer: setInterval(() => {
        if (state.status !== "running") return;
        ctx.drawImage(video, 0, 0, 320, 240);
        send({ type: "frame", data: canvas.toDataURL("image/jpeg", 0.7) });
      }, 500) };
    } catch (err) { e.target.checked = false; banner(T.no_camera, "warn"); }
  });
  function stopCamera() {
    if (!state.camera) return;
    clearInterval(state.camera.timer);
    state.camera.stream.getTracks().forEach((t) => t.stop());
    state.camera = null;
  }

  renderBoard();
  connect();
})();
