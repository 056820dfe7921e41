"""Any face mesh: import an OBJ and rig it from named landmarks (the paper's future work).

The default rig is defined once, on the procedural default head. Everything a rig needs that is
not a vertex of the user's mesh (muscle end points, eye centres, the jaw pivot, which region a
vertex belongs to, the lip and brow tints) is carried over to another face by a warp that takes
the default head's landmarks onto the new face's landmarks (``warp``). Steps, one module each:

- ``obj``: read the OBJ (polygons fan-triangulated), with one-line errors for bad files;
- ``landmark_file``: read the landmark TOML (names from ``configs/face/landmarks.toml``);
- ``orient``: bring the mesh to the project's frame (cm, +y up, +z out, subject's right at -x);
- ``topology``: check it is a usable surface; ``openings``: cut the eyes and mouth open;
- ``reference``: the default head's own landmarks (vertex indices derived in code);
- ``transfer``: regions, sub-regions and tints from the warped default head, then reordering;
- ``fit``: the rigged FaceMesh and MuscleSet; ``rigdir``: the RIGDIR on disk, and back.
"""
