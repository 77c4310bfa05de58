"""The add-on's tests run in Blender-as-a-module (`bpy` from PyPI); where it cannot be
installed they skip, saying so."""

import sys
from pathlib import Path

import pytest

BLENDER = Path(__file__).resolve().parents[1]
REPO = BLENDER.parent

bpy = pytest.importorskip(
    "bpy", reason="bpy (Blender as a Python module, from PyPI) is not installed for this Python"
)

sys.path.insert(0, str(BLENDER))


@pytest.fixture(scope="session")
def addon():
    import shadetree_blender

    shadetree_blender.register()
    yield shadetree_blender
    shadetree_blender.unregister()
