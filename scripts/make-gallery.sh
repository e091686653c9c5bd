#!/usr/bin/env bash
# Regenerates the pictures in docs/gallery/ from the built `capriccio` tool: a sample scene and
# what Capriccio derives from its z-buffer; docs/effects.md with a picture of every effect. Usage: scripts/make-gallery.sh [BUILD_DIR]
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

# docs/effects.md and one picture per effect, from the registry's own declarations.
mkdir -p docs/effects
"$tool" effects --names | while read -r name; do
    mapfile -t example < <("$tool" effects --example "$name")
    "$tool" fill "$tmp/city.epix.exr" --effect "$name" "${example[@]}" -o "docs/effects/$name.png"
done
"$tool" effects --markdown --images effects > docs/effects.md
echo "gallery written to $out, docs/effects.md and docs/effects/"
