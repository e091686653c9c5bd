#!/usr/bin/env bash
# Runs a command on an Xvfb server of its own (Mesa's software OpenGL draws there). The server
# picks a free display number itself (-displayfd), so test suites running at once on one
# machine never race for a number, as two `xvfb-run -a` starting together can.
# Usage: with-xvfb.sh [--screen WxHxDEPTH] COMMAND [ARG...]   (default screen 1600x1000x24)
set -uo pipefail
screen=1600x1000x24
if [ "${1:-}" = "--screen" ]; then
    screen=$2
    shift 2
fi
[ $# -gt 0 ] || { echo "usage: with-xvfb.sh [--screen WxHxD] COMMAND..." >&2; exit 2; }
command -v Xvfb >/dev/null || { echo "with-xvfb: Xvfb is not installed (apt-get install xvfb)" >&2; exit 1; }
dir=$(mktemp -d "${TMPDIR:-/tmp}/with-xvfb.XXXXXX")
pid=""
cleanup() {
    [ -n "$pid" ] && kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
    rm -rf "$dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
mkfifo "$dir/display"
# -noreset: by default the server resets when its last client leaves, and a test connecting
# just then is refused ("Failed to open display").
Xvfb -displayfd 3 -screen 0 "$screen" -nolisten tcp -noreset 3>"$dir/display" 2>"$dir/log" &
pid=$!
if ! read -r -t 60 number <"$dir/display" || [ -z "$number" ]; then
    echo "with-xvfb: Xvfb did not start: $(tail -n 1 "$dir/log")" >&2
    exit 1
fi
DISPLAY=":$number" LIBGL_ALWAYS_SOFTWARE=1 "$@"
