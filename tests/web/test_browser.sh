#!/usr/bin/env bash
# Runs browser_test.mjs against a `vfit serve` of the fixture rules; exits 77 (skipped) where
# Chromium, node or puppeteer-core (web/node_modules: npm ci in web/) is missing.
# Usage: test_browser.sh VFIT SRC RULES SCREENSHOT
set -uo pipefail
VFIT=$1 SRC=$2 RULES=$3 SHOT=$4
case "$SHOT" in /*) ;; *) SHOT=$PWD/$SHOT ;; esac
command -v node >/dev/null || { echo "SKIP: node not installed"; exit 77; }
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || { echo "SKIP: chromium not installed (Debian chromium)"; exit 77; }
[ -d "$SRC/web/node_modules/puppeteer-core" ] || { echo "SKIP: web/node_modules missing (npm ci --prefix web)"; exit 77; }
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
log=$(mktemp)
"$VFIT" serve --rules "$RULES" --port "$port" --body-samples 60 >"$log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -f "$log"' EXIT
for i in $(seq 120); do grep -q "^serving" "$log" && break; sleep 0.5; done
grep -q "^serving" "$log" || { echo "FAIL: vfit serve did not start"; cat "$log"; exit 1; }
cd "$SRC/web" && node browser_test.mjs "http://127.0.0.1:$port/" "$SHOT"
