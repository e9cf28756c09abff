#!/bin/sh
# Build and run the Pinocchio C++ benchmark against the pip-installed Pinocchio (pip install pin
# cmeel-eigen) with the compile definitions its CMake targets export, plain -O3 (no -march=native: the Rust side is built without target-cpu=native either).
# Run from the repository root: sh crates/astronaut/benches/pinocchio_cpp/run.sh
set -e
HERE=$(dirname "$0")
P=$(python3 -c "import cmeel, os; print(os.path.join(os.path.dirname(os.path.dirname(cmeel.__file__)), 'cmeel.prefix'))")
OUT=${TMPDIR:-/tmp}/pinocchio_bench
mkdir -p "$OUT"
python3 "$HERE/export_models.py" "$OUT"
g++ -O3 -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -I"$P/include" -I"$P/include/eigen3" "$HERE/bench.cpp" -o "$OUT/bench" \
  -L"$P/lib" -lpinocchio_default -Wl,-rpath,"$P/lib"
"$OUT/bench" "$OUT/astronaut31_quaternion.txt" "$OUT/astronaut31_euler.txt" "$OUT/system43_quaternion.txt"
