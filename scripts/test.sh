#!/usr/bin/env bash
# `npm test`: set up, build, then run every test runner and report each one.
#
#   1. scripts/setup.sh --test   (toolchain, npm packages, Debian chromium)
#   2. lint                       (Biome, rustfmt, clippy: scripts/lint.sh)
#   3. build the WASM core        (wasm-pack)
#   4. cargo test                 (native Rust tests)
#   5. vitest unit                (tests/unit: pure TypeScript, files in parallel)
#   6. vitest wasm                (tests/wasm on the real WASM build, one file at a time)
#   7. build the web app          (tsc + vite build -> dist/)
#   8. playwright test            (tests/e2e in headless Chromium against dist/, served on
#                                  port 4178 or the next free one, or PREVIEW_PORT)
#
# A failing build stops the run. A failing test runner does not stop the others, so one
# run shows every runner's summary; the exit status is non-zero if anything failed. The
# summary gives each step's wall time.
#
# With TEST_REPORTS=DIR, each runner also writes a per-test report there (vitest and
# Playwright: JUnit XML; cargo: its own output, one `test NAME ... ok|FAILED` line per
# test): what scripts/soak.sh counts.
set -uo pipefail
export PATH="$HOME/.cargo/bin:$PATH"
cd "$(dirname "${BASH_SOURCE[0]}")/.."

declare -a results=()
failed=0
reports="${TEST_REPORTS:-}"
if [ -n "$reports" ]; then
  mkdir -p "$reports"
  reports="$(cd "$reports" && pwd)"
fi
t_all=$SECONDS
# Playwright's server: port 4178, or the next free one when another checkout's tests hold
# it (a machine shared by several checkouts); PREVIEW_PORT chooses one.
if [ -z "${PREVIEW_PORT:-}" ]; then
  PREVIEW_PORT=$(node -e '
    const net = require("node:net");
    const tryPort = (p) => {
      const s = net.createServer();
      s.once("error", () => (p < 4278 ? tryPort(p + 1) : (console.log(4178), process.exit(0))));
      s.listen(p, "127.0.0.1", () => s.close(() => console.log(p)));
    };
    tryPort(4178);')
fi
export PREVIEW_PORT

step() { printf '\n\033[1;35m==> %s\033[0m\n' "$1"; }
record() { # name status seconds
  local t
  t=$(printf '%4ss' "$3")
  if [ "$2" = 0 ]; then results+=("ok      $t  $1"); else results+=("FAILED  $t  $1 (exit $2)"); failed=1; fi
}
summary() {
  printf '\n\033[1;35m==> summary\033[0m\n'
  printf '  %s\n' "${results[@]}"
  printf '  total   %4ss\n' "$((SECONDS - t_all))"
}
must() { # name command... : a step the later ones depend on
  local name="$1"; shift
  step "$name"
  local t0=$SECONDS
  "$@"; local rc=$?
  record "$name" "$rc" "$((SECONDS - t0))"
  if [ "$rc" != 0 ]; then summary; exit "$rc"; fi
}
run() { # name command... : a test runner
  local name="$1"; shift
  step "$name"
  local t0=$SECONDS
  "$@"; local rc=$?
  record "$name" "$rc" "$((SECONDS - t0))"
}

# Per-test report options (empty without TEST_REPORTS).
vitest_report() { # project
  [ -n "$reports" ] && printf '%s\n' --reporter=default --reporter=junit "--outputFile.junit=$reports/vitest-$1.xml"
}
cargo_test() {
  if [ -n "$reports" ]; then
    bash scripts/test-rust.sh 2>&1 | tee "$reports/cargo.txt"
    return "${PIPESTATUS[0]}"
  fi
  bash scripts/test-rust.sh
}
playwright_test() {
  if [ -n "$reports" ]; then
    PLAYWRIGHT_JUNIT_OUTPUT_NAME="$reports/playwright.xml" npx --no-install playwright test --reporter=list,junit
    return
  fi
  npx --no-install playwright test
}

must "setup"            bash scripts/setup.sh --test
run  "lint"             bash scripts/lint.sh
must "build wasm"       bash scripts/build-wasm.sh
run  "cargo test"       cargo_test
# shellcheck disable=SC2046 # one option per line
run  "vitest unit"      npx --no-install vitest run --project unit $(vitest_report unit)
# shellcheck disable=SC2046
run  "vitest wasm"      npx --no-install vitest run --project wasm --no-file-parallelism $(vitest_report wasm)
must "build web"        npm run --silent build:web
run  "playwright e2e"   playwright_test

summary
exit "$failed"
