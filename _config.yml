# Jupyter Book 1 configuration: built with `jupyter-book build . -W -n --keep-going`.
title: "Dynamics of an Inverting Tippe Top, re-derived"
author: "the tippetop developers"
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, .venv, "book/_checks", "**/.ipynb_checkpoints", README.md, tests, benchmarks, .ci]

execute:
  execute_notebooks: cache
  timeout: 900
  allow_errors: false
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - attrs_inline
    - colon_fence
    - deflist
    - dollarmath
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  use_repository_button: false
  use_download_button: true
  use_issues_button: false

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  colab_url: ""
  thebe: false

sphinx:
  extra_extensions:
    - sphinx_proof
    - sphinx-mathjax-offline   # serves MathJax 3.2.2 from _static/mathjax: math renders with no network
    - sphinx.ext.autodoc       # book/api.md: the API reference, from the docstrings
    - sphinx.ext.autosummary   # ... its summary tables (no generated stub pages: the toc lists the pages)
    - sphinx.ext.napoleon      # ... NumPy- and Google-style docstring sections
  local_extensions:
    tippetop_site: _ext      # run note + .ipynb download on every notebook page; paper numbering check
    tippetop_api: _ext       # book/api.md: the library's prose docstrings read as prose, short references resolved
    tippetop_pdf: _ext       # the whole book as one PDF (.ci/pdf.py prints it) in every page's download menu
    tippetop_live: _ext      # explorers' sliders on the static site: precomputed frames, _static/live.js
    tippetop_ledger: _ext    # the ledger's pages read last, stale rows re-run, the results box, ledger.css
  config:
    # MathJax from the site itself, never a CDN (sphinx-mathjax-offline copies it into _static/mathjax).
    mathjax_path: mathjax/tex-chtml.js
    # No require.js / ipywidgets embed manager from a CDN: widget outputs are shown as their
    # PNG, and on the site as precomputed pictures that the sliders swap (_ext/tippetop_live.py).
    nb_ipywidgets_js: {}
    # Markdown outputs of cells (the tables of tippetop.atlas and of the period chapter) are parsed as
    # MyST, which has tables; the default CommonMark has none and printed them as "| a | b |" text.
    nb_render_markdown_format: myst
    nb_mime_priority_overrides:
      - [html, application/vnd.jupyter.widget-view+json, null]
      - [dirhtml, application/vnd.jupyter.widget-view+json, null]
      - [singlehtml, application/vnd.jupyter.widget-view+json, null]
      # SymPy results are typeset by MathJax from their LaTeX, never shown as the PNG strips that
      # SymPy's printer can attach beside it (LaTeX before PNG; matplotlib figures carry only PNG).
      - [html, text/latex, 45]
      - [dirhtml, text/latex, 45]
      - [singlehtml, text/latex, 45]
    # The paper's numbering (sphinx-proof counts each type through the book in toc order).
    tippetop_paper_numbers:
      rational_convex: proposition 1
      local_min: proposition 2
      T_epsilon: proposition 3
      T_upp: proposition 4
      main_example: example 1
    tippetop_paper_counts: {proposition: 4, example: 2, remark: 1}   # Example 2 (Sec. 5) has no label
    nitpicky: true
    # numpydoc type descriptions are words, not classes: "float, optional", "array_like", "2 floats", and value
    # sets such as {"RK4", "Euler"} (napoleon hands each comma-separated piece to Sphinx as a class name)
    nitpick_ignore_regex:
      - [py:class, 'optional|array_like|\d+ floats']
      - [py:class, '[{"''].*|.*[}"'']']
    suppress_warnings: []
    bibtex_reference_style: author_year
    bibtex_default_style: author_year   # the list labelled as the text cites ("[Cohen, 1977]"): _ext/tippetop_site.py
    numfig: true
    math_numfig: true
    math_eqref_format: "({number})"
    html_show_copyright: false
    # pydata-sphinx-theme reads the colour mode from html_context; left empty it logs a console error.
    html_context: {default_mode: auto}
    # The API reference (book/api.md). No intersphinx (no network at build time): the external types of the
    # signatures resolve to the stub entries of the page's "Types from other libraries" section, and the library's
    # own array alias FloatArray is shown by name and resolves to its entry there.
    autosummary_generate: false
    autodoc_member_order: bysource
    autodoc_typehints: signature
    autodoc_preserve_defaults: true   # defaults as written in the source (a SymPy default would print as raw TeX)
    autodoc_type_aliases: {FloatArray: tippetop.FloatArray, ArrayLike: numpy.typing.ArrayLike}
    autodoc_default_options: {exclude-members: "__init__, __new__, __post_init__"}
    napoleon_numpy_docstring: true
    napoleon_use_ivar: true      # an Attributes section is a field list, not a second entry beside the members
    napoleon_google_docstring: true
    python_use_unqualified_type_names: true
