#!/usr/bin/env python3
"""Writes docs/performance.md from Google Benchmark JSON files (capriccio_bench, capriccio_app_bench):
the machine and the date, each issue's speed target against the figure measured, every operation
beside its peer library and memcpy, the scaling plot (gnuplot), and every other row.

usage: bench-report.py OUT.md PLOT.png RESULT.json [RESULT.json ...]
"""
import json
import os
import platform
import re
import subprocess
import sys
from collections import OrderedDict

UNIT_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def load_rows(paths):
    rows, context = OrderedDict(), None
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        context = context or data.get("context", {})
        # Each suite's own date: a report can be rewritten after one suite ran again.
        context.setdefault("dates", []).append(
            f"{data.get('context', {}).get('date', 'unknown')} ({os.path.basename(path)})")
        for b in data.get("benchmarks", []):
            if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            name = b["run_name"] if b.get("run_type") == "aggregate" else b["name"]
            name = re.sub(r"/iterations:\d+", "", re.sub(r"/(manual|real)_time$", "", name))
            if b.get("error_occurred"):
                rows[name] = {"error": b.get("error_message", "skipped")}
                continue
            row = {k: v for k, v in b.items() if isinstance(v, (int, float))}
            row["ms"] = b["real_time"] * UNIT_MS[b.get("time_unit", "ns")]
            row["cpu_ms"] = b["cpu_time"] * UNIT_MS[b.get("time_unit", "ns")]
            row["label"] = b.get("label", "")
            rows[name] = row
    return rows, context or {}


def ms(rows, name):
    r = rows.get(name)
    return None if r is None or "error" in r else r["ms"]


def fmt_ms(v):
    if v is None:
        return "–"
    if v < 0.01:
        return f"{v * 1000:.2f} µs"
    if v < 1:
        return f"{v * 1000:.0f} µs"
    return f"{v:.3g} ms" if v < 1000 else f"{v / 1000:.2f} s"


# The targets the issues state. Each: issue, what, how the figure is made from the rows, the
# comparison (<= or >=), the target value, and the unit of the figure.
def figure(rows, spec):
    kind, *names = spec
    values = [ms(rows, n) for n in (names[:1] if kind == "counter" else names)]
    if any(v is None for v in values):
        return None
    if kind == "ms":
        return values[0]
    if kind == "us":
        return values[0] * 1000
    if kind == "s":
        return values[0] / 1000
    if kind == "ratio":
        return values[0] / values[1]
    if kind == "median":  # the median_ms counter of a row that times each iteration
        return rows[names[0]].get("median_ms")
    if kind == "counter":  # a counter of the row, by name
        return rows[names[0]].get(names[1])
    if kind == "mpx":  # Mpixel/s counter of the row
        r = rows[names[0]]
        return r.get("Mpx/s") or r.get("Mpixel/s")
    raise ValueError(kind)


TARGETS = [
    (3, "normals + positions of 3840×2160 ÷ copying the canvas", ("ratio", "BM_PixelBuffers/3840/2160", "BM_CopyCanvas/3840/2160"), "<=", 2, "×"),
    (3, "full geometry derivation at 1920×1080", ("ms", "BM_DeriveGeometry/1920/1080"), "<=", 25, "ms"),
    (3, "full geometry derivation at 3840×2160", ("ms", "BM_DeriveGeometry/3840/2160"), "<=", 100, "ms"),
    (3, "incremental geometry update of 256×256", ("ms", "BM_UpdateGeometry256/3840/2160"), "<=", 2, "ms"),
    (3, "derived buffers of 3840×2160 (kept runs included)", ("counter", "BM_DeriveGeometry/3840/2160", "MB"), "<=", 200, "MB"),
    (4, "one dab r32, plane + material lock, ink", ("us", "BM_Dab/32/1/2"), "<=", 3, "µs"),
    (4, "1000-dab stroke r64 on 3840×2160 with locks", ("ms", "BM_Stroke1000Dabs_r64_4K_Locked"), "<=", 15, "ms"),
    (4, "locked fill of 3840×2160 (random half) ÷ copy", ("ratio", "BM_LockedFill_4K_RandomHalf/1", "BM_CopyCanvas_4K"), "<=", 1.0, "×"),
    (4, "undo of the 1000-dab stroke", ("ms", "BM_UndoStroke1000Dabs"), "<=", 2, "ms"),
    (5, "colour effect rows, one core", ("mpx", "BM_ColourEffectRow_4K"), ">=", 1200, "Mpx/s"),
    (5, "fog rows (linear), one core", ("mpx", "BM_FogLinearRow_4K"), ">=", 700, "Mpx/s"),
    (5, "fog rows (exponential), one core", ("mpx", "BM_FogExponentialRow_4K"), ">=", 700, "Mpx/s"),
    (5, "perspective texture rows, one core", ("mpx", "BM_TexturePerspectiveRows_City1080p"), ">=", 100, "Mpx/s"),
    (5, "Gaussian blur σ2 ÷ OpenCV's (one thread)", ("ratio", "BM_OursGaussianBlur/2/1", "BM_OpenCVGaussianBlur/2/1"), "<=", 0.5, "×"),
    (5, "Gaussian blur σ8 ÷ OpenCV's (one thread)", ("ratio", "BM_OursGaussianBlur/8/1", "BM_OpenCVGaussianBlur/8/1"), "<=", 0.2, "×"),
    (5, "depth blur ÷ uniform blur σ8 (one thread)", ("ratio", "BM_OursDepthBlur/1", "BM_OursGaussianBlur/8/1"), "<=", 2, "×"),
    (5, "z-buffer edges ÷ OpenCV Sobel dx+dy (one thread)", ("ratio", "BM_OursEdgesEffect/1", "BM_OpenCVSobelDxDy/1"), "<=", 1.0, "×"),
    (7, "open a 3840×2160 document ÷ OIIO reading its pixels", ("ratio", "BM_OpenDocument4K", "BM_OiioReadSamePixels4K"), "<=", 1.5, "×"),
    (8, "app frame while painting 3840×2160 (median)", ("median", "BM_AppFramePainting/3840/2160"), "<=", 16, "ms"),
    (8, "app frame while painting depth (z-buffer brush) 3840×2160 (median)", ("median", "BM_AppFrameDepthBrush/3840/2160"), "<=", 16, "ms"),
    (10, "Sponza 1920×1080 with shadows", ("s", "BM_RenderSponza/1920/1080/1"), "<=", 3, "s"),
]


