"""The model chapter live in JupyterLab: a slider moves and the figure changes.

Starts ``jupyter lab`` on 127.0.0.1 (a free port, a random token) with its root in a temporary
directory holding a copy of ``book/model.md``, opens that file as a notebook through jupytext
(JupyterLab's "Open With -> Jupytext Notebook", through the docmanager:open command), runs all
cells, then presses the right-arrow key on the theta slider's handle and asserts that the
explorer's image (an ipywidgets.Image showing a PNG) got a new ``src``, that the slider moved, and
that the console shows no error. Headless Debian chromium, driven by Playwright, as in test_site.py.

And what a reader gets with no extra step: README command 1 installs the small JupyterLab extension
``.ci/jupyterlab-chapters`` into the environment, so a double-click on ``book/period.md`` in the file
browser opens it as a notebook (jupytext) while ``README.md`` keeps the text editor, and once the
chapter's cells have run, the numbers its prose takes from them (``{glue:text}``, which JupyterLab shows
raw) are printed under the cells that compute them. And the numba cache is warm after command 1.

The same extension shows the MyST roles of a chapter's rendered Markdown readably: ``{doc}`model``` as a
link that opens ``book/model.md`` as a notebook, ``{paper}`ddth3``` as the paper's number, ``{cite}`` as
``[key]``, ``{glue:text}`` as the glued value formatted as the book formats it, and a display equation
labelled with a paper label shows the paper's number beside it. The JupyterLab started
here loads the extension from ``.ci/jupyterlab-chapters`` itself (``JUPYTER_PATH``, searched before the
environment), so it tests the source; ``test_command_1_installs_the_chapter_extension`` checks that the
environment's copy is the same. And a kernel of a Jupyter server says in one line when the numba cache
is cold (the first simulation then compiles for some 10 s), and says nothing when it is warm.
"""

from __future__ import annotations

import ast
import json
import os
import re
import secrets
import shutil
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest
from cpu_limit import cpu_limited
from playwright.sync_api import TimeoutError as PlaywrightTimeout
from playwright.sync_api import sync_playwright
from site_helpers import REPO, chromium, free_port, watch

CHAPTER = REPO / "book" / "model.md"
DOUBLE_CLICKED = REPO / "book" / "period.md"
WITH_ROLES = REPO / "book" / "intro.md"  # {doc}, {ref}, {paper}, {eq}, {numref}, {cite}, {py:func} in its prose
PAPER_NUMBERS = REPO / "book" / "_data" / "paper_numbers.json"
TEXT = REPO / "README.md"  # other Markdown: a double-click opens it in the editor, as JupyterLab always did
EXTENSION = REPO / ".ci" / "jupyterlab-chapters"  # README command 1 installs it into the environment:
INSTALLED = Path(sys.prefix) / "share" / "jupyter" / "labextensions" / "tippetop-chapters"
SLIDER = "θ (rad)"  # the description of TopExplorer's theta slider
FACTORY = "Jupytext Notebook"  # jupytext's "Open With" entry for text notebooks in JupyterLab 4


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A running JupyterLab serving a temporary copy of the chapter; yields (base URL, token)."""
    root = tmp_path_factory.mktemp("lab")
    (root / "book" / "_data").mkdir(parents=True)
    for chapter in (REPO / "book").glob("*.md"):  # every chapter: the targets of the roles' links
        shutil.copy2(chapter, root / "book" / chapter.name)
    shutil.copy2(PAPER_NUMBERS, root / "book" / "_data" / PAPER_NUMBERS.name)
    shutil.copy2(TEXT, root / TEXT.name)
    extensions = root / ".jupyter-path" / "labextensions"  # the extension's source, found before the installed copy
    shutil.copytree(EXTENSION, extensions / INSTALLED.name)
    settings = root / ".settings"  # a clean user-settings dir: no news pop-up, nothing from ~/.jupyter
    (settings / "@jupyterlab" / "apputils-extension").mkdir(parents=True)
    (settings / "@jupyterlab" / "apputils-extension" / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    token, port = secrets.token_hex(16), free_port()
    env = dict(os.environ, JUPYTERLAB_SETTINGS_DIR=str(settings),
               JUPYTERLAB_WORKSPACES_DIR=str(root / ".workspaces"), JUPYTER_RUNTIME_DIR=str(root / ".runtime"),
               JUPYTER_PATH=os.pathsep.join(filter(None, [str(extensions.parent), os.environ.get("JUPYTER_PATH")])))
    jupyter = Path(sys.executable).with_name("jupyter")
    log = open(root / "lab.log", "w")  # noqa: SIM115 - closed below
    proc = subprocess.Popen(
        [str(jupyter), "lab", "--no-browser", f"--port={port}", "--ServerApp.ip=127.0.0.1",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}", "--allow-root",
         "--LabApp.extension_manager=readonly",  # no PyPI queries from the extension manager
         "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
         "--LabApp.expose_app_in_browser=True"],
        cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(f"{base}api/status?token={token}", timeout=2):
                    break
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                if proc.poll() is not None or time.monotonic() > deadline:
                    log.flush()
                    pytest.fail("jupyter lab did not start:\n" + (root / "lab.log").read_text()[-3000:])
                time.sleep(0.3)
        yield base, token
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)
        log.close()



def _open_lab(browser, base: str, token: str):
    """A new page on JupyterLab with every plugin activated; returns (context, page, its PageLog)."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(60_000)
    log = watch(page)
    page.goto(f"{base}lab?token={token}&reset")
    page.wait_for_function("() => window.jupyterapp && window.jupyterapp.restored")
    page.evaluate("() => window.jupyterapp.restored.then(() => true)")  # all plugins activated
    return context, page, log


