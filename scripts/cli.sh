#!/usr/bin/env bash
# Runs a command-line tool (cli/NAME.ts) after making sure the project is set up and the
# WASM core is built; with -h or --help it answers at once, without either (once the npm
# packages are installed): the help lives in cli/help.ts, which needs no WASM build.
#   bash scripts/cli.sh experiment --presets SPHC-1 --out results/x
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
name="$1"
shift
if [ -x node_modules/.bin/tsx ]; then
  for arg in "$@"; do
    case "$arg" in
      -h | --help) exec node_modules/.bin/tsx cli/help.ts "$name" ;;
    esac
  done
fi
bash scripts/setup.sh
npm run --silent build:wasm
exec node_modules/.bin/tsx "cli/$name.ts" "$@"
