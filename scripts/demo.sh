#!/usr/bin/env bash
# The main job on a bundled sample: validate it, subdivide a cage, and take a
# viewer screenshot of the result. Outputs go to ./demo-output.
set -euo pipefail
cd "$(dirname "$0")/.."
Q=build/tools/quadcage
mkdir -p demo-output
$Q info samples/spot.obj
$Q subdiv samples/cube_cage.obj -o demo-output/cube_limit.obj --levels 3 --limit
$Q info demo-output/cube_limit.obj
if [ -x build/viewer/quadcage-viewer ]; then
  xvfb-run -a build/viewer/quadcage-viewer demo-output/cube_limit.obj --screenshot demo-output/cube_limit.png --wireframe
  echo "demo: screenshot in demo-output/cube_limit.png"
fi
