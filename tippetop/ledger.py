"""The verification ledger: the paper's labels and printed numbers, and the rows that checks record.

The paper's LaTeX source labels 40 items (equations, figures, propositions, an example).
:func:`paper_labels` lists them and :func:`paper_numbers` gives the number the printed paper shows
for each: its document class (``sigma.cls``) numbers equations consecutively through the paper,
(1) to (32), and figures, propositions, examples and remarks each with a counter of their own
(Fig. 1-3, Propositions 1-4, Examples 1-2, Remark 1). The book ships both as data
(``book/_data/paper_labels.txt``, ``book/_data/paper_numbers.json``) and the tests regenerate them
from the source when it is at hand.

The ledger page is not typed: each chapter creates a :class:`Ledger` and every check it runs calls
:meth:`Ledger.check`, which asserts the check's own outcome (an ``AssertionError`` fails the cell,
the chapter and the build) and records a :class:`CheckRow` (the paper's item, what the paper
says, the method, the measured value, the tolerance, the outcome, the anchor of the cell) in
``<checks dir>/<chapter>.jsonl``. The ledger page reads the rows that ran (:func:`recorded_rows`),
renders them (:func:`ledger_markdown`) and asserts :func:`problems` is empty: every label of the
paper has at least one executed check, and every "differs" row names its erratum.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path

__all__ = [
    "OUTCOMES",
    "CheckRow",
    "Ledger",
    "book_chapters",
    "checks_dir",
    "ledger_markdown",
    "paper_labels",
    "paper_numbers",
    "paper_numbers_from_tex",
    "problems",
    "recorded_rows",
]

_LABEL = re.compile(r"\\label\{([^}]*)\}")
_DATA = Path(__file__).resolve().parent.parent / "book" / "_data"
OUTCOMES = ("holds", "differs")
_ID = re.compile(r"^[A-Za-z0-9_+\-.]+$")


def _strip_comments(tex: str) -> str:
    return "\n".join(re.split(r"(?<!\\)%", line, maxsplit=1)[0] for line in tex.splitlines())


def paper_labels(tex: str) -> list[str]:
    """The active ``\\label{...}`` names of a LaTeX source, in order: labels on commented-out
    lines or after a ``%`` on their line are not counted."""
    return _LABEL.findall(_strip_comments(tex))


_NUMBERED_MATH = ("equation", "gather", "align", "alignat", "multline", "eqnarray")
_COUNTED = {"figure": "Fig. {}", "proposition": "Proposition {}", "example": "Example {}", "remark": "Remark {}",
            "theorem": "Theorem {}", "lemma": "Lemma {}", "corollary": "Corollary {}", "definition": "Definition {}"}
_TOKEN = re.compile(r"\\begin\{(\w+)\}|\\end\{(\w+)\}|\\label\{([^}]*)\}|\\\\|\\nonumber|\\notag")


def paper_numbers_from_tex(tex: str) -> dict[str, str]:
    """The printed number of every label of a LaTeX source, as the paper shows it.

    Equations: every row of an unstarred ``equation``/``gather``/``align``/``alignat``/``multline``
    without ``\\nonumber`` takes the next number of one counter through the whole paper (the
    ``article`` class, which ``sigma.cls`` loads without ``\\numberwithin``), printed ``"(3)"``.
    Figures, propositions, examples and remarks each count on their own: ``"Fig. 1"``,
    ``"Proposition 2"``. Starred environments are unnumbered."""
    text = _strip_comments(tex)
    eq = 0
    counters: dict[str, int] = {}
    stack: list[tuple[str, int]] = []
    out: dict[str, str] = {}
    math: str | None = None
    row_unnumbered = False
    row_labels: list[str] = []

    def end_row() -> None:
        nonlocal eq, row_unnumbered, row_labels
        if not row_unnumbered:
            eq += 1
            out.update({label: f"({eq})" for label in row_labels})
        row_unnumbered, row_labels = False, []

    for m in _TOKEN.finditer(text):
        begin, end, label = m.groups()
        token = m.group(0)
        if begin is not None:
            if begin in _NUMBERED_MATH:
                math, row_unnumbered, row_labels = begin, False, []
            elif begin in _COUNTED:
                counters[begin] = counters.get(begin, 0) + 1
                stack.append((begin, counters[begin]))
        elif end is not None:
            if end in _NUMBERED_MATH and math == end:
                end_row()
                math = None
            elif end in _COUNTED and stack:
                stack.pop()
        elif label is not None:
            if math is not None:
                row_labels.append(label)
            elif stack:
                kind, n = stack[-1]
                out[label] = _COUNTED[kind].format(n)
            else:
                raise ValueError(f"label {label!r} is outside any numbered environment")
        elif token in ("\\nonumber", "\\notag"):
            row_unnumbered = math is not None or row_unnumbered
        elif token == "\\\\" and math is not None:
            end_row()
    return out


def paper_numbers() -> dict[str, str]:
    """The stored map from every label of the paper to its printed number (``book/_data/paper_numbers.json``)."""
    return json.loads((_DATA / "paper_numbers.json").read_text(encoding="utf-8"))


def checks_dir() -> Path:
    """Where chapters record their checks: ``$TIPPETOP_CHECKS_DIR``, else ``_checks`` in the working
    directory (``book/_checks`` when the book is built or tested: notebooks run in ``book/``)."""
    return Path(os.environ.get("TIPPETOP_CHECKS_DIR", Path.cwd() / "_checks"))


@dataclass(frozen=True)
class CheckRow:
    """One executed check: the paper's ``label`` (or the book's id of a printed claim), the text a
    reader sees for the item, the claim, the method, the measured value, the tolerance, the outcome,
    the erratum (for "differs"), and the chapter and anchor of the cell that ran it."""

    chapter: str
    label: str
    item: str
    claim: str
    method: str
    value: str
    tolerance: str
    outcome: str
    erratum: str
    anchor: str
    order: int

    def _repr_markdown_(self) -> str:
        mark = "✔" if self.outcome == "holds" else "✘ the paper's statement"
        value = f" Measured: {self.value}." if self.value else ""
        tol = f" Tolerance: {self.tolerance}." if self.tolerance else ""
        err = f" See {{ref}}`the erratum <{self.erratum}>`." if self.erratum else ""
        return f"**{mark} {self.outcome}** — {self.item}: {self.claim}. *{self.method}.*{value}{tol}{err}"


class Ledger:
    """A chapter's checks. Creating it clears the chapter's recorded rows; :meth:`check` asserts and records."""

    def __init__(self, chapter: str, directory: Path | str | None = None) -> None:
        if not isinstance(chapter, str) or not _ID.match(chapter):
            raise ValueError(f"chapter must be a page name such as 'period'; got chapter={chapter!r}")
        self.chapter = chapter
        self.path = Path(directory) if directory is not None else checks_dir()
        self.path.mkdir(parents=True, exist_ok=True)
        self.file = self.path / f"{chapter}.jsonl"
        self.file.write_text("", encoding="utf-8")
        self._numbers = paper_numbers()
        self._n = 0

    def check(self, label: str, claim: str, method: str, passed: bool, *, value: str = "", tolerance: str = "",
              anchor: str | None = None, outcome: str = "holds", erratum: str = "", item: str | None = None
              ) -> CheckRow:
        """Assert ``passed`` (the check's own computed outcome) and record the row.

        ``label`` is a label of the paper (the ledger then shows its printed number) or the book's
        id of a printed number or claim, with ``item`` the text a reader sees. ``outcome`` is
        "holds" or "differs" (the computation shows the paper's statement wrong; ``passed`` is then
        the computed evidence of the difference and ``erratum`` the target name of its erratum).
        ``anchor`` (default ``check-<label>``) is the MyST target placed before the checking cell."""
        if not isinstance(passed, (bool,)) and type(passed).__name__ != "bool_":
            raise TypeError(f"passed must be a bool computed by the check; got {type(passed).__name__}")
        if outcome not in OUTCOMES:
            raise ValueError(f"outcome must be one of {OUTCOMES}; got outcome={outcome!r}")
        if (outcome == "differs") != bool(erratum):
            raise ValueError(f"a 'differs' row names its erratum and only such a row does; got outcome={outcome!r}, "
                             f"erratum={erratum!r}")
        if erratum and not re.fullmatch(r"erratum-\d+", erratum):
            raise ValueError(f"erratum must name an entry of the errata page, 'erratum-N'; got erratum={erratum!r}")
        if not _ID.match(label):
            raise ValueError(f"label must be a paper label or an id of letters, digits and _+-.; got label={label!r}")
        if item is None:
            if label not in self._numbers:
                raise ValueError(f"label {label!r} is not a label of the paper: give item='...' for the book's own id")
            item = self._numbers[label]
        if not bool(passed):
            raise AssertionError(f"check failed: {item} ({label}): {claim} [{method}] value={value!r} "
                                 f"tolerance={tolerance!r}")
        row = CheckRow(self.chapter, label, item, claim, method, value, tolerance, outcome, erratum,
                       anchor or f"check-{label.replace('+', '-plus-')}", self._n)
        self._n += 1
        with self.file.open("a", encoding="utf-8") as f:
            f.write(json.dumps(asdict(row), ensure_ascii=False) + "\n")
        return row


def recorded_rows(directory: Path | str | None = None) -> list[CheckRow]:
    """Every row recorded by the chapters' :class:`Ledger` objects in ``directory`` (default :func:`checks_dir`)."""
    path = Path(directory) if directory is not None else checks_dir()
    rows: list[CheckRow] = []
    for file in sorted(path.glob("*.jsonl")):
        for line in file.read_text(encoding="utf-8").splitlines():
            if line.strip():
                rows.append(CheckRow(**json.loads(line)))
    return rows


def problems(rows: list[CheckRow], labels: list[str]) -> list[str]:
    """What is wrong with the recorded rows: a label of the paper with no executed check, a row of an
    unknown outcome, a "differs" row without its erratum."""
    checked = {r.label for r in rows}
    out = [f"paper label {lab!r} has no executed check" for lab in labels if lab not in checked]
    out += [f"row {r.label!r} ({r.chapter}) has outcome {r.outcome!r}" for r in rows if r.outcome not in OUTCOMES]
    out += [f"'differs' row {r.label!r} ({r.chapter}) names no erratum" for r in rows
            if r.outcome == "differs" and not r.erratum]
    return out


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def ledger_markdown(rows: list[CheckRow], chapters: list[tuple[str, str]], labels: list[str]) -> str:
    """The ledger as MyST: one table per chapter (``chapters`` gives (docname stem, title) in reading
    order), the paper's labelled items in the paper's order first, then the printed claims; the
    rows that differ are marked and link to their erratum."""
    order = {lab: i for i, lab in enumerate(labels)}
    out: list[str] = []
    for stem, title in chapters:
        mine = [r for r in rows if r.chapter == stem]
        if not mine:
            continue
        mine.sort(key=lambda r: (order.get(r.label, len(order)), r.order))
        n_diff = sum(r.outcome == "differs" for r in mine)
        out += [f"### {title}", "",
                f"{len(mine)} checks ran in {{doc}}`{stem}`" + (f", {n_diff} of them show the paper wrong." if n_diff
                                                                 else ", all of them hold."), "",
                "| item | the paper says | how the book checks it | measured | outcome |", "|---|---|---|---|---|"]
        for r in mine:
            # a link's text is plain (no math): an item with math gets the link beside it
            link = (f"{_cell(r.item)} ({{ref}}`check <{r.anchor}>`)" if any(ch in r.item for ch in "$`<>")
                    else f"{{ref}}`{_cell(r.item)} <{r.anchor}>`")
            measured = _cell(r.value) + (f" (tolerance {_cell(r.tolerance)})" if r.tolerance else "")
            if r.outcome == "differs":
                verdict = f"[**differs**]{{.ledger-differs}} {{ref}}`erratum <{r.erratum}>`"
            else:
                verdict = "[holds]{.ledger-holds}"
            out.append(f"| {link} | {_cell(r.claim)} | {_cell(r.method)} | {measured} | {verdict} |")
        out.append("")
    return "\n".join(out)


def book_chapters(toc: Path | str) -> list[tuple[str, str]]:
    """(docname stem, title) of every page of a Jupyter Book ``_toc.yml``, in reading order; the
    title is the first heading of the page (a line starting with "# ")."""
    import yaml

    toc = Path(toc)
    data = yaml.safe_load(toc.read_text(encoding="utf-8"))
    files: list[str] = [data["root"]]

    def walk(entries: list[dict]) -> None:
        for entry in entries:
            if "file" in entry:
                files.append(entry["file"])
            walk(entry.get("sections", []) + entry.get("chapters", []))

    walk(data.get("chapters", []))
    for part in data.get("parts", []):
        walk(part.get("chapters", []))
    out = []
    for f in files:
        path = toc.parent / f"{f}.md"
        title = next((line[2:].strip() for line in path.read_text(encoding="utf-8").splitlines()
                      if line.startswith("# ")), Path(f).name) if path.exists() else Path(f).name
        out.append((Path(f).name, title))
    return out
