#!/usr/bin/env bash
# Builds the web viewer and serves it on 127.0.0.1:${PORT:-8080}.
set -euo pipefail
cd "$(dirname "$0")/.."
web/build.sh
port=${PORT:-8080}
echo "hairmesh viewer: http://127.0.0.1:$port/  (embedding example: http://127.0.0.1:$port/embed.html)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory target/site
