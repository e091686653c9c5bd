# Builds the tiny scene of tests/unit/blender_export_test.cpp, enables the add-on and exports the
# scene once through its operator (File > Export > Capriccio EPix, as .epix.exr, with $CAPRICCIO
# as the add-on's capriccio executable):
#
#   CAPRICCIO=build/capriccio blender -b --factory-startup --python tests/blender/make_test_scene.py -- OUTDIR
#
# Writes OUTDIR/scene.blend (for the batch script), OUTDIR/operator.epix.exr and OUTDIR/scene.json:
# the names this script gave the scene (the test's ground truth) and what the export changed in
# the scene's settings (it must change nothing but pass indices).
import json
import os
import sys

import bpy
from mathutils import Vector

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

WIDTH, HEIGHT, SAMPLES = 160, 120, 4


def material(name, colour):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*colour, 1.0)
    return m


def mesh_object(name, add, materials, **kwargs):
    add(**kwargs)
    ob = bpy.context.active_object
    ob.name = name
    for m in materials:
        ob.data.materials.append(m)
    return ob


def build():
    # Started with --factory-startup: remove its cube, light and camera (not by reloading, which
    # would leave a script in the user interface without a context).
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials, bpy.data.cameras,
                       bpy.data.lights):
        for block in list(collection):
            collection.remove(block)
    scene = bpy.context.scene
    ground = material("Ground", (0.4, 0.35, 0.3))
    brick = material("Brick", (0.6, 0.2, 0.1))
    facade = material("Façade ö", (0.8, 0.8, 0.7))  # a name beyond ASCII
    glass = material("Glass", (0.2, 0.3, 0.4))
    unused = material("Unused", (1, 0, 1))  # on no rendered object: not in the tables
    mesh_object("Ground", bpy.ops.mesh.primitive_plane_add, [ground], size=14)
    block = mesh_object("Block", bpy.ops.mesh.primitive_cube_add, [brick], size=2,
                        location=(-1.5, 0.5, 1))
    block.pass_index = 7  # set by the user: kept
    tower = mesh_object("Tower", bpy.ops.mesh.primitive_cylinder_add, [facade, glass],
                        radius=0.8, depth=3, location=(2, 1.5, 1.5))
    # The cylinder's caps are glass, its sides façade: one object, two materials.
    for poly in tower.data.polygons:
        poly.material_index = 1 if abs(poly.normal.z) > 0.5 else 0
    brick.pass_index = 3
    mesh_object("Dome", bpy.ops.mesh.primitive_uv_sphere_add, [facade], radius=0.9,
                location=(0.5, -2, 0.9), segments=24, ring_count=12)
    hidden = mesh_object("Hidden", bpy.ops.mesh.primitive_cube_add, [unused], size=1,
                         location=(0, 0, 4))
    hidden.hide_render = True
    bpy.ops.object.light_add(type="SUN", location=(0, 0, 10), rotation=(0.6, 0.2, 0.8))

    bpy.ops.object.camera_add(location=(9, -8, 5))
    persp = bpy.context.active_object
    persp.name = "Persp"
    persp.data.lens = 30
    aim(persp, (0, 0, 1))
    # Frame 2 moves the camera: each frame's sidecar must follow it.
    persp.keyframe_insert("location", frame=1)
    persp.keyframe_insert("rotation_euler", frame=1)
    persp.location = (7, -10, 4)
    aim(persp, (0.5, 0, 1))
    persp.keyframe_insert("location", frame=2)
    persp.keyframe_insert("rotation_euler", frame=2)
    persp.data.shift_x = 0.05  # an off-centre principal point

    bpy.ops.object.camera_add(location=(6, -6, 9))
    ortho = bpy.context.active_object
    ortho.name = "Ortho"
    ortho.data.type = "ORTHO"
    ortho.data.ortho_scale = 12
    aim(ortho, (0, 0, 0))

    scene.camera = persp
    scene.frame_start, scene.frame_end = 1, 2
    scene.frame_set(1)
    r = scene.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y, r.resolution_percentage = WIDTH, HEIGHT, 100
    r.threads_mode, r.threads = "FIXED", 2
    scene.cycles.samples = SAMPLES
    scene.cycles.device = "CPU"
    world = bpy.data.worlds.new("Sky")
    world.color = (0.5, 0.6, 0.8)
    scene.world = world
    return {"materials": ["Ground", "Brick", "Façade ö", "Glass"],
            "objects": ["Ground", "Block", "Tower", "Dome"],
            "hidden_objects": ["Hidden"], "unused_materials": ["Unused"],
            "preset_pass_indices": {"objects": {"Block": 7}, "materials": {"Brick": 3}}}


