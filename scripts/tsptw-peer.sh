#!/usr/bin/env bash
# evplan against PyVRP on the hard TSPTW sets, one instance at a time, each
# solver given SECONDS per instance (evplan first, then the peer, on the same
# instance). Writes OUT/<group>/tsptw_runs.csv and a log with the load.
#
# Usage: scripts/tsptw-peer.sh SECONDS OUT [SOLVERS] [BIN]
#   SOLVERS: evplan solvers, comma-separated (default auto)
#   BIN: the evplan binary (default target/release/evplan)
# CPU=1: SECONDS of CPU time of the solving thread for both (`--cpu-time`),
#   for a fair comparison on a busy machine.
# Needs PyVRP in .tools/pyvrp (python3 -m venv .tools/pyvrp && .tools/pyvrp/bin/pip install pyvrp==0.14.1)
# or $EVPLAN_PYVRP_PYTHON; without it only evplan runs.
set -euo pipefail
secs=${1:?seconds per instance}
out=${2:?output folder}
solvers=${3:-auto}
bin=${4:-target/release/evplan}
dir=${TSPTW_DIR:-../shared/benchmarks/tsptw}
[ -d "$dir" ] || dir=/work/shared/benchmarks/tsptw
mkdir -p "$out"
log="$out/log.txt"
run() {
    local group=$1; shift
    echo "== $group $(date -u +%FT%TZ) load: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"
    /usr/bin/time -v nice -n 10 "$bin" bench --tsptw "$dir" --solvers "$solvers" \
        --time-limit "$secs" ${CPU:+--cpu-time} --threads 1 --no-charts --quiet \
        --out "$out/$group" "$@" \
        > "$out/$group/table.txt" 2> "$out/$group/stderr.txt" || true
    grep -E "User time|Elapsed" "$out/$group/stderr.txt" | tee -a "$log"
    sed -n '/^set /,$p' "$out/$group/table.txt" | tee -a "$log"
    echo "   load after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"
}
mkdir -p "$out/ohlmann_thomas" "$out/dasilva_urrutia" "$out/dumas"
run ohlmann_thomas --sets ohlmann_thomas
run dasilva_urrutia --sets dasilva_urrutia --per-class 1
run dumas --sets dumas --min-nodes 101
