"""Rig any face mesh from its landmarks: the FaceMesh and MuscleSet of the default rig, carried over.

``rig_face`` runs the steps of the package docstring. What is carried by which map:

- vertices of the new face: its own (placed in the project's frame by orient.py), with the eyes
  and mouth cut open if they were closed (openings.py), regions and tints from the warped
  default head (transfer.py), reordered by region;
- muscle attachments and insertions: the thin-plate spline (warp.py) of the default ones, so a
  muscle keeps its place relative to the landmarks; radii Rs, Rf, elasticity k and wrinkle
  height scaled by the face's size (the similarity's scale);
- eye centres: the spline of the default ones, then moved straight back just far enough that no
  vertex of the new face is nearer than the default head's own margin (its nearest vertex's
  distance from the eye centre): the eyeball (radius from configs/face/eyes.toml) sits behind
  the lids whatever the depth of the new face's sockets;
- jaw pivots: the similarity alone (they lie far behind the face, where a spline through facial
  landmarks says nothing more than the face's size and pose);
- the other named points of the default head (complexion cheeks): the spline, then the nearest
  vertex of the new face; the vocabulary's landmarks are the new face's own points.

Everything else the rig builds from the mesh (lip surface, lids, jaw share, teeth and mouth
interior) is fitted by the stages from those landmarks and regions, as for the default head.
"""

from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from puppeteer.errors import UserError
from puppeteer.face.anymesh import openings as cut
from puppeteer.face.anymesh import topology, transfer
from puppeteer.face.anymesh.landmark_file import LandmarkFile, check_range, vocabulary
from puppeteer.face.anymesh.orient import Placement, place
from puppeteer.face.anymesh.reference import reference_landmarks
from puppeteer.face.anymesh.warp import Similarity, ThinPlate
from puppeteer.face.mesh import FaceMesh, SUBREGIONS
from puppeteer.face.muscles import MuscleSet

#: how far (cm) the eye centres may be moved back to clear the new face's skin
MAX_EYE_SHIFT = 4.0


class RiggedFace(NamedTuple):
    """A rigged face: the mesh (ordered by region), the muscles, and how it was made.

    ``original`` (N,) is each rigged vertex's 0-based index in the source file; ``openings``
    names the openings that were cut; ``placement`` took the file's units and axes to the rig's.
    """

    mesh: FaceMesh
    muscles: MuscleSet
    original: np.ndarray
    openings: tuple[str, ...]
    placement: Placement


def _reference():
    from puppeteer.face.rig import default_rig  # noqa: PLC0415 - the default rig (a head build) only when a mesh is rigged
    rig = default_rig(0)
    return rig.mesh, rig.muscles


def _points(marks: LandmarkFile, vertices: np.ndarray, rank: np.ndarray) -> tuple[dict, dict]:
    """Landmark positions (file units) and their vertex indices in the compacted surface."""
    points, index = {}, {}
    for name, value in marks.indices.items():
        if isinstance(value, int):
            if rank[value] < 0:
                raise UserError(f"{marks.source}: landmark {name} = {value} is a vertex no face uses; "
                                "pick a vertex of the surface")
            index[name] = int(rank[value])
            points[name] = vertices[index[name]]
        else:
            points[name] = np.array(value, dtype=np.float64)
    tree = cKDTree(vertices)
    for name in points:
        if name not in index:
            index[name] = int(tree.query(points[name])[1])
    return points, index


def eye_centre(start: np.ndarray, vertices: np.ndarray, clearance: float) -> np.ndarray:
    """``start`` moved back along -z until no vertex in front of it is nearer than ``clearance``."""
    d = vertices - start
    lateral = d[:, 0] ** 2 + d[:, 1] ** 2
    near = lateral < clearance ** 2
    half = np.sqrt(clearance ** 2 - lateral[near])          # half the chord through the sphere
    dz = d[near, 2]
    front = dz > -half                       # skin behind the eyeball (the skull side) is no matter
    if not front.any():
        return start.copy()
    # a vertex in front of the centre clears the sphere once it is ``half`` in front of it
    shift = float(max((half[front] - dz[front]).max(), 0.0))
    if shift > MAX_EYE_SHIFT:
        raise UserError(f"cannot place the eyeballs: the face is too flat around the eyes "
                        f"(they would have to sit {shift:.1f} cm behind their place)")
    return start - np.array([0.0, 0.0, shift])


