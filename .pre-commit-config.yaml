# `pre-commit install` once; then each commit runs the same checks as part of `make lint`.
# The ruff rev matches the ruff that `make install` puts in .venv (`.venv/bin/ruff --version`);
# bump them together.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff-check  # `ruff check`, configured in pyproject.toml; not the formatter
        files: ^(python|tests|benches)/
  - repo: local
    hooks:
      - id: rustfmt
        name: rustfmt (cargo fmt --all -- --check)
        entry: cargo fmt --all -- --check
        language: system
        types: [rust]
        pass_filenames: false
