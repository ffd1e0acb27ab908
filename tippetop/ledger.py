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

A ledger also notices what did *not* run. Each chapter has a manifest, ``book/_manifests/<chapter>.checks``
(:func:`read_manifest`), listing the id of every check it must record: the check's label, and
``label#2``, ``label#3`` for the second and third check of the same label in the chapter. A row
carries the hash of its chapter's code cells (:func:`chapter_hash`) and of the library's source
(:func:`library_hash`) at the time it ran; :func:`problems` then also reports a check of the manifest
with no row (skipped by an ``if``, or deleted), a check recorded more often than the manifest lists
it (a cell run twice), a check missing from the manifest, and a row recorded by different code
(stale). A manifest line ending in ``configuration`` marks a check that only reads a configured
constant or an input back: it is listed, but not counted as a verified number, and a paper label
checked only by such rows counts as unchecked. The errata page's entries (:func:`errata`) are read
from its source, so the ledger's summary (:func:`summary_markdown`) and the introduction's results
box (:func:`glance_markdown`) count the same errata as that page shows.

``python -m tippetop.ledger --write-manifests`` writes the manifests from the rows of a current
run (keeping the ``configuration`` marks); review the difference before committing it.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path

__all__ = [
    "CONFIGURATION",
    "OUTCOMES",
    "CheckRow",
    "Erratum",
    "Ledger",
    "Manifest",
    "audit",
    "book_chapters",
    "book_parts",
    "chapter_hash",
    "chapter_source",
    "checks_dir",
    "current_chapter_hashes",
    "errata",
    "glance_markdown",
    "is_configuration",
    "ledger_markdown",
    "library_hash",
    "manifests",
    "manifests_dir",
    "paper_labels",
    "paper_numbers",
    "paper_numbers_from_tex",
    "problems",
    "read_manifest",
    "recorded_rows",
    "summary_markdown",
    "write_manifests",
]

_LABEL = re.compile(r"\\label\{([^}]*)\}")
_PACKAGE = Path(__file__).resolve().parent
_BOOK = _PACKAGE.parent / "book"
_DATA = _BOOK / "_data"
OUTCOMES = ("holds", "differs")
_ID = re.compile(r"^[A-Za-z0-9_+\-.]+$")


def _strip_comments(tex: str) -> str:
    return "\n".join(re.split(r"(?<!\\)%", line, maxsplit=1)[0] for line in tex.splitlines())


