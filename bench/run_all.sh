#!/usr/bin/env bash
# Regenerate bench/RESULTS.md and its plots (bench/results/): the paper's four
# families in cumulative mode (Table 2) and fixed-horizon mode (Table 1), then the
# coverage over every folder of ../shared/benchmarks. See bench/README.md.
#
#   bench/run_all.sh [--peer NAME='COMMAND {domain} {problem}' ...]
#
# Options given here go to the two paper sessions (peers run side by side there).
# Settings from the environment (defaults in brackets):
#   LIMIT [60]        seconds per run          JOBS [2]     runs at a time
#   FIXED_STEPS [4]   horizon of the fixed-mode session
#   GIVE_UP [2]       timeouts after which coverage skips a folder's later problems
#   BUDGET [4800]     seconds for the coverage session, which then ends within
#                     BUDGET + 2 LIMIT (under 90 minutes)
#   OUT [bench]       where RESULTS.md, results/ (committed) and out/ (logs) go
#   PAPER_FOLDERS, COVERAGE_FOLDERS   to try the script on a few folders
#   PYTHON [.venv/bin/python]
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-.venv/bin/python}
LIMIT=${LIMIT:-60}
JOBS=${JOBS:-2}
FIXED_STEPS=${FIXED_STEPS:-4}
GIVE_UP=${GIVE_UP:-2}
BUDGET=${BUDGET:-4800}
OUT=${OUT:-bench}
read -r -a PAPER <<< "${PAPER_FOLDERS:-generator-linear generator-nonlinear car-linear car-nonlinear}"
read -r -a COVERAGE <<< "${COVERAGE_FOLDERS:-$(echo ../shared/benchmarks/*/)}"
RESULTS=$OUT/RESULTS.md

mkdir -p "$OUT"
[ -f "$RESULTS" ] || printf '%s\n\n%s\n%s\n\n%s\n' '# casplan benchmark results' \
    '<!-- bench:begin commit -->' '<!-- bench:end commit -->' \
    'The sections between `bench:begin` and `bench:end` markers are written by `bench/run_all.sh` (see bench/README.md); do not edit them by hand.' > "$RESULTS"
# the commit the sessions run (casplan/ as committed, or else said so), written
# into the "commit" section at the end
commit=$(git rev-parse --short HEAD)
git diff --quiet HEAD -- casplan || commit="$commit with uncommitted changes to casplan/"
day=$(date -u +%F)

status=0
bench() {   # NAME OPTIONS...: one session, its report spliced into RESULTS.md
    local name=$1; shift
    "$PYTHON" -m casplan bench --time-limit "$LIMIT" --jobs "$JOBS" --out "$OUT/results/$name" \
        --logs "$OUT/out/$name" --results "$RESULTS" "$@" || status=$?
}
started=$SECONDS
bench paper-cumulative "${PAPER[@]}" --mode cumulative "$@"
bench paper-fixed "${PAPER[@]}" --mode fixed --steps "$FIXED_STEPS" "$@"
bench coverage "${COVERAGE[@]}" --brief --give-up "$GIVE_UP" --budget "$BUDGET"
"$PYTHON" -c 'import sys; from pathlib import Path; from casplan.bench.report import splice
splice(Path(sys.argv[1]), "commit", sys.argv[2])' "$RESULTS" \
    "The generated sections below were run at casplan commit $commit ($day)."
echo "bench/run_all.sh: $((SECONDS - started)) s; $RESULTS updated" >&2
exit "$status"
