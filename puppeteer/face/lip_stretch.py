"""Stretched lips thin and press against the teeth (FACS AU20, the lip stretcher; a broad smile).

The lips are a band of soft tissue held between the mouth corners. Pulled longer, a band under
tension gets thinner, and lips pulled across the dental arch flatten onto it: in FACS' words
AU20 stretches the lips and flattens them. The vector muscles of paper 3.1 only move the lip
surface's control points where their zones reach (the risorius moves the corners 0.53 cm
sideways and the middle of the lips not at all), so on their own the lips kept their height
and their pout however far the corners went. The paper is silent here; this is our rule.

How stretched one side of the lips is: the distance in x from its corner of the lip surface
(the seam at u = 0 or u = 1/2) to the middle of the mouth, over the rest distance, s. Past a
little slack that side thins by the share

    t = clip(thin (s - 1 - slack), 0, most)

of their red's height (measured from the seam, each lip towards it) and of their depth in front
of the teeth (the red's bulge: the press fades out towards the vermilion border, so the skin
round the lips keeps its depth). The two sides hand over across the midline, so a
muscle of one side (a one-sided smile) thins its own side and the middle, as every muscle keeps
to its side. Only widening thins: a pucker narrows the mouth (s < 1) and has its own thickening
(paper 3.2, ``oris``); a jaw opening moves the corners down, not apart.

The shape of the thinning is a displacement field of the control points per unit of t,
fitted once at rest like the surface itself (``LipSurface.fit``): every carried point's height
above or below the seam shrinks, and its depth in front of the upper incisors' labial face.
So the thinning is two scaled additions per solve (one per side), placed with the lips at the
end of the solve (``MouthStage.finish``); the hand-over band takes it times its weight W, as it
takes every motion of the surface, so the skin round the lips follows without a seam.
"""

from __future__ import annotations

import numpy as np

from puppeteer.face import bspline
from puppeteer.face.lips import LipSurface, smoothstep
from puppeteer.face.mouth_config import StretchParams
from puppeteer.face.mouth_frame import MouthFrame
from puppeteer.face.mouth_interior import LIP_TO_TEETH

#: the half-mouth (cm) the mouth interior's sizes are given for (its scale 1)
INTERIOR_HALF_MOUTH = 2.45
#: the press is full from the seam to this share of the lips' extent, then fades to nothing at
#: their edge: the bulge of the red flattens while the skin round the lips keeps its depth (a
#: press carried into the hand-over band drew a ledge above the upper lip)
PRESS_FULL = 0.35
#: cm either side of the midline over which a side's field hands over to the other's: a muscle of
#: one side thins that side's lips and their middle, never the far corner
SIDE_BLEND = 0.4


class LipStretch:
    """How far each side of the lips of one surface thins for a posed control grid, and the
    fields they thin by.

    Attributes:
        field: (2, nu * nv, 3) the control points' displacement per unit of thinning share t of
            the subject's right and left side; their sum is the whole lips' field.
        rest_half: cm from each corner to the middle of the mouth at rest (in x).
    """

    def __init__(self, surface: LipSurface, frame: MouthFrame, params: StretchParams) -> None:
        self.params = params
        # the seam at the right corner, the left corner and the middles of the upper and lower lip
        # (as the few controls each depends on and their weights: it is read once per solve)
        seam = bspline.surface(np.array([0.0, 0.5, 0.25, 0.75]), np.zeros(4), surface.nu, surface.nv)
        self._seam_controls = np.flatnonzero(np.abs(seam).max(axis=0) > 0.0)
        self._seam = np.ascontiguousarray(seam[:, self._seam_controls])
        self.rest_half = self.half_widths(surface.rest_controls)
        if min(self.rest_half) <= 0.0:
            raise ValueError("the lip surface's corners do not lie either side of its middle")
        rest = surface.evaluate(surface.rest_controls)
        teeth = frame.arch_z(rest[:, 0]) - LIP_TO_TEETH * frame.half_width / INTERIOR_HALF_MOUTH
        lip_v = surface.coords.lip_v
        red = 1.0 - smoothstep((surface.uv[:, 1] - PRESS_FULL * lip_v) / ((1.0 - PRESS_FULL) * lip_v))
        target = np.zeros_like(rest)
        target[:, 1] = frame.seam_y(rest[:, 0]) - rest[:, 1]
        target[:, 2] = -params.press * np.clip(rest[:, 2] - teeth, 0.0, None) * red
        whole = surface.fit(target)
        right = 1.0 - smoothstep((surface.rest_controls[:, 0] - frame.centre[0] + SIDE_BLEND) / (2.0 * SIDE_BLEND))
        self.field = np.stack([whole * right[:, None], whole * (1.0 - right)[:, None]])

    def half_widths(self, controls: np.ndarray) -> tuple[float, float]:
        """cm in x from the right and the left corner of the seam of ``controls`` to the middle
        of the mouth (a jaw opening leaves them as they are)."""
        right, left, upper, lower = (self._seam @ controls[self._seam_controls, 0]).tolist()
        middle = 0.5 * (upper + lower)
        return middle - right, left - middle

    def shares(self, controls: np.ndarray) -> np.ndarray:
        """(2,) t in [0, most] of the right and left side: how much the lips of posed
        ``controls`` thin there (0 at rest and where the mouth is narrower). Plain floats
        inside: it runs once per solve on two numbers."""
        p = self.params
        return np.array([min(max(p.thin * (half / rest - 1.0 - p.slack), 0.0), p.most)
                         for half, rest in zip(self.half_widths(controls), self.rest_half)])
