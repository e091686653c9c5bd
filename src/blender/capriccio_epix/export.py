# The export itself, without any user interface: used by the File > Export operator and by the
# batch script src/blender/export_epix.py. Writes what Capriccio's Blender importer reads with no
# further flags (docs/epix-format.md, "Importing Blender files"; src/io/blender_import.cpp):
#   NAME.exr          Blender's multilayer EXR (Combined, Depth, Normal, Position, IndexMA,
#                     IndexOB, CryptoMaterial, CryptoObject), 32-bit float, ZIP
#   NAME.camera.json  the camera sidecar: matrix_world, calc_matrix_camera, resolution, clip,
#                     and the name -> pass index maps of materials and objects
# or, when the output ends in .epix.exr, the two converted by `capriccio convert` into one file.
import dataclasses
import json
import os
import shutil
import subprocess
import tempfile

import bpy

ENGINES = ("CYCLES", "BLENDER_EEVEE")
# Object types that Cycles and EEVEE draw, and so that have a pass index worth a name.
GEOMETRY_TYPES = {"MESH", "CURVE", "SURFACE", "META", "FONT", "CURVES", "POINTCLOUD", "VOLUME"}
CONVENTIONS = (
    "camera_to_world is Blender's matrix_world (camera looks down -Z, +Y up, world Z up); "
    "projection is Blender's calc_matrix_camera (OpenGL-style clip matrix, column vectors); "
    "Depth.Z is planar distance along the view axis; background depth is 1e10")


class ExportError(Exception):
    """A problem the user can fix (no camera, no capriccio executable...), in one line."""


@dataclasses.dataclass
class ExportSettings:
    output: str  # NAME.exr (multilayer + sidecar) or NAME.epix.exr (converted)
    width: int = 0  # 0: the scene's resolution (with its percentage)
    height: int = 0
    engine: str = ""  # "" keeps the scene's engine (when it is Cycles or EEVEE)
    samples: int = 0  # 0 keeps the scene's sample count
    assign_pass_indices: bool = True
    keep_multilayer: bool = False  # with .epix.exr output: keep NAME.exr and its sidecar too
    capriccio: str = ""  # the capriccio executable; "" looks in $CAPRICCIO and on PATH
    open_after: bool = False  # open the result in capriccio-app


@dataclasses.dataclass
class ExportResult:
    files: list = dataclasses.field(default_factory=list)  # what was written, the main file first
    warnings: list = dataclasses.field(default_factory=list)


def is_epix_path(path):
    return path.lower().endswith(".epix.exr")


def multilayer_path(output):
    """The multilayer EXR written for `output` (which may be .epix.exr, .exr or extensionless)."""
    low = output.lower()
    if low.endswith(".epix.exr"):
        return output[: -len(".epix.exr")] + ".exr"
    if low.endswith(".exr"):
        return output
    return output + ".exr"


def sidecar_path(exr_path):
    return exr_path[: -len(".exr")] + ".camera.json"


def find_capriccio(explicit=""):
    """The capriccio executable: the given path, $CAPRICCIO, or `capriccio` on PATH."""
    for candidate in (explicit, os.environ.get("CAPRICCIO", "")):
        if candidate:
            path = bpy.path.abspath(candidate)
            if os.path.isfile(path) and os.access(path, os.X_OK):
                return path
            raise ExportError(f"capriccio executable '{candidate}' not found or not executable")
    found = shutil.which("capriccio")
    if not found:
        raise ExportError("capriccio is not on PATH: set its path in the add-on's preferences "
                          "or $CAPRICCIO, or export a .exr with its sidecar instead")
    return found


# --- What gets rendered ----------------------------------------------------------------------


def rendered_objects(depsgraph):
    """The original objects whose geometry reaches the render, instances included, in a stable
    order (by name)."""
    found = {}
    for inst in depsgraph.object_instances:
        ob = inst.instance_object if inst.is_instance else inst.object
        original = ob.original
        if original.type in GEOMETRY_TYPES and not original.hide_render:
            found[original.name_full] = (original, ob)
    return [found[k] for k in sorted(found)]


