site_name: motioncone
site_description: Analytical planar-pushing mechanics for motion cones and stable-pushing curvature bounds
repo_name: motioncone
docs_dir: docs
exclude_docs: |
  gallery.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
extra_javascript:
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
plugins:
  - search
  - gen-files:
      scripts:
        - docs/gallery.py
  - mkdocs-jupyter:
      execute: true
      include: ["notebooks/*.ipynb"]
      allow_errors: false
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            show_signature_annotations: false
nav:
  - Getting started: index.md
  - Conventions: conventions.md
  - Theory: theory.md
  - Beyond the ellipsoid: limit_surfaces.md
  - Simulator: simulator.md
  - Performance: performance.md
  - Architecture: architecture.md
  - Notebooks:
      - Point versus line contact: notebooks/01_point_vs_line_contact.ipynb
      - Symbolic derivation: notebooks/02_symbolic_derivation.ipynb
      - Where the closed form breaks: notebooks/03_where_the_closed_form_breaks.ipynb
  - Gallery:
      - gallery/index.md
      - gallery/paper_case.md
      - gallery/parameter_sweep.md
      - gallery/point_vs_line_contact.md
      - gallery/limit_surface_error_study.md
      - gallery/sensitivity_experiment.md
      - gallery/ablation_sticking_constraint.md
      - gallery/pictures.md
  - API reference: api.md
  - Changelog: changelog.md
