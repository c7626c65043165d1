# The documentation site: `make docs` builds it into site/ (offline: no fonts, scripts or data
# are fetched), and tests/test_docs.py builds it with --strict, so a broken link or a missing API
# reference fails `make test`.
site_name: screwkit
site_description: Robot mechanics in the screw-theory formulation of Modern Robotics
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  *.py

theme:
  name: material
  font: false          # no web fonts: the system's own
  features:
    - navigation.sections
    - content.code.copy
  palette:
    primary: indigo

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true    # docs/mathml.py turns each formula into MathML at build time
  - pymdownx.highlight
  - pymdownx.superfences

hooks:
  - docs/mathml.py

extra_css:
  - stylesheets/math.css

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: google
            allow_inspection: false   # the native module is read from its stubs, _core.pyi
            show_source: false
            filters: public          # what __all__ names (the native functions are re-exported aliases)
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            extensions:
              - docs/griffe_screwkit.py:ScrewkitDocstrings

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Tutorials:
      - "2. Configuration space": tutorials/ch02-configuration-space.md
      - "3. Rigid-body motions": tutorials/ch03-rigid-body-motions.md
      - "4. Forward kinematics": tutorials/ch04-forward-kinematics.md
      - "5. Velocity kinematics and statics": tutorials/ch05-velocity-kinematics.md
      - "6. Inverse kinematics": tutorials/ch06-inverse-kinematics.md
      - "8. Dynamics": tutorials/ch08-dynamics.md
      - "9. Trajectory generation": tutorials/ch09-trajectories.md
      - "11. Control and simulation": tutorials/ch11-control.md
      - "13. Wheeled mobile robots": tutorials/ch13-mobile.md
  - Command line: cli.md
  - Seeing: seeing.md
  - Studies on Dask: studies.md
  - Coming from:
      - modern_robotics: coming-from-modern-robotics.md
      - Pinocchio: coming-from-pinocchio.md
      - Robotics Toolbox: coming-from-robotics-toolbox.md
  - API reference:
      - screwkit: api/screwkit.md
      - screwkit.so3: api/so3.md
      - screwkit.se3: api/se3.md
      - screwkit.robots: api/robots.md
      - screwkit.ik: api/ik.md
      - screwkit.inertia: api/inertia.md
      - screwkit.trajectory: api/trajectory.md
      - screwkit.control: api/control.md
      - screwkit.mechanisms: api/mechanisms.md
      - screwkit.mobile: api/mobile.md
      - screwkit.plot: api/plot.md
      - screwkit.view: api/view.md
      - screwkit.studies: api/studies.md
      - screwkit.mr: api/mr.md
  - Architecture: architecture.md
  - Benchmarks: benchmarks.md
  - Performance notes: performance-notes.md
  - Reliability: reliability.md
  - mr differences: mr-differences.md
