// Data page: start an export/report job without leaving the page, poll its status JSON,
// show a progress bar, then the download links (and the report itself, sandboxed).
(function () {
  "use strict";
  var POLL_MS = 1000;

  function text(el, value) { if (el) { el.textContent = value; } }

  function link(href, label) {
    var a = document.createElement("a");
    a.href = href;
    a.textContent = label;
    return a;
  }

  // What a researcher checks first after a pilot: did every session run, and with which robot.
  function pilotSummary(r) {
    if (r.sessions === undefined) { return ""; }
    var robot = String(r.generator || "").indexOf("model:") === 0
      ? "the fine-tuned Personality Generator"
      : "the rule-based mapping (no trained model: train it with manage.py train_generator)";
    return count(r.participants, "simulated participant") + ", " + count(r.sessions, "session") + " (" +
      count(r.valid_boards, "valid board") + ") in " + Math.round(r.wall_s) + " s; the robot used " + robot + ".";
  }

  // The power job's answer to "how many participants?": the smallest simulated N per Table 2 row.
  function powerSummary(r, box) {
    var rows = r.smallest_n_table2 || {};
    var list = document.createElement("ul");
    Object.keys(rows).forEach(function (test) {
      var li = document.createElement("li");
      li.textContent = test + ": " + (rows[test] === null ? "not reached by the largest size" : rows[test]);
      list.appendChild(li);
    });
    box.replaceChildren("Smallest N per condition reaching " + Math.round((r.target || 0.8) * 100) +
      "% (effects: " + r.source + "):", list);
  }

  function summary(job) {
    if (!job.done) { return ""; }
    if (job.kind === "pilot") { return pilotSummary(job.result || {}); }
    return "";
  }

  function count(n, noun) { return n + " " + noun + (n === 1 ? "" : "s"); }

  function render(job) {
    var box = document.getElementById("job-live");
    if (!box) { return; }
    box.hidden = false;
    text(box.querySelector("[data-job-kind]"), job.kind + " · " + job.state);
    var bar = box.querySelector("[data-job-progress]");
    if (bar) { bar.value = job.fraction || 0; }
    text(box.querySelector("[data-job-message]"), Math.round((job.fraction || 0) * 100) + "% " + (job.message || ""));
    var err = box.querySelector("[data-job-error]");
    if (err) { err.hidden = !job.error; text(err, job.error || ""); }
    var summaryBox = box.querySelector("[data-job-summary]");
    if (job.done && job.kind === "power" && summaryBox) { powerSummary(job.result || {}, summaryBox); }
    else { text(summaryBox, summary(job)); }
    var list = box.querySelector("[data-job-files]");
    if (list && job.done) {
      list.replaceChildren();
      if (job.view_url) {
        var li = document.createElement("li");
        var open = link(job.view_url, job.kind === "power" ? "Open the power curve in a new tab" : "Open report.html in a new tab");
        open.target = "_blank";
        open.rel = "noopener";
        li.appendChild(open);
        list.appendChild(li);
      }
      job.files.forEach(function (f) {
        var item = document.createElement("li");
        item.appendChild(link(f.url, "Download " + f.name));
        list.appendChild(item);
      });
    }
    // The power curve is an image: shown as one (a sandboxed frame is for the report's HTML).
    var view = box.querySelector(job.kind === "power" ? "[data-job-image]" : "[data-job-view]");
    var other = box.querySelector(job.kind === "power" ? "[data-job-view]" : "[data-job-image]");
    if (other) { other.hidden = true; }
    if (view && job.done && job.view_url && view.dataset.src !== job.view_url) {
      view.dataset.src = job.view_url;
      view.src = job.view_url;
      view.hidden = false;
    }
  }

  function poll(url, onUpdate) {
    fetch(url, { headers: { "X-Requested-With": "fetch" }, credentials: "same-origin", cache: "no-store" })
      .then(function (r) { if (!r.ok) { throw new Error("HTTP " + r.status); } return r.json(); })
      .then(function (job) {
        onUpdate(job);
        if (!job.done) { setTimeout(function () { poll(url, onUpdate); }, POLL_MS); }
      })
      .catch(function (e) { onUpdate({ kind: "job", state: "ERROR", fraction: 0, message: "", error: String(e), done: true, files: [] }); });
  }

  function start(form) {
    var button = form.querySelector("button[type=submit]");
    if (button) { button.disabled = true; }
    fetch(form.action, {
      method: "POST", body: new FormData(form), credentials: "same-origin",
      headers: { "X-Requested-With": "fetch" },
    })
      .then(function (r) { if (!r.ok) { throw new Error("HTTP " + r.status); } return r.json(); })
      .then(function (job) { render(job); listed(job); if (!job.done) { poll(job.status_url, render); } })
      .catch(function (e) { render({ kind: "job", state: "ERROR", fraction: 0, message: "", error: String(e), done: true, files: [] }); })
      .finally(function () { if (button) { button.disabled = false; } });
  }

  // A job started here joins the "Recent jobs" table at once (it would otherwise appear on reload).
  function listed(job) {
    var body = document.querySelector("#job-list tbody");
    if (!body || !job.status_url) { return; }
    var empty = body.querySelector("[data-no-jobs]");
    if (empty) { empty.remove(); }
    var row = document.createElement("tr");
    row.dataset.jobRow = "";
    row.dataset.statusUrl = job.status_url;
    [["kind", job.kind], ["cell-state", job.state], ["cell-progress", ""], ["cell-files", ""]].forEach(function (c) {
      var td = document.createElement("td");
      if (c[0] !== "kind") { td.setAttribute("data-" + c[0], ""); }
      td.textContent = c[1];
      row.appendChild(td);
    });
    body.insertBefore(row, body.firstChild);
    refreshRow(row);
  }

  function refreshRow(row) {
    poll(row.dataset.statusUrl, function (job) {
      text(row.querySelector("[data-cell-state]"), job.state);
      text(row.querySelector("[data-cell-progress]"), Math.round((job.fraction || 0) * 100) + "% " + (job.message || "") + (job.error ? " " + job.error : ""));
      if (job.done) {
        var cell = row.querySelector("[data-cell-files]");
        if (cell) {
          cell.replaceChildren();
          job.files.forEach(function (f) { cell.appendChild(link(f.url, f.name)); cell.appendChild(document.createTextNode(" ")); });
        }
      }
    });
  }

  document.addEventListener("DOMContentLoaded", function () {
    document.querySelectorAll("form[data-job-form]").forEach(function (form) {
      form.addEventListener("submit", function (ev) { ev.preventDefault(); start(form); });
    });
    document.querySelectorAll("tr[data-job-row][data-done='0']").forEach(refreshRow);
  });
})();
