site_name: quasigrasp
site_description: Stability, closure and instantaneous velocity of grasped frictionless objects (Trinkle 1992)
docs_dir: docs
site_dir: site
strict: true
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Grasp files: grasp-files.md
  - Scene files: scenes.md
  - Friction: friction.md
  - Exact answers: exact.md
  - JSON output: output.md
  - Command line: cli.md
  - Conventions: conventions.md
  - Python API: api.md
theme:
  name: mkdocs
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            extensions:
              - scripts/mkdocs_doctests.py:DoctestFences
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            heading_level: 3
            members_order: source
            show_signature_annotations: false
            separate_signature: true
