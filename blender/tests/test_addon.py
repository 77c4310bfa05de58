"""The add-on in headless Blender: F12 through the engine equals shadetree's own render of
the same scene exported to glTF, a material's graph gives its look, a wrong graph path is a
Blender error report, and the packaged zip installs."""

import math
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import shadetree

from conftest import BLENDER, REPO, bpy

W, H, SPP = 64, 48, 4


def look_at(obj, target):
    from mathutils import Vector

    d = Vector(target) - obj.location
    obj.rotation_euler = d.to_track_quat("-Z", "Y").to_euler()


def material(name, rgb):
    m = bpy.data.materials.new(name)
    m.diffuse_color = (*rgb, 1.0)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*rgb, 1.0)
    return m


@pytest.fixture
def scene(addon):
    return build_scene()


def build_scene(width=W, height=H, spp=SPP):
    """A cube, a sphere, a camera and a sun, rendered by shadetree at a small size."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(-0.8, 0.0, 0.5))
    cube = bpy.context.active_object
    cube.name = "Cube"
    cube.data.materials.append(material("Clay", (0.8, 0.4, 0.2)))
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, location=(0.8, 0.0, 0.5))
    sphere = bpy.context.active_object
    sphere.name = "Sphere"
    bpy.ops.object.shade_smooth()
    sphere.data.materials.append(material("Glaze", (0.2, 0.4, 0.8)))
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    sc.collection.objects.link(cam)
    cam.location = (0.0, -5.5, 2.2)
    look_at(cam, (0.0, 0.0, 0.4))
    sc.camera = cam
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy = 3.0
    sc.collection.objects.link(sun)
    sun.rotation_euler = (math.radians(40), math.radians(20), math.radians(30))
    sc.render.engine = "SHADETREE"
    sc.render.resolution_x, sc.render.resolution_y = width, height
    sc.render.resolution_percentage = 100
    sc.render.film_transparent = True
    sc.shadetree.spp = spp
    return sc


def f12(sc, path: Path):
    """Renders through the engine as F12 does and reads the saved render result back."""
    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.image_settings.color_depth = "32"
    sc.render.image_settings.color_mode = "RGBA"
    sc.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(str(path))
    px = np.array(img.pixels[:], dtype=np.float32).reshape(img.size[1], img.size[0], 4)
    bpy.data.images.remove(img)
    return px[::-1]


def shadetree_of(tmp_path, graph=None):
    """shadetree's own render of the scene, exported to glTF by hand."""
    from shadetree_blender import export

    glb = tmp_path / "by-hand.glb"
    export.gltf(str(glb))
    return shadetree.render(glb, graph=graph, camera="Camera", width=W, height=H, spp=SPP,
                            allow_paths=[REPO / "graphs"])["Ci"]


def test_the_engine_is_registered(addon):
    assert "SHADETREE" in {getattr(e, "bl_idname", None) for e in bpy.types.RenderEngine.__subclasses__()}
    assert hasattr(bpy.types.Material, "shadetree")


def test_f12_equals_shadetrees_render_of_the_gltf(scene, tmp_path):
    got = f12(scene, tmp_path / "f12.exr")
    want = shadetree_of(tmp_path)
    assert got.shape == want.shape == (H, W, 4)
    assert np.abs(got - want).max() <= 1 / 255
    # Both objects are there: alpha covers a good part of the frame, not all of it.
    cover = want[..., 3].mean()
    assert 0.1 < cover < 0.9, cover


def test_a_material_naming_toon_shows_the_toon_look(scene, tmp_path):
    plain = f12(scene, tmp_path / "plain.exr")
    toon = str(REPO / "graphs" / "toon.shade")
    for m in bpy.data.materials:
        m.shadetree.graph = toon
    got = f12(scene, tmp_path / "toon.exr")
    assert np.abs(got - shadetree_of(tmp_path, graph=toon)).max() <= 1 / 255
    assert np.abs(got - plain).max() > 0.1
    # Toon: flat tones, so few distinct colours over the covered pixels (the AA edges aside).
    inside = got[got[..., 3] == 1.0][:, :3]
    assert len(np.unique(np.round(inside, 3), axis=0)) < len(inside) / 4


