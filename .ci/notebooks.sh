#!/usr/bin/env bash
# CI step for the notebooks: installs what executing them needs, each part skipped when
# it is already present, then executes every notebook headlessly (notebooks/run-all), failing on
# any cell error. Safe to run again: a second run installs nothing.
#
#   - the evcxr Jupyter kernel: `cargo install --locked evcxr_jupyter` (0.22), then
#     `evcxr_jupyter --install` (registers the `rust` kernel);
#   - Jupyter and nbconvert from PyPI, into a virtual environment this script makes
#     (target/jupyter-venv; a stock Debian python refuses `pip install` outside one, PEP 668),
#     whose bin/ is then put first on PATH for notebooks/run-all. Debian's python3 needs the
#     python3-venv package for `python3 -m venv`; it is installed when missing.
#
# Executed copies and per-notebook logs and timings go to target/notebooks-run/. `R-results.ipynb` reads the
# report's report/results.json (written by `report --check` before this step) and is the one notebook that
# enables the library's `polars` feature; the shared evcxr build folder (target/evcxr) builds polars once.
set -euo pipefail
cd "$(dirname "$0")/.."

step_start=$(date +%s)
if ! command -v evcxr_jupyter >/dev/null 2>&1; then
    echo "notebooks: installing evcxr_jupyter 0.22.0"
    cargo install --locked evcxr_jupyter --version 0.22.0
fi
venv="target/jupyter-venv"
if ! "$venv/bin/python" -c "import nbconvert, jupyter_client, ipykernel, jupyter_core" >/dev/null 2>&1; then
    echo "notebooks: installing jupyter and nbconvert into $venv"
    if ! python3 -m venv --clear "$venv"; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv >/dev/null
        python3 -m venv --clear "$venv"
    fi
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check jupyter nbconvert
fi
export PATH="$PWD/$venv/bin:$PATH"
if ! python3 -m jupyter kernelspec list 2>/dev/null | grep -qE '^\s*rust\s'; then
    echo "notebooks: registering the evcxr kernel"
    evcxr_jupyter --install
fi
echo "notebooks: set-up took $(( $(date +%s) - step_start )) s"

if [ ! -s report/results.json ]; then
    echo "notebooks: report/results.json is missing (R-results.ipynb reads it); run the report first" >&2
    exit 1
fi
notebooks/run-all --out target/notebooks-run
