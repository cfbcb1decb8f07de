# The checks of scripts/check.sh, before each commit (the quick ones) and before each push
# (the ones that need the installed package or a build). Local hooks over the tools that
# `bash scripts/setup.sh --dev` installs, so that pre-commit, .ci/run and a contributor's shell
# run the same versions:
#
#   .venv/bin/pre-commit install --hook-type pre-commit --hook-type pre-push
#   .venv/bin/pre-commit run --all-files                       # the pre-commit ones, now
#   .venv/bin/pre-commit run --all-files --hook-stage pre-push  # the others (reinstall first)
default_install_hook_types: [pre-commit, pre-push]
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: bash scripts/check.sh ruff
        language: system
        types: [python]
        pass_filenames: false
      - id: ruff-format
        name: ruff format --check
        entry: bash scripts/check.sh format
        language: system
        types: [python]
        pass_filenames: false
      - id: mypy
        name: mypy (strict)
        entry: bash scripts/check.sh mypy
        language: system
        types_or: [python, pyi]
        pass_filenames: false
      - id: clang-format
        name: clang-format --dry-run -Werror
        entry: bash scripts/check.sh clang-format
        language: system
        types_or: [c++]
        pass_filenames: false
      - id: stubtest
        name: stubtest of pydelaunay._core (installed package)
        entry: bash scripts/check.sh stubtest
        language: system
        pass_filenames: false
        always_run: true
        stages: [pre-push]
      - id: doctests
        name: doctests of every module (installed package)
        entry: bash scripts/check.sh doctests
        language: system
        pass_filenames: false
        always_run: true
        stages: [pre-push]
      - id: cpp-tests
        name: C++ tests (ctest)
        entry: bash scripts/check.sh cpp-tests
        language: system
        pass_filenames: false
        always_run: true
        stages: [pre-push]
      - id: assertion-scope
        name: CGAL's assertions on for the mesher's templates only
        entry: bash scripts/check.sh assertion-scope
        language: system
        types_or: [c++]
        pass_filenames: false
        stages: [pre-push]
      - id: pytest
        name: pytest
        entry: bash scripts/check.sh pytest
        language: system
        pass_filenames: false
        always_run: true
        stages: [pre-push]
