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


def test_book_chapters_in_reading_order():
    chapters = ledger.book_chapters(ROOT / "_toc.yml")
    assert chapters[0][0] == "intro" and ("ledger", "Verification ledger") in chapters
    assert json.loads((BOOK / "_data" / "paper_numbers.json").read_text())["quadplot"] == "Fig. 3"
