#!/usr/bin/env bash
# Builds the web viewer into target/site/ (index.html, embed.html,
# hairmesh-embed.js, pkg/) with the documentation pages beside it (docs/,
# from web/docs/, and the pictures they show, images/, from web/images/).
#
#   web/build.sh            development: the wasm as rustc and wasm-bindgen
#                           give it, no wasm-opt. A rerun with nothing changed
#                           takes seconds (cargo and wasm-bindgen have nothing
#                           to do but copy).
#   web/build.sh --release  deployment: also wasm-opt -Os, and a gzipped copy
#                           of the wasm and the JS beside them (web/serve.sh
#                           --release serves those with Content-Encoding: gzip).
#                           wasm-opt's output is cached under its input's hash:
#                           an unchanged wasm is not optimized again.
#
# On a fresh machine it installs what it needs and skips what is there: the
# wasm32 target, the wasm-bindgen CLI of exactly the version in Cargo.lock,
# and (for --release) binaryen's wasm-opt from npm (Debian's is too old).
set -euo pipefail
cd "$(dirname "$0")/.."

release=0
case "${1:-}" in
    --release) release=1 ;;
    "") ;;
    *) echo "usage: web/build.sh [--release]" >&2; exit 2 ;;
esac

command -v cargo >/dev/null 2>&1 || source "$HOME/.cargo/env"

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    rustup target add wasm32-unknown-unknown
fi

bindgen_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen_version" ]; then
    echo "installing wasm-bindgen-cli $bindgen_version (a few minutes, once)"
    # Not --locked: one of its locked dependencies is missing from the
    # registry. Built without LTO and at opt-level 1: it runs for seconds,
    # and this cuts its build by about a third.
    # Outside CI's lint wrapper (.ci/run): the tool is not ours to lint.
    env -u RUSTC_WORKSPACE_WRAPPER -u CLIPPY_ARGS \
        CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
        CARGO_PROFILE_RELEASE_OPT_LEVEL=1 \
        cargo install wasm-bindgen-cli --version "=$bindgen_version"
fi

# A target directory of its own, so that this build never waits on (or
# invalidates) the native one, also when the browser test runs it.
export CARGO_TARGET_DIR=target/web
cargo build --lib --profile wasm --target wasm32-unknown-unknown

site=target/site
staging=target/web/site.partial
rm -rf "$staging"
mkdir -p "$staging/pkg"
wasm-bindgen --target web --no-typescript --out-dir "$staging/pkg" \
    target/web/wasm32-unknown-unknown/wasm/hairmesh.wasm
wasm="$staging/pkg/hairmesh_bg.wasm"

if [ "$release" = 1 ]; then
    if [ ! -x web/node_modules/.bin/wasm-opt ]; then
        (cd web && npm install --no-audit --no-fund --loglevel=error)
    fi
    flags=(-Os --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext
           --enable-mutable-globals --enable-reference-types --enable-multivalue)
    key=$( { sha256sum < "$wasm"; echo "${flags[*]}"; web/node_modules/.bin/wasm-opt --version; } \
        | sha256sum | cut -c1-32)
    cache=target/web/wasm-opt-cache
    if [ ! -f "$cache/$key.wasm" ]; then
        echo "wasm-opt -Os (a few minutes; cached for this wasm)"
        mkdir -p "$cache"
        web/node_modules/.bin/wasm-opt "${flags[@]}" "$wasm" -o "$cache/$key.wasm.partial"
        mv "$cache/$key.wasm.partial" "$cache/$key.wasm"
        # Keep the last few results only.
        ls -t "$cache"/*.wasm | tail -n +5 | xargs -r rm --
    fi
    cp "$cache/$key.wasm" "$wasm"
    gzip -9 -k "$wasm" "$staging/pkg/hairmesh.js"
fi

cp index.html web/embed.html web/hairmesh-embed.js "$staging/"
# The documentation, served at /docs/; its links are relative (../index.html,
# ../hairmesh-embed.js, ../images/), so the site works wherever it is copied.
cp -r web/docs "$staging/docs"
cp -r web/images "$staging/images"
# The files the browser test adds survive a rebuild.
if [ -d "$site/test-files" ]; then
    mv "$site/test-files" "$staging/"
fi
rm -rf "$site"
mv "$staging" "$site"
size=$(du -h "$site/pkg/hairmesh_bg.wasm" | cut -f1)
if [ "$release" = 1 ]; then
    echo "built $site for release ($size of wasm, $(du -h "$site/pkg/hairmesh_bg.wasm.gz" | cut -f1) gzipped)"
else
    echo "built $site for development ($size of wasm; web/build.sh --release optimizes it)"
fi
