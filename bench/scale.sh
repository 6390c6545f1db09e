#!/usr/bin/env bash
# The folders of issue 15 (search at scale), each in the reading its authors
# wrote it for, into two sections of bench/RESULTS.md:
#   scale-exact: the folders from the ENHSP and Patty repositories, under
#                --semantics exact, with ENHSP side by side when ENHSP_JAR is set
#                (its plans judged by casplan's validator in the same semantics);
#   scale-val:   the folders with durative actions, which ENHSP does not read,
#                under VAL's reading (the default).
#
#   ENHSP_JAR=/path/to/enhsp.jar bench/scale.sh
#
# Settings from the environment (defaults in brackets): LIMIT [60] seconds per
# run, JOBS [2] runs at a time, GIVE_UP [2] timeouts after which a planner's
# later problems of a folder are skipped, BUDGET [3000] seconds per session,
# OUT [bench], PYTHON [.venv/bin/python]; EXACT_FOLDERS and VAL_FOLDERS to try
# it on a few folders. See bench/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-.venv/bin/python}
LIMIT=${LIMIT:-60}
JOBS=${JOBS:-2}
GIVE_UP=${GIVE_UP:-2}
BUDGET=${BUDGET:-3000}
OUT=${OUT:-bench}
read -r -a EXACT <<< "${EXACT_FOLDERS:-utc utc2 agile-robot hvac hvac-patty chasing-cars-cc1 convoys coop-robots hasp zermelo baxter car-nonlinear}"
read -r -a VAL <<< "${VAL_FOLDERS:-3d-printer generator-nonlinear-rate}"
peer=()
if [ -n "${ENHSP_JAR:-}" ]; then
    peer=(--peer "enhsp=java -jar $ENHSP_JAR -o {domain} -f {problem} -planner sat-aibr")
fi

status=0
bench() {   # NAME OPTIONS...: one session, its report spliced into RESULTS.md
    local name=$1; shift
    "$PYTHON" -m casplan bench --time-limit "$LIMIT" --jobs "$JOBS" --give-up "$GIVE_UP" \
        --budget "$BUDGET" --brief --out "$OUT/results/$name" --logs "$OUT/out/$name" \
        --results "$OUT/RESULTS.md" "$@" || status=$?
}
bench scale-exact "${EXACT[@]}" --semantics exact "${peer[@]}"
bench scale-val "${VAL[@]}"
exit "$status"
