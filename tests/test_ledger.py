"""The ledger's bookkeeping: the paper's labels and printed numbers, and the rows that checks record."""

import json
from pathlib import Path

import pytest

from tippetop import ledger

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
TEX = ROOT.parent / "shared" / "paper" / "inverting-tippe-top.tex"


def test_stored_labels_are_the_papers_forty():
    labels = (BOOK / "_data" / "paper_labels.txt").read_text().split()
    assert len(labels) == 40 and len(set(labels)) == 40
    if TEX.exists():
        assert ledger.paper_labels(TEX.read_text(encoding="utf-8")) == labels


def test_stored_numbers_cover_every_label_and_match_the_source():
    labels = (BOOK / "_data" / "paper_labels.txt").read_text().split()
    numbers = ledger.paper_numbers()
    assert list(numbers) == labels
    equations = [v for v in numbers.values() if v.startswith("(")]
    assert equations == [f"({i})" for i in range(1, 33)]  # consecutive, in the order of the source
    assert [v for v in numbers.values() if v.startswith("Fig.")] == ["Fig. 1", "Fig. 2", "Fig. 3"]
    if TEX.exists():
        assert ledger.paper_numbers_from_tex(TEX.read_text(encoding="utf-8")) == numbers


def test_numbering_rules_on_a_small_source():
    tex = r"""
\begin{gather}\label{a} x \\ y \nonumber \\ z \label{b}\end{gather}
\begin{gather*} w \end{gather*}
\begin{figure}\caption{c}\label{f1}\end{figure}
\begin{proposition}\label{p1} text \begin{gather} q \label{c}\end{gather}\end{proposition}
\begin{example}\label{e1}\end{example}
\begin{gather} u \nonumber \\ v \label{d} \end{gather}
%\begin{gather}\label{commented}\end{gather}
"""
    assert ledger.paper_numbers_from_tex(tex) == {
        "a": "(1)", "b": "(2)", "f1": "Fig. 1", "p1": "Proposition 1", "c": "(3)", "e1": "Example 1", "d": "(4)"}


def test_commented_labels_do_not_count():
    tex = "\\begin{gather}%\\label{A}\n x \\label{B} % \\label{C}\n\\end{gather}\n% \\label{D}\n"
    assert ledger.paper_labels(tex) == ["B"]


def test_a_failing_check_raises_and_records_nothing(tmp_path):
    book = ledger.Ledger("model", tmp_path)
    with pytest.raises(AssertionError, match="check failed"):
        book.check("ddth3", "claim", "method", False)
    assert ledger.recorded_rows(tmp_path) == []


def test_a_passing_check_is_recorded_with_the_printed_number(tmp_path):
    book = ledger.Ledger("model", tmp_path)
    row = book.check("ddth3", "the equation", "SymPy", True, value="0")
    assert row.item == "(3)" and row.anchor == "check-ddth3"
    assert ledger.recorded_rows(tmp_path) == [row]
    assert "✔" in row._repr_markdown_()
    ledger.Ledger("model", tmp_path)  # a re-run of the chapter starts its rows afresh
    assert ledger.recorded_rows(tmp_path) == []


def test_bad_rows_are_refused(tmp_path):
    book = ledger.Ledger("model", tmp_path)
    with pytest.raises(ValueError, match="not a label of the paper"):
        book.check("no_such_label", "c", "m", True)
    with pytest.raises(ValueError, match="names its erratum"):
        book.check("ddth3", "c", "m", True, outcome="differs")
    with pytest.raises(ValueError, match="outcome"):
        book.check("ddth3", "c", "m", True, outcome="maybe")
    with pytest.raises(TypeError, match="passed must be a bool"):
        book.check("ddth3", "c", "m", 1.0)
    with pytest.raises(ValueError, match="chapter"):
        ledger.Ledger("../x", tmp_path)


def test_problems_names_every_unchecked_label(tmp_path):
    book = ledger.Ledger("model", tmp_path)
    book.check("ddth3", "c", "m", True)
    book.check("ex2", "c", "m", True, item="Example 2", outcome="differs", erratum="erratum-2")
    rows = ledger.recorded_rows(tmp_path)
    assert ledger.problems(rows, ["ddth3", "ddph3"]) == ["paper label 'ddph3' has no executed check"]
    md = ledger.ledger_markdown(rows, [("model", "The model")], ["ddth3"])
    assert "{ref}`(3) <check-ddth3>`" in md and "{ref}`erratum <erratum-2>`" in md and ".ledger-differs" in md


