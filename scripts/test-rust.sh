#!/usr/bin/env bash
# Runs the Rust core's unit, integration and doc tests natively.
set -euo pipefail
export PATH="$HOME/.cargo/bin:$PATH"
cd "$(dirname "${BASH_SOURCE[0]}")/../wasm-core"
cargo test --release --locked
