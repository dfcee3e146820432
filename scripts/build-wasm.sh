#!/usr/bin/env bash
# Builds the Rust core to WebAssembly: wasm-core/pkg/evomotion_core{.js,.d.ts,_bg.wasm}.
# Uses the wasm-bindgen CLI on PATH (the version scripts/setup.sh pins), so wasm-pack
# downloads nothing. wasm-pack's own wasm-opt step is disabled in wasm-core/Cargo.toml
# (it would download binaryen), and no wasm-opt runs: its inlining of small functions
# into the recall loop made searches a third slower in V8, and it gained nothing
# measurable elsewhere (BENCHMARKS.md, "The module as LLVM emits it").
set -euo pipefail
export PATH="$HOME/.cargo/bin:$PATH"
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command -v wasm-pack >/dev/null || { echo "wasm-pack not found: run 'npm run setup' first." >&2; exit 1; }
command -v wasm-bindgen >/dev/null || { echo "wasm-bindgen not found: run 'npm run setup' first." >&2; exit 1; }

wasm-pack --log-level warn build wasm-core --release --target web --out-dir pkg --out-name evomotion_core -- --locked

ls -l wasm-core/pkg/evomotion_core_bg.wasm | awk '{ printf "[build:wasm] wasm-core/pkg/evomotion_core_bg.wasm (%d bytes)\n", $5 }'
