#!/usr/bin/env bash
# The paper's experiments, every folder under docs/experiments/ and the
# tables of docs/experiments.md, from the code as it is (docs/experiments.md,
# "How to run"). `make experiments` runs this.
#
# Resumable: run it again after an interruption and each folder whose
# meta.toml records the same command and solver code (`code`, which a later
# commit that changes only docs or the TUI keeps) goes on where it stopped
# (--resume-if-same); other folders start afresh. Parallel over trips (--threads, default: every
# core). Split over machines: SHARD=K/N on machine K writes to OUT/K-of-N/;
# then MERGE=N joins the N parts (copied into OUT/) and fills the tables.
#
# Settings (environment):
#   TRIPS=100          trips per size (the paper: 100)
#   OUT=docs/experiments
#   DOC=docs/experiments.md   the file whose tables are filled (empty: none)
#   ONLY="tenure dod"  only these experiments (default: all, see EXPERIMENTS)
#   SIZES=...          override every experiment's sizes (for a smoke run)
#   ITERATIONS=300     the iteration budget of the per-iteration figures
#   WALL="1 15:20"     the equal-wall-time views of Fig. 5: seconds, and
#                      after a colon the trips per size when not TRIPS (the
#                      15 s view of 100 trips is ~34 CPU-hours; docs/decisions.md)
#   THREADS=           worker threads (default: one per core)
#   EVPLAN=            the binary (default: cargo build --release, then target/release/evplan)
#   TSPTW=../shared/benchmarks/tsptw   the TSPTW benchmark folder (experiment
#                      `tsptw`; skipped with a note when it is not there)
#   TSPTW_MAX_NODES=101                its largest instances (for a smoke run)
#   SHARD=K/N, MERGE=N see above
set -euo pipefail
cd "$(dirname "$0")/.."

TRIPS="${TRIPS:-100}"
OUT="${OUT:-docs/experiments}"
DOC="${DOC-docs/experiments.md}"
ITERATIONS="${ITERATIONS:-300}"
WALL="${WALL:-1 15:20}"
TSPTW="${TSPTW:-../shared/benchmarks/tsptw}"
TSPTW_MAX_NODES="${TSPTW_MAX_NODES:-101}"
EXPERIMENTS="tenure dod repair colony aco-grid tsptw final"
ONLY="${ONLY:-$EXPERIMENTS}"

if [ -z "${EVPLAN:-}" ]; then
    cargo build --release --quiet --bin evplan
    EVPLAN="${CARGO_TARGET_DIR:-target}/release/evplan"
fi

# The sizes of an experiment (SIZES overrides them all).
sizes() { echo "${SIZES:-$1}"; }

# run NAME ARGS...: one bench into its folder, resumed when the folder's
# run is the same command on the same solver code.
run() {
    local name="$1"
    shift
    local dir="$OUT/$name"
    local extra=()
    if [ -n "${SHARD:-}" ]; then
        dir="$OUT/${SHARD/\//-of-}/$name"
        extra+=(--shard "$SHARD")
    fi
    mkdir -p "$dir"
    if [ -f "$dir/meta.toml" ] && [ -f "$dir/runs.journal.csv" ]; then
        extra+=(--resume-if-same)
    fi
    echo "== $name -> $dir ${extra[*]:-}"
    "$EVPLAN" bench "$@" --trips "${VIEW_TRIPS:-$TRIPS}" --seed 1 ${THREADS:+--threads "$THREADS"} \
        ${REFERENCE:+--reference "$REFERENCE"} --out "$dir" "${extra[@]}"
}

# views: the folders of Fig. 5, the 300-iteration run and its wall-time views.
views() {
    echo final
    local v
    for v in $WALL; do echo "final-${v%%:*}s"; done
}

# finished NAME: true when OUT/NAME holds a finished run (its runs.csv has
# every row of its journal; a merged folder has no journal).
finished() {
    local dir="$OUT/$1"
    [ -f "$dir/runs.csv" ] || return 1
    [ ! -f "$dir/runs.journal.csv" ] ||
        [ "$(wc -l <"$dir/runs.csv")" = "$(wc -l <"$dir/runs.journal.csv")" ]
}

# reference [BUT]: the finished views of Fig. 5 other than BUT, comma-separated.
reference() {
    local w list=()
    for w in $(views); do
        [ "$w" != "${1:-}" ] && finished "$w" && list+=("$OUT/$w")
    done
    (IFS=,; echo "${list[*]}")
}

