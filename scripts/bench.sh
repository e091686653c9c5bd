#!/usr/bin/env bash
# `make bench`: runs the benchmark suite (the core's and the app's frame time, each under
# an Xvfb of its own (with-xvfb.sh) so that the renderer and the window have a display) and writes docs/performance.md with
# its plot. BENCH_FILTER narrows the core suite (a Google Benchmark regex); BENCH_MIN_TIME is the
# least seconds each row runs.
set -euo pipefail
build=${1:-build}
out=$build/bench
mkdir -p "$out" docs/performance
xvfb=(bash scripts/with-xvfb.sh)
"${xvfb[@]}" "$build/tests/benchmarks/capriccio_bench" \
    --benchmark_filter="${BENCH_FILTER:-.}" --benchmark_min_time="${BENCH_MIN_TIME:-0.2}" \
    --benchmark_out="$out/core.json" --benchmark_out_format=json
"${xvfb[@]}" --screen 1920x1080x24 "$build/capriccio_app_bench" \
    --benchmark_out="$out/app.json" --benchmark_out_format=json
BENCH_MIN_TIME="${BENCH_MIN_TIME:-0.2}" python3 scripts/bench-report.py docs/performance.md docs/performance/scaling.png \
    "$out/core.json" "$out/app.json"