def test_overrides_reach_the_graph(scene, tmp_path):
    clay = bpy.data.materials["Clay"]
    clay.shadetree.graph = str(REPO / "graphs" / "toon.shade")
    clay.shadetree.set = "base=rgb(0, 1, 0)\nshade=rgb(0, 0.5, 0)"
    got = f12(scene, tmp_path / "green.exr")
    left = got[:, : W // 2][got[:, : W // 2, 3] == 1.0]
    assert (left[:, 1] > left[:, 0]).mean() > 0.5


def test_a_wrong_graph_path_is_a_blender_error_report(scene, tmp_path):
    bpy.data.materials["Clay"].shadetree.graph = str(tmp_path / "no-such.shade")
    with pytest.raises(RuntimeError, match="shadetree: .*no-such.shade"):
        bpy.ops.render.render(write_still=False)
    # Blender is still alive and renders again once the path is fixed.
    bpy.data.materials["Clay"].shadetree.graph = ""
    assert f12(scene, tmp_path / "again.exr").shape == (H, W, 4)


def test_aovs_come_back_as_passes(scene, tmp_path):
    from shadetree_blender import export

    scene.shadetree.aov_depth = True
    scene.shadetree.aov_normal = True
    scene.render.image_settings.file_format = "OPEN_EXR_MULTILAYER"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = str(tmp_path / "passes.exr")
    bpy.ops.render.render(write_still=True)
    got = shadetree.read_exr(tmp_path / "passes.exr", allow_paths=[tmp_path])
    glb = tmp_path / "by-hand.glb"
    export.gltf(str(glb))
    want = shadetree.render(glb, camera="Camera", width=W, height=H, spp=SPP, aovs=["depth", "normal"])
    assert sorted(got) == ["ViewLayer.Combined", "ViewLayer.Depth", "ViewLayer.Normal"]
    np.testing.assert_allclose(got["ViewLayer.Depth"], want["depth"], rtol=0, atol=1e-5)
    np.testing.assert_allclose(got["ViewLayer.Normal"], want["normal"], rtol=0, atol=1e-5)


def test_the_zip_installs_with_the_module_inside(tmp_path):
    wheels = sorted((Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target")) / "wheels").glob("shadetree-*.whl"))
    if not wheels:
        pytest.skip("no shadetree wheel built (maturin build); the zip needs one")
    zip_path = tmp_path / "shadetree-blender.zip"
    subprocess.run([sys.executable, str(BLENDER / "package.py"), "--wheel", str(wheels[-1]),
                    "-o", str(zip_path)], check=True)
    names = zipfile.ZipFile(zip_path).namelist()
    assert "shadetree_blender/__init__.py" in names
    assert any(n.startswith("shadetree_blender/_vendor/shadetree/_native") for n in names)
    script = (
        "import bpy, sys\n"
        f"bpy.ops.preferences.addon_install(filepath={str(zip_path)!r})\n"
        "bpy.ops.preferences.addon_enable(module='shadetree_blender')\n"
        "import shadetree\n"
        "print('engine', 'SHADETREE' in {getattr(e, 'bl_idname', None) for e in bpy.types.RenderEngine.__subclasses__()})\n"
        "print('module', shadetree.__file__)\n"
    )
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "user"), BLENDER_USER_SCRIPTS=str(tmp_path / "user" / "scripts"))
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env)
    assert "engine True" in p.stdout, p.stdout + p.stderr
    assert f"{tmp_path / 'user'}" in p.stdout.split("module ")[1], p.stdout


def test_the_viewports_eye_is_the_cameras_when_they_agree(scene, tmp_path):
    """The viewport renders through a recipe camera made from the view's matrices; seen from
    the scene camera's place with its lens, it draws what F12 draws."""
    from shadetree_blender import export

    cam = scene.camera
    depsgraph = bpy.context.evaluated_depsgraph_get()

    class View:
        view_matrix = cam.matrix_world.inverted()
        window_matrix = cam.calc_matrix_camera(depsgraph, x=W, y=H)

    eye = export.view_camera(View, W / H)
    assert eye["position"] == pytest.approx(export.to_gltf(cam.location), abs=1e-5)
    folder = tmp_path / "view"
    folder.mkdir()
    exported = export.write(scene, str(folder), eye)
    seen = shadetree.render(exported.recipe, width=W, height=H, spp=SPP)["Ci"]
    f12_ci = f12(scene, tmp_path / "f12.exr")
    assert np.abs(seen - f12_ci).mean() < 0.01
