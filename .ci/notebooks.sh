#!/usr/bin/env bash
# CI step for the notebooks, in two phases that `.ci/run` starts at different times:
#
#   .ci/notebooks.sh setup   installs what executing them needs, each part skipped when it is already
#                            present (safe to run again: a second run installs nothing);
#   .ci/notebooks.sh run     executes every notebook headlessly (notebooks/run-all), failing on any
#                            cell error; needs report/results.json (R-results.ipynb reads it);
#   .ci/notebooks.sh         both, one after the other.
#
# What `setup` installs:
#   - the evcxr Jupyter kernel: `cargo install --locked evcxr_jupyter` (0.22), then
#     `evcxr_jupyter --install` (registers the `rust` kernel). Its build, mostly rust-analyzer's crates,
#     is the longest part of the set-up, so it is built at opt-level 1: at 0 the kernel's own analysis
#     of every cell (rust-analyzer inferring the types of the cell's variables) becomes the slowest part
#     of each notebook, at 1 it stays a small share while the build takes far less than at the default 3.
#     The notebooks' own code is compiled by rustc at the level each notebook asks for;
#   - Jupyter and nbconvert from PyPI, into a virtual environment this script makes
#     (target/jupyter-venv; a stock Debian python refuses `pip install` outside one, PEP 668).
#     Debian's python3 needs the python3-venv package for `python3 -m venv`; it is installed when missing.
#
# Executed copies and per-notebook logs and timings go to target/notebooks-run/. `R-results.ipynb` is the
# one notebook that enables the library's `polars` feature; the shared evcxr build folder (target/evcxr)
# builds polars once.
set -euo pipefail
cd "$(dirname "$0")/.."
phase="${1:-all}"
venv="target/jupyter-venv"

setup() {
    local start
    start=$(date +%s)
    if ! command -v evcxr_jupyter >/dev/null 2>&1; then
        echo "notebooks: installing evcxr_jupyter 0.22.0 (opt-level 1)"
        CARGO_PROFILE_RELEASE_OPT_LEVEL=1 cargo install --locked evcxr_jupyter --version 0.22.0
    fi
    if ! "$venv/bin/python" -c "import nbconvert, jupyter_client, ipykernel, jupyter_core" >/dev/null 2>&1; then
        echo "notebooks: installing jupyter and nbconvert into $venv"
        mkdir -p target
        if ! python3 -m venv --clear "$venv"; then
            apt-get update -qq
            DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv >/dev/null
            python3 -m venv --clear "$venv"
        fi
        "$venv/bin/python" -m pip install --quiet --disable-pip-version-check jupyter nbconvert
    fi
    local kernels
    kernels="$(PATH="$PWD/$venv/bin:$PATH" python3 -m jupyter kernelspec list 2>/dev/null || true)"
    if ! grep -qE '^\s*rust\s' <<< "$kernels"; then
        echo "notebooks: registering the evcxr kernel"
        PATH="$PWD/$venv/bin:$PATH" evcxr_jupyter --install
    fi
    echo "notebooks: set-up took $(( $(date +%s) - start )) s"
}

run() {
    if [ ! -s report/results.json ]; then
        echo "notebooks: report/results.json is missing (R-results.ipynb reads it); run the report first" >&2
        exit 1
    fi
    PATH="$PWD/$venv/bin:$PATH" notebooks/run-all --out target/notebooks-run
}

case "$phase" in
    setup) setup ;;
    run) run ;;
    all) setup; run ;;
    *) echo "usage: .ci/notebooks.sh [setup|run]" >&2; exit 2 ;;
esac