def _run_all(page, timeout: int) -> None:
    """Run all cells of the current notebook and wait until each code cell has run and the kernel is idle."""
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function("""() => {
        const nb = window.jupyterapp.shell.currentWidget;
        const ctx = nb.sessionContext;
        if (!ctx.session || !ctx.session.kernel || ctx.session.kernel.status !== 'idle') return false;
        const cells = [...nb.content.widgets].filter(c => c.model.type === 'code');
        return cells.length > 0 && cells.every(c => c.model.executionCount !== null);
    }""", timeout=timeout, polling=250)


# the roles of the chapters' prose; none may show raw in rendered Markdown
RAW_ROLE = re.compile(r"\{(?:doc|ref|numref|eq|paper|cite|glue(?::[a-z]+)?|prf:ref|py:[a-z]+)\}")
PROSE = """() => [...window.jupyterapp.shell.currentWidget.node.querySelectorAll('.jp-RenderedMarkdown')].map(md => {
    const copy = md.cloneNode(true);  // the prose only: a code block may show a directive's {name}
    copy.querySelectorAll('pre').forEach(pre => pre.remove());
    return copy.textContent;
}).join('\\n')"""
# the current notebook's prose once its rendered Markdown shows roles rewritten and none raw, else false
SETTLED = f"""() => {{
    const nb = window.jupyterapp.shell.currentWidget;
    if (!nb || !nb.node.querySelector('.jp-RenderedMarkdown .tippetop-role')) return false;
    const prose = ({PROSE})();
    return new RegExp({json.dumps(RAW_ROLE.pattern)}).test(prose) ? false : prose;
}}"""


def _title(chapter: Path) -> str:
    """A chapter's title: its first level-1 heading."""
    return next(line[2:].strip() for line in chapter.read_text(encoding="utf-8").splitlines() if line.startswith("# "))


def _open_chapter(page, chapter: Path) -> None:
    """Open book/<chapter> as a notebook (Open With -> Jupytext Notebook) and wait until its roles are rewritten."""
    page.evaluate(f"() => window.jupyterapp.commands.execute('docmanager:open', "
                  f"{{path: 'book/{chapter.name}', factory: '{FACTORY}'}})")
    page.locator(".jp-NotebookPanel").first.wait_for(state="visible")
    _wait_settled(page, chapter)


