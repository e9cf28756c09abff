#!/usr/bin/env bash
# Times this crate's to_geodetic / to_geodetic_batch and GeographicLib's Geocentric::Reverse on the
# same points (the criterion bench's two sets), with the same clock (thread CPU time, best of
# PASSES passes), alternating the two programs ALTERNATIONS times in one run. Installs Debian's
# libgeographiclib-dev when it is missing; `cargo test` never needs it.
#
# Usage, from anywhere: bash scripts/geographiclib/run.sh    (ALTERNATIONS=3 PASSES=5 by default)
set -euo pipefail
cd "$(dirname "$0")/../.."
ALTERNATIONS=${ALTERNATIONS:-3}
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
for alt in $(seq "$ALTERNATIONS"); do
  anchor time "$PASSES" | sed "s/^/alternation $alt /" | tee -a "$LOG"
  "$OUT/geographiclib_bench" "$OUT" "$PASSES" "${SETS[@]}" | sed 's/ (checksum.*//' \
    | sed "s/^/alternation $alt /" | tee -a "$LOG"
done
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "# ratios within each alternation (ours / GeographicLib, thread CPU time)"
awk '
  { alt = $2; what = $3 " " $4; set = $5; ns = $6; t[alt, what, set] = ns; w[what] = 1; s[set] = 1; if (alt > n) n = alt }
  END {
    g = "geographiclib Geocentric::Reverse"
    for (what in w) if (what != g && what !~ /par_/) for (set in s) {
      line = sprintf("%-32s %-10s", what, set)
      for (i = 1; i <= n; i++) if ((i, g, set) in t)
        line = line sprintf("  %.3f", t[i, what, set] / t[i, g, set])
      print line
    }
  }' "$LOG" | sort