# merge NAME: joins OUT/1-of-N/NAME ... OUT/N-of-N/NAME into OUT/NAME.
merge() {
    local name="$1" parts=()
    for k in $(seq 1 "$MERGE"); do parts+=("$OUT/$k-of-$MERGE/$name"); done
    echo "== merge $name"
    "$EVPLAN" bench --merge "$(IFS=,; echo "${parts[*]}")" ${REFERENCE:+--reference "$REFERENCE"} \
        --out "$OUT/$name"
}

for name in $ONLY; do
    case "$name" in
        tenure | dod | repair | colony | aco-grid | tsptw | final) ;;
        *) echo "unknown experiment '$name' (known: $EXPERIMENTS)" >&2; exit 2 ;;
    esac
done

# tsptw: the first Dumas instance of every class up to TSPTW_MAX_NODES
# nodes. A few minutes, so neither resumable nor sharded: it runs whole,
# without SHARD or at the MERGE.
tsptw() {
    local dir="$OUT/tsptw"
    if [ ! -d "$TSPTW" ]; then
        echo "note: no TSPTW benchmark folder at $TSPTW (set TSPTW=): tsptw skipped" >&2
        return
    fi
    echo "== tsptw -> $dir"
    "$EVPLAN" bench --tsptw "$TSPTW" --sets dumas --max-nodes "$TSPTW_MAX_NODES" --per-class 1 \
        --solvers bfd,tabu,alns,aco --iterations "$ITERATIONS" --seed 1 --threads 1 --no-peer \
        --quiet --out "$dir"
}

# experiment NAME: runs one experiment into its folder (or goes on with it,
# or scores a finished one again against REFERENCE).
experiment() {
    local view t
    case "$1" in
        tenure) run tenure --experiment tenure --solvers mip:time=10:max_n=15 \
            --sizes "$(sizes 10,15,20,30,45,60,90,120)" --iterations "$ITERATIONS" ;;
        dod) run dod --experiment dod --solvers tabu:iterations=1000 \
            --sizes "$(sizes 15,30,60,120)" --iterations "$ITERATIONS" ;;
        repair) run repair --experiment repair --solvers tabu:iterations=1000 \
            --sizes "$(sizes 15,30,60,120)" --iterations "$ITERATIONS" ;;
        colony) run colony --experiment colony --solvers tabu:iterations=1000 \
            --sizes "$(sizes 10,20,30,60,120)" ;;
        aco-grid) run aco-grid --experiment aco-grid --solvers tabu:iterations=1000 \
            --sizes "$(sizes 10,30,60)" --iterations "$ITERATIONS" ;;
        final) run final --experiment final --sizes "$(sizes 5,10,15,20,30,45,60,90,120)" \
            --iterations "$ITERATIONS" ;;
        final-*s)
            for view in $WALL; do
                t="${view%%:*}"
                [ "$1" = "final-${t}s" ] || continue
                VIEW_TRIPS="$( [ "$view" = "$t" ] || echo "${view#*:}")" \
                    run "final-${t}s" --experiment final \
                    --sizes "$(sizes 5,10,15,20,30,45,60,90,120)" --time-limit "$t"
            done
            ;;
    esac
}

# The folders an experiment name stands for (final: all views of Fig. 5).
folders() {
    if [ "$1" = final ]; then views; else echo "$1"; fi
}

# Each run's reference f(b), once the runs are done (this only scores
# again): the best of every finished view of Fig. 5 (the same trips; the
# longer runs count), proven where a MIP run proved it. The views are
# scored against each other, the sweeps against the views.
rescore() {
    local name f ref
    for name in $ONLY; do
        [ "$name" = tsptw ] && continue
        for f in $(folders "$name"); do
            finished "$f" || continue
            ref="$(reference "$f")"
            [ -n "$ref" ] || continue
            REFERENCE="$ref" "$@" "$f"
        done
    done
}

if [ -n "${MERGE:-}" ]; then
    for name in $ONLY; do
        if [ "$name" = tsptw ]; then
            tsptw
        else
            for f in $(folders "$name"); do merge "$f"; done
        fi
    done
    rescore merge
elif [ -n "${SHARD:-}" ]; then
    for name in $ONLY; do
        [ "$name" = tsptw ] || for f in $(folders "$name"); do experiment "$f"; done
    done
else
    for name in $ONLY; do
        if [ "$name" = tsptw ]; then
            tsptw
        else
            for f in $(folders "$name"); do experiment "$f"; done
        fi
    done
    rescore experiment
fi

if [ -n "$DOC" ] && [ -z "${SHARD:-}" ]; then
    "$EVPLAN" bench --fill-tables "$DOC"
fi
