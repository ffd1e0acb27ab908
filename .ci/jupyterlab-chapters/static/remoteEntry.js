// A JupyterLab 4 extension written by hand (no build step, no dependency): it registers the file type
// "tippetop-chapter" for Markdown files whose name is all lower case (book/model.md, book/period.md, ...; not
// README.md or CONTRIBUTING.md) with jupytext's "Jupytext Notebook" as its default viewer, so a double-click
// in the file browser opens a chapter as a notebook while other Markdown files open in the editor.
// JupyterLab loads it as a federated extension: a container with init() and get() on window._JUPYTERLAB.
// README command 1 (.ci/build) copies this directory to .venv/share/jupyter/labextensions/tippetop-chapters.
var _JUPYTERLAB = window._JUPYTERLAB = window._JUPYTERLAB || {};
_JUPYTERLAB["tippetop-chapters"] = (function () {
  var plugin = {
    id: "tippetop-chapters:plugin",
    description: "Open the tippetop book's chapters (lower-case *.md) as Jupytext notebooks on a double-click.",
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
      }, ["Jupytext Notebook"]);
    }
  };
  return {
    init: function () {},
    get: function () {
      return Promise.resolve(function () { return { __esModule: true, default: plugin }; });
    }
  };
})();
