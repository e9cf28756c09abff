#!/usr/bin/env bash
# Regenerate the MuJoCo goldens of the exported capture scene: export it, then check it in MuJoCo
# (installed with pip in a venv) and write crates/astronaut/golden/mujoco_scene.json.
# Run from anywhere: scripts/mjcf/run.sh [VENV_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
venv="${1:-${TMPDIR:-/tmp}/eva-mjcf-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet mujoco numpy
fi
cargo run --release -p sandbox -- export mjcf --scene --out crates/astronaut/golden/scene.xml
"$venv/bin/python" scripts/mjcf/check_scene.py