def test_an_erratum_without_a_differs_row_is_a_problem(tmp_path):
    book = ledger.Ledger("model", tmp_path)
    book.check("ddth3", "c", "m", True)
    book.check("ex2", "c", "m", True, item="Example 2", outcome="differs", erratum="erratum-2")
    rows = ledger.recorded_rows(tmp_path)
    targets = {"erratum-2", "erratum-10", "erratum-9"}
    assert ledger.problems(rows, ["ddth3"], errata_targets=targets) == [
        "erratum-9 of the errata page has no 'differs' row: no check records its evidence",
        "erratum-10 of the errata page has no 'differs' row: no check records its evidence"]
    assert ledger.problems(rows, ["ddth3"], errata_targets={"erratum-2"}) == []


def test_book_chapters_in_reading_order():
    chapters = ledger.book_chapters(ROOT / "_toc.yml")
    assert chapters[0][0] == "intro" and ("ledger", "Verification ledger") in chapters
    assert json.loads((BOOK / "_data" / "paper_numbers.json").read_text())["quadplot"] == "Fig. 3"


# --- the manifest: a check that did not run, ran twice, is not listed, or ran on other code fails ---

CHAPTER_MD = """---
kernelspec: {{name: python3}}
---
# A chapter

```{{code-cell}} ipython3
x = {x}
```
"""


def _chapter(tmp_path, x=1):
    src = tmp_path / "book" / "model.md"
    src.parent.mkdir(exist_ok=True)
    src.write_text(CHAPTER_MD.format(x=x), encoding="utf-8")
    return src


def _run(tmp_path, *, skip_second=False, twice=False, extra=False):
    """A run of the chapter: three checks of (3), (4) and (3) again, as the chapter's cells would make them."""
    book = ledger.Ledger("model", tmp_path / "checks", source=tmp_path / "book" / "model.md")
    book.check("ddth3", "c", "m", True)
    if not skip_second:  # a check behind an `if`
        book.check("ddph3", "c", "m", True)
    book.check("ddth3", "c2", "m2", True)
    if twice:  # a reader runs the last cell again in the same kernel
        book.check("ddth3", "c2", "m2", True)
    if extra:
        book.check("dot_om3", "c", "m", True)
    return ledger.recorded_rows(tmp_path / "checks")


def _problems(tmp_path, rows, labels=("ddth3", "ddph3")):
    mans = ledger.manifests(tmp_path / "manifests")
    return ledger.problems(rows, list(labels), mans,
                           chapter_hashes=ledger.current_chapter_hashes({"model"}, tmp_path / "book"),
                           library=ledger.library_hash())


@pytest.fixture
def manifest(tmp_path):
    """A chapter, one clean run of it, and the manifest written from that run."""
    _chapter(tmp_path)
    rows = _run(tmp_path)
    ledger.write_manifests(rows, tmp_path / "manifests")
    return tmp_path


def test_a_clean_run_matches_its_manifest(manifest):
    man = ledger.read_manifest(manifest / "manifests" / "model.checks")
    assert man.ids == ("ddth3", "ddph3", "ddth3#2")
    assert _problems(manifest, ledger.recorded_rows(manifest / "checks")) == []


def test_a_skipped_check_fails(manifest):
    # fails even where the label is not the paper's, or is checked elsewhere: the manifest lists the check
    assert _problems(manifest, _run(manifest, skip_second=True), labels=("ddth3",)) == [
        "check 'ddph3' of 'model' did not run: its manifest lists it, and no row was recorded (skipped or deleted)"]


def test_a_removed_check_fails(manifest):
    rows = [r for r in _run(manifest) if r.id != "ddth3#2"]
    found = _problems(manifest, rows)
    assert len(found) == 1 and "'ddth3#2' of 'model' did not run" in found[0]


def test_a_duplicated_check_fails(manifest):
    found = _problems(manifest, _run(manifest, twice=True))
    assert len(found) == 1 and "'ddth3#3' of 'model' is duplicated" in found[0]
    rows = _run(manifest)
    found = _problems(manifest, rows + rows[:1])  # the same row twice on disk
    assert len(found) == 1 and "'ddth3' of 'model' is duplicated: recorded 2 times" in found[0]


def test_a_check_missing_from_the_manifest_fails(manifest):
    found = _problems(manifest, _run(manifest, extra=True))
    assert len(found) == 1 and "'dot_om3' of 'model' is not in its manifest" in found[0]


