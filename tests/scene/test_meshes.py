"""Mesh conversion to OBJ (trimesh, pycollada for DAE), cached by content hash."""

from __future__ import annotations

from pathlib import Path

import pytest

from mosaic_spec.errors import SceneError
from mosaic_spec.scene.meshes import CACHE_ENV, cache_dir, drake_mesh, model_with_drake_meshes

trimesh = pytest.importorskip("trimesh")


@pytest.fixture(autouse=True)
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    return folder


def _box_file(path: Path, size: float = 0.1) -> Path:
    trimesh.creation.box(extents=[size, size, size]).export(str(path))
    return path


def test_the_cache_folder_follows_the_environment(cache: Path, monkeypatch) -> None:
    assert cache_dir() == cache
    monkeypatch.delenv(CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", "/somewhere")
    assert cache_dir() == Path("/somewhere/mosaic-spec")


def test_an_obj_is_used_as_it_is(tmp_path: Path, cache: Path) -> None:
    obj = _box_file(tmp_path / "box.obj")
    assert drake_mesh(obj) == obj
    assert not cache.exists()


@pytest.mark.parametrize("suffix", [".stl", ".dae", ".ply"])
def test_other_formats_become_one_cached_obj(tmp_path: Path, cache: Path, suffix: str) -> None:
    source = _box_file(tmp_path / f"box{suffix}")
    converted = drake_mesh(source)
    assert converted.suffix == ".obj" and converted.parent == cache / "meshes"
    bounds = trimesh.load(str(converted), force="mesh").bounds
    assert bounds.ravel().tolist() == pytest.approx([-0.05] * 3 + [0.05] * 3)
    stamp = converted.stat().st_mtime_ns
    assert drake_mesh(source) == converted and converted.stat().st_mtime_ns == stamp
    # Another file with the same bytes shares the entry; changed bytes get a new one.
    twin = tmp_path / f"twin{suffix}"
    twin.write_bytes(source.read_bytes())
    assert drake_mesh(twin) == converted
    _box_file(source, size=0.2)
    assert drake_mesh(source) != converted


def test_an_unreadable_mesh_is_a_scene_error_naming_the_formats(tmp_path: Path) -> None:
    bad = tmp_path / "bad.stl"
    bad.write_text("solid nothing\n")
    with pytest.raises(SceneError, match=r"holds no triangles.*\.obj.*\.stl, \.dae") as info:
        drake_mesh(bad)
    assert info.value.code == "unsupported_mesh"
    odd = tmp_path / "model.xyzzy"
    odd.write_text("?")
    with pytest.raises(SceneError, match="cannot be read") as info:
        drake_mesh(odd)
    assert info.value.code == "unsupported_mesh"


URDF = """<?xml version="1.0"?>
<robot name="one_link">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0"
      iyz="0"/></inertial>
    <visual><geometry><mesh filename="{visual}"/></geometry></visual>
    <collision><geometry><mesh filename="{collision}"/></geometry></collision>
  </link>
</robot>
"""


def test_a_urdf_with_stl_meshes_is_rewritten_and_parses(tmp_path: Path) -> None:
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    (tmp_path / "meshes").mkdir()
    _box_file(tmp_path / "meshes" / "link.stl")
    _box_file(tmp_path / "meshes" / "link.obj")
    urdf = tmp_path / "one_link.urdf"
    urdf.write_text(URDF.format(visual="meshes/link.obj",
                                collision="package://mine/meshes/link.stl"))
    calls: list[str] = []

    def resolve(raw: str) -> Path:
        calls.append(raw)
        return tmp_path / raw.removeprefix("package://mine/")

    copy = model_with_drake_meshes(urdf, resolve)
    assert copy != urdf and copy.name == urdf.name
    assert ".stl" not in copy.read_text() and sorted(calls) == [
        "meshes/link.obj", "package://mine/meshes/link.stl"]
    plant = MultibodyPlant(0.0)
    (instance,) = Parser(plant).AddModels(str(copy))
    assert plant.GetModelInstanceName(instance) == "one_link"
    # An all-OBJ model is handed to Drake untouched.
    urdf.write_text(URDF.format(visual="meshes/link.obj", collision="meshes/link.obj"))
    assert model_with_drake_meshes(urdf, resolve) == urdf
