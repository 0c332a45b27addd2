#!/usr/bin/env bash
# Renders the README images with `hexplan render`: a Sliding-MCTS plan across the `hole`
# map with leg L5 broken, seed 1, paper preset (it reaches the goal). The plan is kept next to the images
# (hole-sliding-broken5.json) so that they can be redrawn exactly; REPLAN=1 plans it afresh.
# ui.png is a screenshot of the page (docs/images/ui-shot.mjs: Sliding-MCTS across `hole`,
# L5 broken at step 8 and replanned from there, step 24 shown), taken with Debian's Chromium
# through the e2e tests' playwright-core against a `hexplan serve` started here on a free
# loopback port with an empty maps folder; UI=0 skips it.
#   docs/images/make-images.sh            # needs build/hexplan (./run or ./test builds it)
#   HEXPLAN_BIN=build-render/hexplan REPLAN=1 docs/images/make-images.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${HEXPLAN_BIN:-build/hexplan}
plan=docs/images/hole-sliding-broken5.json
if [ "${REPLAN:-0}" = 1 ] || [ ! -f "$plan" ]; then
  "$bin" plan --map hole --method sliding-mcts --broken 5 --seed 1 --preset paper --out "$plan"
fi
# The sheet at the last state; the 3-D view at step 29, where the robot straddles the hole
# with L2 held up over it (an environmental fault) besides the broken L5.
"$bin" render --plan "$plan" --view sheet --size 1280x800 --out docs/images/hole-sliding-sheet.png
"$bin" render --plan "$plan" --view 3d --step "${STEP_3D:-29}" --size 1280x800 --out docs/images/hole-sliding-3d.png

if [ "${UI:-1}" = 1 ]; then
  [ -x /usr/bin/chromium ] || { echo "make-images: /usr/bin/chromium is missing (apt-get install chromium), or UI=0" >&2; exit 1; }
  if [ ! -d tests/e2e/node_modules/playwright-core ]; then (cd tests/e2e && npm ci --no-audit --no-fund --loglevel=error); fi
  port="$(node -e "const s=require('net').createServer();s.listen(0,'127.0.0.1',()=>{console.log(s.address().port);s.close()})")"
  maps="$(mktemp -d)"
  "$bin" serve --host 127.0.0.1 --port "$port" --maps-dir "$maps" >"$maps.log" 2>&1 &
  server=$!
  trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$maps" "$maps.log"' EXIT
  for _ in $(seq 1 100); do
    node -e "fetch(process.argv[1]).then(r=>process.exit(r.ok?0:1),()=>process.exit(1))" "http://127.0.0.1:$port/api/health" && break
    kill -0 "$server" 2>/dev/null || { cat "$maps.log" >&2; exit 1; }
    sleep 0.1
  done
  HEXPLAN_URL="http://127.0.0.1:$port" node docs/images/ui-shot.mjs docs/images/ui.png
fi
