#!/bin/sh
# Work-precision diagram of the dynamic coupling (docs/benchmarks.md, "Work-precision of the
# dynamic coupling"): builds our and rapier's example runners, exports the astronaut MJCF, installs
# MuJoCo and matplotlib with pip into a venv (target/workprecision/venv) and writes
# docs/img/workprecision.png and target/workprecision/table.md.
#   sh scripts/workprecision/run.sh [ROUNDS]
set -eu
cd "$(dirname "$0")/../.."
ROUNDS=${1:-3}
OUT=target/workprecision
VENV=$OUT/venv
mkdir -p "$OUT"
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q "mujoco==4.1.0" matplotlib numpy
fi
cargo build --release -p reference-engine --example dynamic_workprecision
cargo build --release -p rapier-engine --example dynamic_bar
cargo build --release -p sandbox
target/release/sandbox export mjcf --out "$OUT/astronaut.xml"
uptime
"$VENV/bin/python" scripts/workprecision/workprecision.py \
  --ours target/release/examples/dynamic_workprecision \
  --rapier target/release/examples/dynamic_bar \
  --mjcf "$OUT/astronaut.xml" --scenario assets/sts49.json \
  --rounds "$ROUNDS" --png docs/img/workprecision.png --table "$OUT/table.md"
uptime
cat "$OUT/table.md"
