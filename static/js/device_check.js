/* The device check before consent: the 3D view (WebGL), the screen, sound (studies where the robot
   speaks) and the webcam (studies that use it). Consent opens only when every check passes; a
   failed check says why and offers the screen-out ending. Nothing is sent to the server but the
   outcome of the checks, with the consent. */
(function () {
  "use strict";
  var box = document.querySelector("[data-device-check]");
  if (!box) { return; }
  var needsAudio = box.dataset.audio === "1";
  var needsCamera = box.dataset.webcam === "1";
  var minW = parseInt(box.dataset.minWidth, 10), minH = parseInt(box.dataset.minHeight, 10);
  var result = {};
  var consent = document.querySelectorAll("[data-consent] button");
  var field = document.querySelector("input[name=device_check]");

  function mark(name, ok) {
    result[name] = ok;
    var row = box.querySelector('[data-check="' + name + '"]');
    if (row) {
      row.dataset.state = ok ? "ok" : "failed";
      row.querySelector("[data-state-text]").textContent = ok ? box.dataset.okText : box.dataset.failText;
      row.querySelector("[data-why]").hidden = ok;
    }
    settle();
  }

  function settle() {
    var names = ["webgl", "screen"].concat(needsAudio ? ["audio"] : []).concat(needsCamera ? ["webcam"] : []);
    var done = names.every(function (n) { return n in result; });
    var passed = done && names.every(function (n) { return result[n]; });
    consent.forEach(function (b) { b.disabled = !passed; });
    field.value = passed ? "passed" : "";
    box.querySelector("[data-screen-out]").hidden = !(done && !passed);
    box.dataset.outcome = done ? (passed ? "passed" : "failed") : "pending";
  }

  /* The camera is the participant's choice: refusing it ends nothing, the robot then simply does
     not see them (its perception falls back to the default or the experimenter). */
  function skipCamera() {
    mark("webcam", true);
    var row = box.querySelector('[data-check="webcam"]');
    row.dataset.state = "declined";
    row.querySelector("[data-state-text]").textContent = box.dataset.declinedText;
    row.querySelector("[data-why]").hidden = false;
  }

  function webgl() {
    try {
      var c = document.createElement("canvas");
      return !!(c.getContext("webgl2") || c.getContext("webgl"));
    } catch (e) { return false; }
  }

  mark("webgl", webgl());
  mark("screen", window.innerWidth >= minW && window.innerHeight >= minH);

  if (needsAudio) {
    var play = box.querySelector("[data-play-sound]");
    play.addEventListener("click", function () {
      var Ctx = window.AudioContext || window.webkitAudioContext;
      if (!Ctx) { mark("audio", false); return; }
      var ctx = new Ctx(), osc = ctx.createOscillator(), gain = ctx.createGain();
      osc.frequency.value = 660; gain.gain.value = 0.2;
      osc.connect(gain); gain.connect(ctx.destination);
      osc.start(); osc.stop(ctx.currentTime + 0.8);
      box.querySelector("[data-heard]").hidden = false;
    });
    box.querySelectorAll("[data-heard] button").forEach(function (b) {
      b.addEventListener("click", function () { mark("audio", b.value === "yes"); });
    });
  }
  if (needsCamera) {
    var skip = box.querySelector("[data-skip-camera]");
    if (skip) { skip.addEventListener("click", skipCamera); }
    box.querySelector("[data-ask-camera]").addEventListener("click", function () {
      if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) { skipCamera(); return; }
      navigator.mediaDevices.getUserMedia({ video: true }).then(function (stream) {
        stream.getTracks().forEach(function (t) { t.stop(); });
        mark("webcam", true);
      }, function () { skipCamera(); });
    });
  }
  settle();
})();
