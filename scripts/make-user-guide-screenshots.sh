#!/usr/bin/env bash
# Makes the pictures of docs/user-guide.md: each scripts/user-guide/NAME.script is fed to the
# real application (capriccio-app --script) under Xvfb with Mesa's software OpenGL, and the
# window is written to docs/user-guide/NAME.png. The first line "# sample: NAME" picks the
# built-in sample it opens. Usage: scripts/make-user-guide-screenshots.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
app="$build/capriccio-app"
[ -x "$app" ] || { echo "no $app: build the capriccio-app target first" >&2; exit 1; }
mkdir -p docs/user-guide
# The user's own tablet settings neither shape the pictures nor are overwritten by them: each
# picture starts from the defaults.
settings_dir=$(mktemp -d)
trap 'rm -rf "$settings_dir"' EXIT
for script in scripts/user-guide/*.script; do
    rm -f "$settings_dir/tablet.json"
    name=$(basename "$script" .script)
    sample=$(sed -n 's/^# sample: *//p' "$script" | head -n 1)
    bash scripts/with-xvfb.sh \
        "$app" --sample "${sample:-city}" --size 1280 800 --script "$script" \
        --tablet-settings "$settings_dir/tablet.json" \
        --screenshot "docs/user-guide/$name.png"
    echo "wrote docs/user-guide/$name.png"
done
