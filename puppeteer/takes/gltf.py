"""The face as glTF 2.0 (``.glb``): the rest mesh with morph targets, eyes and teeth as nodes, and a
take as an animation of the morph weights, the eyes' rotations and the jaw.

glTF is what engines and editors read (Blender, three.js, Godot, Unity and Unreal through their
importers). The file is written with pygltflib (a maintained pure-Python glTF reader/writer):
this module only lays out the arrays.

What is in it:
- node ``face``: one mesh, two primitives: the skin (positions, normals, vertex colours for the
  skin, lips, brows and the redder cheeks, as the renderer's albedo) and the mouth's cavity
  (which follows the lips). Its morph targets are the 52 ARKit shapes (``targets="arkit"``:
  each target is the solved face at that shape's full weight, ``ArkitTable.levels_of_weights``,
  minus rest) or one per face control (``targets="controls"``: the control at its high end,
  and at its low end for a signed control, minus rest). ``mesh.extras.targetNames`` names
  them, as Blender's importer and three.js read them.
- nodes ``eye_right`` / ``eye_left``: eyeballs at the eye centres (sclera, iris, pupil as
  vertex colours), turned by the gaze; ``teeth_upper`` (teeth and gums, fixed) and ``jaw``
  (lower teeth, gums and tongue) turned by the jaw's rigid transform.
- with a take, one animation at the take's frame rate: ``weights`` of ``face`` per frame (the
  ARKit weights of each frame's face state, or its control levels), the eyes' rotations, the
  jaw's rotation and translation.

Units are metres (glTF's): the rig's centimetres times 0.01, +y up, the face looking along +z,
as glTF's front. Linear morph targets cannot reproduce parallel muscle combination exactly;
``blend_error`` measures by how much (docs/takes.md has the table).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pygltflib as g

from puppeteer.errors import UserError, unknown_name
from puppeteer.face.arkit import ARKIT_SHAPES, arkit_table
from puppeteer.face.controls import FaceState
from puppeteer.face.expressions import expression_layer
from puppeteer.face.eyes import EyeModel
from puppeteer.face.mouth_interior import MouthInterior
from puppeteer.face.teeth import vertex_normals
from puppeteer.pipeline.compose import DRAWN_CONTROLS, Poser
from puppeteer.render.complexion import flush_weights
from puppeteer.render.eye_renderer import uv_sphere
from puppeteer.render.mouth_renderer import has_mouth
from puppeteer.render.scene import has_eyes
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.render import frame_count

M = 0.01                       # metres per centimetre
TARGET_SETS = ("arkit", "controls")
SKIN = (0.80, 0.62, 0.54)      # sRGB albedos, as render/face_renderer.py draws them
FLUSH = (0.78, 0.50, 0.46)
LIP = (0.72, 0.42, 0.42)
BROW = (0.30, 0.22, 0.17)
MUCOSA = (0.42, 0.16, 0.16)
ENAMEL = (0.93, 0.91, 0.85)
GUM = (0.80, 0.45, 0.45)
TONGUE = (0.78, 0.40, 0.40)
SCLERA = (0.86, 0.84, 0.83)

FLOAT, UINT = 5126, 5125        # glTF componentType
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963


def linear(srgb) -> np.ndarray:
    """sRGB 0..1 -> linear (glTF's vertex colours and base colours are linear)."""
    c = np.asarray(srgb, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def quaternion(rotation: np.ndarray) -> list[float]:
    """(3, 3) rotation matrix -> glTF quaternion (x, y, z, w)."""
    r = np.asarray(rotation, dtype=np.float64)
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2.0, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2.0, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2.0, r[1, 0] - r[0, 1])
    q = np.array([x, y, z, w])
    return (q / np.linalg.norm(q)).tolist()


@dataclass
class Target:
    """One morph target: its name and the face state that shows it at weight 1."""

    name: str
    state: FaceState


def arkit_targets(rig, space) -> list[Target]:
    """The 52 ARKit shapes, each as the face state of that shape alone at full weight."""
    table = arkit_table(space, rig)
    targets = []
    for k, name in enumerate(ARKIT_SHAPES):
        weights = np.zeros(len(ARKIT_SHAPES))
        weights[k] = 1.0
        state = FaceState(table.space)
        state.levels[:] = table.levels_of_weights(weights)
        targets.append(Target(name, state))
    return targets


def control_targets(rig, space) -> list[Target]:
    """One target per face control the rig moves (the high end; ``name-`` for a signed
    control's low end); gaze and head pose are not skin shapes (the eyes and the view turn)."""
    targets = []
    for control in space.controls:
        if control.name in DRAWN_CONTROLS or control.name not in rig.controls:
            continue
        for end, suffix in ((control.high, ""), (control.low, "-")):
            if end == control.rest or (suffix and end >= 0):
                continue
            state = FaceState(space)
            state.set(control.name, end)
            targets.append(Target(control.name + suffix, state))
    return targets


def control_weights(targets: list[Target], state: FaceState) -> np.ndarray:
    """Weights of ``control_targets`` showing ``state``: each control's level (after the
    expression layer) over its end."""
    out = np.zeros(len(targets))
    space = state.space
    levels = state.levels
    if state.expressions or state.action_units:
        levels = expression_layer(space).resolve(state)
    for k, target in enumerate(targets):
        name, signed = target.name.rstrip("-"), target.name.endswith("-")
        control = space.controls[space.index[name]]
        level = float(levels[space.index[name]])
        end = control.low if signed else control.high
        out[k] = float(np.clip((level - control.rest) / (end - control.rest), 0.0, 1.0))
    return out


@dataclass
class Layout:
    """The binary chunk and the accessors, buffer views, meshes, nodes of a document being built."""

    blob: bytearray = field(default_factory=bytearray)
    views: list = field(default_factory=list)
    accessors: list = field(default_factory=list)

    def accessor(self, array: np.ndarray, kind: str, target: int | None = None, bounds: bool = False) -> int:
        data = np.ascontiguousarray(array, dtype=np.uint32 if kind == "SCALAR_UINT" else np.float32)
        while len(self.blob) % 4:
            self.blob.append(0)
        self.views.append(g.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=data.nbytes, target=target))
        self.blob += data.tobytes()
        flat = data.reshape(len(data), -1)
        kind_name = "SCALAR" if kind == "SCALAR_UINT" else kind
        accessor = g.Accessor(bufferView=len(self.views) - 1, componentType=UINT if kind == "SCALAR_UINT" else FLOAT,
                              count=len(data), type=kind_name)
        if bounds:
            accessor.min = flat.min(axis=0).astype(float).tolist()
            accessor.max = flat.max(axis=0).astype(float).tolist()
        self.accessors.append(accessor)
        return len(self.accessors) - 1


