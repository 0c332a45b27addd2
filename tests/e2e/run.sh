#!/usr/bin/env bash
# Browser end-to-end tests: installs the locked npm packages when needed, starts
# `hexplan serve` on a free port with a temporary maps dir, waits for /api/health, runs the
# specs with node's test runner against Debian's Chromium, and always stops the server.
#   HEXPLAN_BIN=path/to/hexplan   binary to test (default: build/hexplan)
#   UPDATE_BASELINES=1            rewrite the screenshot baselines in baselines/
#   E2E_FILTER=regex              run only the specs whose file name matches
#   HEXPLAN_URL=http://host:port  test a server that is already running instead
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BIN="${HEXPLAN_BIN:-$ROOT/build/hexplan}"
cd "$HERE"

if [ ! -x "$BIN" ]; then echo "e2e: no hexplan binary at $BIN (build it, or set HEXPLAN_BIN)" >&2; exit 1; fi
if [ ! -x /usr/bin/chromium ]; then echo "e2e: /usr/bin/chromium is missing (apt-get install chromium)" >&2; exit 1; fi

# npm ci only when node_modules is missing or older than the lock file
stamp=node_modules/.package-lock.sha
want="$(sha256sum package-lock.json | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  npm ci --no-audit --no-fund --loglevel=error
  echo "$want" > "$stamp"
fi

# One health request, at most 2 s.
health() { node -e "fetch(process.argv[1],{signal:AbortSignal.timeout(2000)}).then(r=>process.exit(r.ok?0:1),()=>process.exit(1))" "$1/api/health"; }

# The whole browser run is bounded: coreutils' timeout stops node after this long (and
# kills it 10 s later if it has not gone). Every wait inside a spec has its own bound
# (tests/e2e/lib/harness.mjs). Node 18 (Debian 12's) has no --test-timeout option.
RUN_TIMEOUT_S=1800

if [ -n "${HEXPLAN_URL:-}" ]; then
  # a server that is already running (development)
  health "$HEXPLAN_URL" || { echo "e2e: no server answers at $HEXPLAN_URL" >&2; exit 1; }
  exec timeout --kill-after=10 "$RUN_TIMEOUT_S" node --test --test-concurrency=1 specs/*.test.mjs
fi

port="$(node -e "const s=require('net').createServer();s.listen(0,'127.0.0.1',()=>{console.log(s.address().port);s.close()})")"
maps="$(mktemp -d)"
log="$(mktemp)"
"$BIN" serve --host 127.0.0.1 --port "$port" --maps-dir "$maps" >"$log" 2>&1 &
server=$!
cleanup() {
  # SIGTERM, at most 10 s to exit, then SIGKILL: the wait below always returns.
  kill "$server" 2>/dev/null || true
  for _ in $(seq 1 100); do kill -0 "$server" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  rm -rf "$maps" "$log"
}
trap cleanup EXIT

for _ in $(seq 1 100); do
  if health "http://127.0.0.1:$port"; then break; fi
  if ! kill -0 "$server" 2>/dev/null; then echo "e2e: the server exited:" >&2; cat "$log" >&2; exit 1; fi
  sleep 0.1
done
health "http://127.0.0.1:$port" || { echo "e2e: /api/health did not answer" >&2; cat "$log" >&2; exit 1; }

specs=(specs/*.test.mjs)
if [ -n "${E2E_FILTER:-}" ]; then
  mapfile -t specs < <(printf '%s\n' "${specs[@]}" | grep -E "$E2E_FILTER")
fi
status=0
HEXPLAN_URL="http://127.0.0.1:$port" timeout --kill-after=10 "$RUN_TIMEOUT_S" node --test --test-concurrency=1 "${specs[@]}" || status=$?
if [ "$status" -eq 124 ]; then echo "e2e: the browser run took longer than $RUN_TIMEOUT_S s and was stopped" >&2; fi
if [ "$status" -ne 0 ]; then echo "e2e: server log:" >&2; tail -n 40 "$log" >&2; fi
exit "$status"