def rendered_materials(objects):
    """The materials of the rendered objects (evaluated, so geometry nodes' count), by name."""
    found = {}
    for original, evaluated in objects:
        for slot in evaluated.material_slots:
            if slot.material is not None:
                found[slot.material.original.name_full] = slot.material.original
        data = getattr(evaluated, "data", None)
        for m in getattr(data, "materials", []) or []:
            if m is not None:
                found[m.original.name_full] = m.original
    return [found[k] for k in sorted(found)]


def assign_missing_indices(ids, warnings, what):
    """Gives every id whose pass_index is 0 a new one above those in use; ids that already have
    one keep it (the user's compositing may rely on it). Linked ids cannot change: warned."""
    used = {i.pass_index for i in ids if i.pass_index > 0}
    next_index = max(used, default=0) + 1
    for i in ids:
        if i.pass_index == 0:
            if i.library is not None:
                warnings.append(f"{what} '{i.name}' is linked from a library and has no pass "
                                "index; it stays unnamed")
                continue
            i.pass_index = next_index
            next_index += 1


def index_table(ids, warnings, what):
    """name -> pass index, as the sidecar stores it; warns about indices shared by two names
    (the importer can give such pixels only one of them)."""
    table, owner = {}, {}
    for i in ids:
        if i.pass_index <= 0:
            continue
        if i.pass_index in owner:
            warnings.append(f"{what}s '{owner[i.pass_index]}' and '{i.name}' share pass index "
                            f"{i.pass_index}")
        owner.setdefault(i.pass_index, i.name)
        table[i.name] = i.pass_index
    return table


# --- The camera sidecar ----------------------------------------------------------------------


def matrix_rows(m):
    return [[float(v) for v in row] for row in m]


def camera_sidecar(scene, depsgraph, camera, materials, objects):
    """The sidecar of the current frame, in the form src/io/blender_import.cpp reads."""
    r = scene.render
    width = int(r.resolution_x * r.resolution_percentage / 100)
    height = int(r.resolution_y * r.resolution_percentage / 100)
    cam_eval = camera.evaluated_get(depsgraph)
    projection = cam_eval.calc_matrix_camera(depsgraph, x=width, y=height,
                                             scale_x=r.pixel_aspect_x, scale_y=r.pixel_aspect_y)
    data = cam_eval.data
    return {
        "camera_to_world": matrix_rows(cam_eval.matrix_world),
        "projection": matrix_rows(projection),
        "type": data.type,
        "lens_mm": data.lens,
        "sensor_width_mm": data.sensor_width,
        "ortho_scale": data.ortho_scale,
        "resolution": [width, height],
        "clip": [data.clip_start, data.clip_end],
        "materials": materials,
        "objects": objects,
        "camera": camera.name,
        "frame": scene.frame_current,
        "blender": bpy.app.version_string,
        "engine": r.engine,
        "conventions": CONVENTIONS,
    }


# --- Render settings, changed for the export and put back afterwards -------------------------


class Overrides:
    """Sets RNA properties and remembers their old values, so that the user's scene is as it was
    after the export (except the pass indices given, which later exports should reuse)."""

    def __init__(self):
        self.saved = []

    def set(self, owner, name, value):
        if not hasattr(owner, name):
            return  # a property of another Blender version or engine
        self.remember(owner, name)
        setattr(owner, name, value)

    def remember(self, owner, name):
        """Saves a value before a change elsewhere alters it (the file format resets the colour
        depth)."""
        self.saved.append((owner, name, getattr(owner, name)))

    def restore(self):
        # Some values are valid only once another is back (an 8-bit depth needs PNG again):
        # those are set after every other one.
        pending = []
        for owner, name, value in reversed(self.saved):
            try:
                setattr(owner, name, value)
            except (TypeError, ValueError):
                pending.append((owner, name, value))
        for owner, name, value in reversed(pending):
            setattr(owner, name, value)
        self.saved.clear()


