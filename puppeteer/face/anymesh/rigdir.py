"""A rigged face on disk (RIGDIR, docs/any-mesh.md) and back to a FaceRig.

Files, all text:
- ``mesh.obj``: the rigged mesh, vertices ordered by region, cm, +y up, +z out of the face,
  triangles counter-clockwise from outside (the eyes and mouth open);
- ``regions.txt``: the paper's description file, each region's first and last vertex;
- ``muscles.toml``: the fitted muscles, in the format of configs/face/muscles.toml;
- ``rig.json``: the rest (landmarks, sub-regions, tints, where each vertex came from, the
  placement of the source file, which openings were cut).

Writing is atomic: everything goes into a temporary directory beside RIGDIR, which replaces
RIGDIR by renames only when complete; on any error the temporary directory is removed and an
existing RIGDIR is left as it was. A non-empty directory that is not a RIGDIR (other files in it,
or no rig.json of ours) is never replaced, nor a folder holding the mesh or landmarks read.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.anymesh.fit import RiggedFace
from puppeteer.face.anymesh.obj import parse_obj, read_text, write_obj
from puppeteer.face.mesh import REGION_NUMBER, FaceMesh
from puppeteer.face.muscles import MuscleSet, load_muscles

FORMAT, VERSION = "puppeteer-rigdir", 1
FILES = ("mesh.obj", "regions.txt", "muscles.toml", "rig.json")
_LINE = re.compile(r"^(?P<label>.+?) start vertex (?P<first>\d+) (?P=label) end vertex (?P<last>\d+)\s*$")


def _toml_value(v) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def muscles_text(muscles: MuscleSet, source: str) -> str:
    lines = [f"# Waters vector muscles fitted to {source} (cm, +y up, +z out, subject's right at -x).",
             "# Same format as configs/face/muscles.toml; written by `puppeteer rig`.", ""]
    for entry in muscles.as_dicts():
        lines.append(f"[muscle.{entry.pop('name')}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in entry.items()]
        lines.append("")
    return "\n".join(lines)


def _document(face: RiggedFace, mesh_source: str, landmark_source: str) -> dict:
    m, p = face.mesh, face.placement
    return {
        "format": FORMAT, "version": VERSION, "units": "cm",
        "axes": {"up": "+y", "out_of_face": "+z", "subject_right": "-x"},
        "source": {"mesh": mesh_source, "landmarks": landmark_source,
                   "scale": p.scale, "rotation": p.rotation.tolist(), "translation": p.translation.tolist(),
                   "scale_inferred": p.inferred_scale, "axes_inferred": p.inferred_axes},
        "openings_cut": list(face.openings),
        "original_index": face.original.tolist(),
        "landmarks": {k: np.asarray(v, float).tolist() for k, v in m.landmarks.items()},
        "subregions": {k: np.flatnonzero(v).tolist() for k, v in m.subregions.items()},
        "tint": np.asarray(m.tint, dtype=np.float64).round(6).tolist(),
    }


def is_rigdir(folder: Path) -> bool:
    """True for a folder holding only what ``write_rigdir`` writes, with our rig.json: the only
    kind of folder a new rig may replace (anything else in it would be deleted with it)."""
    names = {p.name for p in folder.iterdir()}
    if not names <= set(FILES) or "rig.json" not in names:
        return False
    try:
        doc = json.loads((folder / "rig.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(doc, dict) and doc.get("format") == FORMAT


def check_out(out: Path | str, overwrite: bool, inputs: tuple[Path | str, ...] = ()) -> None:
    """UserError unless a rig may be written to ``out``: a new or empty folder, or (with
    ``overwrite``) a rig of ours; never a link, a file, or a folder holding one of the inputs."""
    out = Path(out)
    if out.is_symlink():
        raise UserError(f"{out}: is a symbolic link; --out needs a directory of its own to write the rig to")
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a directory; --out needs a directory to write the rig to")
    for source in inputs:
        if os.path.abspath(source).startswith(os.path.abspath(out) + os.sep):
            raise UserError(f"{out}: holds the input {source}; writing the rig there would replace it")
    if out.is_dir() and any(out.iterdir()):
        if not is_rigdir(out):
            raise UserError(f"{out}: is a non-empty directory that is not a rig (files other than "
                            f"{', '.join(FILES)}); choose a new --out directory")
        if not overwrite:
            raise UserError(f"{out}: holds a rig already; choose a new --out directory or add --overwrite")


def write_rigdir(face: RiggedFace, out: Path | str, mesh_source: str, landmark_source: str,
                 overwrite: bool = True) -> Path:
    """Write a RIGDIR atomically (see the module docstring); returns its path."""
    out = Path(out)
    check_out(out, overwrite, (mesh_source, landmark_source))
    parent = out.resolve().parent
    if not parent.is_dir():
        raise UserError(f"{out}: its parent directory {parent} does not exist")
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=parent))
    old = None
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)            # mkdtemp's 0700 would survive the rename
        m = face.mesh
        write_obj(tmp / "mesh.obj", m.vertices, m.triangles,
                  f"Rigged face from {mesh_source} (puppeteer rig), cm, +y up, +z out of the face.\n"
                  "Vertices ordered by region: see regions.txt.")
        (tmp / "regions.txt").write_text(f"# Regions of the rigged face from {mesh_source}, vertices ordered by region.\n"
                                         + m.description(), encoding="utf-8")
        (tmp / "muscles.toml").write_text(muscles_text(face.muscles, mesh_source), encoding="utf-8")
        (tmp / "rig.json").write_text(json.dumps(_document(face, mesh_source, landmark_source)), encoding="utf-8")
        if out.exists():
            old = parent / f".{out.name}.old{os.getpid()}"
            os.replace(out, old)
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if old is not None and old.exists() and not out.exists():
            os.replace(old, out)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return out


def parse_regions(text: str, n_vertices: int, source: str) -> np.ndarray:
    """(N,) region numbers from a description file; every vertex must be in exactly one range."""
    region = np.zeros(n_vertices, dtype=np.int8)
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        match = _LINE.match(line.strip())
        name = match and match["label"].lower().replace(" ", "_")
        if not match or name not in REGION_NUMBER:
            raise UserError(f"{source}:{number}: expected '<Region> start vertex A <Region> end vertex B' "
                            f"with a region of: {', '.join(REGION_NUMBER)}")
        first, last = int(match["first"]), int(match["last"])
        if not first <= last < n_vertices or region[first:last + 1].any():
            raise UserError(f"{source}:{number}: range {first}..{last} overlaps another or is outside 0..{n_vertices - 1}")
        region[first:last + 1] = REGION_NUMBER[name]
    if not region.all() or np.any(np.diff(region) < 0):
        raise UserError(f"{source}: the ranges must cover every vertex 0..{n_vertices - 1} in region order")
    return region


def load_rigdir(path: Path | str) -> tuple[FaceMesh, MuscleSet]:
    """The mesh and muscles of a RIGDIR (UserError for a directory that is not one)."""
    path = Path(path)
    if not path.is_dir():
        raise UserError(f"{path}: no such rig directory (make one with `puppeteer rig MESH.obj --landmarks L.toml --out {path}`)")
    missing = [f for f in FILES if not (path / f).is_file()]
    if missing:
        raise UserError(f"{path}: not a rig directory: missing {', '.join(missing)} (it needs {', '.join(FILES)})")
    try:
        doc = json.loads(read_text(path / "rig.json", "rig file"))
    except json.JSONDecodeError as exc:
        raise UserError(f"{path / 'rig.json'}: not valid JSON: {exc}") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise UserError(f"{path / 'rig.json'}: not a {FORMAT} file")
    if doc.get("version") != VERSION:
        raise UserError(f"{path / 'rig.json'}: version {doc.get('version')!r} is not supported; valid: {VERSION}")
    obj = parse_obj(read_text(path / "mesh.obj"), str(path / "mesh.obj"))
    n = len(obj.vertices)
    region = parse_regions(read_text(path / "regions.txt", "description file"), n, str(path / "regions.txt"))
    try:
        sub = {}
        for name, idx in doc["subregions"].items():
            sub[name] = np.zeros(n, dtype=bool)
            sub[name][np.asarray(idx, dtype=np.intp)] = True
        tint = np.asarray(doc["tint"], dtype=np.float32).reshape(n, 3)
        landmarks = {k: np.asarray(v, dtype=np.float64).reshape(3) for k, v in doc["landmarks"].items()}
    except (KeyError, ValueError, IndexError, TypeError, AttributeError) as exc:
        raise UserError(f"{path / 'rig.json'}: damaged ({type(exc).__name__}: {exc}); rig the mesh again") from None
    mesh = FaceMesh(vertices=obj.vertices, triangles=obj.triangles.astype(np.int32), region=region,
                    subregions=sub, tint=tint, landmarks=landmarks, lod=0)
    return mesh, load_muscles(path / "muscles.toml")


@lru_cache(maxsize=4)
def _cached_rig(path: str, stamp: tuple):
    from puppeteer.face.rig import FaceRig  # noqa: PLC0415 - the rig only when a rig directory is loaded
    from puppeteer.face.stages import default_stages  # noqa: PLC0415 - the stages only when a rig directory is loaded
    mesh, muscles = load_rigdir(path)
    return FaceRig(mesh, muscles, default_stages(mesh))


def face_rig(path: Path | str):
    """The FaceRig of a RIGDIR (the default rig's stages on its mesh), cached until its files change."""
    p = Path(path)
    if not p.is_dir():
        load_rigdir(p)                       # raises the UserError
    stamp = tuple((f, (p / f).stat().st_mtime_ns) if (p / f).is_file() else (f, None) for f in FILES)
    return _cached_rig(str(p.resolve()), stamp)
