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

  // On a narrow screen (a phone) a figure shrunk to the column would show its text below MIN_TEXT_PX:
  // such a picture keeps the width at which its smallest text is MIN_TEXT_PX and scrolls sideways in
  // its own box. A picture's smallest text (pixels of the PNG) is the "minpx=" of its Tippetop-Text
  // chunk (tippetop.plotting.png_text), which the build copies onto the <img> as data-tippetop-text
  // (no fetch of the PNG: a browser refuses that when the site is opened from disk), or the
  // data-tippetop-text of an animation.
  var MIN_TEXT_PX = 9;
  var NARROW = 960;

  function minPx(text) {
    var m = /minpx=([0-9.]+)/.exec(text || "");
    return m ? parseFloat(m[1]) : null;
  }

  function keepReadable(img, minpx) {
    if (!minpx || !img.naturalWidth) return;
    var need = Math.ceil(img.naturalWidth * MIN_TEXT_PX / minpx);
    img.setAttribute("data-min-text-px", String(minpx));
    if (window.innerWidth >= NARROW || img.getBoundingClientRect().width >= need - 0.5) return;
    img.style.maxWidth = "none";
    img.style.width = need + "px";
    img.style.height = "auto";
    var box = img.closest("figure, div.animation, div.cell_output") || img.parentElement;
    box.style.overflowX = "auto";
    box.style.maxWidth = "100%";
  }

  function readableFigures() {
    document.querySelectorAll("article.bd-article img").forEach(function (img) {
      var anim = img.closest("div.animation");
      if (anim) {
        var apply = function () { keepReadable(img, minPx(anim.getAttribute("data-tippetop-text"))); };
        if (img.complete) apply(); else img.addEventListener("load", apply, {once: true});
        return;
      }
      var px = minPx(img.getAttribute("data-tippetop-text"));
      if (px === null) return;
      var apply = function () { keepReadable(img, px); };
      if (img.complete) apply(); else img.addEventListener("load", apply, {once: true});
    });
  }

  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", readableFigures);
  } else {
    readableFigures();
  }
})();
