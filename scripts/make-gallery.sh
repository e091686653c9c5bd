#!/usr/bin/env bash
# Regenerates the pictures in docs/gallery/ from the built `capriccio` tool: a sample scene and
# what Capriccio derives from its z-buffer. Usage: scripts/make-gallery.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
tool="${1:-build}/capriccio"
out=docs/gallery
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$tool" sample city --size 640,400 -o "$tmp/city.epix.exr"
"$tool" export "$tmp/city.epix.exr" -o "$out/city.png"
for view in depth normals planes orientations edges; do
    "$tool" inspect "$tmp/city.epix.exr" --show "$view" -o "$out/city-$view.png"
done
"$tool" sample courtyard --ortho --size 640,400 -o "$tmp/court.epix.exr"
"$tool" export "$tmp/court.epix.exr" -o "$out/courtyard-ortho.png"
echo "gallery written to $out"
