#!/usr/bin/env bash
# Times this crate's to_geodetic / to_geodetic_batch and GeographicLib's Geocentric::Reverse on the
# same points (the criterion bench's two sets), with the same clock (thread CPU time, best of
# PASSES passes), alternating the two programs ROUNDS times in one session. Installs Debian's
# libgeographiclib-dev when it is missing; `cargo test` never needs it.
#
# Usage, from anywhere: bash scripts/geographiclib/run.sh    (ROUNDS=3 PASSES=5 by default)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROUNDS=${ROUNDS:-3}
PASSES=${PASSES:-5}
OUT="$PWD/target/geodesy-anchor"
SETS=(near_earth wide)

if [ ! -f /usr/include/GeographicLib/Geocentric.hpp ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libgeographiclib-dev g++
fi
mkdir -p "$OUT"
g++ -O3 -march=native -std=c++17 scripts/geographiclib/bench.cpp -lGeographicLib \
  -o "$OUT/geographiclib_bench"
anchor() { cargo bench -q -p geodetic --features rayon --bench anchor -- "$@"; }
anchor write "$OUT" >/dev/null

echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD)$(git diff --quiet || echo '+dirty')"
echo "# $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores;" \
  "GeographicLib $(dpkg-query -W -f '${Version}' libgeographiclib-dev 2>/dev/null || echo '?')"
echo "# load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
LOG="$OUT/run.log"
: >"$LOG"
for round in $(seq "$ROUNDS"); do
  anchor time "$PASSES" | sed "s/^/round $round /" | tee -a "$LOG"
  "$OUT/geographiclib_bench" "$OUT" "$PASSES" "${SETS[@]}" | sed 's/ (checksum.*//' \
    | sed "s/^/round $round /" | tee -a "$LOG"
done
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "# same-round ratios (ours / GeographicLib, thread CPU time)"
awk '
  { round = $2; what = $3 " " $4; set = $5; ns = $6; t[round, what, set] = ns; w[what] = 1; s[set] = 1; r[round] = 1 }
  END {
    g = "geographiclib Geocentric::Reverse"
    for (what in w) if (what != g && what !~ /par_/) for (set in s) {
      line = sprintf("%-32s %-10s", what, set)
      for (round in r) if ((round, g, set) in t)
        line = line sprintf("  %.3f", t[round, what, set] / t[round, g, set])
      print line
    }
  }' "$LOG" | sort