def target_rows(rows):
    out = ["| issue | target | measured | verdict |", "|---|---|---|---|"]
    for issue, what, spec, op, goal, unit in TARGETS:
        v = figure(rows, spec)
        bound = f"{'≤' if op == '<=' else '≥'} {goal:g} {unit}"
        if v is None:
            out.append(f"| {issue} | {what} {bound} | not measured | – |")
            continue
        met = v <= goal if op == "<=" else v >= goal
        factor = v / goal if op == "<=" else goal / v
        verdict = "met" if met else f"missed, {factor:.1f}× off"
        shown = f"{v:.0f}" if abs(v) >= 1000 else f"{v:.3g}"
        out.append(f"| {issue} | {what} {bound} | {shown} {unit} | {verdict} |")
    return out


def peer_rows(rows):
    out = ["| operation | size | ours | peer | peer time | ours ÷ peer | memcpy | ours ÷ memcpy |",
           "|---|---|---|---|---|---|---|---|"]
    for name, r in rows.items():
        if "error" in r or "peer_ms" not in r:
            continue
        op, size = split_size(name)
        peer = r["label"].split("vs ", 1)[-1]
        x_copy = f"{r['x_copy']:.1f}" if "x_copy" in r else "–"
        out.append(f"| {op} | {size} | {fmt_ms(r['ms'])} | {peer} | {fmt_ms(r['peer_ms'])} | "
                   f"{r['ratio']:.2f} | {fmt_ms(r.get('copy_ms'))} | {x_copy} |")
    return out


def split_size(name):
    m = re.match(r"(.*?)/(\d+)/(\d+)(/.*)?$", name)
    if not m:
        return name, "–"
    return m.group(1) + (m.group(4) or ""), f"{m.group(2)}×{m.group(3)}"


