"""glTF export: the face with ARKit (or per-control) morph targets, eyes and teeth as nodes, and a
take's animation; every file passes the Khronos validator and loads back in trimesh."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pygltflib
import pytest

from puppeteer.face.arkit import ARKIT_SHAPES, arkit_table
from puppeteer.face.controls import FaceState, default_space
from puppeteer.face.rig import default_rig
from puppeteer.takes.gltf import GltfScene, blend_error, quaternion, write_glb
from tests.takes_support import run_cli, write_take

ROOT = Path(__file__).resolve().parents[1]
VALIDATOR = ROOT / "tests" / "node"


def validate(*paths: Path) -> list[dict]:
    """The Khronos glTF validator's report of each file (npm package gltf-validator, run by node)."""
    if shutil.which("node") is None or not (VALIDATOR / "node_modules" / "gltf-validator").is_dir():
        pytest.skip("the glTF validator is not installed: run `npm install --prefix tests/node` "
                    "(scripts/install.sh does it when npm is there)")
    done = subprocess.run(["node", str(VALIDATOR / "validate_gltf.mjs"), *map(str, paths)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


@pytest.fixture(scope="module")
def scene():
    return GltfScene(default_rig(), default_space())


@pytest.fixture(scope="module")
def face_glb(tmp_path_factory):
    path = tmp_path_factory.mktemp("gltf") / "face.glb"
    result = run_cli("export", "--gltf", str(path))
    assert result.returncode == 0, result.stderr
    return path


def test_the_face_file_is_valid_and_holds_the_52_arkit_targets(face_glb):
    report, = validate(face_glb)
    assert report["errors"] == 0, report["messages"]
    doc = pygltflib.GLTF2().load_binary(str(face_glb))
    face = next(m for m in doc.meshes if m.name == "face")
    assert face.extras["targetNames"] == list(ARKIT_SHAPES)
    assert all(len(p.targets) == 52 for p in face.primitives)
    assert {n.name for n in doc.nodes} >= {"face", "eye_right", "eye_left", "teeth_upper", "jaw"}
    import trimesh
    loaded = trimesh.load(face_glb)
    rig = default_rig()
    assert len(loaded.geometry["face"].vertices) == rig.mesh.n_vertices
    assert len(loaded.geometry["face"].faces) == rig.mesh.n_triangles
    np.testing.assert_allclose(loaded.geometry["face"].vertices, rig.mesh.vertices * 0.01, atol=1e-6)


def test_targets_move_the_skin_where_the_shape_says(scene):
    mesh = scene.rig.mesh
    n = mesh.n_vertices
    delta = dict(zip((t.name for t in scene.targets), (d[:n] for d in scene.deltas)))
    chin = int(np.argmin(np.linalg.norm(mesh.vertices - mesh.landmarks["chin"], axis=1)))
    assert delta["jawOpen"][chin, 1] < -0.5                       # the chin drops (cm)
    # a blink closes the subject's left lid (+x side) and leaves the right one
    left = mesh.region == 9
    right = mesh.region == 4
    assert delta["eyeBlinkLeft"][left, 1].min() < -0.3
    assert np.abs(delta["eyeBlinkLeft"][right]).max() < 0.05
    corner = mesh.landmarks["mouth_corner_left"]
    near = np.linalg.norm(mesh.vertices - corner, axis=1) < 0.5
    assert delta["mouthSmileLeft"][near, 0].mean() > 0.1          # the left corner goes out (+x)
    assert delta["mouthSmileLeft"][near, 1].mean() > 0.1          # and up


def test_blend_shapes_stay_close_to_the_solved_face(scene):
    space = default_space()
    for name in ("happiness", "surprise", "anger"):
        state = FaceState(space)
        state.set(f"expression:{name}", 1.0)
        worst, mean = blend_error(scene, state)
        assert worst < 1.0 and mean < 0.08, (name, worst, mean)     # docs/takes.md has the table
        assert worst > 0.0                                          # not the solver itself


@pytest.fixture(scope="module")
def take_glb(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gltf_take")
    take = write_take(folder / "t.take", {"zygomatic_major_left": [0.0, 0.5, 1.0, 1.0], "jaw_open": [0.0, 0.2, 0.4, 0.6],
                                          "gaze_x": [0.0, 0.5, 1.0, 0.0]}, fps=10.0)
    path = folder / "take.glb"
    result = run_cli("export", str(take), "--gltf", str(path), "--fps", "10")
    assert result.returncode == 0, result.stderr
    return take, path


def test_a_take_animates_weights_eyes_and_jaw_at_its_rate(take_glb):
    take_path, path = take_glb
    report, = validate(path)
    assert report["errors"] == 0, report["messages"]
    doc = pygltflib.GLTF2().load_binary(str(path))
    blob = doc.binary_blob()

    def read(index):
        accessor = doc.accessors[index]
        view = doc.bufferViews[accessor.bufferView]
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[accessor.type]
        return np.frombuffer(blob, np.float32, accessor.count * width, view.byteOffset).reshape(accessor.count, -1)
    animation, = doc.animations
    by_target = {(doc.nodes[c.target.node].name, c.target.path): animation.samplers[c.sampler] for c in animation.channels}
    times = read(by_target[("face", "weights")].input)[:, 0]
    np.testing.assert_allclose(times, [0.0, 0.1, 0.2, 0.3], atol=1e-6)
    weights = read(by_target[("face", "weights")].output).reshape(4, 52)
    from puppeteer.takes.load import load_any
    take = load_any(take_path)
    table = arkit_table(take.space, default_rig())
    for i in range(4):
        state = FaceState(take.space)
        for j, target in enumerate(take.targets):
            state.set(target, float(take.values[i, j]))
        np.testing.assert_allclose(weights[i], table.weights(state), atol=1e-6)
    assert weights[3, ARKIT_SHAPES.index("jawOpen")] > weights[1, ARKIT_SHAPES.index("jawOpen")] > 0
    eye = read(by_target[("eye_left", "rotation")].output)
    assert np.allclose(eye[0], [0, 0, 0, 1], atol=1e-6) and not np.allclose(eye[2], [0, 0, 0, 1], atol=1e-3)
    jaw = read(by_target[("jaw", "rotation")].output)
    assert abs(jaw[3, 0]) > abs(jaw[1, 0]) > 0                     # the jaw turns about x, more as it opens


def test_control_targets_and_a_rigged_face_are_valid(tmp_path):
    from tests.anymesh_support import MP_OBJ, mediapipe_face
    if not MP_OBJ.exists():
        pytest.skip(f"the MediaPipe canonical face is not at {MP_OBJ}")
    rig = default_rig()
    controls = GltfScene(rig, default_space(), "controls")
    assert [t.name for t in controls.targets if t.name.startswith("jaw_open")] == ["jaw_open"]
    write_glb(controls.document(), tmp_path / "controls.glb")
    _, rigged = mediapipe_face()
    write_glb(GltfScene(rigged, default_space()).document(), tmp_path / "rigged.glb")
    for report in validate(tmp_path / "controls.glb", tmp_path / "rigged.glb"):
        assert report["errors"] == 0, report["messages"]


def test_quaternions_of_rotations():
    assert quaternion(np.eye(3)) == [0.0, 0.0, 0.0, 1.0]
    c, s = np.cos(0.4), np.sin(0.4)
    q = quaternion(np.array([[1, 0, 0], [0, c, -s], [0, s, c]]))
    np.testing.assert_allclose(q, [np.sin(0.2), 0, 0, np.cos(0.2)], atol=1e-12)


def test_gltf_mistakes_are_one_line(tmp_path, cli):
    for args, words in ((["--gltf", str(tmp_path / "face.gltf")], "must name a .glb file"),
                        (["--gltf", str(tmp_path / "face.glb"), "--targets", "visemes"], "--targets set")):
        result = cli("export", *args)
        assert result.returncode == 2 and words in result.stderr, result.stderr
        assert len(result.stderr.strip().splitlines()) == 1
    assert not any(tmp_path.iterdir())
