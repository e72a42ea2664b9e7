#!/usr/bin/env bash
# Installs every dependency from Debian 12's packages (one apt-get line) and builds
# quadcage in Release into ./build. Safe to re-run.
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

# chromium (~120 MB download, ~20 s to install): the test that opens the HTML report
# in a headless browser (tests/test_report.cpp; skipped without it).
PACKAGES="cmake g++ make pkg-config libopenmesh-dev libosd-dev libeigen3-dev libglfw3-dev libimgui-dev \
libopenimageio-dev libsuitesparse-dev libopenblas-dev libgl-dev libgl1-mesa-dri xvfb xauth mesa-utils \
libcli11-dev nlohmann-json3-dev libtbb-dev libgtest-dev libbenchmark-dev libcgal-dev chromium"

missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "setup: installing$missing"
  $SUDO apt-get update -qq
  # A concurrent apt run holds the dpkg lock: retry a few times.
  for attempt in 1 2 3 4 5; do
    if $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing; then break; fi
    if [ "$attempt" = 5 ]; then echo "setup: apt-get install failed" >&2; exit 1; fi
    sleep 10
  done
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${QUADCAGE_CMAKE_ARGS:-}
cmake --build build -j"$(nproc)"
echo "setup: built build/tools/quadcage and build/viewer/quadcage-viewer"
