site_name: mmplan
site_description: Whole-body motion planning for mobile manipulators with nonholonomic platforms
repo_url: https://github.com/mmplan/mmplan
docs_dir: docs
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            # the docstrings group parameters ("x, y, theta: ..."), which griffe's
            # Google parser reads as unknown names: not an error of the page
            docstring_options:
              warnings: false
            show_source: false
            show_root_heading: true
            show_submodules: false
            members_order: source
            merge_init_into_class: true
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.snippets:
      base_path: [docs]
      check_paths: true
# The narrative of the generated task-file page (scripts/docs_reference.py reads it).
exclude_docs: |
  includes/
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Getting started: index.md
  - Task files: task-file.md
  - Robots and platforms: robots.md
  - Joint limits: limits.md
  - Collisions: collisions.md
  - Vibration: vibration.md
  - Sweeps: sweeps.md
  - From plan to robot: export.md
  - Step API: step.md
  - Interruptions and inputs: robustness.md
  - The method: METHOD.md
  - The method in code: design.md
  - Benchmarks: bench.md
  - API reference: api.md
