// The results page's navigation: one section shown at a time (from the address's #hash or
// ?run=), and one 3-D view at a time (a browser allows few WebGL contexts), mounted into the
// shown section for the run its source buttons choose.
(function () {
  "use strict";
  var current = null;

  function runData(key) {
    var el = document.getElementById("run-" + key);
    if (!el) throw new Error("the page holds no data of run " + key);
    return JSON.parse(el.textContent);
  }

  function mountInto(slot, key) {
    if (current) { current.view.dispose(); current.slot.innerHTML = ""; current = null; }
    var view = PlatformView.mount(slot, runData(key));
    current = { view: view, slot: slot, key: key };
    window.platformView = view;
    window.platformViewRun = key;
  }

  function showSection(name, runKey) {
    var sections = document.querySelectorAll(".main section");
    var target = document.getElementById("s-" + name) || sections[0];
    sections.forEach(function (s) { s.classList.toggle("shown", s === target); });
    document.querySelectorAll(".nav a").forEach(function (a) {
      a.classList.toggle("active", a.getAttribute("href") === "#" + target.dataset.name);
    });
    window.scrollTo(0, 0);
    var slot = target.querySelector(".view-slot");
    if (current && current.slot !== slot) { current.view.dispose(); current.slot.innerHTML = ""; current = null; }
    if (!slot) return;
    var buttons = target.querySelectorAll(".sources button");
    var key = runKey || (buttons.length ? buttons[0].dataset.run : slot.dataset.run);
    buttons.forEach(function (b) { b.classList.toggle("on", b.dataset.run === key); });
    mountInto(slot, key);
  }

  document.querySelectorAll(".sources button").forEach(function (b) {
    b.addEventListener("click", function () {
      var section = b.closest("section");
      var t = current ? current.view.time() : null;
      section.querySelectorAll(".sources button").forEach(function (o) { o.classList.toggle("on", o === b); });
      mountInto(section.querySelector(".view-slot"), b.dataset.run);
      if (t !== null) current.view.seek(t);
    });
  });
  window.addEventListener("hashchange", function () { showSection(location.hash.slice(1)); });
  var query = new URLSearchParams(location.search);
  var run = query.get("run");
  var section = location.hash.slice(1);
  if (run) {
    var button = document.querySelector(".sources button[data-run='" + run + "']") ||
      document.querySelector(".view-slot[data-run='" + run + "']");
    if (button) section = button.closest("section").dataset.name;
  }
  showSection(section, run);
})();
