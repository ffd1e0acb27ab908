// tippetop: keep every display equation inside its column (issue 13).
// After MathJax has typeset the page, a display equation wider than its box is scaled down to fit,
// to no less than MIN_SCALE; what is still too wide scrolls inside its own box, never the page.
// The scale used is left in data-fit-scale, which the browser test reads.
// A table wider than its column is set in smaller type, to no less than TABLE_MIN_SCALE of its
// size; what is still too wide (on a phone) scrolls inside its own box, never the page.
(function () {
  "use strict";
  var MIN_SCALE = 0.45;
  var TABLE_MIN_SCALE = 0.8;

  function fitTables() {
    document.querySelectorAll("article.bd-article table").forEach(function (table) {
      var box = table.parentElement;
      table.style.fontSize = "";
      var base = parseFloat(getComputedStyle(table).fontSize);
      var scale = 1;
      while (box && box.scrollWidth > box.clientWidth + 1 && scale > TABLE_MIN_SCALE + 1e-9) {
        scale = Math.max(TABLE_MIN_SCALE, scale - 0.05);
        table.style.fontSize = (base * scale).toFixed(2) + "px";
      }
      table.setAttribute("data-fit-scale", String(scale));
    });
  }

  function fit() {
    fitTables();
    var boxes = document.querySelectorAll('mjx-container[display="true"]');
    boxes.forEach(function (box) {
      box.style.fontSize = "";
      var avail = box.clientWidth;
      var need = box.scrollWidth;
      var scale = 1;
      if (avail > 0 && need > avail + 1) {
        scale = Math.max(MIN_SCALE, Math.floor((avail / need) * 1000) / 1000);
        box.style.fontSize = (scale * 100).toFixed(1) + "%";
      }
      box.setAttribute("data-fit-scale", String(scale));
    });
    document.documentElement.setAttribute("data-equations-fitted", String(boxes.length));
  }

  function whenTypeset() {
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
      MathJax.startup.promise.then(fit);
    } else if (document.querySelector(".math")) {
      setTimeout(whenTypeset, 50);
    } else {
      fitTables();
      document.documentElement.setAttribute("data-equations-fitted", "0");
    }
  }

  var timer = null;
  window.addEventListener("resize", function () {
    clearTimeout(timer);
    timer = setTimeout(fit, 100);
  });
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", whenTypeset);
  } else {
    whenTypeset();
  }
})();
