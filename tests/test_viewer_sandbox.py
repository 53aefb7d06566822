"""Mesh sandbox: a URDF cannot copy files from outside the robot's folders into
animation.html (absolute, file://, package://../.., symlinked meshes; Collada textures
that are not images or lie outside); refused meshes are warned about by name and drawn
as placeholder boxes."""

from __future__ import annotations

import base64
import json
import struct
import warnings

import pytest

from mmplan.viewer.geometry import PLACEHOLDER_SIZE, MeshRefused, load_visuals
from mmplan.viewer.objects import visual_object

SECRET = "mmplan-secret-4b1d"


def binary_stl(header: bytes) -> bytes:
    """A binary STL of one triangle with an 80-byte ``header``."""
    triangle = struct.pack("<12fH", *([0.0] * 3 + [0, 0, 0, 1, 0, 0, 0, 1, 0]), 0)
    return header.ljust(80, b"\0")[:80] + struct.pack("<I", 1) + triangle


PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg=="
)


def collada(texture: str) -> str:
    return (
        '<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" '
        'version="1.4.1"><library_images><image id="t"><init_from>'
        f"{texture}</init_from></image></library_images></COLLADA>"
    )


@pytest.fixture
def robot(tmp_path):
    """A robot folder with one legitimate mesh and texture, and secrets outside it."""
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.stl").write_bytes(binary_stl(SECRET.encode()))
    (outside / "secret.txt").write_text(SECRET)
    (outside / "secret.png").write_bytes(PNG + SECRET.encode())
    folder = tmp_path / "robot"
    (folder / "meshes").mkdir(parents=True)
    (folder / "pkg").mkdir()
    (folder / "meshes" / "ok.stl").write_bytes(binary_stl(b"fine"))
    (folder / "meshes" / "ok.png").write_bytes(PNG)
    (folder / "meshes" / "fake.png").write_text(SECRET)  # named like an image, is not one
    (folder / "meshes" / "link.stl").symlink_to(outside / "secret.stl")
    return folder, outside


def urdf(folder, filenames) -> str:
    links = "".join(
        f'<link name="l{i}"><visual><geometry><mesh filename="{name}"/></geometry></visual></link>'
        for i, name in enumerate(filenames)
    )
    joints = "".join(
        f'<joint name="j{i}" type="fixed"><parent link="l0"/><child link="l{i}"/></joint>'
        for i in range(1, len(filenames))
    )
    path = folder / "robot.urdf"
    path.write_text(f'<robot name="r">{links}{joints}</robot>')
    return path


def lowered(shapes) -> str:
    return json.dumps([visual_object(s).lower() for s in shapes], default=str)


@pytest.mark.parametrize(
    "filename",
    [
        "{outside}/secret.stl",
        "file://{outside}/secret.stl",
        "package://pkg/../../outside/secret.stl",
        "../outside/secret.stl",
        "meshes/link.stl",
    ],
)
def test_meshes_outside_the_robot_are_refused(robot, filename):
    """Absolute, file://, package://..-escapes, ../ and a symlink to a file outside: not
    read; a MeshRefused warning names the mesh; a placeholder box is drawn instead."""
    folder, outside = robot
    name = filename.format(outside=outside)
    path = urdf(folder, ["meshes/ok.stl", name])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        shapes = load_visuals(path)
    refused = [w for w in caught if w.category is MeshRefused]
    assert len(refused) == 1 and name in str(refused[0].message)
    assert [s.kind for s in shapes] == ["mesh", "box"]
    assert shapes[1].size == (PLACEHOLDER_SIZE,) * 3
    text = lowered(shapes)
    assert SECRET not in text
    assert base64.b64encode(binary_stl(SECRET.encode())[:60]).decode()[:40] not in text


@pytest.mark.parametrize(
    "texture",
    [
        "{outside}/secret.txt",
        "/etc/passwd",
        "fake.png",
        "{outside}/secret.png",
        "file://{outside}/secret.png",
    ],
)
def test_collada_textures_only_images_inside(robot, texture):
    """A Collada <init_from> naming /etc/passwd, a file outside, or a non-image named
    .png: not embedded, a warning names the mesh; an image beside it is embedded."""
    folder, outside = robot
    name = texture.format(outside=outside)
    (folder / "meshes" / "bad.dae").write_text(collada(name))
    (folder / "meshes" / "good.dae").write_text(collada("ok.png"))
    path = urdf(folder, ["meshes/bad.dae", "meshes/good.dae"])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        shapes = load_visuals(path)
        objects = [visual_object(s).lower()["object"] for s in shapes]
    bad, good = objects
    assert bad["resources"] == {} and list(good["resources"]) == ["ok.png"]
    assert good["resources"]["ok.png"].startswith("data:image/png;base64,")
    messages = [str(w.message) for w in caught if w.category is MeshRefused]
    assert len(messages) == 1 and "bad.dae" in messages[0] and name in messages[0]
    text = json.dumps(objects)
    assert SECRET not in text and "root:x:0:0" not in text


def test_package_of_the_robot_resolves(robot):
    """package:// inside the robot's own package folder still resolves (no warning)."""
    folder, _ = robot
    (folder / "pkg" / "m.stl").write_bytes(binary_stl(b"pkg"))
    path = urdf(folder, ["package://pkg/m.stl", "meshes/ok.stl"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshRefused)
        shapes = load_visuals(path)
    assert [s.kind for s in shapes] == ["mesh", "mesh"]
