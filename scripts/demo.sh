#!/usr/bin/env bash
# The main job on a bundled sample: remesh spot into a pure-quad cage (field, cut,
# MIQ map, extraction, quality report), preview its Catmull-Clark limit surface and
# take viewer screenshots of both. Outputs go to ./demo-output.
set -euo pipefail
cd "$(dirname "$0")/.."
Q=build/tools/quadcage
mkdir -p demo-output
$Q remesh samples/spot.obj -o demo-output/spot_cage.obj --faces 2000 --report demo-output/spot_cage_report.json
$Q stats demo-output/spot_cage.obj --reference samples/spot.obj
$Q subdiv demo-output/spot_cage.obj -o demo-output/spot_limit.obj --levels 2 --limit
if [ -x build/viewer/quadcage-viewer ]; then
  xvfb-run -a build/viewer/quadcage-viewer demo-output/spot_cage.obj --screenshot demo-output/spot_cage.png --wireframe
  xvfb-run -a build/viewer/quadcage-viewer demo-output/spot_limit.obj --screenshot demo-output/spot_limit.png
  echo "demo: cage in demo-output/spot_cage.obj, screenshots in demo-output/spot_cage.png and spot_limit.png"
fi
