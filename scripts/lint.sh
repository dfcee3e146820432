#!/usr/bin/env bash
# `npm run lint`: every formatter in check mode and every linter, warnings as errors.
#   bash scripts/lint.sh          # check (what `npm test` and CI run)
#   bash scripts/lint.sh --write  # `npm run format`: rewrite the files instead
set -uo pipefail
export PATH="$HOME/.cargo/bin:$PATH"
cd "$(dirname "${BASH_SOURCE[0]}")/.."

CRATES=(wasm-core bench/rapier-star)
failed=0
check() { # name command...
  printf '\033[1;36m[lint]\033[0m %s\n' "$1"; shift
  "$@" || failed=1
}

if [ "${1:-}" = "--write" ]; then
  npx --no-install biome format --write . || failed=1
  for c in "${CRATES[@]}"; do (cd "$c" && cargo fmt) || failed=1; done
  exit "$failed"
fi

check "biome (TypeScript, CSS, HTML: format and lint)" npx --no-install biome check --error-on-warnings .
for c in "${CRATES[@]}"; do
  check "rustfmt $c" bash -c "cd '$c' && cargo fmt --check"
  check "clippy $c" bash -c "cd '$c' && cargo clippy --release --locked --all-targets --quiet -- -D warnings"
done
exit "$failed"
