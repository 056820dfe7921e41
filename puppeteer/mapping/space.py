"""The control space mappings are checked against.

Expressions are defined by the face work in ``configs/expressions.toml``. Until a checkout has
that file, the six EMFACS emotions of the paper's section 6 (the names every default mapping
uses) are taken as the expression vocabulary, so the default mappings load and the expression
intensities land in the face state for the expression layer to read. As soon as the file exists,
its names are used and nothing here adds to them.
"""

from __future__ import annotations

from functools import cache

from puppeteer.face.controls import ControlSpace, default_space

EMOTIONS = ("happiness", "sadness", "surprise", "fear", "anger", "disgust")


@cache
def mapping_space() -> ControlSpace:
    space = default_space()
    if space.expressions:
        return space
    return ControlSpace(space.controls, EMOTIONS, space.action_units)
