#!/usr/bin/env bash
# Runs every libFuzzer target of BIN_DIR (*_fuzz) for SECONDS each, on corpora kept under
# CORPUS_ROOT/<target> (grown run after run), seeded with the library's own seeds
# (capriccio_fuzz_seeds), the real files of ../shared/data when present (small ones whole, large
# EXRs cut down by oiiotool to a corner that keeps their channels and headers), and the kept
# crash inputs of tests/fuzz/regressions. A crash is saved as CORPUS_ROOT/../artifacts/<target>-*
# and fails the run. Writes CORPUS_ROOT/../fuzz-report.txt: executions and corpus size per target.
#   scripts/fuzz.sh BIN_DIR CORPUS_ROOT SECONDS     (FUZZ_TARGETS="epix palette" runs only those)
set -uo pipefail
bin_dir=$1 corpus_root=$2 seconds=$3
root=$(cd "$(dirname "$0")/.." && pwd)
data="$root/../shared/data"
artifacts="$corpus_root/../artifacts"
report="$corpus_root/../fuzz-report.txt"
mkdir -p "$corpus_root" "$artifacts"
: > "$report"

# Seeds from the library (EPix files, palettes, recipes, sidecars), once, and again when a
# target is new (its corpus folder is missing).
unseeded=""
for fuzzer in "$bin_dir"/*_fuzz; do
    [ -d "$corpus_root/$(basename "$fuzzer" _fuzz)" ] || unseeded=yes
done
if [ -x "$bin_dir/capriccio_fuzz_seeds" ] && { [ ! -e "$corpus_root/.seeded" ] || [ -n "$unseeded" ]; }; then
    "$bin_dir/capriccio_fuzz_seeds" "$corpus_root" && touch "$corpus_root/.seeded"
fi
# Seeds from ../shared/data (never copied into the project: they live under build-*).
if [ -d "$data" ] && [ ! -e "$corpus_root/.shared-seeded" ]; then
    mkdir -p "$corpus_root/exr_import" "$corpus_root/epix" "$corpus_root/blender_sidecar" \
        "$corpus_root/intrinsics" "$corpus_root/cryptomatte_manifest" "$corpus_root/image_depth"
    n=0
    while IFS= read -r -d '' exr; do
        n=$((n + 1))
        if [ "$(stat -c %s "$exr")" -le 600000 ]; then
            cp "$exr" "$corpus_root/exr_import/shared-$n.exr"
        elif command -v oiiotool >/dev/null; then
            oiiotool -a "$exr" --cut 48x32+0+0 -o "$corpus_root/exr_import/shared-$n-cut.exr" \
                >/dev/null 2>&1 || true
        fi
    done < <(find "$data/exr" "$data/blender" -name '*.exr' -print0 2>/dev/null)
    find "$data/blender" -name '*.camera.json' -exec cp {} "$corpus_root/blender_sidecar/" \; 2>/dev/null
    find "$data/rgbd" -maxdepth 1 -name '*.json' -exec cp {} "$corpus_root/intrinsics/" \; 2>/dev/null
    # Manifest seeds: byte 0 odd = a manif_file sidecar, even = inline.
    for m in $(find "$data/exr" -name '*.json' -size -64k 2>/dev/null); do
        { printf '\001'; cat "$m"; } > "$corpus_root/cryptomatte_manifest/shared-$(basename "$m")"
        { printf '\000'; cat "$m"; } > "$corpus_root/cryptomatte_manifest/inline-$(basename "$m")"
    done
    # A real depth image: byte 0 = 1 (the depth), byte 1 = 0 (PNG, millimetres).
    d=$(find "$data/rgbd" -name '*.png' -size -200k 2>/dev/null | head -n 1)
    [ -n "$d" ] && { printf '\001\000'; cat "$d"; } > "$corpus_root/image_depth/shared-depth.png"
    touch "$corpus_root/.shared-seeded"
elif [ ! -d "$data" ]; then
    echo "fuzz: ../shared/data is absent; the targets start from the library's own seeds"
fi

# The same leak suppressions as the sanitizer pass of the suite (third-party libraries only).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0}"
status=0
printf '%-22s %12s %10s %12s %s\n' target executions corpus corpus_kb result | tee -a "$report"
for fuzzer in "$bin_dir"/*_fuzz; do
    [ -x "$fuzzer" ] || continue
    name=$(basename "$fuzzer" _fuzz)
    if [ -n "${FUZZ_TARGETS:-}" ] && [[ " $FUZZ_TARGETS " != *" $name "* ]]; then
        continue
    fi
    mkdir -p "$corpus_root/$name"
    dirs=("$corpus_root/$name")
    [ -d "$root/tests/fuzz/regressions/$name" ] && dirs+=("$root/tests/fuzz/regressions/$name")
    log="$corpus_root/../$name.log"
    nice -n 10 "$fuzzer" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2560 \
        -max_len=1048576 -print_final_stats=1 -artifact_prefix="$artifacts/$name-" \
        "${dirs[@]}" > "$log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
    corp=$(grep -o 'corp: [0-9]*/[0-9]*[a-zA-Z]*' "$log" | tail -n 1 | cut -d' ' -f2)
    files=$(find "$corpus_root/$name" -type f | wc -l)
    kb=$(du -sk "$corpus_root/$name" | cut -f1)
    result=ok
    if [ $rc -ne 0 ]; then
        result="FAILED (rc $rc, see $log)"
        status=1
    fi
    printf '%-22s %12s %10s %12s %s\n' "$name" "${runs:-?}" "$files" "$kb" "$result (libFuzzer corp ${corp:-?})" | tee -a "$report"
done
exit $status
