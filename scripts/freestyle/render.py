"""Blender Freestyle's lines of a glTF scene, as the peer for `strokes(...)`.

    python3 scripts/freestyle/render.py SCENE.gltf OUT.png --eye X Y Z --at X Y Z --fov DEG \
        --size W H [--width PX]

Needs the Blender Python module (`pip install "bpy<5"`, Python 3.11). The eye, target and
vertical field of view are in glTF's frame (+Y up), as shadetree's recipe [camera] takes them.
Every surface is white and the world white, so the picture is Freestyle's lines alone:
silhouette, crease (134.43 degrees), border and material boundary, `--width` pixels wide.
"""
import argparse
import math

import bpy
from mathutils import Vector


def gltf_to_blender(v):
    # The glTF importer turns +Y up into Blender's +Z up: (x, y, z) -> (x, -z, y).
    return Vector((v[0], -v[2], v[1]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--eye", type=float, nargs=3, required=True)
    ap.add_argument("--at", type=float, nargs=3, required=True)
    ap.add_argument("--fov", type=float, required=True)
    ap.add_argument("--size", type=int, nargs=2, default=[480, 360])
    ap.add_argument("--width", type=float, default=1.5)
    a = ap.parse_args()

    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=a.scene)
    scene = bpy.context.scene

    white = bpy.data.materials.new("white")
    white.use_nodes = True
    nodes = white.node_tree.nodes
    nodes.clear()
    emit = nodes.new("ShaderNodeEmission")
    emit.inputs["Color"].default_value = (1, 1, 1, 1)
    out = nodes.new("ShaderNodeOutputMaterial")
    white.node_tree.links.new(emit.outputs[0], out.inputs[0])
    for ob in scene.objects:
        if ob.type == "MESH":
            # Keep the slots (material boundaries are between them), paint them all white.
            if not ob.material_slots:
                ob.data.materials.append(white)
            for slot in ob.material_slots:
                if slot.material is not None:
                    slot.material.use_nodes = True
                    t = slot.material.node_tree
                    t.nodes.clear()
                    e = t.nodes.new("ShaderNodeEmission")
                    e.inputs["Color"].default_value = (1, 1, 1, 1)
                    o = t.nodes.new("ShaderNodeOutputMaterial")
                    t.links.new(e.outputs[0], o.inputs[0])

    world = bpy.data.worlds.new("white")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
    scene.world = world

    cam_data = bpy.data.cameras.new("cam")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(a.fov)
    cam_data.clip_start = 0.01
    cam = bpy.data.objects.new("cam", cam_data)
    scene.collection.objects.link(cam)
    eye, at = gltf_to_blender(a.eye), gltf_to_blender(a.at)
    cam.location = eye
    cam.rotation_euler = (at - eye).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam

    r = scene.render
    r.engine = "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in [
        e.identifier for e in bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items
    ] else "BLENDER_EEVEE"
    r.resolution_x, r.resolution_y = a.size
    r.resolution_percentage = 100
    r.use_freestyle = True
    r.line_thickness_mode = "ABSOLUTE"
    r.line_thickness = a.width
    scene.view_settings.view_transform = "Standard"
    fs = bpy.context.view_layer.freestyle_settings
    fs.crease_angle = math.radians(134.43)
    ls = fs.linesets[0] if fs.linesets else fs.linesets.new("lines")
    ls.select_by_visibility = True
    ls.visibility = "VISIBLE"
    ls.select_by_edge_types = True
    ls.select_silhouette = True
    ls.select_border = True
    ls.select_crease = True
    ls.select_material_boundary = True
    if ls.linestyle is None:
        ls.linestyle = bpy.data.linestyles.new("ink")
    ls.linestyle.color = (0, 0, 0)
    ls.linestyle.thickness = a.width
    r.filepath = a.out
    bpy.ops.render.render(write_still=True)


main()
