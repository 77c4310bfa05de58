"""The scene as shadetree reads it: Blender's glTF exporter writes the geometry, cameras and
lights into a temporary folder, and a recipe beside it names each material's graph and
overrides (and, for the viewport, the view's camera)."""

import json
import math
import os

import bpy

from .properties import overrides


def _toml(value) -> str:
    """A TOML value: JSON's strings, numbers and arrays are TOML's too."""
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_toml(v)}" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return json.dumps(value)


def graph_path(text: str) -> str:
    """A graph path as Blender shows it (``//`` is the .blend's folder), made absolute."""
    return os.path.abspath(bpy.path.abspath(text)) if text else ""


class Exported:
    """A scene written for shadetree: the recipe, and the folders its graphs may read."""

    def __init__(self, recipe: str, allowed: list):
        self.recipe = recipe
        self.allowed = allowed


def gltf(path: str):
    """The whole scene as a GLB, cameras and lights included, modifiers applied."""
    bpy.ops.export_scene.gltf(
        filepath=path,
        export_format="GLB",
        export_cameras=True,
        export_lights=True,
        export_apply=True,
        export_yup=True,
        use_selection=False,
        export_animations=False,
    )


def to_gltf(v):
    """A Blender (Z up) vector in glTF's axes (Y up), as the exporter turns them."""
    return [v[0], v[2], -v[1]]


def view_camera(region_data, aspect: float) -> dict:
    """The viewport's eye as a recipe `[camera]` (glTF axes)."""
    m = region_data.view_matrix.inverted()
    eye = m.translation
    forward = -m.col[2].xyz
    up = m.col[1].xyz
    p = region_data.window_matrix
    fov = math.degrees(2.0 * math.atan(1.0 / p[1][1])) if p[1][1] else 40.0
    return {
        "position": to_gltf(eye),
        "look_at": to_gltf(eye + forward),
        "up": to_gltf(up),
        "fov": fov,
    }


def write(scene, folder: str, camera: dict = None) -> Exported:
    """Exports ``scene`` into ``folder``: ``scene.glb`` and ``scene.toml``, the recipe."""
    glb = os.path.join(folder, "scene.glb")
    gltf(glb)
    settings = scene.shadetree
    lines = ['gltf = "scene.glb"']
    if not scene.render.film_transparent:
        lines.append(f"background = {_toml(list(world_colour(scene)))}")
    allowed = []
    default = graph_path(settings.graph)
    if camera:
        lines.append("[camera]")
        lines += [f"{k} = {_toml(v)}" for k, v in camera.items()]
    elif scene.camera is not None:
        lines.append("[camera]")
        lines.append(f"name = {_toml(scene.camera.name)}")
    lines.append("[shading]")
    if default:
        lines.append(f"graph = {_toml(default)}")
        allowed.append(os.path.dirname(default))
    for mat in used_materials(scene):
        own = mat.shadetree
        path = graph_path(own.graph)
        sets = overrides(own.set)
        if not path and not sets:
            continue
        lines.append("[[shading.assign]]")
        lines.append(f"material = {_toml(mat.name)}")
        if path or default:
            lines.append(f"graph = {_toml(path or default)}")
        if sets:
            try:
                lines.append(f"set = {_toml(sets)}")
            except ValueError as e:
                raise ValueError(f"material '{mat.name}': {e}") from None
        if path:
            allowed.append(os.path.dirname(path))
    recipe = os.path.join(folder, "scene.toml")
    with open(recipe, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    if bpy.data.filepath:
        allowed.append(os.path.dirname(bpy.data.filepath))
    return Exported(recipe, sorted(set(allowed)))


def used_materials(scene):
    seen = []
    for obj in scene.objects:
        for slot in getattr(obj, "material_slots", []):
            if slot.material is not None and slot.material not in seen:
                seen.append(slot.material)
    return seen


def world_colour(scene):
    w = scene.world
    if w is None:
        return (0.05, 0.05, 0.05)
    if w.use_nodes and w.node_tree is not None:
        bg = w.node_tree.nodes.get("Background")
        if bg is not None:
            return tuple(bg.inputs["Color"].default_value)[:3]
    return tuple(w.color)
