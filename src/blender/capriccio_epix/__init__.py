# Capriccio EPix exporter for Blender: File > Export > Capriccio EPix. Renders the active camera
# with the passes Capriccio needs and writes a multilayer EXR with its camera sidecar, or one
# .epix.exr converted by `capriccio convert`. See docs/blender.md.
bl_info = {
    "name": "Capriccio EPix",
    "author": "Capriccio",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "File > Export > Capriccio EPix",
    "description": "Render the active camera with depth, normals, positions, material and object "
                   "ids for painting in Capriccio",
    "category": "Import-Export",
}

import os

if "bpy" in locals():  # F8 / "Reload Scripts" reloads the export module too
    import importlib
    importlib.reload(export)  # noqa: F821
else:
    from . import export

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper


class CapriccioPreferences(bpy.types.AddonPreferences):
    bl_idname = __name__

    capriccio_path: StringProperty(
        name="capriccio executable", subtype="FILE_PATH",
        description="The capriccio command, for .epix.exr output and for opening the result "
                    "(empty: $CAPRICCIO, then PATH); capriccio-app is looked for beside it")

    def draw(self, context):
        self.layout.prop(self, "capriccio_path")


def preferences(context):
    addon = context.preferences.addons.get(__name__)
    return addon.preferences if addon else None


class EXPORT_SCENE_OT_capriccio_epix(bpy.types.Operator, ExportHelper):
    """Render the active camera into an EPix that Capriccio opens"""

    bl_idname = "export_scene.capriccio_epix"
    bl_label = "Export Capriccio EPix"
    bl_options = {"PRESET"}

    filename_ext = ".exr"
    filter_glob: StringProperty(default="*.exr", options={"HIDDEN"})

    output_kind: EnumProperty(
        name="Write",
        items=(("SIDECAR", "EXR + Sidecar",
                "Blender's multilayer EXR and NAME.camera.json beside it"),
               ("EPIX", ".epix.exr", "One file, converted by capriccio into Capriccio's own format")),
        default="SIDECAR")
    engine: EnumProperty(
        name="Engine",
        items=(("CYCLES", "Cycles", "Every pass, Position and index passes included"),
               ("BLENDER_EEVEE", "EEVEE",
                "Faster; no Position or index passes (names come from Cryptomatte)")),
        default="CYCLES")
    use_scene_size: BoolProperty(name="Scene Resolution", default=True,
                                 description="Render at the scene's resolution and percentage")
    width: IntProperty(name="Width", default=1280, min=4, max=32768, subtype="PIXEL")
    height: IntProperty(name="Height", default=800, min=4, max=32768, subtype="PIXEL")
    samples: IntProperty(name="Samples", default=0, min=0, max=65536,
                         description="Render samples (0: the scene's)")
    assign_pass_indices: BoolProperty(
        name="Assign Pass Indices", default=True,
        description="Give objects and materials without a pass index a new one (kept in the "
                    "scene, so later exports agree)")
    keep_multilayer: BoolProperty(name="Keep Multilayer EXR", default=False,
                                  description="With .epix.exr: keep the EXR and sidecar too")
    open_after: BoolProperty(name="Open in Capriccio", default=False,
                             description="Start capriccio-app on the result")

    def check(self, context):
        # The file name follows the chosen kind: NAME.exr or NAME.epix.exr.
        stem = self.filepath
        for ext in (".epix.exr", ".exr"):
            if stem.lower().endswith(ext):
                stem = stem[: -len(ext)]
                break
        wanted = stem + (".epix.exr" if self.output_kind == "EPIX" else ".exr")
        changed = wanted != self.filepath
        self.filepath = wanted
        return changed

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        camera = context.scene.camera
        box = layout.box()
        if camera is None:
            box.label(text="No active camera", icon="ERROR")
        else:
            kind = {"PERSP": "perspective", "ORTHO": "orthographic"}.get(camera.data.type,
                                                                        camera.data.type.lower())
            box.label(text=f"{camera.name} ({kind})", icon="CAMERA_DATA")
        layout.prop(self, "output_kind")
        layout.prop(self, "engine")
        layout.prop(self, "samples")
        layout.prop(self, "use_scene_size")
        col = layout.column(align=True)
        col.enabled = not self.use_scene_size
        col.prop(self, "width")
        col.prop(self, "height")
        layout.prop(self, "assign_pass_indices")
        row = layout.row()
        row.enabled = self.output_kind == "EPIX"
        row.prop(self, "keep_multilayer")
        layout.prop(self, "open_after")

    def execute(self, context):
        prefs = preferences(context)
        settings = export.ExportSettings(
            output=self.filepath,
            width=0 if self.use_scene_size else self.width,
            height=0 if self.use_scene_size else self.height,
            engine=self.engine, samples=self.samples,
            assign_pass_indices=self.assign_pass_indices,
            keep_multilayer=self.keep_multilayer,
            capriccio=prefs.capriccio_path if prefs else "",
            open_after=self.open_after)
        if self.output_kind == "EPIX" and not export.is_epix_path(settings.output):
            settings.output = export.multilayer_path(settings.output)[: -len(".exr")] + ".epix.exr"
        try:
            result = export.export_frame(context.scene, context.view_layer, context.scene.camera,
                                         settings)
        except export.ExportError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        for w in result.warnings:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, "Wrote " + ", ".join(os.path.basename(f) for f in result.files))
        return {"FINISHED"}


def menu_export(self, context):
    self.layout.operator(EXPORT_SCENE_OT_capriccio_epix.bl_idname, text="Capriccio EPix (.exr)")


CLASSES = (CapriccioPreferences, EXPORT_SCENE_OT_capriccio_epix)


def register():
    for c in CLASSES:
        bpy.utils.register_class(c)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    for c in reversed(CLASSES):
        bpy.utils.unregister_class(c)
