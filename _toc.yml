# Table of contents: one chapter per section or proposition of the paper.
format: jb-book
root: book/intro
parts:
  - caption: The paper, step by step
    chapters:
      - file: book/model
      - file: book/equations
      - file: book/main_equation
      - file: book/proposition1
      - file: book/proposition2
      - file: book/oscillation
      - file: book/inversion_scan
      - file: book/period
  - caption: Beyond the paper
    chapters:
      - file: book/atlas
      - file: book/beyond
  - caption: Checking the paper
    chapters:
      - file: book/ledger
      - file: book/errata
      - file: book/bibliography
  - caption: Using the library
    chapters:
      - file: book/api
