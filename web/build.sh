#!/usr/bin/env bash
# Builds the web viewer into target/site/ (index.html, embed.html, pkg/),
# installing on a fresh machine what it needs and skipping what is there:
# the wasm32 target, the wasm-bindgen CLI of exactly the version in
# Cargo.lock, and binaryen's wasm-opt (from npm: Debian's is too old).
set -euo pipefail
cd "$(dirname "$0")/.."

command -v cargo >/dev/null 2>&1 || source "$HOME/.cargo/env"

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    rustup target add wasm32-unknown-unknown
fi

bindgen_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen_version" ]; then
    echo "installing wasm-bindgen-cli $bindgen_version (a few minutes, once)"
    # Not --locked: one of its locked dependencies is missing from the registry.
    cargo install wasm-bindgen-cli --version "=$bindgen_version"
fi

if [ ! -x web/node_modules/.bin/wasm-opt ]; then
    (cd web && npm install --no-audit --no-fund --loglevel=error)
fi

# A target directory of its own, so that this build never waits on (or
# invalidates) the native one, also when the browser test runs it.
export CARGO_TARGET_DIR=target/web
cargo build --lib --release --target wasm32-unknown-unknown

site=target/site
rm -rf "$site"
mkdir -p "$site/pkg"
wasm-bindgen --target web --no-typescript --out-dir "$site/pkg" \
    target/web/wasm32-unknown-unknown/release/hairmesh.wasm
# Size optimization; WASM_OPT=-O1 trades ~7% of size for minutes of build
# time (the browser test uses it).
web/node_modules/.bin/wasm-opt "${WASM_OPT:--Os}" \
    --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    --enable-mutable-globals --enable-reference-types --enable-multivalue \
    "$site/pkg/hairmesh_bg.wasm" -o "$site/pkg/hairmesh_bg.wasm"
cp index.html web/embed.html "$site/"
echo "built $site ($(du -h "$site/pkg/hairmesh_bg.wasm" | cut -f1) of wasm)"
