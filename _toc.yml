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
      - file: book/api/index
        sections:
          - file: book/api/model
          - file: book/api/integrals
          - file: book/api/dynamics
          - file: book/api/vector_model
          - file: book/api/rolling
          - file: book/api/mett
          - file: book/api/diagnostics
          - file: book/api/minimum
          - file: book/api/oscillation
          - file: book/api/period
          - file: book/api/checks
          - file: book/api/integrator
          - file: book/api/cache
          - file: book/api/atlas
          - file: book/api/laws
          - file: book/api/validate
          - file: book/api/ledger
          - file: book/api/engine
          - file: book/api/motion
          - file: book/api/datafile
          - file: book/api/runs
          - file: book/api/symbolic
          - file: book/api/symbolic-eom
          - file: book/api/symbolic-mett
          - file: book/api/symbolic-oscillation
          - file: book/api/symbolic-convexity
          - file: book/api/symbolic-minimum
          - file: book/api/symbolic-period
          - file: book/api/plotting-model
          - file: book/api/plotting-potential
          - file: book/api/plotting-minimum
          - file: book/api/plotting-oscillation
          - file: book/api/plotting-period
          - file: book/api/plotting
          - file: book/api/plotting-atlas
          - file: book/api/plotting-beyond
          - file: book/api/plotting-top3d
          - file: book/api/widgets
          - file: book/api/widgets-model
          - file: book/api/widgets-potential
          - file: book/api/widgets-minimum
          - file: book/api/widgets-oscillation
          - file: book/api/widgets-period
          - file: book/api/widgets-beyond
          - file: book/api/widgets-static
          - file: book/api/widgets-top3d
          - file: book/api/types