def paper_labels(tex: str) -> list[str]:
    """The active ``\\label{...}`` names of a LaTeX source, in order: labels on commented-out
    lines or after a ``%`` on their line are not counted.

    Parameters
    ----------
    tex : str
        The LaTeX source text.

    Returns
    -------
    list of str
        The labels in order.
    """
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
    ``"Proposition 2"``. Starred environments are unnumbered.

    Parameters
    ----------
    tex : str
        The LaTeX source text.

    Returns
    -------
    dict
        label -> printed number.

    Raises
    ------
    ValueError
        If a label is outside any numbered environment.
    """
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
    """The stored map from every label of the paper to its printed number (``book/_data/paper_numbers.json``).

    Returns
    -------
    dict
        label -> printed number.
    """
    return json.loads((_DATA / "paper_numbers.json").read_text(encoding="utf-8"))


def checks_dir() -> Path:
    """Where chapters record their checks: ``$TIPPETOP_CHECKS_DIR``, else ``_checks`` in the working
    directory (``book/_checks`` when the book is built or tested: notebooks run in ``book/``).

    Returns
    -------
    pathlib.Path
        The folder.
    """
    return Path(os.environ.get("TIPPETOP_CHECKS_DIR", Path.cwd() / "_checks"))


_CODE_CELL = re.compile(r"^(`{3,}|~{3,})\{code-cell\}[^\n]*\n(.*?)^\1[ \t]*$", re.MULTILINE | re.DOTALL)


def chapter_hash(source: Path | str) -> str:
    """The hash of a MyST text notebook's code cells (their options and source, in order), 16 hex digits.

    Only code cells count: they are what a check runs, and what the execution cache keys on, so an
    edit of the prose alone leaves the chapter's recorded rows current.

    Parameters
    ----------
    source : str or pathlib.Path
        The MyST file.

    Returns
    -------
    str
        16 hex digits.
    """
    text = Path(source).read_text(encoding="utf-8")
    h = hashlib.sha256()
    for match in _CODE_CELL.finditer(text):
        h.update(match.group(2).strip().encode("utf-8") + b"\0")
    return h.hexdigest()[:16]


def library_hash(package: Path | str | None = None) -> str:
    """The hash of the library's source: every ``*.py`` file of the ``tippetop`` package (its path and
    content, in sorted order), 16 hex digits.

    Parameters
    ----------
    package : str or pathlib.Path, optional
        The package's folder (default this package).

    Returns
    -------
    str
        16 hex digits.
    """
    root = Path(package) if package is not None else _PACKAGE
    h = hashlib.sha256()
    for file in sorted(root.rglob("*.py")):
        if "__pycache__" in file.parts:
            continue
        h.update(file.relative_to(root).as_posix().encode("utf-8") + b"\0" + file.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def chapter_source(chapter: str) -> Path | None:
    """The MyST source of a chapter: ``<chapter>.md`` in the working directory (where a notebook runs),
    else in the book's folder beside the package; None if neither exists.

    Parameters
    ----------
    chapter : str
        The chapter (docname stem).

    Returns
    -------
    pathlib.Path or None
        The file, or None.
    """
    for folder in (Path.cwd(), _BOOK):
        path = folder / f"{chapter}.md"
        if path.is_file():
            return path
    return None


@dataclass(frozen=True)
class CheckRow:
    """One executed check: the paper's ``label`` (or the book's id of a printed claim), the text a
    reader sees for the item, the claim, the method, the measured value, the tolerance, the outcome,
    the erratum (for "differs"), and the chapter and anchor of the cell that ran it; ``id`` is the
    label, with ``#2``, ``#3`` for a label's later checks in the chapter, and ``chapter_hash`` and
    ``library_hash`` say which code recorded the row.

    Parameters
    ----------
    chapter : str
        The chapter (docname stem).
    label : str
        The paper's label, or the book's id of a printed claim.
    item : str
        The text a reader sees for the item.
    claim : str
        The claim.
    method : str
        How it is checked.
    value : str
        The measured value.
    tolerance : str
        The tolerance.
    outcome : str
        The outcome, one of ``OUTCOMES``.
    erratum : str
        The erratum's target (``erratum-N``) of a differing row, else ''.
    anchor : str
        The target in the chapter where the check is.
    order : int
        Its place in the chapter.
    id : str, optional
        The check's id.
    chapter_hash : str, optional
        The chapter's :func:`chapter_hash` when it was recorded.
    library_hash : str, optional
        The :func:`library_hash` when it was recorded.
    """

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
    id: str = ""
    chapter_hash: str = ""
    library_hash: str = ""

    def _repr_markdown_(self) -> str:
        mark = "✔" if self.outcome == "holds" else "✘ the paper's statement"
        value = f" Measured: {self.value}." if self.value else ""
        tol = f" Tolerance: {self.tolerance}." if self.tolerance else ""
        err = f" See {{ref}}`the erratum <{self.erratum}>`." if self.erratum else ""
        return f"**{mark} {self.outcome}** — {self.item}: {self.claim}. *{self.method}.*{value}{tol}{err}"


class Ledger:
    """A chapter's checks. Creating it clears the chapter's recorded rows; :meth:`check` asserts and records.

    ``source`` is the chapter's MyST file (default :func:`chapter_source`); its code cells' hash and the
    library's hash are recorded with every row, so that the ledger can tell a row of an earlier run.

    Parameters
    ----------
    chapter : str
        The chapter (docname stem).
    directory : str or pathlib.Path, optional
        The folder of the recorded rows (default :func:`checks_dir`).
    source : str or pathlib.Path, optional
        The chapter's MyST file (default :func:`chapter_source`).

    Raises
    ------
    ValueError
        If ``chapter`` is not a page name such as 'period'.
    """

    def __init__(self, chapter: str, directory: Path | str | None = None, *, source: Path | str | None = None
                 ) -> None:
        if not isinstance(chapter, str) or not _ID.match(chapter):
            raise ValueError(f"chapter must be a page name such as 'period'; got chapter={chapter!r}")
        self.chapter = chapter
        self.path = Path(directory) if directory is not None else checks_dir()
        self.path.mkdir(parents=True, exist_ok=True)
        self.file = self.path / f"{chapter}.jsonl"
        self.file.write_text("", encoding="utf-8")
        self._numbers = paper_numbers()
        self._n = 0
        self._seen: Counter[str] = Counter()
        src = Path(source) if source is not None else chapter_source(chapter)
        self.chapter_hash = chapter_hash(src) if src is not None and src.is_file() else ""
        self.library_hash = library_hash()

    def check(self, label: str, claim: str, method: str, passed: bool, *, value: str = "", tolerance: str = "",
              anchor: str | None = None, outcome: str = "holds", erratum: str = "", item: str | None = None
              ) -> CheckRow:
        """Assert ``passed`` (the check's own computed outcome) and record the row.

        ``label`` is a label of the paper (the ledger then shows its printed number) or the book's
        id of a printed number or claim, with ``item`` the text a reader sees. ``outcome`` is
        "holds" or "differs" (the computation shows the paper's statement wrong; ``passed`` is then
        the computed evidence of the difference and ``erratum`` the target name of its erratum).
        ``anchor`` (default ``check-<label>``) is the MyST target placed before the checking cell.
        The row's id is the label, or ``label#k`` for the chapter's k-th check of that label: the
        ids the chapter's manifest lists.

        Parameters
        ----------
        label : str
            The paper's label, or the book's id of a printed number or claim.
        claim : str
            The claim.
        method : str
            How it is checked.
        passed : bool
            The check's own computed outcome.
        value : str, optional
            The measured value.
        tolerance : str, optional
            The tolerance.
        anchor : str, optional
            The target in the chapter (default made from ``label``).
        outcome : str, optional
            The outcome, one of ``OUTCOMES``.
        erratum : str, optional
            The erratum's target of a differing row.
        item : str, optional
            The text a reader sees for the item (default made from ``label``).

        Returns
        -------
        CheckRow
            The recorded row.

        Raises
        ------
        ValueError
            If ``outcome``, ``erratum`` or ``label`` is not valid (a differing row names its erratum, and
            only such a row does).
        TypeError
            If ``passed`` is not a bool.
        AssertionError
            If ``passed`` is False: the check failed.
        """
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
        self._seen[label] += 1
        k = self._seen[label]
        row = CheckRow(self.chapter, label, item, claim, method, value, tolerance, outcome, erratum,
                       anchor or f"check-{label.replace('+', '-plus-')}", self._n, label if k == 1 else f"{label}#{k}",
                       self.chapter_hash, self.library_hash)
        self._n += 1
        with self.file.open("a", encoding="utf-8") as f:
            f.write(json.dumps(asdict(row), ensure_ascii=False) + "\n")
        return row


def recorded_rows(directory: Path | str | None = None) -> list[CheckRow]:
    """Every row recorded by the chapters' :class:`Ledger` objects in ``directory`` (default :func:`checks_dir`).

    Parameters
    ----------
    directory : str or pathlib.Path, optional
        The folder of the recorded rows (default :func:`checks_dir`).

    Returns
    -------
    list of CheckRow
        The rows.
    """
    path = Path(directory) if directory is not None else checks_dir()
    rows: list[CheckRow] = []
    for file in sorted(path.glob("*.jsonl")):
        for line in file.read_text(encoding="utf-8").splitlines():
            if line.strip():
                rows.append(CheckRow(**json.loads(line)))
    return rows


_MANIFEST_ID = re.compile(r"^[A-Za-z0-9_+\-.]+(#[2-9]|#[1-9][0-9]+)?$")
CONFIGURATION = "configuration"


@dataclass(frozen=True)
class Manifest:
    """The checks a chapter must record: their ids in order, and the ids that are configuration
    (a check that reads a configured constant or an input back, not counted as a verified number).

    Parameters
    ----------
    chapter : str
        The chapter (docname stem).
    ids : tuple of str
        The check ids in order.
    configuration : frozenset of str, optional
        The ids that are configuration.
    path : str, optional
        The file it was read from.
    """

    chapter: str
    ids: tuple[str, ...]
    configuration: frozenset[str] = field(default_factory=frozenset)
    path: str = ""

    @property
    def labels(self) -> dict[str, int]:
        """How many checks of each label the chapter must record."""
        return dict(Counter(i.split("#")[0] for i in self.ids))


def manifests_dir() -> Path:
    """Where the manifests are kept: ``book/_manifests`` beside the chapters.

    Returns
    -------
    pathlib.Path
        The folder.
    """
    return _BOOK / "_manifests"


def read_manifest(path: Path | str) -> Manifest:
    """Read ``<chapter>.checks``: one check id a line, optionally followed by ``configuration``;
    lines starting with ``#`` and blank lines are comments.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``<chapter>.checks`` file.

    Returns
    -------
    Manifest
        The manifest.

    Raises
    ------
    ValueError
        If a line is neither an id nor an id followed by ``configuration``.
    """
    path = Path(path)
    ids: list[str] = []
    config: set[str] = set()
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if not _MANIFEST_ID.match(words[0]) or words[1:] not in ([], [CONFIGURATION]):
            raise ValueError(f"{path}:{n}: a line is a check id ('label' or 'label#2') optionally followed by "
                             f"'{CONFIGURATION}'; got {line!r}")
        if words[0] in ids:
            raise ValueError(f"{path}:{n}: check id {words[0]!r} is listed twice")
        ids.append(words[0])
        if words[1:]:
            config.add(words[0])
    return Manifest(path.stem, tuple(ids), frozenset(config), str(path))


def manifests(directory: Path | str | None = None) -> dict[str, Manifest]:
    """Every chapter's manifest in ``directory`` (default :func:`manifests_dir`), by chapter.

    Parameters
    ----------
    directory : str or pathlib.Path, optional
        The manifests' folder (default :func:`manifests_dir`).

    Returns
    -------
    dict
        chapter -> manifest.
    """
    path = Path(directory) if directory is not None else manifests_dir()
    return {m.chapter: m for m in map(read_manifest, sorted(path.glob("*.checks")))}


_MANIFEST_HEADER = """\
# The checks that book/{chapter}.md must record, one id a line, in the order they run: the label
# of Ledger.check, with #2, #3 for the chapter's second and third check of the same label.
# "configuration" after an id: the check only reads a configured constant or an input back;
# it is listed in the ledger but not counted as a verified number.
# The ledger fails when a check listed here does not run, runs twice, or is not listed.
# Written from a run by `python -m tippetop.ledger --write-manifests`; review its difference.
"""


def write_manifests(rows: list[CheckRow], directory: Path | str | None = None) -> list[Path]:
    """Write ``<chapter>.checks`` for every chapter of ``rows`` (the rows of a current run), keeping
    the ``configuration`` marks of the manifests already there. Returns the files written.

    Parameters
    ----------
    rows : list of CheckRow
        The rows of a current run.
    directory : str or pathlib.Path, optional
        The manifests' folder (default :func:`manifests_dir`).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    path = Path(directory) if directory is not None else manifests_dir()
    path.mkdir(parents=True, exist_ok=True)
    old = manifests(path)
    written = []
    for chapter in sorted({r.chapter for r in rows}):
        mine = sorted((r for r in rows if r.chapter == chapter), key=lambda r: r.order)
        config = old[chapter].configuration if chapter in old else frozenset()
        seen: Counter[str] = Counter()
        ids = []
        for r in mine:  # the ids Ledger.check gives: label, label#2, ... in the order the checks ran
            seen[r.label] += 1
            ids.append(r.label if seen[r.label] == 1 else f"{r.label}#{seen[r.label]}")
        lines = [i + (f" {CONFIGURATION}" if i in config else "") for i in ids]
        file = path / f"{chapter}.checks"
        file.write_text(_MANIFEST_HEADER.format(chapter=chapter) + "\n".join(lines) + "\n", encoding="utf-8")
        written.append(file)
    return written


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


_PROTECTED = re.compile(r"(\$[^$]*\$|`[^`]*`)")
_SCI = re.compile(r"(?<![\w.\\])([-+−]?\d+(?:\.\d+)?[eE][-+−]?\d+)(?!\w)")


def _nobreak(text: str) -> str:
    """A table cell whose numbers in e-notation ("2.2e-16") are never broken at their minus sign:
    each becomes a span of the class ``ledger-num`` (kept on one line by ledger.css); math and code are left alone."""
    parts = _PROTECTED.split(_cell(text))
    return "".join(part if i % 2 else _SCI.sub(r"[\1]{.ledger-num}", part) for i, part in enumerate(parts))


def _row_id(r: CheckRow) -> str:
    return r.id or r.label


def is_configuration(row: CheckRow, manifests: dict[str, Manifest] | None) -> bool:
    """True when the chapter's manifest marks the row as configuration.

    Parameters
    ----------
    row : CheckRow
        The row.
    manifests : dict
        chapter -> its manifest (default :func:`manifests`).

    Returns
    -------
    bool
        Whether it is configuration.
    """
    return bool(manifests) and row.chapter in manifests and _row_id(row) in manifests[row.chapter].configuration


def problems(rows: list[CheckRow], labels: list[str], manifests: dict[str, Manifest] | None = None, *,
             chapter_hashes: dict[str, str] | None = None, library: str | None = None,
             errata_targets: set[str] | None = None) -> list[str]:
    """What is wrong with the recorded rows: a label of the paper with no executed check (or only
    configuration rows), a row of an unknown outcome, a "differs" row without its erratum (or naming
    an erratum the errata page does not have), an erratum that no "differs" row records. With ``manifests``: a chapter that recorded nothing, a
    check of a manifest with no row (skipped or deleted), a check recorded more often than listed
    (duplicated), a check not in its manifest, a chapter without a manifest. With ``chapter_hashes``
    (chapter -> :func:`chapter_hash` of its current source) and ``library`` (:func:`library_hash`
    now): rows recorded by other code (stale).

    Parameters
    ----------
    rows : list of CheckRow
        Recorded rows (:func:`recorded_rows`).
    labels : list of str
        The paper's labels (:func:`paper_labels`).
    manifests : dict, optional
        chapter -> its manifest (default :func:`manifests`).
    chapter_hashes : dict, optional
        chapter -> its current hash (:func:`current_chapter_hashes`); None: not checked.
    library : str, optional
        The current :func:`library_hash`; None: not checked.
    errata_targets : set of str, optional
        The errata page's targets; None: not checked.

    Returns
    -------
    list of str
        The problems, empty if none.
    """
    checked = {r.label for r in rows}
    verified = {r.label for r in rows if not is_configuration(r, manifests)}
    out = []
    for lab in labels:
        if lab not in checked:
            out.append(f"paper label {lab!r} has no executed check")
        elif lab not in verified:
            out.append(f"paper label {lab!r} is checked only by configuration rows, not by a verified number")
    out += [f"row {r.label!r} ({r.chapter}) has outcome {r.outcome!r}" for r in rows if r.outcome not in OUTCOMES]
    out += [f"'differs' row {r.label!r} ({r.chapter}) names no erratum" for r in rows
            if r.outcome == "differs" and not r.erratum]
    if errata_targets is not None:
        out += [f"row {r.label!r} ({r.chapter}) names {r.erratum!r}, which the errata page does not have" for r in rows
                if r.erratum and r.erratum not in errata_targets]
        shown = {r.erratum for r in rows if r.outcome == "differs"}
        out += [f"{t} of the errata page has no 'differs' row: no check records its evidence"
                for t in sorted(errata_targets - shown, key=lambda t: int(t.split("-")[1]))]
    by_chapter: dict[str, list[CheckRow]] = {}
    for r in rows:
        by_chapter.setdefault(r.chapter, []).append(r)
    if manifests is not None:
        for chapter, man in manifests.items():
            mine = by_chapter.get(chapter, [])
            if not mine:
                out.append(f"chapter {chapter!r} recorded no checks; its manifest lists {len(man.ids)} (the chapter "
                           f"did not run, or its rows were cleared)")
                continue
            counts = Counter(map(_row_id, mine))
            out += [f"check {i!r} of {chapter!r} did not run: its manifest lists it, and no row was recorded "
                    f"(skipped or deleted)" for i in man.ids if i not in counts]
            for i, n in counts.items():
                label = i.split("#")[0]
                if n > 1:
                    out.append(f"check {i!r} of {chapter!r} is duplicated: recorded {n} times")
                elif i not in man.ids and man.labels.get(label):
                    out.append(f"check {i!r} of {chapter!r} is duplicated: its manifest lists {man.labels[label]} "
                               f"check(s) of {label!r} and the run recorded more")
                elif i not in man.ids:
                    out.append(f"check {i!r} of {chapter!r} is not in its manifest {man.path or chapter + '.checks'}")
        out += [f"chapter {chapter!r} recorded checks but has no manifest" for chapter in by_chapter
                if chapter not in manifests]
    for chapter, mine in by_chapter.items():
        if chapter_hashes is not None and chapter in chapter_hashes:
            old = sorted({r.chapter_hash or "none" for r in mine if r.chapter_hash != chapter_hashes[chapter]})
            if old:
                out.append(f"rows of {chapter!r} are stale: recorded by other code of the chapter (code hash "
                           f"{', '.join(old)}; now {chapter_hashes[chapter]})")
        if library is not None:
            old = sorted({r.library_hash or "none" for r in mine if r.library_hash != library})
            if old:
                out.append(f"rows of {chapter!r} are stale: recorded with other library code (library hash "
                           f"{', '.join(old)}; now {library})")
    return out


def current_chapter_hashes(chapters: list[str] | set[str], book: Path | str | None = None) -> dict[str, str]:
    """:func:`chapter_hash` of every chapter's source in ``book`` (default: the book's folder), where it exists.

    Parameters
    ----------
    chapters : list of str
        The chapters (docname stems).
    book : str or pathlib.Path, optional
        The book's folder (default: the ``book`` folder beside the package).

    Returns
    -------
    dict
        chapter -> hash.
    """
    folder = Path(book) if book is not None else _BOOK
    return {c: chapter_hash(folder / f"{c}.md") for c in sorted(chapters) if (folder / f"{c}.md").is_file()}


def audit(directory: Path | str | None = None, *, book: Path | str | None = None) -> list[str]:
    """:func:`problems` of the rows in ``directory`` (default :func:`checks_dir`) against everything the
    book has now: the paper's labels, the manifests, the chapters' code, the library, the errata page.

    Parameters
    ----------
    directory : str or pathlib.Path, optional
        The folder of the recorded rows (default :func:`checks_dir`).
    book : str or pathlib.Path, optional
        The book's folder (default: the ``book`` folder beside the package).

    Returns
    -------
    list of str
        The problems, empty if none.
    """
    folder = Path(book) if book is not None else _BOOK
    rows = recorded_rows(directory)
    labels = (folder / "_data" / "paper_labels.txt").read_text(encoding="utf-8").split()
    mans = manifests(folder / "_manifests")
    targets = {e.target for e in errata(folder / "errata.md")} if (folder / "errata.md").is_file() else None
    return problems(rows, labels, mans, chapter_hashes=current_chapter_hashes(set(mans) | {r.chapter for r in rows},
                                                                                folder),
                    library=library_hash(), errata_targets=targets)


@dataclass(frozen=True)
class Erratum:
    """An entry of the errata page: its number, its target name (``erratum-N``), its title and its
    kind (the heading of the errata page's section it stands in).

    Parameters
    ----------
    number : int
        Its number N.
    target : str
        Its target name, ``erratum-N``.
    title : str
        Its title.
    kind : str
        The heading of its section of the errata page.
    """

    number: int
    target: str
    title: str
    kind: str


_ERRATUM = re.compile(r"^\((erratum-(\d+))\)=[ \t]*\n:{3,}\{admonition\}[ \t]*Erratum[ \t]+(\d+)[ \t]*[—–-][ \t]*(.+?)[ \t]*$"
                      r"|^## (.+?)[ \t]*$", re.MULTILINE)


def errata(source: Path | str | None = None) -> list[Erratum]:
    """The entries of the errata page (default ``book/errata.md``), in order: each is a target
    ``(erratum-N)=`` followed by an admonition titled "Erratum N — ...", numbered 1, 2, ... in order.

    Parameters
    ----------
    source : str or pathlib.Path, optional
        The errata page (default ``book/errata.md``).

    Returns
    -------
    list of Erratum
        The entries in order.

    Raises
    ------
    ValueError
        If the entries are not numbered 1, 2, ... in order.
    """
    path = Path(source) if source is not None else _BOOK / "errata.md"
    kind = ""
    out: list[Erratum] = []
    for m in _ERRATUM.finditer(path.read_text(encoding="utf-8")):
        if m.group(5) is not None:
            kind = m.group(5)
            continue
        target, n, shown, title = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
        if n != shown or n != len(out) + 1:
            raise ValueError(f"{path}: erratum target {target!r} is titled 'Erratum {shown}' as entry {len(out) + 1}; "
                             f"the entries must be numbered 1, 2, ... in order")
        out.append(Erratum(n, target, title, kind))
    return out


def _kinds(errata_list: list[Erratum]) -> str:
    counts = Counter(e.kind for e in errata_list)
    return ", ".join(f"{n} {k[:1].lower() + k[1:]}" for k, n in counts.items())


def _differ(n: int) -> str:
    return f"{n} differs" if n == 1 else f"{n} differ"


def _titles(chapters: list[tuple[str, str]]) -> dict[str, str]:
    return dict(chapters)


def summary_markdown(rows: list[CheckRow], errata_list: list[Erratum], chapters: list[tuple[str, str]],
                     manifests: dict[str, Manifest] | None = None) -> str:
    """The opening of the ledger page: the counts, and one line per erratum of the errata page with
    the checks that record its difference (MyST).

    Parameters
    ----------
    rows : list of CheckRow
        Recorded rows (:func:`recorded_rows`).
    errata_list : list of Erratum
        The errata (:func:`errata`).
    chapters : list of tuple
        (docname stem, title) of the chapters in reading order (:func:`book_chapters`).
    manifests : dict, optional
        chapter -> its manifest (default :func:`manifests`).

    Returns
    -------
    str
        The MyST text.
    """
    titles = _titles(chapters)
    n_config = sum(is_configuration(r, manifests) for r in rows)
    differs = [r for r in rows if r.outcome == "differs"]
    shown = {e.target for e in errata_list} & {r.erratum for r in differs}
    out = [(f"**{len(rows)} checks ran** in {len({r.chapter for r in rows})} chapters: {len(rows) - n_config} verify a "
           f"computed number or claim, {n_config} only read a configured value or an input back (marked "
           f"*configuration*, not counted as verified). **{len(differs)} of them show the printed paper wrong**; they "
           f"are the evidence of {len(shown)} of the **{len(errata_list)} errata** of the {{doc}}`errata` page "
           f"({_kinds(errata_list)})."), "",
           ":::{table} What does not hold as printed",
           ":class: ledger-table ledger-summary", "",
           "| erratum | what the paper prints | the checks that show it |", "|---|---|---|"]
    for e in errata_list:
        mine = [r for r in differs if r.erratum == e.target]
        per_chapter: dict[str, list[CheckRow]] = {}
        for r in mine:
            per_chapter.setdefault(r.chapter, []).append(r)
        links = ", ".join(f"{{ref}}`{_cell(titles.get(c, c))} <{rs[0].anchor}>`" + (f" ({len(rs)} checks)" if len(rs) > 1
                                                                                   else "")
                          for c, rs in per_chapter.items())
        out.append(f"| [{{ref}}`Erratum {e.number} <{e.target}>`]{{.ledger-differs}} | {_nobreak(e.title)} | "
                   f"{links or 'no check records it as differing (see the erratum)'} |")
    out += [":::", ""]
    return "\n".join(out)


def ledger_markdown(rows: list[CheckRow], chapters: list[tuple[str, str]], labels: list[str],
                    manifests: dict[str, Manifest] | None = None) -> str:
    """The ledger as MyST: one folded table per chapter (``chapters`` gives (docname stem, title) in
    reading order), the paper's labelled items in the paper's order first, then the printed claims;
    the rows that differ are marked and link to their erratum, configuration rows are marked.

    Parameters
    ----------
    rows : list of CheckRow
        Recorded rows (:func:`recorded_rows`).
    chapters : list of tuple
        (docname stem, title) of the chapters in reading order (:func:`book_chapters`).
    labels : list of str
        The paper's labels in order (:func:`paper_labels`).
    manifests : dict, optional
        chapter -> its manifest (default :func:`manifests`).

    Returns
    -------
    str
        The MyST text.
    """
    order = {lab: i for i, lab in enumerate(labels)}
    out: list[str] = []
    for stem, title in chapters:
        mine = [r for r in rows if r.chapter == stem]
        if not mine:
            continue
        mine.sort(key=lambda r: (order.get(r.label, len(order)), r.order))
        n_diff = sum(r.outcome == "differs" for r in mine)
        n_config = sum(is_configuration(r, manifests) for r in mine)
        head = f"{title}: {len(mine)} checks, " + (_differ(n_diff) if n_diff else "all hold")
        out += [f"::::{{dropdown}} {_cell(head)}", ":class-container: ledger-chapter", "",
                f"{len(mine)} checks ran in {{doc}}`{stem}`" + (f", {n_diff} of them {'shows' if n_diff == 1 else 'show'} "
                                                                 "the paper wrong" if n_diff else ", all of them hold")
                + (f"; {n_config} only read a configured value back" if n_config else "") + ".", "",
                ":::{table}", ":class: ledger-table", "",
                "| item | the paper says | how the book checks it | measured | outcome |", "|---|---|---|---|---|"]
        for r in mine:
            # a link's text is plain (no math): an item with math gets the link beside it
            link = (f"{_cell(r.item)} ({{ref}}`check <{r.anchor}>`)" if any(ch in r.item for ch in "$`<>")
                    else f"{{ref}}`{_cell(r.item)} <{r.anchor}>`")
            measured = _nobreak(r.value) + (f" (tolerance {_nobreak(r.tolerance)})" if r.tolerance else "")
            if r.outcome == "differs":
                verdict = f"[**differs**]{{.ledger-differs}} {{ref}}`erratum <{r.erratum}>`"
            else:
                verdict = "[holds]{.ledger-holds}"
            if is_configuration(r, manifests):
                verdict += " [configuration]{.ledger-config}"
            out.append(f"| {link} | {_nobreak(r.claim)} | {_nobreak(r.method)} | {measured} | {verdict} |")
        out += [":::", "::::", ""]
    return "\n".join(out)


_STATEMENT_KINDS = ("Theorem", "Proposition", "Lemma", "Corollary", "Example", "Remark")
_STATEMENT = re.compile(rf"^({'|'.join(_STATEMENT_KINDS)}) (\d+)$")


def glance_markdown(rows: list[CheckRow], errata_list: list[Erratum], chapters: list[tuple[str, str]],
                    parts: list[tuple[str, list[str]]], manifests: dict[str, Manifest] | None = None) -> str:
    """The introduction's "results at a glance" (MyST): which of the paper's statements hold, how many
    errata of which kind, what holds beyond the paper; every count from the recorded ``rows``.

    Parameters
    ----------
    rows : list of CheckRow
        Recorded rows (:func:`recorded_rows`).
    errata_list : list of Erratum
        The errata (:func:`errata`).
    chapters : list
        (docname stem, title) of the chapters in reading order (:func:`book_chapters`).
    parts : list of tuple
        (caption, docname stems) of the parts (:func:`book_parts`).
    manifests : dict, optional
        chapter -> its manifest (default :func:`manifests`).

    Returns
    -------
    str
        The MyST text.
    """
    statements: dict[str, list[CheckRow]] = {}
    for r in rows:
        if _STATEMENT.match(r.item):
            statements.setdefault(r.item, []).append(r)
    names = sorted(statements, key=lambda s: (_STATEMENT_KINDS.index(s.split()[0]), int(s.split()[1])))
    hold = [s for s in names if all(r.outcome == "holds" for r in statements[s])]
    fail = [s for s in names if s not in hold]

    def linked(name: str) -> str:
        r = statements[name][0]
        return f"{{ref}}`{name} <{r.anchor}>`"

    differs = [r for r in rows if r.outcome == "differs"]
    n_config = sum(is_configuration(r, manifests) for r in rows)
    beyond_chapters = [s for caption, stems in parts if caption.lower().startswith("beyond") for s in stems]
    beyond = [r for r in rows if r.chapter in beyond_chapters or r.item.lower().startswith("beyond the paper")]
    by_chapter = Counter(r.chapter for r in beyond)
    beyond_hold = sum(r.outcome == "holds" for r in beyond)
    order = [s for s, _ in chapters]
    where = ", ".join(f"{n} in {{doc}}`{c}`" for c, n in sorted(by_chapter.items(),
                                                                 key=lambda kv: order.index(kv[0]) if kv[0] in order
                                                                 else len(order)))
    out = [f"- **The paper's statements:** {len(hold)} of {len(names)} hold as stated — "
           + ", ".join(map(linked, hold)) + " (every check of each statement holds)"
           + (f"; **{len(fail)} {'does' if len(fail) == 1 else 'do'} not**: " + ", ".join(map(linked, fail))
              if fail else "") + ".",
           (f"- **{len(errata_list)} errata** on the {{doc}}`errata` page: {_kinds(errata_list)}; "
           f"{len(differs)} checks record the differences from the printed paper."),
           f"- **Beyond the paper:** {beyond_hold} of {len(beyond)} checks hold ({where}).",
           (f"- **All told**, {len(rows)} checks ran in {len({r.chapter for r in rows})} chapters, listed in the "
           f"{{doc}}`ledger`: {len(rows) - n_config} verify a computed number or claim, {n_config} only read a "
           f"configured value back.")]
    return "\n".join(out)


def book_parts(toc: Path | str) -> list[tuple[str, list[str]]]:
    """(caption, [docname stems]) of every part of a Jupyter Book ``_toc.yml``, in reading order.

    Parameters
    ----------
    toc : str or pathlib.Path
        The ``_toc.yml`` file.

    Returns
    -------
    list
        (caption, docname stems) of each part.
    """
    import yaml

    data = yaml.safe_load(Path(toc).read_text(encoding="utf-8"))
    return [(part.get("caption", ""), [Path(c["file"]).name for c in part.get("chapters", []) if "file" in c])
            for part in data.get("parts", [])]


def book_chapters(toc: Path | str) -> list[tuple[str, str]]:
    """(docname stem, title) of every chapter of a Jupyter Book ``_toc.yml`` (the pages in the root page's
    folder, not the API reference's pages in a folder below it, whose stems repeat the chapters'), in
    reading order; the title is the first heading of the page (a line starting with "# ").

    Parameters
    ----------
    toc : str or pathlib.Path
        The ``_toc.yml`` file.

    Returns
    -------
    list
        (docname stem, title) of each chapter.
    """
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
    chapters_dir = Path(data["root"]).parent  # the chapters sit beside the root page; book/api/* are not chapters
    for f in files:
        if Path(f).parent != chapters_dir:
            continue
        path = toc.parent / f"{f}.md"
        title = next((line[2:].strip() for line in path.read_text(encoding="utf-8").splitlines()
                      if line.startswith("# ")), Path(f).name) if path.exists() else Path(f).name
        out.append((Path(f).name, title))
    return out


def main(argv: list[str] | None = None) -> int:
    """``python -m tippetop.ledger --write-manifests [CHECKS_DIR]``: write the manifests from the rows
    of a current run; ``python -m tippetop.ledger [CHECKS_DIR]``: print the ledger's problems."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m tippetop.ledger", description=main.__doc__)
    parser.add_argument("checks", nargs="?", default=str(_BOOK / "_checks"), help="the recorded rows (book/_checks)")
    parser.add_argument("--write-manifests", action="store_true", help="write book/_manifests/<chapter>.checks")
    args = parser.parse_args(argv)
    if args.write_manifests:
        for file in write_manifests(recorded_rows(args.checks)):
            print(file)
        return 0
    found = audit(args.checks)
    print("\n".join(found) if found else "the ledger has no problems")
    return 1 if found else 0


if __name__ == "__main__":
    raise SystemExit(main())