def configure_render(o, scene, view_layer, camera, settings):
    r = scene.render
    if settings.engine:
        if settings.engine not in ENGINES:
            raise ExportError(f"engine '{settings.engine}' is not one of {', '.join(ENGINES)}")
        o.set(r, "engine", settings.engine)
    elif r.engine not in ENGINES:
        o.set(r, "engine", "CYCLES")
    if settings.width > 0 and settings.height > 0:
        o.set(r, "resolution_x", settings.width)
        o.set(r, "resolution_y", settings.height)
        o.set(r, "resolution_percentage", 100)
    # The whole frame, the raw passes (no compositor or sequencer), one view layer, no blur:
    # the depth must belong to the pixel and the camera of the sidecar.
    o.set(r, "use_border", False)
    o.set(r, "use_compositing", False)
    o.set(r, "use_sequencer", False)
    o.set(r, "use_single_layer", True)
    o.set(r, "use_motion_blur", False)
    o.set(r, "use_multiview", False)
    o.set(camera.data.dof, "use_dof", False)
    f = r.image_settings
    o.remember(f, "color_depth")
    o.remember(f, "exr_codec")
    o.set(f, "file_format", "OPEN_EXR_MULTILAYER")
    o.set(f, "color_depth", "32")  # half floats would quantise depth and positions
    o.set(f, "exr_codec", "ZIP")
    for p in ("use_pass_combined", "use_pass_z", "use_pass_normal", "use_pass_position",
              "use_pass_material_index", "use_pass_object_index",
              "use_pass_cryptomatte_material", "use_pass_cryptomatte_object"):
        o.set(view_layer, p, True)
    if r.engine == "CYCLES":
        if settings.samples > 0:
            o.set(scene.cycles, "samples", settings.samples)
            o.set(scene.cycles, "use_adaptive_sampling", False)
        # Denoising would smear the data passes it is given as guides; they are kept exact.
        o.set(scene.cycles, "use_denoising", False)
    elif settings.samples > 0:
        o.set(scene.eevee, "taa_render_samples", settings.samples)


