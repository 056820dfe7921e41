"""PC2 point cache export: the cache replays the solver's vertices to float32 precision, beside a
rest OBJ in the same vertex order, and is never left half-written."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.compose import Poser
from puppeteer.takes.load import load_any
from puppeteer.takes.pointcache import HEADER, read_pc2, write_pc2
from tests.takes_support import write_take

FPS = 10.0


@pytest.fixture(scope="module")
def smile_take(tmp_path_factory):
    path = tmp_path_factory.mktemp("pc2") / "smile.take"
    ramp = list(np.linspace(0.0, 1.0, 8)) + [1.0, 0.5]
    return write_take(path, {"zygomatic_major_left": ramp, "zygomatic_major_right": ramp,
                             "jaw_open": list(np.linspace(0.0, 0.6, 10))}, fps=FPS)


def test_the_cache_holds_the_solver_vertices_of_every_frame(tmp_path, smile_take, cli):
    out = tmp_path / "smile.pc2"
    result = cli("export", str(smile_take), "--pc2", str(out), "--fps", str(FPS))
    assert result.returncode == 0, result.stderr
    cache = read_pc2(out)
    rig = default_rig()
    take = load_any(smile_take)
    assert cache.points.shape == (10, rig.mesh.n_vertices, 3)
    assert (cache.start, cache.sampling) == (0.0, 1.0)
    poser = Poser(rig)
    for i in (0, 4, 9):
        state = FaceState(take.space)
        for j, target in enumerate(take.targets):
            state.set(target, float(take.values[i, j]))
        expected = poser.pose(state).vertices.astype(np.float32)
        np.testing.assert_array_equal(cache.points[i], expected)
    moved = np.abs(cache.points[9] - cache.points[0]).max()
    assert moved > 0.3                      # the smile and the jaw moved the skin (cm)


def test_the_rest_obj_has_the_cache_vertex_order(tmp_path, smile_take, cli):
    out = tmp_path / "take.pc2"
    assert cli("export", str(smile_take), "--pc2", str(out)).returncode == 0
    lines = (tmp_path / "take.obj").read_text().splitlines()
    assert not any(line.startswith("g ") for line in lines)      # no groups: importers keep the order
    vertices = np.array([[float(v) for v in line.split()[1:]] for line in lines if line.startswith("v ")])
    faces = [line for line in lines if line.startswith("f ")]
    rig = default_rig()
    np.testing.assert_allclose(vertices, rig.mesh.vertices, atol=1e-6)
    assert len(faces) == rig.mesh.n_triangles
    np.testing.assert_allclose(read_pc2(out).points[0], vertices, atol=1e-5)   # a neutral first frame is rest


def test_a_failing_frame_source_leaves_no_cache(tmp_path):
    out = tmp_path / "cut.pc2"

    def frames():
        yield np.zeros((4, 3))
        raise RuntimeError("solver died")
    with pytest.raises(RuntimeError):
        write_pc2(out, frames(), 4)
    assert list(tmp_path.iterdir()) == []


def test_a_truncated_or_foreign_file_is_one_line(tmp_path):
    good = tmp_path / "good.pc2"
    write_pc2(good, iter([np.ones((3, 3)), np.zeros((3, 3))]), 3)
    data = good.read_bytes()
    assert struct.unpack_from("<i", data, HEADER.size - 4)[0] == 2
    cut = tmp_path / "cut.pc2"
    cut.write_bytes(data[:-4])
    with pytest.raises(UserError, match="header says"):
        read_pc2(cut)
    other = tmp_path / "other.pc2"
    other.write_bytes(b"x" * 64)
    with pytest.raises(UserError, match="not a PC2"):
        read_pc2(other)


def test_a_pc2_name_without_its_suffix_is_one_line(tmp_path, smile_take, cli):
    result = cli("export", str(smile_take), "--pc2", str(tmp_path / "take.mdd"))
    assert result.returncode == 2
    assert "must name a .pc2 file" in result.stderr and len(result.stderr.strip().splitlines()) == 1
