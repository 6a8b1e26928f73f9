#!/usr/bin/env bash
# Builds the web viewer and serves it on 127.0.0.1:${PORT:-8080}, with the
# documentation pages at /docs/.
#   web/serve.sh            development build (no wasm-opt; seconds when nothing changed)
#   web/serve.sh --release  the size-optimized build, served gzipped
set -euo pipefail
cd "$(dirname "$0")/.."
web/build.sh "$@"
port=${PORT:-8080}
echo "hairmesh viewer: http://127.0.0.1:$port/  (documentation: http://127.0.0.1:$port/docs/, embedding example: http://127.0.0.1:$port/embed.html)"
exec python3 web/serve.py "$port" target/site
