#!/usr/bin/env bash
# Regenerates the pictures of docs/blender.md: the add-on's export dialog (Blender with a window
# on a virtual X server, scripts/blender-panel-screenshot.py), and the test scene exported by the
# batch script as Capriccio opens it (colour, and the normals it read). Needs blender, xvfb-run
# and the built capriccio. Usage: scripts/make-blender-docs.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
tool="$(realpath "${1:-build}")/capriccio"
out=docs/blender
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --window-geometry 0 0 1100 680 \
    --python scripts/blender-panel-screenshot.py -- "$out/export-dialog.png"

CAPRICCIO="$tool" blender -b --factory-startup --python tests/blender/make_test_scene.py -- "$tmp"
blender -b --factory-startup "$tmp/scene.blend" --python src/blender/export_epix.py -- \
    --camera Persp --size 480,360 --samples 32 -o "$tmp/scene.exr"
"$tool" info "$tmp/scene.exr"
"$tool" export "$tmp/scene.exr" -o "$out/test-scene.png"
"$tool" inspect "$tmp/scene.exr" --show normals -o "$out/test-scene-normals.png"
echo "pictures written to $out"
