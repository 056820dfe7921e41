# The same lint and type checks as .ci/run, before each commit: `pre-commit install` once, or
# `pre-commit run --all-files`. Local hooks use the project's own environment (.venv, made by
# scripts/install.sh), so they check with the ruff and mypy versions and the configuration
# (pyproject.toml) that CI uses.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types: [python]
      - id: mypy
        name: mypy (puppeteer/)
        entry: .venv/bin/mypy
        language: system
        types: [python]
        pass_filenames: false
