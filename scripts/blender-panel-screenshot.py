# Takes the picture of the add-on's export dialog for docs/blender.md: Blender with a window (on a
# virtual X server), the test scene, File > Export > Capriccio EPix opened, a screenshot, quit.
#
#   xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --window-geometry 0 0 1100 680 \
#       --python scripts/blender-panel-screenshot.py -- docs/blender/export-dialog.png
#
# (scripts/make-blender-docs.sh runs exactly this.)
import os
import sys
import tempfile

import bpy

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "src", "blender"))
sys.path.insert(0, os.path.join(SOURCE, "tests", "blender"))
import capriccio_epix  # noqa: E402
import make_test_scene  # noqa: E402

OUT = os.path.abspath(sys.argv[sys.argv.index("--") + 1])
FOLDER = tempfile.mkdtemp(prefix="capriccio-dialog-")


def window_and_area():
    window = bpy.context.window_manager.windows[0]
    area = max(window.screen.areas, key=lambda a: a.width * a.height)
    return window, area


def open_dialog():
    window, area = window_and_area()
    with bpy.context.temp_override(window=window, area=area, screen=window.screen):
        bpy.ops.export_scene.capriccio_epix("INVOKE_DEFAULT",
                                            filepath=os.path.join(FOLDER, "courtyard.exr"))
    bpy.app.timers.register(take_picture, first_interval=2.0)


def take_picture():
    window = bpy.context.window_manager.windows[-1]  # the dialog, where it is its own window
    with bpy.context.temp_override(window=window, screen=window.screen):
        bpy.ops.screen.screenshot(filepath=OUT, check_existing=False)
    print(f"wrote {OUT}")
    bpy.app.timers.register(quit_blender, first_interval=0.5)


def quit_blender():
    bpy.ops.wm.quit_blender()


def main():
    make_test_scene.build()
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(FOLDER, "courtyard.blend"))
    capriccio_epix.register()
    prefs = bpy.context.preferences
    prefs.view.filebrowser_display_type = "SCREEN"  # the dialog fills the main window
    prefs.view.ui_scale = 1.0
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    bpy.app.timers.register(open_dialog, first_interval=1.0)


try:
    main()
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
