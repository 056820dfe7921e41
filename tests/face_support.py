"""Check that a face state moved the solved mesh and the offscreen frame where it should.

Used by the HID, serial and OSC end-to-end tests: the state a device produced through the
mapping layer is solved with the default rig and rendered headless, and the pixels that change
must lie where the moved vertices project.
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.render.offscreen import OffscreenRenderer


def assert_mesh_and_frame_move(state: FaceState, size=(160, 160)) -> int:
    """Solve and render ``state`` against the rest face; return the number of moved vertices."""
    rig = default_rig(0)
    rest = rig.solve(FaceState(state.space))
    posed = rig.solve(state)
    moved = np.linalg.norm(posed - rest, axis=1) > 1e-3
    assert moved.sum() > 20, "the mesh did not move"
    with OffscreenRenderer(rig.mesh, size, samples=0) as renderer:
        before = np.asarray(renderer.render(rest), dtype=np.int16)
        after = np.asarray(renderer.render(posed), dtype=np.int16)
        px = renderer.camera("front").project(rig.mesh.vertices[moved], size)
    changed = np.abs(after - before).sum(axis=2) > 12
    assert changed.sum() > 20, "the frame did not change"
    rows, cols = np.nonzero(changed)
    x_lo, x_hi = px[:, 0].min() - 4, px[:, 0].max() + 4
    y_lo, y_hi = size[1] - px[:, 1].max() - 4, size[1] - px[:, 1].min() + 4
    inside = (cols >= x_lo) & (cols <= x_hi) & (rows >= y_lo) & (rows <= y_hi)
    assert inside.mean() > 0.9, "pixels changed away from the moved vertices"
    return int(moved.sum())
