# Batch export to Capriccio EPix, without the user interface:
#
#   blender -b scene.blend --python src/blender/export_epix.py -- \
#       [--camera NAME ...] [--frames 1-3,7] [--size 640,400] [--engine CYCLES|BLENDER_EEVEE] \
#       [--samples N] [--view-layer NAME] [--capriccio PATH] [--keep-multilayer] \
#       [--no-assign-pass-indices] -o OUT.exr|OUT.epix.exr
#
# One file (OUT.exr + OUT.camera.json, or OUT.epix.exr) per camera and frame: with several
# cameras _CAMERA, with several frames _FRAME (4 digits) come before the extension. Without
# --camera the scene's active camera, without --frames the current frame. Exits 1 with one line
# on stderr when something is wrong.
import argparse
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from capriccio_epix import export  # noqa: E402 (the package lies beside this script)


def parse_frames(text):
    """'1-3,7' -> [1, 2, 3, 7]."""
    frames = []
    for part in text.split(","):
        lo, sep, hi = part.strip().partition("-")
        try:
            first, last = int(lo), int(hi) if sep else int(lo)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a frame list like 1-3,7")
        if last < first:
            raise argparse.ArgumentTypeError(f"frame range '{part}' runs backwards")
        frames += range(first, last + 1)
    return frames


def parse_size(text):
    try:
        w, h = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a size like 640,400")
    if w <= 0 or h <= 0:
        raise argparse.ArgumentTypeError("the size must be positive")
    return w, h


def parse_args(argv):
    p = argparse.ArgumentParser(prog="export_epix.py",
                                description="Export cameras and frames to Capriccio EPix")
    p.add_argument("-o", "--output", required=True,
                   help="OUT.exr (multilayer + OUT.camera.json) or OUT.epix.exr (converted)")
    p.add_argument("--camera", action="append", default=[], help="camera object (repeatable)")
    p.add_argument("--frames", type=parse_frames, help="frames, e.g. 1-3,7")
    p.add_argument("--size", type=parse_size, help="render size W,H (default: the scene's)")
    p.add_argument("--engine", choices=export.ENGINES, help="default: the scene's")
    p.add_argument("--samples", type=int, default=0, help="default: the scene's")
    p.add_argument("--view-layer", help="default: the active view layer")
    p.add_argument("--capriccio", default="", help="the capriccio executable, for .epix.exr")
    p.add_argument("--keep-multilayer", action="store_true",
                   help="with .epix.exr: keep the multilayer EXR and its sidecar too")
    p.add_argument("--no-assign-pass-indices", action="store_true",
                   help="leave objects and materials without a pass index unnamed")
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    scene = bpy.context.scene
    if args.view_layer:
        view_layer = scene.view_layers.get(args.view_layer)
        if view_layer is None:
            raise export.ExportError(f"no view layer '{args.view_layer}'")
    else:
        view_layer = bpy.context.view_layer
    cameras = []
    for name in args.camera or ([scene.camera.name] if scene.camera else []):
        ob = bpy.data.objects.get(name)
        if ob is None or ob.type != "CAMERA":
            raise export.ExportError(f"no camera object '{name}'")
        cameras.append(ob)
    if not cameras:
        raise export.ExportError("the scene has no active camera; name one with --camera")
    settings = export.ExportSettings(
        output=args.output, width=args.size[0] if args.size else 0,
        height=args.size[1] if args.size else 0, engine=args.engine or "",
        samples=args.samples, assign_pass_indices=not args.no_assign_pass_indices,
        keep_multilayer=args.keep_multilayer, capriccio=args.capriccio)
    results = export.export_batch(scene, view_layer, cameras,
                                  args.frames or [scene.frame_current], settings)
    for r in results:
        for w in r.warnings:
            print(f"export_epix: warning: {w}", file=sys.stderr)
        print("wrote " + ", ".join(r.files))


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    try:
        main(argv)
    except export.ExportError as e:
        print(f"export_epix: {e}", file=sys.stderr)
        sys.exit(1)
    except Exception:  # Blender would print it and exit 0: a batch must fail visibly
        import traceback
        traceback.print_exc()
        sys.exit(1)
