"""The backdrop behind the face: the studio gradient, a solid key colour, or nothing (alpha).

The studio backdrop is a neutral vertical gradient with a soft vignette, drawn as one triangle.

Drawn first with depth testing off, so it never occludes the head and costs one cheap fragment
per pixel. The gradient is a function of the pixel position only, so drawing it into a
multisampled target and into a plain one gives the same colour wherever nothing covers it
(``frame.py`` relies on that to draw it once into a cached plain framebuffer).

For compositing, ``--background transparent`` clears the backdrop to transparent black instead:
the face's colour is then premultiplied by its coverage wherever it is drawn (the multisample
resolve and FXAA blend the four channels alike), and the writers turn it into straight alpha
(``straight_alpha``) for PNG and video. ``--background "#00ff00"`` draws a solid colour, exactly
that sRGB value in every pixel the face leaves, for a chroma key or an OBS colour filter.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import moderngl
import numpy as np

from puppeteer.errors import UserError

from puppeteer.render.lights import Studio, srgb_to_linear
from puppeteer.render.programs import load_program, set_uniforms


BACKDROP_CHOICES = "studio (the default gradient), transparent, or a colour as #rrggbb"


@dataclass(frozen=True)
class Backdrop:
    """What is behind the face: ``kind`` is "studio", "colour" (``colour``: sRGB 0..1) or
    "transparent"."""

    kind: str = "studio"
    colour: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def alpha(self) -> bool:
        """Frames carry an alpha channel (the face over nothing)."""
        return self.kind == "transparent"

    def __str__(self) -> str:
        if self.kind == "colour":
            return "#" + "".join(f"{round(c * 255):02x}" for c in self.colour)
        return self.kind


STUDIO = Backdrop()


def parse_backdrop(text: str | None) -> Backdrop:
    """``--background`` text -> Backdrop; UserError naming the valid forms otherwise."""
    if text is None:
        return STUDIO
    value = str(text).strip().lower()
    if value in ("studio", "transparent"):
        return Backdrop(value)
    m = re.fullmatch(r"#?([0-9a-f]{6})", value)
    if m is None:
        raise UserError(f"bad --background {text!r}; expected {BACKDROP_CHOICES}")
    digits = m.group(1)
    red, green, blue = (int(digits[i:i + 2], 16) / 255.0 for i in (0, 2, 4))
    return Backdrop("colour", (red, green, blue))


def straight_alpha(rgba: np.ndarray) -> np.ndarray:
    """Premultiplied RGBA uint8 (..., 4) -> straight (unassociated) alpha, as PNG and the video
    codecs store it: colour divided by coverage, rounded; fully transparent pixels stay black."""
    alpha = rgba[..., 3:4].astype(np.uint16)
    colour = (rgba[..., :3].astype(np.uint16) * 255 + alpha // 2) // np.maximum(alpha, 1)
    out = np.empty(rgba.shape, np.uint8)
    out[..., :3] = np.minimum(colour, 255)
    out[..., 3:] = rgba[..., 3:]
    return out


class Background:
    """Draws the backdrop (studio gradient, solid colour or transparent) into a framebuffer."""

    def __init__(self, ctx: moderngl.Context, studio: Studio | None = None,
                 backdrop: Backdrop | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.backdrop = backdrop or STUDIO
        self.program = load_program(ctx, "background.vert", "background.frag")
        self.vao = ctx.vertex_array(self.program, [])

    def draw(self, fbo: moderngl.Framebuffer) -> None:
        fbo.use()
        if self.backdrop.kind != "studio":
            red, green, blue = self.backdrop.colour
            fbo.clear(red, green, blue, 0.0 if self.backdrop.alpha else 1.0)
            return
        width, height = fbo.size
        set_uniforms(self.program,
                     u_top=srgb_to_linear(self.studio.background_top),
                     u_bottom=srgb_to_linear(self.studio.background_bottom),
                     u_aspect=(width / max(height, 1), 1.0))
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.vao.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        self.vao.release()
        self.program.release()
