# Wheels and the sdist, built and tested on every tag (v*), published to PyPI.
# Adapted from `maturin generate-ci github` (maturin 1.16). One abi3 wheel per platform
# serves CPython >= 3.11 (pyo3's abi3-py311 feature). Linux wheels are built in the
# manylinux2014 container (manylinux: auto), so they need glibc >= 2.17.
name: release

on:
  push:
    tags: ["v*"]
  workflow_dispatch:

permissions:
  contents: read

jobs:
  linux:
    runs-on: ubuntu-22.04
    strategy:
      matrix:
        target: [x86_64, aarch64]
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.11"
      - name: Build wheel
        uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.target }}
          args: --release --out dist
          manylinux: auto
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-linux-${{ matrix.target }}
          path: dist
      - name: Test wheel (x86_64)
        if: matrix.target == 'x86_64'
        shell: bash
        run: |
          set -e
          python -m venv "$RUNNER_TEMP/venv"
          "$RUNNER_TEMP/venv/bin/pip" install dist/mtrrt-*.whl pytest
          cd "$RUNNER_TEMP"
          venv/bin/mtrrt plan maze --plot maze.png
          venv/bin/python -m pytest -q --rootdir "$GITHUB_WORKSPACE" "$GITHUB_WORKSPACE/tests/test_planner.py" "$GITHUB_WORKSPACE/tests/test_cli.py"
      - name: Test wheel (aarch64, emulated)
        if: matrix.target == 'aarch64'
        uses: uraimo/run-on-arch-action@v3
        with:
          arch: aarch64
          distro: ubuntu24.04
          githubToken: ${{ github.token }}
          install: |
            apt-get update
            apt-get install -y --no-install-recommends python3 python3-venv
          run: |
            set -e
            python3 -m venv /tmp/venv
            /tmp/venv/bin/pip install dist/mtrrt-*.whl pytest
            cd /tmp && /tmp/venv/bin/mtrrt plan maze

  macos:
    runs-on: ${{ matrix.runner }}
    strategy:
      matrix:
        include:
          - runner: macos-15-intel
            target: x86_64
          - runner: macos-latest
            target: aarch64
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.11"
      - name: Build wheel
        uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.target }}
          args: --release --out dist
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-macos-${{ matrix.target }}
          path: dist
      - name: Test wheel
        run: |
          set -e
          python -m venv "$RUNNER_TEMP/venv"
          "$RUNNER_TEMP/venv/bin/pip" install dist/mtrrt-*.whl pytest
          cd "$RUNNER_TEMP"
          venv/bin/mtrrt plan maze --plot maze.png
          venv/bin/python -m pytest -q --rootdir "$GITHUB_WORKSPACE" "$GITHUB_WORKSPACE/tests/test_planner.py" "$GITHUB_WORKSPACE/tests/test_cli.py"

  windows:
    runs-on: windows-latest
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.11"
          architecture: x64
      - name: Build wheel
        uses: PyO3/maturin-action@v1
        with:
          target: x64
          args: --release --out dist
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-windows-x64
          path: dist
      - name: Test wheel
        shell: bash
        run: |
          set -e
          python -m venv "$RUNNER_TEMP/venv"
          "$RUNNER_TEMP/venv/Scripts/pip" install dist/mtrrt-*.whl
          cd "$RUNNER_TEMP"
          venv/Scripts/mtrrt plan maze

  sdist:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v6
      - name: Build sdist
        uses: PyO3/maturin-action@v1
        with:
          command: sdist
          args: --out dist
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-sdist
          path: dist

  publish:
    runs-on: ubuntu-latest
    if: startsWith(github.ref, 'refs/tags/')
    needs: [linux, macos, windows, sdist]
    permissions:
      id-token: write
      contents: write
      attestations: write
    steps:
      - uses: actions/download-artifact@v7
      - name: Attest the artifacts
        uses: actions/attest@v4
        with:
          subject-path: "wheels-*/*"
      - uses: astral-sh/setup-uv@v7
      - name: Publish to PyPI
        run: uv publish 'wheels-*/*'
        env:
          UV_PUBLISH_TOKEN: ${{ secrets.PYPI_API_TOKEN }}