def test_a_chapter_that_did_not_run_fails(manifest):
    (manifest / "checks" / "model.jsonl").unlink()
    found = _problems(manifest, [])
    assert "chapter 'model' recorded no checks; its manifest lists 3 (the chapter did not run, or its rows were " \
           "cleared)" in found


def test_rows_of_other_chapter_code_are_stale(manifest):
    rows = ledger.recorded_rows(manifest / "checks")
    _chapter(manifest, x=2)  # the chapter's code changed after its rows were recorded
    found = _problems(manifest, rows)
    assert len(found) == 1 and found[0].startswith("rows of 'model' are stale: recorded by other code of the chapter")
    _chapter(manifest, x=1)
    assert _problems(manifest, rows) == []
    _chapter(manifest, x=1)
    with open(manifest / "book" / "model.md", "a", encoding="utf-8") as f:
        f.write("\nMore prose only: the rows stay current.\n")
    assert _problems(manifest, rows) == []


def test_rows_of_other_library_code_are_stale(manifest, tmp_path):
    rows = ledger.recorded_rows(manifest / "checks")
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "a.py").write_text("x = 1\n")
    other = ledger.library_hash(package)
    assert other != ledger.library_hash()
    found = ledger.problems(rows, ["ddth3", "ddph3"], ledger.manifests(manifest / "manifests"), library=other)
    assert len(found) == 1 and found[0].startswith("rows of 'model' are stale: recorded with other library code")
    (package / "a.py").write_text("x = 2\n")
    assert ledger.library_hash(package) != other


def test_configuration_rows_are_not_verified_numbers(manifest):
    path = manifest / "manifests" / "model.checks"
    path.write_text(path.read_text().replace("ddph3\n", "ddph3 configuration\n"))
    rows = ledger.recorded_rows(manifest / "checks")
    mans = ledger.manifests(manifest / "manifests")
    assert [ledger.is_configuration(r, mans) for r in rows] == [False, True, False]
    assert _problems(manifest, rows) == [
        "paper label 'ddph3' is checked only by configuration rows, not by a verified number"]
    md = ledger.ledger_markdown(rows, [("model", "The model")], ["ddth3", "ddph3"], mans)
    assert md.count(".ledger-config") == 1
    # rewriting the manifest from a run keeps the mark
    ledger.write_manifests(rows, manifest / "manifests")
    assert ledger.read_manifest(path).configuration == {"ddph3"}


def test_bad_manifest_lines_are_refused(tmp_path):
    path = tmp_path / "x.checks"
    for text in ("ddth3 maybe\n", "ddth3\nddth3\n", "ddth3#1\n", "a b c\n"):
        path.write_text(text)
        with pytest.raises(ValueError, match="x.checks"):
            ledger.read_manifest(path)


def test_every_chapter_that_records_checks_has_a_manifest():
    chapters = {p.stem for p in BOOK.glob("*.md") if 'Ledger("' in p.read_text(encoding="utf-8")}
    mans = ledger.manifests()
    assert chapters == set(mans), f"chapters without a manifest: {chapters - set(mans)}; manifests without a " \
                                  f"chapter: {set(mans) - chapters}"
    for chapter, man in mans.items():
        assert f'Ledger("{chapter}")' in (BOOK / f"{chapter}.md").read_text(encoding="utf-8")
        assert man.ids, chapter
    # the configuration marks: the two rows whose method says they only compare inputs with the printed values
    marked = {(c, i) for c, m in mans.items() for i in m.configuration}
    assert marked == {("oscillation", "number-fig3-parameters"), ("period", "number-prop4-delta")}


def test_recorded_rows_of_the_book_pass_the_audit():
    """After a build or a run of the chapters, the rows on disk are those of the current code."""
    checks = BOOK / "_checks"
    if not any(checks.glob("*.jsonl")):
        pytest.skip("no recorded checks: build the book or run its chapters first")
    assert ledger.audit(checks) == []


# --- the errata page and the counts that the ledger and the introduction show ---

def test_errata_are_read_from_the_errata_page():
    found = ledger.errata()
    text = (BOOK / "errata.md").read_text(encoding="utf-8")
    boxes = text.count(":class: erratum")  # every erratum box of the page
    assert len(found) == boxes and [e.number for e in found] == list(range(1, boxes + 1))
    assert all(f"({e.target})=" in text for e in found)
    assert {e.kind for e in found} <= {line[3:].strip() for line in text.splitlines() if line.startswith("## ")}