def skin_colours(mesh) -> np.ndarray:
    """(N, 3) linear albedo per vertex: skin, the redder flush zones, lips, brows (as skin.frag)."""
    tint = np.asarray(mesh.tint, dtype=np.float64)
    flush = flush_weights(mesh.vertices, mesh.landmarks)[:, None]
    albedo = (1 - flush) * linear(SKIN) + flush * linear(FLUSH)
    lip = np.clip(tint[:, :1], 0.0, 1.0)
    albedo = (1 - lip) * albedo + lip * linear(LIP)
    brow = np.clip((1.0 - np.linalg.norm(tint[:, 1:], axis=1)) / 0.35, 0.0, 1.0)[:, None]
    return (1 - brow) * albedo + brow * linear(BROW)


def normals_of(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    return vertex_normals(np.asarray(positions, dtype=np.float64), np.asarray(triangles))


def eyeball(config, iris_name: str | None, rings: int = 32, segments: int = 48):
    """(positions cm about the centre, normals, linear colours, triangles) of one eyeball."""
    points, triangles = uv_sphere(rings, segments)
    points = points.astype(np.float64)
    iris = config.iris(iris_name)
    sin_angle = np.hypot(points[:, 0], points[:, 1])
    front = points[:, 2] > 0
    iris_sin, pupil_sin = config.iris_radius / config.radius, config.pupil_radius / config.radius
    t = np.clip((sin_angle - pupil_sin) / (iris_sin - pupil_sin), 0.0, 1.0)[:, None]
    colour = np.tile(linear(SCLERA), (len(points), 1))
    in_iris = front & (sin_angle < iris_sin)
    ring = np.clip((t - 0.8) / 0.2, 0.0, 1.0)
    iris_colour = (1 - t) * linear(iris.pupil_side) + t * linear(iris.outer)
    iris_colour = (1 - ring) * iris_colour + ring * linear(iris.limbus)
    colour[in_iris] = iris_colour[in_iris]
    colour[front & (sin_angle < pupil_sin)] = 0.01
    return points * config.radius, points, colour, triangles


class GltfScene:
    """Builds the document for one rig: targets, meshes, nodes; ``animate`` adds a take."""

    def __init__(self, rig, space, targets: str = "arkit", iris: str | None = None) -> None:
        if targets not in TARGET_SETS:
            raise unknown_name("--targets set", targets, TARGET_SETS)
        self.rig, self.space, self.kind = rig, space, targets
        self.poser = Poser(rig)
        self.targets = arkit_targets(rig, space) if targets == "arkit" else control_targets(rig, space)
        if targets == "arkit":
            self.table = arkit_table(space, rig)
        self.iris = iris
        self.rest = self._posed(FaceState(space))
        self.deltas = [self._posed(t.state) - self.rest for t in self.targets]

    def _posed(self, state: FaceState) -> np.ndarray:
        """Skin vertices followed by the cavity's (cm) for a face state."""
        posed = self.poser.pose(state)
        vertices = posed.vertices.copy()
        interior = self._interior()
        if interior is None:
            return vertices
        return np.vstack([vertices, interior.cavity(vertices, interior.jaw_angle(posed.rigid))])

    def _interior(self):
        if not hasattr(self, "_mouth"):
            self._mouth = MouthInterior(self.rig.mesh) if has_mouth(self.rig.mesh) else None
        return self._mouth

    def weights(self, state: FaceState) -> np.ndarray:
        """The morph weights showing ``state``."""
        if self.kind == "arkit":
            return self.table.weights(state)
        return control_weights(self.targets, state)

    def blend(self, weights: np.ndarray) -> np.ndarray:
        """Skin vertices (cm) the morph targets give at ``weights`` (what an engine shows)."""
        n = self.rig.mesh.n_vertices
        out = self.rest[:n].copy()
        for w, delta in zip(weights, self.deltas):
            if w:
                out += w * delta[:n]
        return out

    def document(self, animation: dict | None = None):
        """The pygltflib GLTF2 document (``animation``: from ``take_animation``)."""
        layout = Layout()
        mesh = self.rig.mesh
        n = mesh.n_vertices
        materials = [g.Material(name=name, doubleSided=double,
                                pbrMetallicRoughness=g.PbrMetallicRoughness(baseColorFactor=[1, 1, 1, 1],
                                                                             metallicFactor=0.0,
                                                                             roughnessFactor=rough))
                     for name, rough, double in (("skin", 0.55, False), ("mouth", 0.4, True),
                                                 ("teeth", 0.3, False), ("eye", 0.15, False))]

        def primitive(positions, normals, colours, triangles, material, deltas=None):
            attributes = g.Attributes(POSITION=layout.accessor(positions * M, "VEC3", ARRAY_BUFFER, bounds=True),
                                      NORMAL=layout.accessor(normals, "VEC3", ARRAY_BUFFER),
                                      COLOR_0=layout.accessor(colours, "VEC3", ARRAY_BUFFER))
            prim = g.Primitive(attributes=attributes, material=material,
                               indices=layout.accessor(np.asarray(triangles).reshape(-1), "SCALAR_UINT",
                                                       ELEMENT_ARRAY_BUFFER, bounds=True))
            if deltas is not None:
                prim.targets = [{"POSITION": layout.accessor(d * M, "VEC3", ARRAY_BUFFER, bounds=True)}
                                for d in deltas]
            return prim

        skin = primitive(self.rest[:n], self.rig.normals(self.rest[:n]), skin_colours(mesh), mesh.triangles, 0,
                         [d[:n] for d in self.deltas])
        primitives = [skin]
        interior = self._interior()
        if interior is not None:
            cavity = self.rest[n:]
            primitives.append(primitive(cavity, normals_of(cavity, interior.triangles),
                                        np.tile(linear(MUCOSA), (len(cavity), 1)), interior.triangles, 1,
                                        [d[n:] for d in self.deltas]))
        meshes = [g.Mesh(name="face", primitives=primitives, weights=[0.0] * len(self.targets),
                         extras={"targetNames": [t.name for t in self.targets]})]
        nodes = [g.Node(name="face", mesh=0)]
        children = [0]
        if interior is not None:
            for name, parts in (("teeth_upper", ((interior.upper_teeth, ENAMEL), (interior.upper_gums, GUM))),
                                ("jaw", ((interior.lower_teeth, ENAMEL), (interior.lower_gums, GUM),
                                         (interior.tongue, TONGUE)))):
                pivot = interior.pivot if name == "jaw" else np.zeros(3)
                prims = [primitive(p.positions - pivot, p.normals, np.tile(linear(colour), (len(p.positions), 1)),
                                   p.triangles, 2 if colour is ENAMEL else 1) for p, colour in parts]
                meshes.append(g.Mesh(name=name, primitives=prims))
                nodes.append(g.Node(name=name, mesh=len(meshes) - 1, translation=(pivot * M).tolist()))
                children.append(len(nodes) - 1)
        if has_eyes(mesh):
            eyes = EyeModel.from_mesh(mesh)
            positions, normals, colours, triangles = eyeball(eyes.config, self.iris)
            meshes.append(g.Mesh(name="eyeball", primitives=[primitive(positions, normals, colours, triangles, 3)]))
            for side in ("right", "left"):
                nodes.append(g.Node(name=f"eye_{side}", mesh=len(meshes) - 1,
                                    translation=(eyes.eyes[side].centre * M).tolist()))
                children.append(len(nodes) - 1)
        nodes.append(g.Node(name="puppeteer_head", children=children))
        animations = []
        if animation is not None:
            animations.append(self._animation(layout, nodes, animation))
        doc = g.GLTF2(asset=g.Asset(version="2.0", generator="puppeteer"), scene=0,
                      scenes=[g.Scene(name="puppeteer", nodes=[len(nodes) - 1])], nodes=nodes, meshes=meshes,
                      materials=materials, accessors=layout.accessors, bufferViews=layout.views,
                      buffers=[g.Buffer(byteLength=0)], animations=animations)
        while len(layout.blob) % 4:
            layout.blob.append(0)
        doc.buffers[0].byteLength = len(layout.blob)
        doc.set_binary_blob(bytes(layout.blob))
        return doc

    def _animation(self, layout: Layout, nodes: list, animation: dict):
        times = layout.accessor(animation["times"], "SCALAR", bounds=True)
        samplers, channels = [], []

        def channel(node_name: str, path: str, values: np.ndarray, kind: str) -> None:
            index = next((i for i, node in enumerate(nodes) if node.name == node_name), None)
            if index is None:
                return
            samplers.append(g.AnimationSampler(input=times, output=layout.accessor(values, kind), interpolation="LINEAR"))
            channels.append(g.AnimationChannel(sampler=len(samplers) - 1,
                                               target=g.AnimationChannelTarget(node=index, path=path)))
        channel("face", "weights", animation["weights"].reshape(-1), "SCALAR")
        for side in ("right", "left"):
            channel(f"eye_{side}", "rotation", animation[f"eye_{side}"], "VEC4")
        channel("jaw", "rotation", animation["jaw_rotation"], "VEC4")
        channel("jaw", "translation", animation["jaw_translation"], "VEC3")
        return g.Animation(name=animation["name"], samplers=samplers, channels=channels)

    def take_animation(self, take, fps: float, start: float = 0.0, end: float | None = None) -> dict:
        """Per export frame of ``take`` (frame i at take time start + i/fps, as the video
        export): morph weights, eye rotations and the jaw's transform."""
        end = take.duration if end is None else min(end, take.duration)
        count = frame_count(max(0.0, end - start), fps)
        player, state = TakePlayer(take), FaceState(take.space)
        eyes = EyeModel.from_mesh(self.rig.mesh) if has_eyes(self.rig.mesh) else None
        interior = self._interior()
        pivot = interior.pivot if interior is not None else np.zeros(3)
        origin = float(take.times[0]) + start
        weights = np.zeros((count, len(self.targets)), np.float32)
        eye = {side: np.zeros((count, 4), np.float32) for side in ("right", "left")}
        jaw_r, jaw_t = np.zeros((count, 4), np.float32), np.zeros((count, 3), np.float32)
        for i in range(count):
            player.state_at(origin + i / fps, state)
            posed = self.poser.pose(state)
            weights[i] = self.weights(state)
            if eyes is not None:
                pose = eyes.gaze_rotations(*posed.gaze)
                for side in eye:
                    eye[side][i] = quaternion(pose[side].matrix)
            m = np.asarray(posed.rigid.get("jaw", np.eye(4)))
            jaw_r[i] = quaternion(m[:3, :3])
            jaw_t[i] = (m[:3, :3] @ pivot + m[:3, 3]) * M      # the node's origin is the pivot at rest
        return {"name": "take", "times": np.arange(count, dtype=np.float32) / fps, "weights": weights,
                "eye_right": eye["right"], "eye_left": eye["left"], "jaw_rotation": jaw_r,
                "jaw_translation": jaw_t, "frames": count}


def write_glb(doc, path: Path) -> None:
    """Save ``doc`` as binary glTF under a temporary name, renamed over ``path`` when complete."""
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    try:
        doc.save_binary(str(partial))
        partial.replace(path)
    except OSError as exc:
        partial.unlink(missing_ok=True)
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None


def blend_error(scene: GltfScene, state: FaceState) -> tuple[float, float]:
    """(max, mean) vertex distance in cm between the morph-target face an engine shows for
    ``state`` and the solved face."""
    solved = scene.poser.pose(state).vertices
    blended = scene.blend(scene.weights(state))
    distance = np.linalg.norm(blended - solved, axis=1)
    return float(distance.max()), float(distance.mean())
