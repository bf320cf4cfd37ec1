#!/usr/bin/env bash
# The heavy reliability runs (docs/reliability.md): the large property run,
# the timing of the huge hostile files, the ignored tests, and a long fuzzing
# session. Usage: scripts/nightly.sh [FUZZ_SECONDS]   (default 3600)
set -euo pipefail
cd "$(dirname "$0")/.."

FUZZ_SECONDS="${1:-${FUZZ_SECONDS:-3600}}"
LOG_DIR="${LOG_DIR:-target/nightly}"
mkdir -p "$LOG_DIR"

echo "== property tests: thousands of generated trips x every solver"
# About 1.1 s CPU a trip (release): the default 2,000 take ~37 min CPU.
# EVPLAN_PROPERTY_CASES sets the number (docs/reliability.md).
time nice -n 10 cargo test --release --test properties -- --include-ignored 2>&1 | tee "$LOG_DIR/properties.log"

echo "== hostile files (20,000 events, 5 MB lines, deep nesting) and their times"
cargo test --release --test hostile -- --include-ignored --nocapture 2>&1 | tee "$LOG_DIR/hostile.log"

echo "== saving under injected faults (tmpfs cases need root)"
cargo test --release --test save_faults 2>&1 | tee "$LOG_DIR/save_faults.log"

echo "== fuzzing parse + validate + compile for ${FUZZ_SECONDS} s"
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz@0.13.2 --locked
fi
mkdir -p fuzz/corpus/parse
cp tests/data/good/*.toml tests/data/bad/*.toml tests/data/hostile/*.toml sample-trips/*.toml fuzz/corpus/parse/
(
    cd fuzz
    # -s none: libFuzzer with coverage, no sanitizer: works on stable (NOTES-crates.md §8).
    cargo fuzz run -s none parse corpus/parse -- \
        -max_total_time="$FUZZ_SECONDS" -max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
) 2>&1 | tee "$LOG_DIR/fuzz.log" | grep -E "^#[0-9]+ +(pulse|DONE)|^stat::|crash|Timeout|panicked" || true
if ls fuzz/artifacts/parse/crash-* fuzz/artifacts/parse/timeout-* fuzz/artifacts/parse/oom-* >/dev/null 2>&1; then
    echo "fuzzing found inputs that fail: fuzz/artifacts/parse/ — add each as a regression test"
    exit 1
fi
echo "== fuzzing the .osm.pbf reader for ${FUZZ_SECONDS} s"
mkdir -p fuzz/corpus/pbf
cp tests/data/osm/*.osm.pbf tests/data/osm/hostile/*.osm.pbf fuzz/corpus/pbf/
(
    cd fuzz
    cargo fuzz run -s none pbf corpus/pbf -- \
        -max_total_time="$FUZZ_SECONDS" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
) 2>&1 | tee "$LOG_DIR/fuzz-pbf.log" | grep -E "^#[0-9]+ +(pulse|DONE)|^stat::|crash|Timeout|panicked" || true
if ls fuzz/artifacts/pbf/crash-* fuzz/artifacts/pbf/timeout-* fuzz/artifacts/pbf/oom-* >/dev/null 2>&1; then
    echo "fuzzing found inputs that fail: fuzz/artifacts/pbf/ — add each to tests/data/osm/hostile/"
    exit 1
fi
echo "nightly: all green (logs in $LOG_DIR)"