def _muscles(muscles: MuscleSet, spline: ThinPlate, scale: float, source: str) -> MuscleSet:
    return replace(muscles, v1=spline(muscles.v1), v2=spline(muscles.v2), rs=muscles.rs * scale,
                   rf=muscles.rf * scale, k=muscles.k * scale, wrinkle_height=muscles.wrinkle_height * scale,
                   source=source)


def _landmarks(ref: FaceMesh, own: dict[str, np.ndarray], spline: ThinPlate, sim: Similarity,
               vertices: np.ndarray, keep: np.ndarray) -> dict[str, np.ndarray]:
    tree = cKDTree(vertices[keep])
    out = {}
    for name, p in ref.landmarks.items():
        if name in own and not name.startswith("cheek_"):
            out[name] = np.array(own[name], dtype=np.float64)
        elif name.startswith("jaw_pivot"):
            out[name] = sim(p)
        elif name.startswith("eye_") and name.endswith("_center"):
            clearance = float(np.linalg.norm(ref.vertices - p, axis=1).min())
            out[name] = eye_centre(spline(p), vertices[keep], clearance)
        else:
            out[name] = vertices[keep][tree.query(spline(p))[1]].copy()
    return out


def _drop_unused(v: np.ndarray, tris: np.ndarray, found: list[cut.Opening]):
    """Vertices left inside a cut opening (no triangle uses them) dropped, indices renumbered."""
    kept = np.zeros(len(v), dtype=bool)
    kept[tris.reshape(-1)] = True
    new = np.cumsum(kept) - 1
    found = [o._replace(upper=new[o.upper], lower=new[o.lower]) for o in found]
    return v[kept], new[tris], found, np.flatnonzero(kept)


def rig_face(vertices: np.ndarray, triangles: np.ndarray, marks: LandmarkFile,
             source: str = "<mesh>") -> RiggedFace:
    """The rigged face of a mesh (file units and numbering) and its landmark file."""
    ref, ref_muscles = _reference()
    check_range(marks, len(vertices))
    surf = topology.surface(vertices, triangles, source)
    rank = np.full(len(vertices), -1, dtype=np.int64)
    rank[surf.original] = np.arange(len(surf.original))
    raw_points, index = _points(marks, surf.vertices, rank)
    reference = reference_landmarks(ref)
    placement = place(raw_points, marks, reference)
    v = placement(surf.vertices)
    points = {n: placement(p) for n, p in raw_points.items()}
    tris = topology.outward(v, surf.triangles)
    tris, found = cut.open_up(v, tris, index, source)
    v, tris, found, kept = _drop_unused(v, tris, found)
    original = surf.original[kept]
    names = list(vocabulary())
    src = np.array([reference[n] for n in names])
    dst = np.array([points[n] for n in names])
    spline, sim = ThinPlate.fit(src, dst), Similarity.fit(src, dst)
    region, sub, tint = transfer.regions_of(ref, spline(ref.vertices), v, tris, found)
    landmarks = _landmarks(ref, points, spline, sim, v, np.ones(len(v), dtype=bool))
    order, new = transfer.region_order(region)
    mesh = FaceMesh(vertices=v[order], triangles=new[tris].astype(np.int32), region=region[order].astype(np.int8),
                    subregions={k: sub[k][order] for k in SUBREGIONS}, tint=tint[order], landmarks=landmarks, lod=0)
    return RiggedFace(mesh, _muscles(ref_muscles, spline, sim.scale, f"{source} (fitted)"),
                      original[order], tuple(o.name for o in found if o.cut), placement)