def _wait_settled(page, chapter: Path) -> str:
    """Wait until the current notebook's rendered Markdown shows no raw role and return its prose; fail naming the
    roles that stay raw (JupyterLab may render a cell again, e.g. when the kernel starts: the extension's next pass
    rewrites it)."""
    try:
        return page.wait_for_function(SETTLED, timeout=30_000, polling=250).json_value()
    except PlaywrightTimeout:
        raw = RAW_ROLE.findall(page.evaluate(PROSE))
        pytest.fail(f"{chapter.name} as a notebook: its roles are not rewritten; raw in its rendered Markdown: "
                    f"{raw[:12]}")


def test_slider_moves_the_model_figure(lab):
    base, token = lab
    with sync_playwright() as p, chromium(p) as browser:
        context, page, log = _open_lab(browser, base, token)
        # What a reader does: right-click book/model.md, Open With -> Jupytext Notebook.
        factories = page.evaluate(f"() => [...window.jupyterapp.docRegistry.preferredWidgetFactories("
                                  f"'book/{CHAPTER.name}')].map(f => f.name)")
        assert FACTORY in factories, f"JupyterLab offers {factories} for model.md: is jupytext's extension enabled?"
        page.evaluate(f"() => window.jupyterapp.commands.execute('docmanager:open', "
                      f"{{path: 'book/{CHAPTER.name}', factory: '{FACTORY}'}})")

        # The chapter opens as a notebook (jupytext), not in the text editor, with a kernel.
        panel = page.locator(".jp-NotebookPanel").first
        panel.wait_for(state="visible")
        page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
                               " && window.jupyterapp.shell.currentWidget.sessionContext"
                               " && window.jupyterapp.shell.currentWidget.sessionContext.session"
                               " && window.jupyterapp.shell.currentWidget.sessionContext.session.kernel")
        assert page.locator(".jp-NotebookPanel .jp-Cell").count() > 5, "model.md did not open as a notebook"

        _run_all(page, timeout=90_000)
        errors = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']"
                              ", .jp-RenderedText[data-mime-type='application/vnd.jupyter.error']")
        assert errors.count() == 0, "a cell of model.md raised:\n" + "\n".join(errors.all_inner_texts())[:2000]

        slider = page.locator(".widget-slider", has=page.locator(f"label:text-is('{SLIDER}')")).first
        slider.scroll_into_view_if_needed()
        box = slider.locator("xpath=ancestor::div[contains(@class,'widget-vbox')][1]").first
        image = box.locator("img").first
        image.wait_for(state="visible")
        page.wait_for_function("el => el.naturalWidth > 0 && el.src", arg=image.element_handle())
        src_before = image.get_attribute("src")
        readout = slider.locator(".widget-readout").first
        # the readout is filled in by the widget view a moment after the slider appears
        page.wait_for_function("el => el.textContent.trim() !== ''", arg=readout.element_handle())
        readout_before = readout.text_content().strip()

        handle = slider.locator(".noUi-handle").first
        handle.focus()
        for _ in range(10):
            handle.press("ArrowRight")
        page.wait_for_function("([el, s]) => el.getAttribute('src') !== s && el.naturalWidth > 0",
                               arg=[image.element_handle(), src_before], timeout=20_000)
        page.wait_for_function("([el, r]) => el.textContent.trim() !== '' && el.textContent.trim() !== r",
                               arg=[readout.element_handle(), readout_before], timeout=20_000)
        readout_after = readout.text_content().strip()
        assert float(readout_after) > float(readout_before), (readout_before, readout_after)
        assert image.get_attribute("src") != src_before
        problems = [m for m in log.problems() if "request leaving" in m or "uncaught" in m or "console error" in m]
        assert not problems, "\n".join(problems)
        context.close()


def test_command_1_installs_the_chapter_extension():
    files = sorted(p.relative_to(EXTENSION) for p in EXTENSION.rglob("*") if p.is_file())
    assert files, EXTENSION
    for rel in files:
        assert (INSTALLED / rel).is_file(), f"no {INSTALLED / rel}: README command 1 (bash .ci/build) installs {EXTENSION}"
        assert (INSTALLED / rel).read_bytes() == (EXTENSION / rel).read_bytes(), f"{INSTALLED / rel} is out of date"


