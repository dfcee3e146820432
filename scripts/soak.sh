#!/usr/bin/env bash
# `npm run soak -- N`: runs the whole `npm test` N times (default 3) with one core kept
# busy by a CPU hog, and reports passes and failures per test over the N runs. Green means
# N of N; any test that failed once is listed with its count, so a flaky test shows.
#
#   npm run soak -- 10                 # ten runs
#   SOAK_HOG=0 npm run soak -- 2       # without the hog
#
# The hog is one busy shell loop per run, bounded in time (SOAK_HOG_SECONDS, default 1800 s
# per run) and killed when the run ends, when the soak is interrupted and on any exit.
# Each run writes its log and per-test reports (TEST_REPORTS, see scripts/test.sh) to
# test-artifacts/soak/STAMP/run-I/; the summary is test-artifacts/soak/STAMP/summary.txt.
# The Playwright server takes a free port (scripts/test.sh), or PREVIEW_PORT.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

runs="${1:-3}"
if ! [[ "$runs" =~ ^[1-9][0-9]*$ ]]; then
  echo "soak: the number of runs must be a positive whole number, got '$runs'" >&2
  exit 2
fi
hog_seconds="${SOAK_HOG_SECONDS:-1800}"
stamp="$(date -u +%Y%m%dT%H%M%SZ)"
out="test-artifacts/soak/$stamp"
mkdir -p "$out"

hog=""
stop_hog() {
  if [ -n "$hog" ]; then
    kill "$hog" 2>/dev/null
    wait "$hog" 2>/dev/null
    hog=""
  fi
}
trap stop_hog EXIT
trap 'stop_hog; exit 130' INT TERM

declare -a lines=()
green=0
for i in $(seq 1 "$runs"); do
  dir="$out/run-$i"
  mkdir -p "$dir"
  if [ "${SOAK_HOG:-1}" != 0 ]; then
    timeout "$hog_seconds" bash -c 'while :; do :; done' &
    hog=$!
  fi
  printf '\033[1;35m==> soak run %d of %d%s\033[0m (log: %s/log.txt)\n' "$i" "$runs" "${hog:+, one core busy}" "$dir"
  t0=$SECONDS
  TEST_REPORTS="$dir" bash scripts/test.sh >"$dir/log.txt" 2>&1
  rc=$?
  took=$((SECONDS - t0))
  stop_hog
  # The summary scripts/test.sh printed: each step's status and time.
  sed -n '/==> summary/,$p' "$dir/log.txt" | sed 's/\x1b\[[0-9;]*m//g' | tail -n +2 >"$dir/steps.txt"
  sed 's/^/    /' "$dir/steps.txt"
  if [ "$rc" = 0 ]; then
    green=$((green + 1))
    lines+=("run $i: green in ${took} s")
  else
    lines+=("run $i: RED (exit $rc) in ${took} s")
  fi
done

{
  printf 'soak: %d of %d runs green (%s; hog: %s)\n' "$green" "$runs" "$stamp" "$([ "${SOAK_HOG:-1}" != 0 ] && echo "one core busy" || echo none)"
  printf '  %s\n' "${lines[@]}"
  node scripts/soak-report.mjs "$out"
} | tee "$out/summary.txt"
[ "$green" = "$runs" ]
