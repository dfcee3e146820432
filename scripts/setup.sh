#!/usr/bin/env bash
# Installs whatever EvoMotion needs and is missing; skips what is already there.
#
#   bash scripts/setup.sh          # for `npm start` / `npm run build`
#   bash scripts/setup.sh --test   # for `npm test`: also Debian's chromium for Playwright
#
# Works before node_modules exists (plain bash). Expects rustup's Rust, Node 20+ and npm.
# A second run only checks versions and file dates: it takes seconds.
set -euo pipefail

export PATH="$HOME/.cargo/bin:$PATH"
cd "$(dirname "${BASH_SOURCE[0]}")/.."

WASM_TARGET="wasm32-unknown-unknown"
# Pinned: bump here (and only here) to move to another wasm-pack.
WASM_PACK_VERSION="0.15.1"
# The wasm-bindgen CLI must match the wasm-bindgen crate exactly, or wasm-pack would try to
# download a matching binary. The crate version is read from the lock file, so the two
# can never drift apart.
WASM_BINDGEN_VERSION="$(awk '
  $0 == "name = \"wasm-bindgen\"" { found = 1; next }
  found && /^version = / { gsub(/"/, "", $3); print $3; exit }
' wasm-core/Cargo.lock)"
CHROMIUM="${CHROMIUM_PATH:-/usr/bin/chromium}"

want_browser=0
for arg in "$@"; do
  case "$arg" in
    --test) want_browser=1 ;;
    *) echo "setup: unknown option $arg" >&2; exit 2 ;;
  esac
done

say() { printf '\033[1;36m[setup]\033[0m %s\n' "$*"; }
die() { printf '\033[1;31m[setup] %s\033[0m\n' "$*" >&2; exit 1; }

# --- Rust -------------------------------------------------------------------------------
command -v cargo >/dev/null || die "cargo not found: install Rust with rustup (https://rustup.rs), then run this again."
command -v rustup >/dev/null || die "rustup not found: EvoMotion needs rustup's Rust to add the $WASM_TARGET target."
[ -n "$WASM_BINDGEN_VERSION" ] || die "could not read the wasm-bindgen version from wasm-core/Cargo.lock."

if rustup target list --installed | grep -qx "$WASM_TARGET"; then
  say "rust target $WASM_TARGET: installed"
else
  say "adding rust target $WASM_TARGET"
  rustup target add "$WASM_TARGET"
fi

# rustfmt and clippy: the house formatter and linter (`npm run lint`, part of `npm test`).
for component in rustfmt clippy; do
  if rustup component list --installed | grep -q "^$component"; then
    say "rust component $component: installed"
  else
    say "adding rust component $component"
    rustup component add "$component"
  fi
done

installed_version() { # prints "X.Y.Z" from "tool X.Y.Z", or nothing
  "$1" --version 2>/dev/null | awk '{ print $2; exit }' || true
}

if [ "$(installed_version wasm-pack)" = "$WASM_PACK_VERSION" ]; then
  say "wasm-pack $WASM_PACK_VERSION: installed"
else
  say "installing wasm-pack $WASM_PACK_VERSION (cargo install, a few minutes once)"
  if ! cargo install wasm-pack --version "$WASM_PACK_VERSION" --locked --force; then
    say "retrying wasm-pack $WASM_PACK_VERSION without its lock file"
    cargo install wasm-pack --version "$WASM_PACK_VERSION" --force
  fi
fi
[ "$(installed_version wasm-pack)" = "$WASM_PACK_VERSION" ] ||
  die "wasm-pack $WASM_PACK_VERSION is not on PATH after installing it (found: $(installed_version wasm-pack))."


if [ "$(installed_version wasm-bindgen)" = "$WASM_BINDGEN_VERSION" ]; then
  say "wasm-bindgen-cli $WASM_BINDGEN_VERSION: installed"
else
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (cargo install, a few minutes once)"
  # --locked first (the CLI's own lock file). If the registry lacks a version named there,
  # resolve its dependencies afresh: the CLI itself stays at the pinned version, which is
  # what must match the crate.
  if ! cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --locked --force; then
    say "retrying wasm-bindgen-cli $WASM_BINDGEN_VERSION without its lock file"
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
  fi
fi
[ "$(installed_version wasm-bindgen)" = "$WASM_BINDGEN_VERSION" ] ||
  die "wasm-bindgen $WASM_BINDGEN_VERSION is not on PATH after installing it (found: $(installed_version wasm-bindgen))."


# --- npm packages -----------------------------------------------------------------------
command -v npm >/dev/null || die "npm not found: install Node.js 20 or newer with npm."
# Vite 8 needs Node.js 20.19 or newer.
node -e 'const [a, b] = process.versions.node.split(".").map(Number); process.exit(a > 20 || (a === 20 && b >= 19) ? 0 : 1)' ||
  die "Node.js $(node --version) is too old: EvoMotion needs Node.js 20.19 or newer."

# npm ci writes node_modules/.package-lock.json; if the lock file is newer, reinstall.
# A node_modules that is a link (a worktree or a clone sharing another checkout's
# packages) is never reinstalled from here: npm ci would empty the directory it points to,
# under the other checkout's feet; a fresh checkout's lock file is always "newer".
if [ -L node_modules ] && [ -f node_modules/.package-lock.json ]; then
  say "npm packages: node_modules links to $(readlink node_modules); left as it is (run npm ci there to update it)"
elif [ -f node_modules/.package-lock.json ] && [ ! package-lock.json -nt node_modules/.package-lock.json ]; then
  say "npm packages: up to date"
else
  say "installing npm packages (npm ci)"
  npm ci --no-audit --no-fund
fi

# --- Browser for the e2e tests (npm test only) ---------------------------------------------
if [ "$want_browser" = 1 ]; then
  if [ -x "$CHROMIUM" ]; then
    say "chromium: $CHROMIUM"
  else
    say "installing Debian's chromium (apt-get)"
    SUDO=""
    if [ "$(id -u)" != 0 ]; then
      command -v sudo >/dev/null || die "chromium is missing and sudo is not available: run 'apt-get install -y chromium' as root."
      SUDO="sudo"
    fi
    $SUDO apt-get update
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y chromium
    [ -x "$CHROMIUM" ] || die "chromium was installed but $CHROMIUM does not exist; set CHROMIUM_PATH to the browser binary."
  fi
fi

say "done"