def test_double_click_opens_a_chapter_as_a_notebook_showing_its_numbers(lab):
    base, token = lab
    with sync_playwright() as p, chromium(p) as browser:
        context, page, log = _open_lab(browser, base, token)
        # What a reader does: double-click the folder book, then the chapter.
        listing = page.locator(".jp-DirListing-content")
        listing.get_by_text("book", exact=True).dblclick()
        try:
            listing.get_by_text(DOUBLE_CLICKED.name, exact=True).dblclick()
        except Exception as exc:  # say what the file browser showed
            raise AssertionError(f"no {DOUBLE_CLICKED.name} in the file browser: "
                                 f"{listing.locator('.jp-DirListing-itemText').all_inner_texts()}") from exc
        panel = page.locator(".jp-NotebookPanel").first
        panel.wait_for(state="visible")
        assert page.locator(".jp-FileEditor").count() == 0, "the chapter opened in the text editor"
        factory = page.evaluate(f"() => window.jupyterapp.docRegistry.defaultWidgetFactory('{DOUBLE_CLICKED.name}').name")
        assert factory == FACTORY, factory
        # Other Markdown stays text: the default viewer of README.md is not jupytext's.
        other = page.evaluate(f"() => window.jupyterapp.docRegistry.defaultWidgetFactory('{TEXT.name}').name")
        assert other != FACTORY, f"{TEXT.name} would open as a notebook"
        page.wait_for_function("() => window.jupyterapp.shell.currentWidget.sessionContext.session"
                               " && window.jupyterapp.shell.currentWidget.sessionContext.session.kernel")
        page.wait_for_function("() => document.querySelectorAll('.jp-NotebookPanel .jp-Cell').length > 5")
        # Before the run the prose says where its numbers come from, not the raw role.
        prose = _wait_settled(page, DOUBLE_CLICKED)
        # A display equation labelled with a paper label shows the paper's number beside it, not the label.
        numbers = json.loads(PAPER_NUMBERS.read_text(encoding="utf-8"))
        labelled = re.findall(r"\$\$[ \t]*\(([^()\s]+)\)[ \t]*$", DOUBLE_CLICKED.read_text(encoding="utf-8"),
                              re.MULTILINE)
        assert any(label in numbers for label in labelled), labelled
        expected = [numbers.get(label, f"({label})") for label in labelled]
        script = ("e => JSON.stringify([...document.querySelectorAll('.jp-NotebookPanel .tippetop-eq-label')]"
                  ".map(n => n.textContent)) === JSON.stringify(e)")
        try:
            page.wait_for_function(script, arg=expected, timeout=20_000, polling=250)
        except PlaywrightTimeout:
            shown = page.locator(".jp-NotebookPanel .tippetop-eq-label").all_text_contents()
            pytest.fail(f"equation numbers beside the displays: {shown}, not the paper's {expected}")
        assert "(see the output of the cell that computes eps_max)" in prose
        _run_all(page, timeout=600_000)
        errors = page.locator(".jp-RenderedText[data-mime-type='application/vnd.jupyter.error']")
        assert errors.count() == 0, "a cell raised:\n" + "\n".join(errors.all_inner_texts())[:2000]
        # The prose says {glue:text}`eps_max:.4f` (shown raw); the cell that computes it prints the value.
        # textContent, not innerText: JupyterLab skips rendering the cells far from the view (content-visibility)
        outputs = "\n".join(page.locator(".jp-OutputArea-output").all_text_contents())
        glued = re.findall(r"\{glue:text\}`([A-Za-z0-9_]+)", DOUBLE_CLICKED.read_text(encoding="utf-8"))
        assert len(glued) > 10
        shown = {m.group(1): m.group(2) for m in re.finditer(r"^([A-Za-z0-9_]+) = (\S.*)$", outputs, re.MULTILINE)}
        missing = sorted(set(glued) - set(shown))
        assert not missing, f"glued numbers of the prose not shown in the notebook: {missing}"
        float(shown["eps_max"])  # a number, not a placeholder
        # And the prose shows each glued value as the book does: MyST-NB's format of the glued text/plain.
        _wait_settled(page, DOUBLE_CLICKED)
        page.wait_for_function("() => !document.querySelector('.jp-NotebookPanel .tippetop-glue-pending')",
                               timeout=10_000, polling=250)
        pasted = page.evaluate("""() => {
            const glued = {};
            for (const cell of window.jupyterapp.shell.currentWidget.content.model.cells) {
                for (let j = 0; cell.outputs && j < cell.outputs.length; j++) {
                    const out = cell.outputs.get(j), scrap = out.metadata && out.metadata.scrapbook;
                    if (scrap) glued[scrap.name] = out.data[(scrap.mime_prefix || '') + 'text/plain'];
                }
            }
            return [...document.querySelectorAll('.jp-NotebookPanel .tippetop-glue')].map(node =>
                [node.dataset.glueName, node.dataset.glueSpec, node.textContent, glued[node.dataset.glueName]]);
        }""")
        assert len(pasted) >= len(glued), (len(pasted), len(glued))
        wrong = []
        for name, spec, text, plain in pasted:
            value = ast.literal_eval(plain)  # as myst_nb.core.variables.format_plain_text reads it
            expected = str(value) if spec in ("", "s") else format(
                int(value) if spec[-1] == "d" else float(value) if spec[-1] in "efg%" else value, spec)
            if text != expected:
                wrong.append((name, spec, plain, text, expected))
        assert not wrong, f"glued values shown unlike the book (name, spec, glued, shown, book's): {wrong[:10]}"
        problems = [m for m in log.problems() if "request leaving" in m or "uncaught" in m]
        assert not problems, "\n".join(problems)
        context.close()