def scaling_series(rows):
    """{operation: [(megapixels, ms)]} for the rows run at every size of the plot."""
    series = OrderedDict()
    for name, r in rows.items():
        m = re.match(r"BM_Scale_(\w+)/(\d+)/(\d+)$", name)
        if m and "error" not in r:
            series.setdefault(m.group(1), []).append((int(m.group(2)) * int(m.group(3)) / 1e6, r["ms"]))
    # The copy ran beside every row: its median per size is the plot's floor.
    copies = OrderedDict()
    for name, r in rows.items():
        m = re.match(r"BM_Scale_\w+/(\d+)/(\d+)$", name)
        if m and "copy_ms" in r:
            copies.setdefault(int(m.group(1)) * int(m.group(2)) / 1e6, []).append(r["copy_ms"])
    if copies:
        series["memcpy of the canvas"] = [(mp, sorted(v)[len(v) // 2]) for mp, v in copies.items()]
    return series


def plot(series, png):
    data = png + ".dat"
    with open(data, "w") as f:
        for op, points in series.items():
            f.write(f'"{op}"\n')
            for mp, t in sorted(points):
                f.write(f"{mp} {t}\n")
            f.write("\n\n")
    # The copy is the floor every other line is read against: grey and dashed.
    lines = ", ".join(
        f"'{data}' index {i} using 1:2 with linespoints lw 2 pt 7 "
        + ("lc rgb 'gray40' dt 2 " if op.startswith("memcpy") else f"lt {i + 1} ")
        + f"title '{op}'"
        for i, op in enumerate(series))
    script = f"""
set terminal pngcairo size 1100,700 font 'DejaVu Sans,11'
set output '{png}'
set title 'Cost against image size (blur and edges on every core, the rest one thread; log-log: slope 1 is linear in pixels)'
set xlabel 'megapixels (480×270 … 3840×2160)'
set ylabel 'milliseconds'
set logscale xy
set grid
set key outside right
plot {lines}
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.remove(data)


def machine(context):
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            mem = f"{int(f.readline().split()[1]) / 2**20:.0f} GiB memory, "
    except OSError:
        pass
    copy = "baseline"
    try:
        with open("/proc/cpuinfo") as f:
            flags = next(l for l in f if l.startswith("flags")).split()
        copy = ("AVX-512" if {"avx512f", "avx512bw", "avx512dq", "avx512vl"} <= set(flags)
                else "AVX2" if "avx2" in flags else "baseline")
    except (OSError, StopIteration):
        pass
    load = context.get("load_avg", [])
    return (f"{model} (runs the {copy} copies), {context.get('num_cpus', os.cpu_count())} cores at "
            f"{context.get('mhz_per_cpu', '?')} MHz, {mem}{platform.system()} "
            f"{platform.release()}; load average at the start "
            f"{', '.join(f'{x:.1f}' for x in load) or 'unknown'}")


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__.strip())
    out_md, png, inputs = sys.argv[1], sys.argv[2], sys.argv[3:]
    rows, context = load_rows(inputs)
    series = scaling_series(rows)
    if series:
        plot(series, png)
    md = ["# Performance", "",
          "Written by `make bench` (scripts/bench-report.py) from the Google Benchmark suite in",
          "`tests/benchmarks/`; do not edit by hand. Every peer ran in the same process, on the same",
          "data, in the same loop as our operation, so both saw the same load.", "",
          f"- Date: {', '.join(context.get('dates', [context.get('date', 'unknown')]))}",
          f"- Machine: {machine(context)}",
          f"- Benchmark library build: {context.get('library_build_type', '?')} "
          "(Debian's libbenchmark; our code is built RelWithDebInfo, -O2, for the x86-64 baseline, its "
          "hot loops with AVX2 and AVX-512 copies chosen at load time)",
          f"- Each row ran for at least {os.environ.get('BENCH_MIN_TIME', '?')} s: a row slower "
          "than that ran once, after one untimed round where the benchmark has one "
          "(rows of `bench_support.h`'s time_against, the effect fills, the strokes), else with "
          "its first-touch costs (page faults of fresh buffers) included.", "",
          "## The issues' targets", ""] + target_rows(rows) + [
          "", "## Beside the peers", "",
          "Each row: our time, the peer library's on the same data, the ratio, and memcpy of the",
          "canvas bytes (the physical limit of anything that reads and writes the image once).", ""]
    md += peer_rows(rows)
    if series:
        rel = os.path.relpath(png, os.path.dirname(out_md) or ".")
        md += ["", "## How the cost scales with the image", "", f"![cost against image size]({rel})", "",
               "| operation | " + " | ".join(f"{mp:g} Mpx" for mp, _ in sorted(next(iter(series.values())))) + " |",
               "|---|" + "---|" * len(next(iter(series.values())))]
        for op, points in series.items():
            md.append(f"| {op} | " + " | ".join(fmt_ms(t) for _, t in sorted(points)) + " |")
    md += ["", "## Every row", "",
           "Time is wall-clock; CPU is the benchmark thread's own (worker threads and, for the app,",
           "Mesa's software rasteriser are not in it).", "",
           "| benchmark | time | CPU | counters | note |", "|---|---|---|---|---|"]
    for name, r in rows.items():
        if "error" in r:
            md.append(f"| {name} | – | – | – | skipped: {r['error']} |")
            continue
        counters = ", ".join(
            f"{k} {v:.4g}" for k, v in r.items()
            if k not in ("ms", "cpu_ms", "label", "real_time", "cpu_time", "iterations", "repetitions",
                         "repetition_index", "threads", "family_index",
                         "per_family_instance_index"))
        md.append(f"| {name} | {fmt_ms(r['ms'])} | {fmt_ms(r['cpu_ms'])} | {counters} | {r['label']} |")
    with open(out_md, "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"bench-report: wrote {out_md} ({len(rows)} rows) and {png}")


if __name__ == "__main__":
    main()
