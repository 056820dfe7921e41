"""Dear ImGui draw data drawn with moderngl, into whatever framebuffer the frame goes to.

imgui-bundle's own Python backends draw through PyOpenGL into the current window. The live app
needs the overlay in the window *and* in the offscreen EGL frame (``--offscreen``, screenshots,
tests), with the renderer's context and framebuffer, so this is the ~100-line moderngl port of
``ImGui_ImplOpenGL3``: one program, one growing vertex and index buffer written straight from
ImGui's memory (no copies in Python), a scissor per command, and textures managed the 1.92 way
(``RendererHasTextures``: ImGui asks for atlas textures to be created, updated in rectangles and
destroyed, so glyphs are rasterised at whatever size is asked for).
"""

from __future__ import annotations

import ctypes

import moderngl
import numpy as np
from imgui_bundle import imgui

VERTEX = """
#version 330
uniform vec2 u_scale;          // 2 / display size, y flipped
in vec2 in_pos;
in vec2 in_uv;
in vec4 in_colour;
out vec2 v_uv;
out vec4 v_colour;
void main() {
    v_uv = in_uv;
    v_colour = in_colour;
    gl_Position = vec4(in_pos * u_scale + vec2(-1.0, 1.0), 0.0, 1.0);
}
"""

FRAGMENT = """
#version 330
uniform sampler2D u_texture;
in vec2 v_uv;
in vec4 v_colour;
out vec4 out_colour;
void main() {
    out_colour = v_colour * texture(u_texture, v_uv);
}
"""


class ImguiRenderer:
    """Draws ``imgui.get_draw_data()`` into a moderngl framebuffer."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
        self.program["u_texture"].value = 0  # type: ignore[union-attr]  # moderngl-stubs: a program member is typed as a union
        self.vbo = ctx.buffer(reserve=1 << 18, dynamic=True)
        self.ibo = ctx.buffer(reserve=1 << 17, dynamic=True)
        self.vao = ctx.vertex_array(
            self.program, [(self.vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_colour")],
            index_buffer=self.ibo, index_element_size=imgui.INDEX_SIZE)
        self.textures: dict[int, moderngl.Texture] = {}
        io = imgui.get_io()
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        platform = imgui.get_platform_io()
        platform.renderer_texture_max_width = platform.renderer_texture_max_height = ctx.info["GL_MAX_TEXTURE_SIZE"]

    # -- textures --------------------------------------------------------------------------
    def update_textures(self) -> None:
        for tex in imgui.get_platform_io().textures:
            status = tex.status
            if status == imgui.ImTextureStatus.want_create:
                self._create(tex)
            elif status == imgui.ImTextureStatus.want_updates:
                self._update(tex)
            elif status == imgui.ImTextureStatus.want_destroy and tex.unused_frames > 0:
                self._destroy(tex)

    def _create(self, tex) -> None:
        texture = self.ctx.texture((tex.width, tex.height), 4, tex.get_pixels_array().tobytes())
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        texture.repeat_x = texture.repeat_y = False
        self.textures[texture.glo] = texture
        tex.set_tex_id(texture.glo)
        tex.status = imgui.ImTextureStatus.ok

    def _update(self, tex) -> None:
        texture = self.textures.get(tex.tex_id)
        if texture is None:
            return self._create(tex)
        pixels = tex.get_pixels_array().reshape(tex.height, tex.width, 4)
        for r in tex.updates:
            block = np.ascontiguousarray(pixels[r.y:r.y + r.h, r.x:r.x + r.w])
            texture.write(block.tobytes(), viewport=(r.x, r.y, r.w, r.h))
        tex.status = imgui.ImTextureStatus.ok

    def _destroy(self, tex) -> None:
        texture = self.textures.pop(tex.tex_id, None)
        if texture is not None:
            texture.release()
        tex.set_tex_id(0)
        tex.status = imgui.ImTextureStatus.destroyed

    # -- drawing ---------------------------------------------------------------------------
    def render(self, draw_data, fbo: moderngl.Framebuffer) -> None:
        """Draw ``draw_data`` over what ``fbo`` holds (alpha blended, no depth)."""
        self.update_textures()
        width, height = draw_data.display_size.x, draw_data.display_size.y
        if width <= 0 or height <= 0 or not draw_data.cmd_lists_count:
            return
        fb_w, fb_h = fbo.size
        sx, sy = fb_w / width, fb_h / height          # HiDPI: framebuffer pixels per point
        ctx = self.ctx
        fbo.use()
        self.program["u_scale"].value = (2.0 / width, -2.0 / height)  # type: ignore[union-attr]  # moderngl-stubs: a program member is typed as a union
        ctx.enable(moderngl.BLEND)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,  # type: ignore[assignment]  # moderngl-stubs: blend_func also takes four factors
                          moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)
        try:
            for commands in draw_data.cmd_lists:
                self._upload(commands)
                for cmd in commands.cmd_buffer:
                    clip = cmd.clip_rect
                    x0, y0 = max(0.0, clip.x * sx), max(0.0, clip.y * sy)
                    x1, y1 = min(fb_w, clip.z * sx), min(fb_h, clip.w * sy)
                    if x1 <= x0 or y1 <= y0 or not cmd.elem_count:
                        continue
                    texture = self.textures.get(cmd.tex_ref.get_tex_id())
                    if texture is None:
                        continue
                    texture.use(0)
                    fbo.scissor = (int(x0), int(fb_h - y1), int(x1 - x0), int(y1 - y0))
                    self.vao.render(moderngl.TRIANGLES, vertices=cmd.elem_count, first=cmd.idx_offset)
        finally:
            fbo.scissor = None  # type: ignore[assignment]  # moderngl-stubs: scissor takes None (the whole framebuffer)
            ctx.disable(moderngl.BLEND)
            ctx.blend_func = moderngl.DEFAULT_BLENDING  # type: ignore[assignment]  # moderngl-stubs: DEFAULT_BLENDING is typed as an int

    def _upload(self, commands) -> None:
        vsize = commands.vtx_buffer.size() * imgui.VERTEX_SIZE
        isize = commands.idx_buffer.size() * imgui.INDEX_SIZE
        # Fresh storage for every list: overwriting a buffer that earlier draws of this frame
        # still read would make the driver finish them first (on llvmpipe: rasterise the whole
        # frame so far, once per list). Orphaning hands the old storage to those draws instead.
        self.vbo.orphan(max(vsize, self.vbo.size))
        self.ibo.orphan(max(isize, self.ibo.size))
        # Straight from ImGui's arrays: a ctypes view of its memory, no Python-side copy.
        self.vbo.write((ctypes.c_char * vsize).from_address(commands.vtx_buffer.data_address()))
        self.ibo.write((ctypes.c_char * isize).from_address(commands.idx_buffer.data_address()))

    def release(self) -> None:
        for texture in self.textures.values():
            texture.release()
        self.textures.clear()
        for obj in (self.vao, self.vbo, self.ibo, self.program):
            obj.release()
