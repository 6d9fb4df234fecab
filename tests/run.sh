#!/usr/bin/env bash
# The test command: provisions what the tests need, then runs them all.
#
#   tests/run.sh [ARGS...]      # ARGS go to `cargo test --release`
#
# The tests need, besides Rust:
#   - Mesa's EGL and OpenGL (llvmpipe): the rendering tests draw for real on
#     the software adapter (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri);
#   - Xvfb: the window test runs the real app under a virtual X server
#     (Debian: xvfb);
#   - Python 3 with venv: the Python module (python/) is installed into
#     target/python-venv with maturin, NumPy, pytest, gsd, freud, Pillow and
#     OVITO (its GSD reader),
#     and its tests and example run there;
#   - Python 3 with ASE and Pillow: a trajectory test reads our extended
#     XYZ, and the compare-view test our GIF recording, with readers we did
#     not write. They go into the project-local target/python (pip install
#     --target), never into the system's Python.
#
# What is already there is left alone, so a second run installs nothing.
# What is missing is installed with apt-get (as root, or through sudo
# without a password) and pip. Where that cannot be done (no root, no
# network) the script names what to install and exits 1: no test is ever
# skipped for lack of a tool.
set -euo pipefail
cd "$(dirname "$0")/.."

target=${CARGO_TARGET_DIR:-target}
python_dir=$(mkdir -p "$target" && cd "$target" && pwd)/python

say() { echo "tests/run.sh: $*" >&2; }

# --- system packages -------------------------------------------------------
need=()
ldconfig -p 2>/dev/null | grep -q 'libEGL\.so\.1' || need+=(libegl1)
ldconfig -p 2>/dev/null | grep -q 'libEGL_mesa\.so' || need+=(libegl-mesa0 libgl1-mesa-dri)
command -v Xvfb >/dev/null || need+=(xvfb)
command -v python3 >/dev/null || need+=(python3 python3-pip)
if command -v python3 >/dev/null && ! python3 -m pip --version >/dev/null 2>&1; then
  need+=(python3-pip)
fi
if command -v python3 >/dev/null && ! python3 -c "import ensurepip, venv" 2>/dev/null; then
  need+=(python3-venv)
fi

if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    as_root=()
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
    as_root=(sudo -n)
  else
    say "missing system packages: ${need[*]}"
    say "install them as root and run this again:"
    say "  apt-get update && apt-get install -y ${need[*]}"
    exit 1
  fi
  say "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if ! "${as_root[@]}" apt-get update -q || ! "${as_root[@]}" apt-get install -y -q "${need[@]}"; then
    say "apt-get could not install ${need[*]} (no network?)"
    say "install them and run this again: apt-get install -y ${need[*]}"
    exit 1
  fi
fi

# --- ASE and Pillow, project-local -------------------------------------------
export PYTHONPATH="$python_dir${PYTHONPATH:+:$PYTHONPATH}"
if ! python3 -c "import ase, PIL" 2>/dev/null; then
  say "installing ASE and Pillow into $python_dir"
  if ! python3 -m pip install -q --disable-pip-version-check --no-warn-conflicts \
       --root-user-action=ignore --target "$python_dir" ase pillow; then
    say "pip could not install ASE and Pillow (no network?)"
    say "install them and run this again: python3 -m pip install --target $python_dir ase pillow"
    exit 1
  fi
  python3 -c "import ase, PIL" || { say "ASE or Pillow installed into $python_dir but does not import"; exit 1; }
fi

# --- the Python module's environment, project-local ---------------------------
# A virtual environment in target/python-venv with maturin (the module's
# build backend), NumPy, pytest, gsd, freud, Pillow and OVITO: the module's
# tests read its files with readers we did not write. Never the system's
# Python.
venv="$(cd "$target" && pwd)/python-venv"
vpy="$venv/bin/python"
if [ ! -x "$vpy" ]; then
  say "making the virtual environment $venv"
  if ! python3 -m venv "$venv"; then
    say "python3 -m venv failed: install Python's venv module (Debian: apt-get install python3-venv)"
    exit 1
  fi
fi
if ! "$vpy" -c "import maturin, numpy, pytest, gsd.hoomd, freud, PIL, ovito" 2>/dev/null; then
  say "installing maturin, numpy, pytest, gsd, freud-analysis, pillow and ovito into $venv"
  if ! "$vpy" -m pip install -q --disable-pip-version-check maturin numpy pytest gsd \
       freud-analysis pillow ovito; then
    say "pip could not install them (no network?)"
    say "install them and run this again: $vpy -m pip install maturin numpy pytest gsd freud-analysis pillow ovito"
    exit 1
  fi
fi

# --- the tests ---------------------------------------------------------------
# The test command compares pictures, never rewrites them: UPDATE_SNAPSHOTS
# from the environment would make egui_kittest write the golden pictures
# (tests/ui_snapshots.rs fails such a run anyway).
unset UPDATE_SNAPSHOTS
# Every test binary runs, even after a failure, so that one failure does not
# hide the others.
status=0
cargo test --release --no-fail-fast "$@" || status=$?
# The headless build (no gui feature: no wgpu, winit, egui), whose users
# script runs and figures: its library's own tests, which need no renderer
# (only the library is built again without the feature). Not when ARGS pick
# tests of the default build.
if [ $# -eq 0 ]; then
  say "the headless build's library tests (--no-default-features)"
  cargo test --release --no-default-features --lib || status=$?
  # The Python module as a user installs it (pip install ./python: maturin
  # builds it in this target folder, sharing every dependency), its tests,
  # and the example docs/python.md walks through.
  say "the Python module: pip install ./python, its tests, python/examples/fig3_alpha.py"
  if PATH="$venv/bin:$PATH" "$vpy" -m pip install -q --disable-pip-version-check \
       --no-build-isolation ./python; then
    GRANULAR_GAS_BIN="$target/release/granular-gas" "$vpy" -m pytest -q python/tests || status=$?
    "$vpy" python/examples/fig3_alpha.py || status=$?
  else
    say "pip install ./python failed"
    status=1
  fi
fi
exit $status
