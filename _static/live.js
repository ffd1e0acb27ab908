/* tippetop: the explorers' sliders on the static site (no kernel, no network).
   Each div.tt-live carries its precomputed frames in a JSON script element (made by
   tippetop.widgets.static); a slider snaps to the precomputed values and swaps the <img> to the
   picture the library drew for them. Without JavaScript the default picture and its caption stay. */
(function () {
  "use strict";

  function init(root) {
    const script = root.querySelector("script.tt-live-data");
    const img = root.querySelector("img.tt-live-img");
    if (!script || !img || root.dataset.ttLiveReady) return;
    const data = JSON.parse(script.textContent);
    const base = img.getAttribute("src").replace(/[^/]*$/, "");
    const box = root.querySelector(".tt-live-controls");
    const idx = data.controls.map(c => c.default);
    const inputs = [], outputs = [];
    let preloaded = false, timer = null, playButton = null;

    function preload() {
      if (preloaded) return;
      preloaded = true;
      for (const name of Object.values(data.frames)) { const im = new Image(); im.src = base + name; }
    }

    function show() {
      const name = data.frames[idx.join(",")];
      if (name && img.getAttribute("src") !== base + name) img.setAttribute("src", base + name);
      data.controls.forEach((c, k) => {
        inputs[k].value = String(idx[k]);
        outputs[k].textContent = c.labels[idx[k]];
        if (c.kind !== "choice") inputs[k].setAttribute("aria-valuetext", c.labels[idx[k]]);
      });
    }

    function set(k, i) {
      idx[k] = i;
      if (!(idx.join(",") in data.frames)) {  // one control at a time: the others go back to their start
        data.controls.forEach((c, j) => { if (j !== k) idx[j] = c.default; });
      }
      show();
    }

    data.controls.forEach((c, k) => {
      const label = document.createElement("label");
      label.className = "tt-live-control";
      const name = document.createElement("span");
      name.className = "tt-live-label";
      name.textContent = c.label;
      let input;
      if (c.kind === "choice") {
        input = document.createElement("select");
        c.labels.forEach((text, i) => {
          const opt = document.createElement("option");
          opt.value = String(i);
          opt.textContent = text;
          input.appendChild(opt);
        });
      } else {
        input = document.createElement("input");
        input.type = "range";
        input.min = "0";
        input.max = String(c.values.length - 1);
        input.step = "1";
      }
      input.className = "tt-live-input";
      input.dataset.control = c.name;
      input.value = String(c.default);
      const out = document.createElement("output");
      out.className = "tt-live-value";
      if (c.kind === "choice") { out.hidden = true; out.setAttribute("aria-hidden", "true"); }  // the select shows it
      input.addEventListener("input", () => { preload(); set(k, Number(input.value)); });
      input.addEventListener("change", () => set(k, Number(input.value)));
      input.addEventListener("focus", preload);
      label.append(name, input, out);
      box.appendChild(label);
      inputs.push(input);
      outputs.push(out);
      if (data.play === c.name) {
        playButton = document.createElement("button");
        playButton.type = "button";
        playButton.className = "tt-live-play";
        playButton.textContent = "Play";
        playButton.addEventListener("click", () => {
          preload();
          if (timer) { stop(); return; }
          if (idx[k] >= c.values.length - 1) set(k, 0);
          playButton.textContent = "Pause";
          timer = setInterval(() => {
            if (idx[k] >= c.values.length - 1) { stop(); return; }
            set(k, idx[k] + 1);
          }, 120);
        });
        box.appendChild(playButton);
      }
    });

    function stop() {
      clearInterval(timer);
      timer = null;
      if (playButton) playButton.textContent = "Play";
    }

    root.addEventListener("pointerenter", preload, { once: true });
    if ("IntersectionObserver" in window) {
      const io = new IntersectionObserver(entries => {
        if (entries.some(e => e.isIntersecting)) { preload(); io.disconnect(); }
      }, { rootMargin: "400px" });
      io.observe(root);
    }
    root.dataset.ttLiveReady = "1";
    show();
  }

  function initAll() { document.querySelectorAll("div.tt-live").forEach(init); }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", initAll);
  else initAll();
})();
