#!/usr/bin/env bash
# The Python module (python/) and the Blender add-on (blender/) under CI, called by .ci/run
# after `cargo build` (so the dependencies are built) and before `cargo test` (whose summary
# closes the log). In a virtual environment made here: maturin builds the module's wheel with
# the dev profile into the same target folder (only the binding crate is compiled anew), pip
# installs it beside numpy, pytest and bpy (Blender as a Python module, from PyPI; where it
# cannot be installed the add-on's tests say they skip), then pytest runs both test folders.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
begin=$(date +%s)
python=$(command -v python3.11 || command -v python3) \
    || { echo "python3 is required for the Python module's tests"; exit 1; }
venv="$target/py-venv"
[ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
pip=("$venv/bin/python" -m pip install -q --disable-pip-version-check)
"${pip[@]}" "maturin>=1.5,<2" numpy pytest
# bpy's wheels exist for one Python per Blender release (3.11 for 4.x).
"${pip[@]}" "bpy<5" || echo "note: bpy could not be installed for $("$venv/bin/python" --version); the Blender tests skip"
start=$(date +%s)
rm -rf "$target/wheels"
"$venv/bin/maturin" build --profile dev -m python/Cargo.toml -i "$venv/bin/python" -o "$target/wheels"
"${pip[@]}" --force-reinstall --no-deps "$target"/wheels/shadetree-*.whl
echo "python: wheel built and installed in $(( $(date +%s) - start )) s"
SHADETREE="$(cd "$target" && pwd)/debug/shadetree" CARGO_TARGET_DIR="$(cd "$target" && pwd)" \
    "$venv/bin/python" -m pytest -q -rs -p no:cacheprovider python/tests blender/tests
echo "python: the Python part of CI took $(( $(date +%s) - begin )) s"
