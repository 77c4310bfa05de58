"""shadetree as a Blender render engine.

F12 renders the scene with shadetree: the scene goes across as glTF (Blender's own exporter,
cameras and lights included) into a temporary folder beside a recipe naming each material's
graph (``material.shadetree.graph``, a ``.shade`` file or a preset) and its overrides
(``material.shadetree.set``, ``NAME=VALUE`` lines); the picture comes back as the render
result, the AOVs as passes. The viewport's rendered mode draws the same at low resolution.
"""

bl_info = {
    "name": "shadetree",
    "author": "shadetree",
    "version": (0, 1, 0),
    "blender": (4, 2, 0),
    "location": "Render Properties > Render Engine > shadetree",
    "description": "Art-directed non-photorealistic rendering with shadetree",
    "category": "Render",
}

import os
import sys

_VENDOR = os.path.join(os.path.dirname(__file__), "_vendor")
if os.path.isdir(_VENDOR) and _VENDOR not in sys.path:
    # The packaged add-on carries the shadetree module (the wheel, unpacked).
    sys.path.insert(0, _VENDOR)

import bpy  # noqa: E402

from . import engine, properties  # noqa: E402

_CLASSES = properties.CLASSES + engine.CLASSES


def register():
    for c in _CLASSES:
        bpy.utils.register_class(c)
    properties.attach()
    engine.show_panels()


def unregister():
    engine.hide_panels()
    properties.detach()
    for c in reversed(_CLASSES):
        bpy.utils.unregister_class(c)
