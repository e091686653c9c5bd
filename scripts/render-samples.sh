#!/usr/bin/env bash
# Renders the project's own models (samples/models/*.obj, written by make-sample-models.py) to
# EPix files with `capriccio render`: BUILD/samples/models/{city,courtyard,interior}.epix.exr.
# Without a display it runs itself on an Xvfb of its own (with-xvfb.sh, Mesa's software OpenGL).
# Usage: scripts/render-samples.sh BUILD_DIR [SIZE]
set -euo pipefail
build=${1:?usage: render-samples.sh BUILD_DIR [WIDTHxHEIGHT]}
size=${2:-1280x800}
root=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "${DISPLAY:-}" ] && [ -z "${CAPRICCIO_UNDER_XVFB:-}" ]; then
    exec env CAPRICCIO_UNDER_XVFB=1 bash "$(dirname "$0")/with-xvfb.sh" --screen 640x480x24 \
        "$0" "$@"
fi
cli="$build/capriccio"
out="$build/samples/models"
models="$root/samples/models"
mkdir -p "$out"
# A street of the town seen from a first floor window, the cloister from a corner of its
# arcade, the room from its doorway side: each with the sun where it shows the forms.
"$cli" render "$models/city.obj" -o "$out/city.epix.exr" --size "$size" \
    --eye -30,-40,60 --target 85,95,0 --fov 45 --sun 150,35 --shadows
"$cli" render "$models/courtyard.obj" -o "$out/courtyard.epix.exr" --size "$size" \
    --eye 2,6,1.7 --target 26,28,3.5 --fov 62 --sun 210,48 --shadows
"$cli" render "$models/interior.obj" -o "$out/interior.epix.exr" --size "$size" \
    --eye 1,0.6,1.6 --target 4.5,6,0.9 --fov 70 --sun 100,25 --shadows
