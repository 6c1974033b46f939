// The dashboard's Personality Generator banner: while the model trains, poll its status and update
// the words and the bar; a failure offers the retry button; once the model is ready the banner goes.
(function () {
  "use strict";
  var POLL_MS = 2000;
  var box = document.getElementById("generator-banner");
  if (!box) { return; }
  var url = box.dataset.statusUrl;

  function render(s) {
    if (!s.text) { box.hidden = true; return; }
    box.querySelector("[data-generator-text]").textContent = s.text;
    var bar = box.querySelector("[data-generator-progress]");
    if (bar) { bar.value = s.fraction || 0; bar.hidden = s.state !== "training"; }
    var retry = box.querySelector("[data-generator-retry]");
    retry.hidden = !s.retry || box.dataset.canRetry !== "1";
    box.className = "messages generator-banner " + (s.retry ? "error" : "info");
  }

  function poll() {
    fetch(url, { credentials: "same-origin", headers: { Accept: "application/json" } })
      .then(function (r) { return r.ok ? r.json() : null; })
      .then(function (s) {
        if (!s) { setTimeout(poll, POLL_MS * 5); return; }
        render(s);
        if (s.state === "training") { setTimeout(poll, POLL_MS); }
      })
      .catch(function () { setTimeout(poll, POLL_MS * 5); });
  }
  if (box.dataset.state === "training") { setTimeout(poll, POLL_MS); }
})();
