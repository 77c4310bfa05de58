"""What the add-on stores in a .blend: a material's graph and overrides, the scene's samples
and AOVs. The names are other tools' too: ``material.shadetree.graph`` and
``material.shadetree.set``."""

import bpy
from bpy.props import BoolProperty, IntProperty, PointerProperty, StringProperty


class ShadetreeMaterial(bpy.types.PropertyGroup):
    graph: StringProperty(
        name="Graph",
        description="A .shade graph or a preset .toml (empty: the scene's default graph)",
        subtype="FILE_PATH",
    )
    set: StringProperty(
        name="Overrides",
        description="Parameter overrides, NAME=VALUE, one a line (or separated by ';')",
    )


class ShadetreeScene(bpy.types.PropertyGroup):
    graph: StringProperty(
        name="Default graph",
        description="The graph of materials that name none (empty: shadetree's built-in)",
        subtype="FILE_PATH",
    )
    spp: IntProperty(name="Samples", description="Samples per pixel", default=16, min=1, soft_max=256)
    preview_spp: IntProperty(name="Viewport samples", default=1, min=1, soft_max=16)
    preview_scale: IntProperty(
        name="Viewport divisor", description="The viewport renders at 1/N of its size", default=4, min=1, max=16
    )
    aov_depth: BoolProperty(name="Depth", description="shadetree's depth as the Depth pass")
    aov_normal: BoolProperty(name="Normal", description="shadetree's normal as a pass")
    aov_luminance: BoolProperty(name="Luminance", description="shadetree's light luminance as a pass")
    aov_ao: BoolProperty(name="AO", description="shadetree's ambient occlusion as a pass")


def overrides(text: str) -> dict:
    """``NAME=VALUE`` lines (or ``;``-separated) as a dict; blank lines and ``#`` comments
    are skipped. A line without ``=`` is an error naming it."""
    out = {}
    for raw in text.replace(";", "\n").splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        name, eq, value = line.partition("=")
        if not eq or not name.strip():
            raise ValueError(f"override `{line}`: write NAME=VALUE")
        out[name.strip()] = value.strip()
    return out


CLASSES = [ShadetreeMaterial, ShadetreeScene]


def attach():
    bpy.types.Material.shadetree = PointerProperty(type=ShadetreeMaterial)
    bpy.types.Scene.shadetree = PointerProperty(type=ShadetreeScene)


def detach():
    del bpy.types.Material.shadetree
    del bpy.types.Scene.shadetree
