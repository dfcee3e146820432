#!/usr/bin/env bash
# `npm test`: set up, build, then run every test runner and report each one.
#
#   1. scripts/setup.sh --test   (toolchain, npm packages, Debian chromium)
#   2. lint                       (Biome, rustfmt, clippy: scripts/lint.sh)
#   3. build the WASM core        (wasm-pack)
#   4. cargo test                 (native Rust tests)
#   5. vitest run                 (tests/unit and tests/wasm, on the real WASM build)
#   6. build the web app          (tsc + vite build -> dist/)
#   7. playwright test            (tests/e2e in headless Chromium against dist/)
#
# A failing build stops the run. A failing test runner does not stop the others, so one
# run shows every runner's summary; the exit status is non-zero if anything failed.
set -uo pipefail
export PATH="$HOME/.cargo/bin:$PATH"
cd "$(dirname "${BASH_SOURCE[0]}")/.."

declare -a results=()
failed=0

step() { printf '\n\033[1;35m==> %s\033[0m\n' "$1"; }
record() { # name status
  if [ "$2" = 0 ]; then results+=("ok      $1"); else results+=("FAILED  $1 (exit $2)"); failed=1; fi
}
summary() {
  printf '\n\033[1;35m==> summary\033[0m\n'
  printf '  %s\n' "${results[@]}"
}
must() { # name command... : a step the later ones depend on
  local name="$1"; shift
  step "$name"
  "$@"; local rc=$?
  record "$name" "$rc"
  if [ "$rc" != 0 ]; then summary; exit "$rc"; fi
}
run() { # name command... : a test runner
  local name="$1"; shift
  step "$name"
  "$@"; record "$name" $?
}

must "setup"            bash scripts/setup.sh --test
run  "lint"             bash scripts/lint.sh
must "build wasm"       bash scripts/build-wasm.sh
run  "cargo test"       bash scripts/test-rust.sh
run  "vitest"           npx --no-install vitest run
must "build web"        npm run --silent build:web
run  "playwright e2e"   npx --no-install playwright test

summary
exit "$failed"
