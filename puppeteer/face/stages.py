"""The deformation stages of the default rig besides the vector muscles, in solve order.

Each entry builds one ``puppeteer.face.solver.Stage`` for a mesh (lip surface and Orbicularis
Oris, jaw, eyelids and Orbicularis Oculi, ...). Keeping the list here, apart from FaceRig, lets
each stage live in its own module and lets a rig for an imported mesh choose its own stages.
"""

from __future__ import annotations

from collections.abc import Callable

from puppeteer.face.mesh import FaceMesh
from puppeteer.face.mouth import mouth_stage
from puppeteer.face.solver import Stage

#: factories, each ``(mesh) -> Stage | None`` (None: the mesh lacks what the stage needs, e.g.
#: an imported mask without lip landmarks); appended to by the registration below
FACTORIES: list[Callable[[FaceMesh], Stage | None]] = []


def default_stages(mesh: FaceMesh) -> list[Stage]:
    """The stages of the default rig for ``mesh``, in the order they are combined."""
    return [stage for stage in (factory(mesh) for factory in FACTORIES) if stage is not None]


def _register() -> None:
    from puppeteer.face.eyelids.stage import eyelid_stage  # noqa: PLC0415 - the eyelid stage registers itself when the stages are first asked for
    FACTORIES.append(mouth_stage)
    FACTORIES.append(eyelid_stage)


_register()