def test_a_chapter_shows_its_roles_readably_and_its_links_open_chapters(lab):
    """intro.md's prose, with {doc}, {ref}, {paper}, {eq}, {numref}, {cite} and {py:*} roles, reads as text and links:
    the paper's numbers from book/_data/paper_numbers.json, the chapters' titles, and a {doc} link opens its chapter
    as a notebook."""
    base, token = lab
    source = WITH_ROLES.read_text(encoding="utf-8")
    assert {"doc", "ref", "paper", "cite"} <= set(re.findall(r"\{([a-z:]+)\}`", source)), "intro.md lost its roles"
    numbers = json.loads(PAPER_NUMBERS.read_text(encoding="utf-8"))
    with sync_playwright() as p, chromium(p) as browser:
        context, page, log = _open_lab(browser, base, token)
        _open_chapter(page, WITH_ROLES)
        try:  # intro.md has no code, hence no kernel: say so if JupyterLab asks for one
            page.locator(".jp-Dialog button", has_text="No Kernel").click(timeout=10_000)
        except PlaywrightTimeout:
            pass
        paper = f"such as {numbers['ddth3']}"  # the source's words around {paper}`ddth3`
        try:
            page.wait_for_function(f"() => ({PROSE})().includes({json.dumps(paper)})", timeout=15_000, polling=250)
        except PlaywrightTimeout:
            prose = _wait_settled(page, WITH_ROLES)
            pytest.fail(f"{{paper}}`ddth3` is not the paper's number {numbers['ddth3']}: "
                        f"{prose[max(0, prose.find('such as') - 50):][:200]!r}")
        model_link = page.locator(f".jp-NotebookPanel a[data-tippetop-open='book/{CHAPTER.name}']").first
        page.wait_for_function("([el, t]) => el.textContent === t", arg=[model_link.element_handle(), _title(CHAPTER)],
                               timeout=15_000)  # {doc}`model`: the chapter's title, once read
        prose = _wait_settled(page, WITH_ROLES)
        assert paper in prose
        assert not re.search(r"^\([^()\s]+\)=$", prose, re.MULTILINE), "a MyST target line (label)= shows"
        for key in re.findall(r"\{cite\}`([^`]+)`", source):
            assert f"[{key}]" in prose, f"{{cite}}`{key}` not shown as [{key}]"
        errata = page.locator(".jp-NotebookPanel a[data-tippetop-open='book/errata.md']")
        assert errata.count() >= 2, "{doc}`errata` and {ref}`errata` are not links to the errata chapter"
        assert _title(REPO / "book" / "errata.md") in errata.all_text_contents()

        model_link.scroll_into_view_if_needed()
        model_link.click()
        page.wait_for_function(f"""() => {{
            const w = window.jupyterapp.shell.currentWidget;
            return w && w.context && w.context.path === 'book/{CHAPTER.name}'
                && w.node.classList.contains('jp-NotebookPanel')
                && w.node.querySelectorAll('.jp-Cell').length > 5;
        }}""", timeout=30_000)
        assert page.locator(".jp-FileEditor").count() == 0, "the link opened the chapter in the text editor"
        _wait_settled(page, CHAPTER)  # and the chapter it opened shows its roles readably too
        problems = [m for m in log.problems() if "request leaving" in m or "uncaught" in m or "console error" in m]
        assert not problems, "\n".join(problems)
        context.close()


