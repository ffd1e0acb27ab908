// A JupyterLab 4 extension written by hand (no build step, no dependency). It does two things:
//  1. It registers the file type "tippetop-chapter" for Markdown files whose name is all lower case
//     (book/model.md, book/period.md, ...; not README.md or CONTRIBUTING.md) with jupytext's "Jupytext Notebook"
//     as its default viewer, so a double-click in the file browser opens a chapter as a notebook while other
//     Markdown files open in the editor.
//  2. It makes the MyST roles of the chapters' prose readable in rendered Markdown cells, which JupyterLab
//     shows raw ("{doc}" followed by the role's content as inline code): see roles() below.
// JupyterLab loads it as a federated extension: a container with init() and get() on window._JUPYTERLAB.
// README command 1 (.ci/build) copies this directory to .venv/share/jupyter/labextensions/tippetop-chapters.
var _JUPYTERLAB = window._JUPYTERLAB = window._JUPYTERLAB || {};
_JUPYTERLAB["tippetop-chapters"] = (function () {
  "use strict";
  var FACTORY = "Jupytext Notebook";

  // Rendered Markdown shows a role {name}`content` as the text "{name}" followed by <code>content</code>.
  // roles() watches the page (a MutationObserver) and, in every rendered Markdown cell of an open document,
  // replaces each such pair by what the book shows, as text the cell's own renderer would never produce:
  //   {doc}`model`, {doc}`text <model>`  a link (the chapter's title, or "text") opening book/model.md as a notebook;
  //   {ref}, {numref}, {prf:ref}         the text, else the heading or paper number of the label, linked to the
  //                                      chapter that defines the label when that is another chapter;
  //   {paper}`ddth3`, {eq}`ddth3`        the paper's printed number, "(3)" (book/_data/paper_numbers.json);
  //                                      the book's own equations by their label, "(smooth-plane-energy)";
  //   {glue:text}`name:.4f`              the value the notebook's own outputs glued under name, formatted as
  //                                      the book formats it, else "(see the output of the cell that computes name)";
  //   {cite}`key`                        [key];
  //   {py:func}`text <target>` etc.      the text (or target, "~a.b.c" as "c") as inline code;
  //   (label)=                           a line of its own before a heading or paragraph: the target is dropped;
  //   $$ ... $$ (label)                  the label after a display equation: the paper's number, "(3)", if it has one.
  // A pass changes only pairs it has not changed yet (the "{name}" text is gone afterwards), so it is idempotent;
  // when JupyterLab renders a cell again (after an edit) the new pair is rewritten by the next pass. Files are
  // read through the Jupyter contents API, each once, and only after the listing of its folder shows it, so a
  // missing file is no failed request; every failure leaves the readable fallback text in place.
  function roles(app) {
    var contents = app.serviceManager.contents;
    var listings = new Map();  // folder -> Promise<Set of names>
    var texts = new Map();     // file -> Promise<text or null>
    var indexes = new Map();   // folder -> Promise<Map label -> {path, title}>
    var ROLE = /\{([a-z]+(?::[a-z]+)*)\}$/;  // a role's name at the end of the text before <code>
    var TARGET = /^\([^()\s]+\)=[ \t]*(?:\n|$)/;  // a MyST target line, "(label)=", starting a paragraph
    var EQ_LABEL = /^\s*\(([^()\s]+)\)/;  // "(label)" right after a display equation typeset by MathJax

    function dirname(path) { return path.indexOf("/") < 0 ? "" : path.slice(0, path.lastIndexOf("/")); }
    function basename(path) { return path.slice(path.lastIndexOf("/") + 1); }
    function join(dir, rel) {  // a path relative to dir ("/..." from the server's root), normalised
      var out = [];
      ((rel.charAt(0) === "/" ? "" : dir) + "/" + rel).split("/").forEach(function (part) {
        if (part === "..") out.pop(); else if (part && part !== ".") out.push(part);
      });
      return out.join("/");
    }
    function listing(dir) {  // the names in dir; empty when dir is absent (its parent is listed first)
      if (!listings.has(dir)) {
        var parent = dir ? listing(dirname(dir)) : Promise.resolve(null);
        listings.set(dir, parent.then(function (names) {
          if (names && !names.has(basename(dir))) return new Set();
          return contents.get(dir, {content: true}).then(function (model) {
            return new Set((model.content || []).map(function (entry) { return entry.name; }));
          });
        }).catch(function () { return new Set(); }));
      }
      return listings.get(dir);
    }
    function read(path) {  // the text of a file, or null
      if (!texts.has(path)) {
        texts.set(path, listing(dirname(path)).then(function (names) {
          if (!names.has(basename(path))) return null;
          return contents.get(path, {type: "file", format: "text", content: true}).then(function (model) {
            return typeof model.content === "string" ? model.content : null;
          });
        }).catch(function () { return null; }));
      }
      return texts.get(path);
    }
    function withoutCode(text) { return text.replace(/^(`{3,}|~{3,})[^\n]*\n[\s\S]*?^\1[ \t]*$/gm, ""); }
    function title(text) {  // a chapter's title: its first "# " heading outside code cells
      var match = text && /^#[ \t]+(.+?)[ \t#]*$/m.exec(withoutCode(text));
      return match ? match[1].replace(/[*_`]/g, "") : null;
    }
    function paperNumbers(dir) {  // label -> the paper's printed number, or {}
      return read(join(dir, "_data/paper_numbers.json")).then(function (text) {
        try { return text ? JSON.parse(text) : {}; } catch (err) { return {}; }
      });
    }
    function labels(dir) {  // label -> {path of the chapter that defines it, the heading it labels or null}
      if (!indexes.has(dir)) {
        indexes.set(dir, listing(dir).then(function (names) {
          var chapters = Array.from(names).filter(function (name) { return /^[a-z][a-z0-9_]*\.md$/.test(name); });
          return Promise.all(chapters.map(function (name) { return read(join(dir, name)); })).then(function (all) {
            var index = new Map();
            all.forEach(function (text, i) {
              var path = join(dir, chapters[i]), prose = withoutCode(text || ""), match;
              var target = /^\(([^()\s]+)\)=[ \t]*\n(?:[ \t]*\n)*(#+[ \t]+(.+))?/gm;  // (label)= and its heading
              var option = /^:(?:label|name):[ \t]*(\S+)|\$\$[ \t]*\(([^()\s]+)\)[ \t]*$/gm;  // directives, $$ (eq)
              while ((match = target.exec(prose)) !== null) {
                if (!index.has(match[1])) index.set(match[1], {path: path, title: match[3] ? match[3].trim() : null});
              }
              while ((match = option.exec(prose)) !== null) {
                var label = match[1] || match[2];
                if (!index.has(label)) index.set(label, {path: path, title: null});
              }
            });
            return index;
          });
        }).catch(function () { return new Map(); }));
      }
      return indexes.get(dir);
    }

    function parse(content) {  // "text <target>" -> {text, target}; "target" -> {text: null, target}
      var match = /^([\s\S]*?\S)\s*<([^<>]+)>$/.exec(content.trim());
      return match ? {text: match[1], target: match[2].trim()} : {text: null, target: content.trim()};
    }
    function span(text, cls) {
      var node = document.createElement("span");
      node.className = "tippetop-role" + (cls ? " " + cls : "");
      node.textContent = text;
      return node;
    }
    function linkTo(node, path) {  // make node a link opening path as a notebook (the click handler below)
      var link = document.createElement("a");
      link.className = node.className;
      link.textContent = node.textContent;
      link.href = "#";
      link.title = "Open " + path + " as a notebook";
      link.setAttribute("data-tippetop-open", path);
      if (node.parentNode) node.replaceWith(link);
      return link;
    }

    function render(role, content, file) {  // the node that replaces "{role}" + <code>content</code>
      var dir = dirname(file), ref = parse(content), node;
      if (role === "doc") {
        var path = join(dir, ref.target) + (/\.[a-z]+$/i.test(ref.target) ? "" : ".md");
        node = linkTo(span(ref.text || ref.target, "tippetop-doc"), path);
        read(path).then(function (text) {
          if (text === null) { node.replaceWith(span(node.textContent, "tippetop-doc")); return; }
          if (!ref.text && title(text)) node.textContent = title(text);
        });
        return node;
      }
      if (role === "ref" || role === "numref" || role === "prf:ref" || role === "eq" || role === "paper") {
        node = span(ref.text || ref.target, "tippetop-ref");
        if (role === "eq") node.textContent = "(" + ref.target + ")";
        if (role === "numref" && !ref.text) node.textContent = "Fig. " + ref.target;
        Promise.all([paperNumbers(dir), role === "eq" || role === "paper" ? null : labels(dir)]).then(function (found) {
          var number = found[0][ref.target], where = found[1] && found[1].get(ref.target);
          if (!ref.text && number) node.textContent = number;
          else if (!ref.text && where && where.title) node.textContent = where.title;
          if (where && where.path !== file && node.parentNode) linkTo(node, where.path);
        });
        return node;
      }
      if (role === "glue:text" || role === "glue") {
        var colon = content.lastIndexOf(":");  // name:spec, as MyST-NB splits it
        node = span("", "tippetop-glue");
        node.setAttribute("data-glue-name", (colon < 0 ? content : content.slice(0, colon)).trim());
        node.setAttribute("data-glue-spec", colon < 0 ? "" : content.slice(colon + 1).trim());
        fillGlue(node, new Map());
        return node;
      }
      if (role === "cite") {
        var keys = content.split(",").map(function (key) { return key.trim(); });
        return span("[" + keys.join("; ") + "]", "tippetop-cite");
      }
      node = document.createElement("code");  // {py:func} and any other role: its text as inline code
      node.className = "tippetop-role";
      node.textContent = ref.text || (ref.target.charAt(0) === "~" ? ref.target.slice(ref.target.lastIndexOf(".") + 1)
                                                                 : ref.target);
      return node;
    }

    // What MyST-NB's {glue:text} shows: Python's format(value, spec) of the glued value's text/plain read back as a
    // Python literal, for the specs the chapters use ("", "d", "g", ".4f", ".1e", ".0%", ",.0f", ...); null for others.
    function pyFormat(plain, spec) {
      var text = plain.replace(/^'([^'\\]*)'$|^"([^"\\]*)"$/, "$1$2");
      if (!spec || spec === "s") return text;
      var x = Number(text), m = /^(,?)(?:\.(\d+))?([defg%]?)$/.exec(spec);
      if (!m || !isFinite(x) || !/^[-+]?[\d.]/.test(text)) return null;
      var p = m[2] === undefined ? 6 : Number(m[2]), type = m[3], out;
      var pad = function (s) { return s.replace(/e([+-])(\d)$/, "e$10$2"); };  // Python's two-digit exponent
      var round = function (y, digits, how) {  // y.toFixed or y.toExponential, but a tie goes to the even digit
        var long = y[how](Math.min(100, digits + 30)), at = long.indexOf(".") + 1 + digits;
        var tie = long.indexOf(".") >= 0 && /^50*(e|$)/.test(long.slice(at));
        var even = "02468".indexOf(long.charAt(digits ? at - 1 : at - 2)) >= 0;
        if (!tie || !even) return y[how](digits);  // JavaScript rounds a tie away from zero
        var exponent = long.indexOf("e") < 0 ? "" : long.slice(long.indexOf("e"));
        return long.slice(0, digits ? at : at - 1) + exponent;
      };
      if (type === "f") out = round(x, p, "toFixed");
      else if (type === "%") out = round(100 * x, p, "toFixed") + "%";
      else if (type === "e") out = pad(round(x, p, "toExponential"));
      else if (type === "d") out = String(Math.trunc(x));  // MyST-NB takes int(value)
      else {  // "g" (and no type with a precision): fixed or exponent notation, trailing zeros dropped
        p = Math.max(p, 1);
        var exp = x === 0 ? 0 : Number(round(x, p - 1, "toExponential").split("e")[1]);
        out = exp >= -4 && exp < p ? round(x, p - 1 - exp, "toFixed") : pad(round(x, p - 1, "toExponential"));
        var parts = out.split("e");
        if (parts[0].indexOf(".") >= 0) parts[0] = parts[0].replace(/\.?0+$/, "");
        out = parts.join("e");
      }
      if (m[1]) out = out.replace(/^(-?\d+)/, function (int) { return int.replace(/\B(?=(\d{3})+$)/g, ","); });
      return out;
    }
    function glued(widget) {  // name -> text/plain of every value glued in the notebook's outputs (MyST-NB's glue)
      var values = new Map(), cells = widget.content && widget.content.model && widget.content.model.cells;
      for (var i = 0; cells && i < cells.length; i++) {
        var outputs = cells.get(i).outputs;
        for (var j = 0; outputs && j < outputs.length; j++) {
          var output = outputs.get(j), scrap = output.metadata && output.metadata.scrapbook;
          var plain = scrap && output.data[(scrap.mime_prefix || "") + "text/plain"];
          if (scrap && typeof plain === "string") values.set(scrap.name, plain);
        }
      }
      return values;
    }
    function fillGlue(node, values) {
      var name = node.getAttribute("data-glue-name"), plain = values.get(name);
      var text = plain === undefined ? null : pyFormat(plain, node.getAttribute("data-glue-spec"));
      text = text === null ? "(see the output of the cell that computes " + name + ")" : text;
      if (node.textContent !== text) node.textContent = text;  // no change, no mutation: passes come to rest
      node.classList.toggle("tippetop-glue-pending", plain === undefined);
    }

    function pass() {
      scheduled = false;
      Array.from(app.shell.widgets("main")).forEach(function (widget) {
        var file = widget.context && widget.context.path;
        if (!file) return;
        try {
          widget.node.querySelectorAll(".jp-RenderedMarkdown code").forEach(function (code) {
            var before = code.previousSibling, match = before && before.nodeType === 3 && ROLE.exec(before.data);
            if (!match || code.closest("pre")) return;
            before.data = before.data.slice(0, match.index);
            code.replaceWith(render(match[1], code.textContent, file));
          });
          widget.node.querySelectorAll(".jp-RenderedMarkdown p").forEach(function (par) {
            var first = par.firstChild, match = first && first.nodeType === 3 && TARGET.exec(first.data);
            if (!match) return;
            first.data = first.data.slice(match[0].length);
            if (!par.textContent.trim() && !par.querySelector("img")) par.style.display = "none";
          });
          widget.node.querySelectorAll(".jp-RenderedMarkdown mjx-container[display='true']").forEach(function (math) {
            var after = math.nextSibling, match = after && after.nodeType === 3 && EQ_LABEL.exec(after.data);
            if (!match) return;
            after.data = after.data.slice(match[0].length);
            var label = span("(" + match[1] + ")", "tippetop-eq-label");
            after.parentNode.insertBefore(label, after);
            paperNumbers(dirname(file)).then(function (numbers) {
              if (numbers[match[1]]) label.textContent = numbers[match[1]];
            });
          });
          var pending = widget.node.querySelectorAll(".tippetop-glue");
          if (pending.length) {
            var values = glued(widget);
            pending.forEach(function (node) { fillGlue(node, values); });
          }
        } catch (err) {  // a widget in the middle of being disposed: the next pass sees it settled
        }
      });
    }
    var scheduled = false;
    new MutationObserver(function () {
      if (!scheduled) { scheduled = true; setTimeout(pass, 150); }
    }).observe(document.body, {childList: true, subtree: true});  // a cell rendered (again), an output, typeset math

    document.addEventListener("click", function (event) {  // a role's link opens its chapter as a notebook
      var link = event.target.closest && event.target.closest("a[data-tippetop-open]");
      if (!link) return;
      event.preventDefault();
      event.stopPropagation();
      app.commands.execute("docmanager:open", {path: link.getAttribute("data-tippetop-open"), factory: FACTORY});
    }, true);
    var style = document.createElement("style");
    style.textContent = ".tippetop-glue-pending { font-style: italic; color: var(--jp-content-font-color2); }\n"
      + ".tippetop-eq-label { display: block; text-align: right; }";  // an equation's number, as the book sets it
    document.head.appendChild(style);
  }

  var plugin = {
    id: "tippetop-chapters:plugin",
    description: "Open the tippetop book's chapters (lower-case *.md) as Jupytext notebooks on a double-click, "
      + "and show the MyST roles of their prose readably.",
    autoStart: true,
    activate: function (app) {
      app.docRegistry.addFileType({
        name: "tippetop-chapter",
        displayName: "Chapter of the tippetop book (MyST notebook)",
        contentType: "notebook",
        fileFormat: "text",
        mimeTypes: ["text/markdown"],
        extensions: [],  // only the pattern: README.md keeps the "markdown" type alone
        pattern: "^[a-z][a-z0-9_]*\\.md$"
      }, [FACTORY]);
      roles(app);
    }
  };
  return {
    init: function () {},
    get: function () {
      return Promise.resolve(function () { return { __esModule: true, default: plugin }; });
    }
  };
})();
