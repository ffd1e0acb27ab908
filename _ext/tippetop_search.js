// tippetop: the site's search lists the chapters before the API reference (Sphinx html_search_scorer,
// set by _ext/tippetop_site.py). Sphinx's default scores, and every hit on a page of the API reference
// (book/api/...) ranked below every hit on a chapter.
var Scorer = {
  score: result => {
    const [docname, title, anchor, descr, score, filename] = result;
    return docname.startsWith("book/api/") ? score - 1000 : score;
  },
  objNameMatch: 11,
  objPartialMatch: 6,
  objPrio: { 0: 15, 1: 5, 2: -5 },
  objPrioDefault: 0,
  title: 15,
  partialTitle: 7,
  term: 5,
  partialTerm: 2,
};