def aim(ob, target):
    direction = ob.location - Vector(target)
    ob.rotation_euler = direction.to_track_quat("Z", "Y").to_euler()


def install_addon(out):
    """Enables the add-on as a user would (from a scripts folder), with the capriccio executable
    of $CAPRICCIO in its preferences rather than in the environment."""
    import addon_utils
    addons = os.path.join(out, "scripts", "addons")
    os.makedirs(addons, exist_ok=True)
    link = os.path.join(addons, "capriccio_epix")
    if not os.path.exists(link):
        os.symlink(os.path.join(SOURCE, "src", "blender", "capriccio_epix"), link)
    bpy.context.preferences.filepaths.script_directory = os.path.join(out, "scripts")
    bpy.utils.refresh_script_paths()
    if addon_utils.enable("capriccio_epix", default_set=True, handle_error=None) is None:
        raise RuntimeError("the add-on did not enable")
    # capriccio beside a stand-in capriccio-app that notes what it was asked to open.
    tools = os.path.join(out, "bin")
    os.makedirs(tools, exist_ok=True)
    capriccio = os.path.join(tools, "capriccio")
    if not os.path.exists(capriccio):
        os.symlink(os.environ.pop("CAPRICCIO"), capriccio)
    app = os.path.join(tools, "capriccio-app")
    with open(app, "w") as f:
        # Written whole then renamed: the app is started detached, so the test waits for it.
        f.write('#!/bin/sh\nprintf "%s\\n" "$@" > "$0.part" && mv "$0.part" "$0.opened"\n')
    os.chmod(app, 0o755)
    prefs = bpy.context.preferences.addons["capriccio_epix"].preferences
    prefs.capriccio_path = capriccio


def settings_snapshot(scene):
    """The settings the export touches, to check that it puts them back."""
    r, vl = scene.render, scene.view_layers[0]
    values = {
        "engine": r.engine, "resolution": [r.resolution_x, r.resolution_y],
        "percentage": r.resolution_percentage, "filepath": r.filepath,
        "file_format": r.image_settings.file_format, "color_depth": r.image_settings.color_depth,
        "use_compositing": r.use_compositing, "use_single_layer": r.use_single_layer,
        "camera": scene.camera.name, "frame": scene.frame_current,
        "samples": scene.cycles.samples, "dof": scene.camera.data.dof.use_dof,
    }
    for p in ("use_pass_z", "use_pass_normal", "use_pass_position", "use_pass_material_index",
              "use_pass_object_index", "use_pass_cryptomatte_material"):
        values[p] = getattr(vl, p)
    return values


def main(out):
    os.makedirs(out, exist_ok=True)
    truth = build()
    scene = bpy.context.scene
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, "scene.blend"))
    before = settings_snapshot(scene)
    install_addon(out)
    # A file of the user's where the intermediate multilayer EXR would go: it must survive.
    with open(os.path.join(out, "operator.exr"), "w") as f:
        f.write("the user's own file\n")
    status = bpy.ops.export_scene.capriccio_epix(
        filepath=os.path.join(out, "operator.epix.exr"), output_kind="EPIX", engine="CYCLES",
        samples=SAMPLES, use_scene_size=False, width=WIDTH, height=HEIGHT, open_after=True)
    after = settings_snapshot(scene)
    truth["operator_status"] = sorted(status)
    truth["export_menu_entries"] = sum(
        getattr(f, "__module__", "") == "capriccio_epix"
        for f in bpy.types.TOPBAR_MT_file_export._dyn_ui_initialize())
    truth["changed_settings"] = sorted(k for k in before if before[k] != after[k])
    truth["pass_indices_after_export"] = {
        "objects": {ob.name: ob.pass_index for ob in bpy.data.objects if ob.type == "MESH"},
        "materials": {m.name: m.pass_index for m in bpy.data.materials},
    }
    with open(os.path.join(out, "scene.json"), "w", encoding="utf-8") as f:
        json.dump(truth, f, indent=1, ensure_ascii=False)


if __name__ == "__main__":
    try:
        main(sys.argv[sys.argv.index("--") + 1])
    except Exception:
        import traceback
        traceback.print_exc()
        sys.exit(1)
