"""The render engine ``SHADETREE``: F12 and the viewport's rendered mode through
``shadetree.render``, progress in the status bar, Esc honoured, errors as Blender reports."""

import tempfile

import bpy
import numpy as np

from . import export

try:
    import shadetree
except ImportError:  # shown when rendering, so the add-on still registers
    shadetree = None

# shadetree's AOVs as Blender passes: scene setting, AOV name, pass name, channels.
PASSES = [
    ("aov_depth", "depth", "Depth", "Z"),
    ("aov_normal", "normal", "Normal", "XYZ"),
    ("aov_luminance", "luminance", "Luminance", "X"),
    ("aov_ao", "ao", "AO", "X"),
]


def wanted(scene):
    return [p for p in PASSES if getattr(scene.shadetree, p[0])]


def size_of(scene):
    pct = scene.render.resolution_percentage / 100.0
    return max(1, int(scene.render.resolution_x * pct)), max(1, int(scene.render.resolution_y * pct))


def set_pass(render_pass, array):
    """Fills a pass from an array of shadetree's (row 0 at the top; Blender's is the bottom)."""
    flat = np.ascontiguousarray(array[::-1], dtype=np.float32).ravel()
    try:
        render_pass.rect.foreach_set(flat)
    except (AttributeError, TypeError):
        channels = 1 if array.ndim == 2 else array.shape[2]
        render_pass.rect = flat.reshape(-1, channels).tolist()


class ShadetreeRenderEngine(bpy.types.RenderEngine):
    bl_idname = "SHADETREE"
    bl_label = "shadetree"
    bl_use_preview = False
    bl_use_postprocess = True

    def render(self, depsgraph):
        scene = depsgraph.scene
        width, height = size_of(scene)
        arrays = self.shade(scene, width, height, scene.shadetree.spp, None)
        if arrays is None:
            return
        passes = wanted(scene)
        for _, _, name, chan in passes:
            self.add_pass(name, len(chan), chan)
        result = self.begin_result(0, 0, width, height)
        layer = result.layers[0]
        set_pass(layer.passes["Combined"], arrays["Ci"])
        for _, aov, name, _ in passes:
            if aov in arrays and name in layer.passes:
                set_pass(layer.passes[name], arrays[aov])
        self.end_result(result)

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", "COLOR")
        for _, _, name, chan in wanted(scene):
            kind = "VALUE" if len(chan) == 1 else "VECTOR"
            self.register_pass(scene, renderlayer, name, len(chan), chan, kind)

    def shade(self, scene, width, height, spp, camera):
        """The scene rendered by shadetree as arrays, or None after reporting why not."""
        if shadetree is None:
            self.report({"ERROR"}, "shadetree: the Python module is not installed (see the add-on's README)")
            return None
        aovs = [aov for _, aov, _, _ in wanted(scene)] if camera is None else []
        with tempfile.TemporaryDirectory(prefix="shadetree-") as folder:
            try:
                self.update_stats("", "shadetree: exporting the scene")
                exported = export.write(scene, folder, camera)
                self.update_stats("", "shadetree: rendering")
                return shadetree.render(
                    exported.recipe,
                    width=width,
                    height=height,
                    spp=spp,
                    aovs=aovs,
                    allow_paths=exported.allowed,
                    progress=self.progress,
                )
            except shadetree.RenderError as e:
                if "cancelled" in str(e):
                    return None
                self.report({"ERROR"}, f"shadetree: {e}")
            except (shadetree.ShadetreeError, ValueError) as e:
                self.report({"ERROR"}, f"shadetree: {e}")
            return None

    def progress(self, done, total):
        if total:
            self.update_progress(done / total)
            self.update_stats("", f"shadetree: {done} of {total} tiles")
        return self.test_break()

    # The viewport's rendered mode: the view's own eye at 1/N of the region's size. Exporting
    # runs an operator, which a draw callback may not, so an edit schedules the render on a
    # timer (the main loop) and the draw callback only draws what the last one made.
    def view_update(self, context, depsgraph):
        self._pixels = None
        region, rv3d = context.region, context.region_data
        scene = depsgraph.scene
        n = scene.shadetree.preview_scale
        w, h = max(1, region.width // n), max(1, region.height // n)
        camera = {} if rv3d.view_perspective == "CAMERA" else export.view_camera(rv3d, w / h)

        def later():
            arrays = self.shade(scene, w, h, scene.shadetree.preview_spp, camera)
            if arrays is not None:
                self._pixels = (w, h, np.ascontiguousarray(arrays["Ci"][::-1], dtype=np.float32).ravel())
                self.tag_redraw()
            return None

        bpy.app.timers.register(later, first_interval=0.0)

    def view_draw(self, context, depsgraph):
        import gpu
        from gpu_extras.presets import draw_texture_2d

        pixels = getattr(self, "_pixels", None)
        if pixels is None:
            return
        w, h, ci = pixels
        texture = gpu.types.GPUTexture((w, h), format="RGBA16F", data=gpu.types.Buffer("FLOAT", ci.size, ci))
        region = context.region
        gpu.state.blend_set("ALPHA_PREMULT")
        self.bind_display_space_shader(depsgraph.scene)
        draw_texture_2d(texture, (0, 0), region.width, region.height)
        self.unbind_display_space_shader()
        gpu.state.blend_set("NONE")


class RENDER_PT_shadetree(bpy.types.Panel):
    bl_label = "shadetree"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"SHADETREE"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        s = context.scene.shadetree
        col = self.layout.column()
        col.prop(s, "graph")
        col.prop(s, "spp")
        col.prop(s, "preview_spp")
        col.prop(s, "preview_scale")
        col.label(text="Passes")
        for prop, *_ in PASSES:
            col.prop(s, prop)


class MATERIAL_PT_shadetree(bpy.types.Panel):
    bl_label = "shadetree"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "material"
    COMPAT_ENGINES = {"SHADETREE"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES and context.material is not None

    def draw(self, context):
        m = context.material.shadetree
        self.layout.prop(m, "graph")
        self.layout.prop(m, "set")


CLASSES = [ShadetreeRenderEngine, RENDER_PT_shadetree, MATERIAL_PT_shadetree]


def _panels():
    """Blender's own panels that fit any engine (dimensions, output, camera, light...)."""
    for name in ("RENDER_PT_format", "RENDER_PT_output", "RENDER_PT_frame_range", "DATA_PT_camera",
                 "DATA_PT_lens", "DATA_PT_context_light", "DATA_PT_light", "MATERIAL_PT_preview",
                 "EEVEE_MATERIAL_PT_context_material", "RENDER_PT_color_management"):
        p = getattr(bpy.types, name, None)
        if p is not None and hasattr(p, "COMPAT_ENGINES"):
            yield p


def show_panels():
    for p in _panels():
        p.COMPAT_ENGINES.add("SHADETREE")


def hide_panels():
    for p in _panels():
        p.COMPAT_ENGINES.discard("SHADETREE")