def _synthetic_rows(tmp_path):
    book = ledger.Ledger("model", tmp_path, source=BOOK / "model.md")
    book.check("rational_convex", "c", "m", True)
    book.check("local_min", "c", "m", True)
    book.check("ddth3", "c", "m", True, outcome="differs", erratum="erratum-2")
    book.check("x-prop4", "c", "m", True, item="Proposition 4", outcome="differs", erratum="erratum-6")
    other = ledger.Ledger("atlas", tmp_path, source=BOOK / "atlas.md")
    other.check("atlas-threshold", "c", "m", True, item="Section 2: the threshold")
    other.check("atlas-x", "c", "m", True, item="another", outcome="differs", erratum="erratum-6")
    return ledger.recorded_rows(tmp_path)


def _numbers(text: str) -> list[int]:
    import re

    return [int(n) for n in re.findall(r"(?<![\w.#-])(\d+)(?![\w.-])", re.sub(r"\{[a-z]+\}`[^`]*`", "", text))]


def test_the_glance_counts_are_those_of_the_rows(tmp_path):
    rows = _synthetic_rows(tmp_path)
    errata_list = ledger.errata()
    chapters = ledger.book_chapters(ROOT / "_toc.yml")
    parts = ledger.book_parts(ROOT / "_toc.yml")
    text = ledger.glance_markdown(rows, errata_list, chapters, parts, {})
    lines = text.splitlines()
    assert "2 of 3 hold as stated" in lines[0] and "**1 does not**" in lines[0]
    assert "{ref}`Proposition 4 <check-x-prop4>`" in lines[0].split("does not")[1]
    kinds = {}
    for e in errata_list:
        kinds[e.kind] = kinds.get(e.kind, 0) + 1
    assert _numbers(lines[1]) == [len(errata_list), *kinds.values(), 3]
    assert _numbers(lines[2]) == [1, 2, 2]  # atlas is a chapter of the part "Beyond the paper"
    assert _numbers(lines[3]) == [6, 2, 6, 0]


def test_the_glance_and_summary_of_the_recorded_rows_agree_with_them():
    checks = BOOK / "_checks"
    rows = ledger.recorded_rows(checks) if checks.is_dir() else []
    if not rows:
        pytest.skip("no recorded checks: build the book or run its chapters first")
    errata_list = ledger.errata()
    mans = ledger.manifests()
    chapters = ledger.book_chapters(ROOT / "_toc.yml")
    n_config = sum(ledger.is_configuration(r, mans) for r in rows)
    n_diff = sum(r.outcome == "differs" for r in rows)
    glance = ledger.glance_markdown(rows, errata_list, chapters, ledger.book_parts(ROOT / "_toc.yml"), mans)
    last = glance.splitlines()[-1]
    assert _numbers(last) == [len(rows), len({r.chapter for r in rows}), len(rows) - n_config, n_config]
    assert f"**{len(errata_list)} errata**" in glance and f"; {n_diff} checks record the differences" in glance
    summary = ledger.summary_markdown(rows, errata_list, chapters, mans)
    assert f"**{len(rows)} checks ran**" in summary and f"**{n_diff} of them show the printed paper wrong**" in summary
    assert f"**{len(errata_list)} errata**" in summary
    table = [line for line in summary.splitlines() if line.startswith("| [{ref}`Erratum ")]
    assert len(table) == len(errata_list)


# --- Proposition 2: its check of delta_1 fails when the library's formula changes ---

def _delta_one_cell() -> str:
    text = (BOOK / "proposition2.md").read_text(encoding="utf-8")
    after = text.split("(check-number-delta-one)=", 1)[1]
    return after.split("```{code-cell} ipython3\n", 1)[1].split("\n```", 1)[0]


def _run_delta_one_cell(tmp_path):
    import numpy as np
    import sympy as sp

    import tippetop as tt
    from tippetop.symbolic import SYM

    top = tt.TippeTop.example1()
    namespace = {"np": np, "sp": sp, "tt": tt, "S": SYM, "alpha": SYM.alpha, "gamma": SYM.gamma, "lam": SYM.lam,
                 "top": top, "lam2": 2 * top.lambda_thres,
                 "ledger": ledger.Ledger("proposition2", tmp_path, source=BOOK / "proposition2.md")}
    code = "\n".join(line for line in _delta_one_cell().splitlines() if not line.startswith(":tags:"))
    exec(compile(code, "proposition2.md: check-number-delta-one", "exec"), namespace)  # noqa: S102 (the chapter cell)
    return ledger.recorded_rows(tmp_path)


