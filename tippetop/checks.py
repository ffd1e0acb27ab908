"""Comparing computed numbers with the digits the paper prints.

A printed number such as ``"6.88e-6"`` or ``"0.0497"`` carries its own precision: agreement
"to the printed digits" means the computed value rounds to it, i.e. lies within half a unit in
the last printed place. :func:`printed_tolerance` states that tolerance and :func:`agrees` tests
it; :class:`Comparison` collects rows for the paper-versus-book tables of the chapters.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from decimal import Decimal, InvalidOperation

from .validate import ArgumentError, real

__all__ = ["Comparison", "Table", "agrees", "printed_tolerance"]


def _decimal(printed: str) -> Decimal:
    if not isinstance(printed, str):
        raise ArgumentError("printed", "a string with the digits the paper prints, such as '6.88e-6'", printed)
    try:
        d = Decimal(printed.strip().replace("·10^", "e").replace("*10^", "e"))
    except InvalidOperation as exc:
        raise ValueError(f"printed must be a decimal number such as '6.88e-6'; got printed={printed!r}") from exc
    if not d.is_finite():
        raise ValueError(f"printed must be finite; got printed={printed!r}")
    return d


def printed_tolerance(printed: str) -> float:
    """Half a unit in the last printed place of ``printed`` (``"6.88e-6"`` -> 5e-9).

    Parameters
    ----------
    printed : str
        The printed number; a string with the digits the paper prints, such as '6.88e-6'.

    Returns
    -------
    float
        The tolerance.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    return float(Decimal(5).scaleb(_decimal(printed).as_tuple().exponent - 1))


def agrees(value: float, printed: str) -> bool:
    """True when ``value`` lies within half a unit in the last place of the number ``printed``.

    Parameters
    ----------
    value : float
        The computed value; a finite real number.
    printed : str
        The printed number; a string with the digits the paper prints, such as '6.88e-6'.

    Returns
    -------
    bool
        Whether it agrees.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    value = real("value", value)
    return abs(float(value) - float(_decimal(printed))) <= printed_tolerance(printed) * (1 + 1e-12)


@dataclass
class Comparison:
    """Rows of (quantity, what the paper prints, what the book computes, verdict).

    ``add`` computes the verdict from the printed digits unless one is given; ``all_agree``
    is what a chapter asserts; displayed in a notebook it renders as a table.

    Parameters
    ----------
    title : str, optional
        The table's title.
    rows : list of tuple, optional
        The rows (quantity, printed, computed, verdict, note).
    """

    title: str = ""
    rows: list[tuple[str, str, str, str, bool]] = field(default_factory=list)

    def add(self, quantity: str, printed: str | None, value: float | str, *, fmt: str = ".6g",
            verdict: bool | None = None, note: str = "") -> bool:
        """Add one row. With ``printed`` a number and no ``verdict``, agreement to the printed digits
        is computed. ``printed=None`` marks a value the paper does not print. Returns the verdict.

        Parameters
        ----------
        quantity : str
            What is compared.
        printed : str or None
            The paper's digits, or None for a value it does not print.
        value : float or str
            The book's value (a number, formatted with ``fmt``, or text).
        fmt : str, optional
            Format of a number.
        verdict : bool, optional
            The verdict, instead of the one computed from the digits.
        note : str, optional
            A note on the row.

        Returns
        -------
        bool
            The verdict.
        """
        shown = value if isinstance(value, str) else format(float(value), fmt)
        if verdict is None:
            verdict = True if printed is None else agrees(float(value), printed)
        if printed is None:
            text = "not printed" + (f"; {note}" if note else "")
        else:
            text = ("agrees to the printed digits" if verdict else "differs") + (f"; {note}" if note else "")
        self.rows.append((quantity, printed if printed is not None else "—", shown, text, bool(verdict)))
        return bool(verdict)

    @property
    def all_agree(self) -> bool:
        """True when every row's verdict is True."""
        return all(r[4] for r in self.rows)

    def failures(self) -> list[str]:
        """The quantities whose verdict is False.

        Returns
        -------
        list of str
            The quantities.
        """
        return [r[0] for r in self.rows if not r[4]]

    def _repr_markdown_(self) -> str:
        lines = ["| quantity | paper | this book | verdict |", "|---|---|---|---|"]
        lines += [f"| {q} | {p} | {v} | {t} |" for q, p, v, t, _ in self.rows]
        return (f"**{self.title}**\n\n" if self.title else "") + "\n".join(lines)

    def _repr_html_(self) -> str:
        head = "<tr><th>quantity</th><th>paper</th><th>this book</th><th>verdict</th></tr>"
        body = "".join(
            f"<tr><td>{html.escape(q)}</td><td>{html.escape(p)}</td><td>{html.escape(v)}</td><td>{html.escape(t)}</td></tr>"
            for q, p, v, t, _ in self.rows
        )
        cap = f"<caption>{html.escape(self.title)}</caption>" if self.title else ""
        return f'<table class="tippetop-comparison">{cap}<thead>{head}</thead><tbody>{body}</tbody></table>'


@dataclass
class Table:
    """A small result table for a chapter: a title, column headers and rows of cells.

    Cells are strings (MyST: ``$math$`` is typeset) or numbers, formatted with ``fmt``; displayed
    in a notebook it renders as a Markdown table, so a result reads as a table, not as a dict.

    Parameters
    ----------
    title : str
        The title.
    columns : list of str
        The column headers.
    rows : list of list, optional
        The rows of cells.
    fmt : str, optional
        Format of a number cell.
    """

    title: str
    columns: list[str]
    rows: list[list[str]] = field(default_factory=list)
    fmt: str = ".6g"

    def add(self, *cells: object) -> Table:
        """Append one row (as many cells as columns); returns the table, so calls can be chained.

        Parameters
        ----------
        *cells : object
            One cell per column (str or number).

        Returns
        -------
        Table
            The table.

        Raises
        ------
        ValueError
            If the number of cells is not that of the columns.
        """
        if len(cells) != len(self.columns):
            raise ValueError(f"a row has {len(self.columns)} cells ({', '.join(self.columns)}); got {len(cells)}")
        self.rows.append([c if isinstance(c, str) else format(float(c), self.fmt) for c in cells])  # type: ignore[arg-type]
        return self

    def _repr_markdown_(self) -> str:
        def cell(text: str) -> str:
            return " ".join(text.split()).replace("|", "\\|")

        lines = ["| " + " | ".join(map(cell, self.columns)) + " |", "|" + "---|" * len(self.columns)]
        lines += ["| " + " | ".join(map(cell, r)) + " |" for r in self.rows]
        return (f"**{self.title}**\n\n" if self.title else "") + "\n".join(lines)