def render_still(scene, view_layer, path):
    """Renders the current frame into the multilayer EXR `path` (every pass of the view layer)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    # write_still appends the frame number to paths without '#'; render into a scratch name in
    # the same folder and move it into place.
    scratch = tempfile.mkdtemp(prefix=".capriccio-", dir=os.path.dirname(os.path.abspath(path)))
    try:
        o = Overrides()
        o.set(scene.render, "filepath", os.path.join(scratch, "render_#"))
        o.set(scene.render, "use_file_extension", True)
        try:
            bpy.ops.render.render(write_still=True, scene=scene.name, layer=view_layer.name)
        finally:
            o.restore()
        written = [f for f in os.listdir(scratch) if f.endswith(".exr")]
        if len(written) != 1:
            raise ExportError(f"Blender wrote {written or 'nothing'} instead of one EXR")
        os.replace(os.path.join(scratch, written[0]), path)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def convert(capriccio, exr, out):
    p = subprocess.run([capriccio, "convert", exr, "-o", out], capture_output=True, text=True)
    if p.returncode != 0:
        message = (p.stderr or p.stdout).strip().splitlines()
        raise ExportError(message[-1] if message else f"capriccio convert failed ({p.returncode})")
    return [line.removeprefix("capriccio: warning: ") for line in p.stderr.splitlines()
            if line.strip()]


def open_in_capriccio(capriccio, path):
    """Starts capriccio-app (beside the capriccio executable or the file it links to, else on
    PATH) on `path`, without waiting for it."""
    # The folder of the path as given comes first: a link's own folder may hold its own app.
    beside = dict.fromkeys([os.path.dirname(capriccio),
                            os.path.dirname(os.path.realpath(capriccio))])
    apps = [os.path.join(d, "capriccio-app") for d in beside] if capriccio else []
    app = next((a for a in apps if os.access(a, os.X_OK)), None) or shutil.which("capriccio-app")
    if not app:
        raise ExportError("capriccio-app was not found beside capriccio or on PATH")
    subprocess.Popen([app, path], start_new_session=True)


# --- The export ------------------------------------------------------------------------------


def export_frame(scene, view_layer, camera, settings):
    """Exports the current frame as seen by `camera`. Returns an ExportResult."""
    if camera is None or camera.type != "CAMERA":
        raise ExportError("the scene has no active camera")
    if camera.data.type not in ("PERSP", "ORTHO"):
        raise ExportError(f"camera '{camera.name}' is {camera.data.type}; Capriccio opens "
                          "perspective and orthographic cameras")
    result = ExportResult()
    capriccio = ""
    if is_epix_path(settings.output) or settings.open_after:
        capriccio = find_capriccio(settings.capriccio)  # fail before a long render
    o = Overrides()
    o.set(scene, "camera", camera)
    scratch = None
    try:
        configure_render(o, scene, view_layer, camera, settings)
        depsgraph = view_layer.depsgraph
        depsgraph.update()
        objects = rendered_objects(depsgraph)
        materials = rendered_materials(objects)
        originals = [ob for ob, _ in objects]
        if settings.assign_pass_indices:
            assign_missing_indices(originals, result.warnings, "object")
            assign_missing_indices(materials, result.warnings, "material")
        sidecar = camera_sidecar(scene, depsgraph, camera,
                                 index_table(materials, result.warnings, "material"),
                                 index_table(originals, result.warnings, "object"))
        if scene.render.engine != "CYCLES":
            result.warnings.append("EEVEE has no Position or index passes; names come from "
                                   "Cryptomatte")
        exr = multilayer_path(bpy.path.abspath(settings.output))
        if is_epix_path(settings.output) and not settings.keep_multilayer:
            # Only the .epix.exr stays: the intermediate goes to a scratch folder, never over a
            # NAME.exr the user already has.
            scratch = tempfile.mkdtemp(prefix="capriccio-export-")
            exr = os.path.join(scratch, os.path.basename(exr))
        render_still(scene, view_layer, exr)
        with open(sidecar_path(exr), "w", encoding="utf-8") as f:
            json.dump(sidecar, f, indent=1, ensure_ascii=False)
            f.write("\n")
    except BaseException:
        if scratch:
            shutil.rmtree(scratch, ignore_errors=True)
        raise
    finally:
        o.restore()
    if is_epix_path(settings.output):
        out = bpy.path.abspath(settings.output)
        try:
            result.warnings += convert(capriccio, exr, out)
        finally:
            if not settings.keep_multilayer:
                shutil.rmtree(os.path.dirname(exr), ignore_errors=True)
        result.files.append(out)
        if settings.keep_multilayer:
            result.files += [exr, sidecar_path(exr)]
    else:
        result.files += [exr, sidecar_path(exr)]
    if settings.open_after:
        open_in_capriccio(capriccio, result.files[0])
    return result


def frame_output(output, camera_name, frame, several_cameras, several_frames):
    """`output` with _CAMERA and/or _FRAME (4 digits) before its extension when a batch writes
    several files."""
    low = output.lower()
    ext = ".epix.exr" if low.endswith(".epix.exr") else ".exr" if low.endswith(".exr") else ""
    stem = output[: len(output) - len(ext)] if ext else output
    if several_cameras:
        stem += "_" + bpy.path.clean_name(camera_name)
    if several_frames:
        stem += f"_{frame:04d}"
    return stem + (ext or ".exr")


def export_batch(scene, view_layer, cameras, frames, settings):
    """Exports every camera (objects) at every frame; returns the ExportResults in order."""
    results = []
    frame_before = scene.frame_current
    try:
        for frame in frames:
            scene.frame_set(frame)
            for camera in cameras:
                output = frame_output(settings.output, camera.name, frame, len(cameras) > 1,
                                      len(frames) > 1)
                one = dataclasses.replace(settings, output=output, open_after=False)
                results.append(export_frame(scene, view_layer, camera, one))
    finally:
        scene.frame_set(frame_before)
    return results
