#!/usr/bin/env bash
# Renders the README images with `hexplan render`: a Sliding-MCTS plan across the `hole`
# map with leg L5 broken, seed 1, paper preset (it reaches the goal). The plan is kept next to the images
# (hole-sliding-broken5.json) so that they can be redrawn exactly; REPLAN=1 plans it afresh.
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
