"""CITATION.cff is a well-formed Citation File Format 1.2.0 record of this book that lists the paper among
its references, and the book's "How to cite" section and LICENSE say the same. The structure is checked
against the keys, types and patterns of the CFF 1.2.0 schema (the schema itself is not shipped here)."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
CFF = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))

TOP_KEYS = {"abstract", "authors", "cff-version", "commit", "contact", "date-released", "doi", "identifiers",
            "keywords", "license", "license-url", "message", "preferred-citation", "references", "repository",
            "repository-artifact", "repository-code", "title", "type", "url", "version"}
PERSON_KEYS = {"family-names", "given-names", "name-particle", "name-suffix", "affiliation", "address", "city",
               "country", "email", "fax", "orcid", "post-code", "region", "tel", "website", "alias"}
ENTITY_KEYS = {"name", "address", "city", "country", "email", "fax", "orcid", "post-code", "region", "tel",
               "website", "alias", "date-end", "date-start", "location"}
REFERENCE_TYPES = {"article", "book", "software", "software-code", "conference-paper", "report", "thesis",
                   "website", "dataset", "generic", "manual", "proceedings", "chapter"}
DOI = re.compile(r"^10\.\d{4,9}(\.\d+)?/[A-Za-z0-9:/_;\-\.\(\)\[\]\\]+$")  # the schema's DOI pattern
SPDX_USED = {"MIT", "CC-BY-4.0"}
PAPER_DOI = "10.3842/SIGMA.2014.017"


def check_author(author: object) -> None:
    assert isinstance(author, dict) and author, author
    keys = set(author)
    if "name" in keys:  # an entity
        assert keys <= ENTITY_KEYS and isinstance(author["name"], str) and author["name"], author
    else:  # a person needs a name part
        assert keys <= PERSON_KEYS and keys & {"family-names", "given-names"}, author
    assert all(isinstance(v, str) and v for v in author.values() if not isinstance(v, dict)), author


def check_work(work: dict, *, top: bool) -> None:
    assert isinstance(work.get("title"), str) and work["title"].strip()
    assert isinstance(work.get("authors"), list) and work["authors"], "authors: a non-empty list"
    for a in work["authors"]:
        check_author(a)
    if "doi" in work:
        assert isinstance(work["doi"], str) and DOI.match(work["doi"]), work["doi"]
    if top:
        assert work.get("type", "software") in {"software", "dataset"}
    else:
        assert work.get("type") in REFERENCE_TYPES, work.get("type")
    for key in ("volume", "year", "pages"):
        if key in work:
            assert isinstance(work[key], int) and not isinstance(work[key], bool), (key, work[key])


def test_top_level_structure():
    assert CFF["cff-version"] == "1.2.0"
    assert set(CFF) <= TOP_KEYS, set(CFF) - TOP_KEYS
    assert isinstance(CFF["message"], str) and "cite" in CFF["message"]
    check_work(CFF, top=True)
    licences = CFF["license"] if isinstance(CFF["license"], list) else [CFF["license"]]
    assert set(licences) == SPDX_USED
    assert all(isinstance(k, str) for k in CFF.get("keywords", []))


def test_version_is_the_library_version():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert isinstance(CFF["version"], str) and CFF["version"] == project["version"]


def test_references_list_the_paper():
    for ref in CFF["references"]:
        check_work(ref, top=False)
    (paper,) = [r for r in CFF["references"] if r.get("doi") == PAPER_DOI]
    assert paper["type"] == "article" and paper["title"] == "Dynamics of an Inverting Tippe Top"
    assert [a["family-names"] for a in paper["authors"]] == ["Rauch-Wojciechowski", "Rutstam"]
    assert (paper["volume"], paper["year"]) == (10, 2014)


def test_the_checks_can_fail():
    with pytest.raises(AssertionError):
        check_author({"email": "x@example.org"})  # a person without a name
    with pytest.raises(AssertionError):
        check_work({"title": "t", "authors": [{"name": "n"}], "type": "article", "doi": "doi:10.1/x"}, top=False)
    with pytest.raises(AssertionError):
        check_work({"title": "t", "authors": [{"name": "n"}], "type": "article", "volume": "10"}, top=False)


def test_the_site_and_licence_say_the_same():
    page = (ROOT / "book" / "bibliography.md").read_text(encoding="utf-8")
    cite = page[page.index("## How to cite"):]
    assert CFF["title"] in " ".join(cite.replace("*", "").replace(">", " ").split())
    assert f"version = {{{CFF['version']}}}" in cite and f"version {CFF['version']}" in cite
    assert PAPER_DOI in cite and "CC BY 4.0" in cite and "MIT" in cite
    licence = " ".join((ROOT / "LICENSE").read_text(encoding="utf-8").split())
    assert "MIT License" in licence and "Creative Commons Attribution 4.0 International" in licence