def test_the_delta_one_check_holds(tmp_path):
    rows = _run_delta_one_cell(tmp_path)
    assert [r.id for r in rows] == ["number-delta-one"] and rows[0].outcome == "holds"


@pytest.mark.parametrize("factor", [lambda al: 1 - al, lambda al: 1.0, lambda al: 1 + 2 * al])
def test_the_delta_one_check_fails_on_a_changed_formula(tmp_path, monkeypatch, factor):
    import numpy as np

    import tippetop as tt

    def mutant(top, lam):
        return np.asarray(top.gamma * factor(top.alpha) * np.asarray(lam, dtype=float))

    monkeypatch.setattr(tt, "delta_one", mutant)
    with pytest.raises(AssertionError, match="check failed"):
        _run_delta_one_cell(tmp_path)


def test_the_introduction_types_no_speed_up_and_has_the_results_box():
    intro = (BOOK / "intro.md").read_text(encoding="utf-8")
    assert "times faster" not in intro
    assert "```{results-at-a-glance}" in intro.split("\n## ", 1)[0]  # before the first section


# --- the build: a chapter whose rows are not current is read (and so run) again, its rows cleared ---

def _fake_app(tmp_path):
    from types import SimpleNamespace

    return SimpleNamespace(srcdir=str(tmp_path), outdir=str(tmp_path / "_build" / "html"),
                           config=SimpleNamespace(nb_execution_mode="off", nb_execution_cache_path=""))


def test_the_build_reruns_a_chapter_whose_rows_are_not_current(manifest, monkeypatch):
    import sys
    from types import SimpleNamespace

    monkeypatch.syspath_prepend(str(ROOT / "_ext"))
    sys.modules.pop("tippetop_ledger", None)
    import tippetop_ledger

    (manifest / "book" / "_manifests").mkdir()
    for f in (manifest / "manifests").iterdir():
        (manifest / "book" / "_manifests" / f.name).write_text(f.read_text())
    monkeypatch.setenv("TIPPETOP_CHECKS_DIR", str(manifest / "checks"))
    app = _fake_app(manifest)
    env = SimpleNamespace(found_docs={"book/model", "book/intro", "book/ledger"})
    _run(manifest)
    assert tippetop_ledger._stale_chapters(app) == []
    # nothing changed: nothing is read
    assert tippetop_ledger.refresh_stale(app, env, set(), set(), set()) == []
    # a chapter changed: the pages that render its rows are read again, after it
    assert tippetop_ledger.refresh_stale(app, env, set(), {"book/model"}, set()) == ["book/intro", "book/ledger"]
    docs = ["book/ledger", "book/model", "book/intro"]
    tippetop_ledger.ledger_last(app, env, docs)
    assert docs == ["book/model", "book/intro", "book/ledger"]
    # a skipped check, and then rows of other code: the chapter is read again and its rows are cleared
    for broken in (lambda: _run(manifest, skip_second=True), lambda: _chapter(manifest, x=3)):
        _chapter(manifest, x=1)
        _run(manifest)
        broken()
        assert tippetop_ledger._stale_chapters(app) == ["model"]
        assert tippetop_ledger.refresh_stale(app, env, set(), set(), set()) == ["book/intro", "book/ledger",
                                                                                "book/model"]
        assert not (manifest / "checks" / "model.jsonl").exists()


def test_a_stale_chapter_loses_its_cached_execution(tmp_path, monkeypatch):
    import sys
    from types import SimpleNamespace

    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    monkeypatch.syspath_prepend(str(ROOT / "_ext"))
    sys.modules.pop("tippetop_ledger", None)
    import tippetop_ledger

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x = 1")])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    cache = get_cache(str(tmp_path / "cache"))
    for uri in ("/elsewhere/book/model.md", "/elsewhere/book/period.md"):
        cache.cache_notebook_bundle(CacheBundleIn(nb, uri), check_validity=False, overwrite=True)
        nb.cells[0].source += "\n"  # another notebook
    app = SimpleNamespace(config=SimpleNamespace(nb_execution_mode="cache",
                                                 nb_execution_cache_path=str(tmp_path / "cache")),
                          outdir=str(tmp_path / "html"))
    tippetop_ledger._drop_cached_execution(app, ["book/model"])
    assert [r.uri for r in get_cache(str(tmp_path / "cache")).list_cache_records()] == ["/elsewhere/book/period.md"]