COLD_NOTE = "import tippetop.notebook"


def _kernel_import(cache: Path | None) -> str:
    """What importing tippetop.notebook prints in a Jupyter server's kernel (JPY_SESSION_NAME set), with numba's
    cache in ``cache`` (None: where README command 1 warmed it)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env["JPY_SESSION_NAME"] = "chapter.md"
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = str(cache)
    done = subprocess.run([sys.executable, "-c", COLD_NOTE], capture_output=True, text=True, env=env, cwd=REPO,
                          check=True, preexec_fn=cpu_limited(120, grace=5))
    return done.stdout


def test_a_kernel_says_when_the_numba_cache_is_cold(tmp_path):
    """A chapter's first cell (it imports tippetop.notebook) says that the first simulation compiles, only when the
    numba cache is cold: an empty cache directory here, and nothing where README command 1 warmed the cache."""
    from tippetop.motion import FRICTION_LAWS

    cold = _kernel_import(tmp_path)
    assert "cache" in cold and "cold" in cold and " s of CPU" in cold, f"no note on a cold numba cache: {cold!r}"
    assert all(law in cold for law in FRICTION_LAWS), cold
    assert len(cold.strip().splitlines()) == 1, cold
    warm = _kernel_import(None)
    assert warm == "", f"a note on a cold cache where README command 1 warmed it (is it warm?): {warm!r}"


WARM = """
import time
import tippetop as tt
from tippetop.motion import FRICTION_LAWS
start = time.process_time()
for law in FRICTION_LAWS:
    tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 0.05, friction=law).locate("theta_dot")
print(time.process_time() - start)
"""


def test_the_numba_cache_is_warm_after_command_1():
    """A chapter's first figure comes in seconds: README command 1 compiled every friction law's integrator
    into the on-disk numba cache, so a fresh process's first runs load it (10 to 13 s of CPU a law to compile).
    The child may use 30 s of CPU in all (imports included; the kernel kills it past that), its runs 5 s."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    done = subprocess.run([sys.executable, "-c", WARM], capture_output=True, text=True, env=env, cwd=REPO,
                          preexec_fn=cpu_limited(30, grace=1), check=False)
    assert done.returncode == 0, (f"a fresh process's first runs did not finish within 30 s of CPU (exit code "
                                  f"{done.returncode}): is the numba cache warm? Run README command 1.\n{done.stderr[-2000:]}")
    cpu = float(done.stdout.split()[-1])
    assert cpu < 5, f"a fresh process's first run of each friction law took {cpu:.1f} s of CPU: the numba cache is cold"


# What running a chapter writes: its checks for the ledger, JupyterLab's checkpoints, MuJoCo's log, numba's cache,
# the build. None of it may show in a reader's `git status`.
WRITTEN = ["book/_checks/period.jsonl", "book/.ipynb_checkpoints/period-checkpoint.md", "MUJOCO_LOG.TXT",
           "book/MUJOCO_LOG.TXT", "tippetop/__pycache__/integrator._step-1.py311.nbi", "_build/html/index.html",
           "book/period.ipynb"]


def test_what_a_run_writes_is_git_ignored():
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
    done = subprocess.run(["git", "check-ignore", "--no-index", *WRITTEN], cwd=REPO, capture_output=True, text=True,
                          check=False)
    ignored = set(done.stdout.split())
    assert ignored == set(WRITTEN), f"not git-ignored: {sorted(set(WRITTEN) - ignored)}"
