#!/usr/bin/env bash
# Runs a command-line tool (cli/NAME.ts) after making sure the project is set up and the
# WASM core is built; with -h or --help it answers at once, without either.
#   bash scripts/cli.sh experiment --presets SPHC-1 --out results/x
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
name="$1"
shift
for arg in "$@"; do
  case "$arg" in
    -h | --help) exec npx --no-install tsx "cli/$name.ts" "$@" ;;
  esac
done
bash scripts/setup.sh
npm run --silent build:wasm
exec npx --no-install tsx "cli/$name.ts" "$@"
