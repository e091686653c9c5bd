#!/usr/bin/env bash
# Real X events against the real window, for the GUI tests: starts capriccio-app on the built-in
# sample, clicks the toolbox's 100% button at (X, Y), drags a stroke from (700, 300) to (900, 360)
# in window coordinates, presses Ctrl+Z when UNDO is 1, parks the pointer over the toolbox and
# quits with Ctrl+Q (N: without saving the stroke); the app writes what the window showed to OUT.
# Usage: xdotool_stroke.sh APP OUT UNDO X Y   (needs an X display: run under xvfb-run)
set -euo pipefail
app=$1 out=$2 undo=$3 bx=$4 by=$5
"$app" --interactive --screenshot "$out" --size 1280 800 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
# This process's window (the test's own may have the same title), once its title says that the
# document is open and its geometry derived.
title='Capriccio - city \(built-in sample\)$'
wid=$(timeout 60 xdotool search --sync --all --pid "$pid" --name "$title" | head -n1)
# With no window manager, raise and focus it by hand: pointer and keys then reach it.
xdotool windowraise "$wid"
xdotool windowfocus --sync "$wid" 2>/dev/null || true
xdotool mousemove --window "$wid" "$bx" "$by"
sleep 0.2
xdotool click 1
sleep 0.3
xdotool mousemove --window "$wid" 700 300
sleep 0.2
xdotool mousedown 1
for i in $(seq 1 12); do
    xdotool mousemove --window "$wid" $((700 + i * 200 / 12)) $((300 + i * 60 / 12))
    sleep 0.03
done
xdotool mouseup 1
sleep 0.3
if [ "$undo" = 1 ]; then
    xdotool key ctrl+z
    sleep 0.3
fi
xdotool mousemove --window "$wid" 60 700
sleep 0.3
xdotool key ctrl+q
if [ "$undo" != 1 ]; then
    # The painted sample has unsaved changes: "Don't save (N)".
    sleep 0.3
    xdotool key n
fi
timeout 60 tail --pid="$pid" -f /dev/null
trap - EXIT
wait "$pid"
