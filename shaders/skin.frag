#version 330 core
// Skin, per pixel: the per-vertex linear radiance, tone-mapped and encoded to sRGB at the end.
// Back faces (the inside of the head) take the inside's shade (inside.glsl), so the WRINKLES
// program is also correct drawn with culling off; FaceRenderer draws them with interior.frag
// instead, only where an opening shows them, and draws the other variants with back faces culled
// (so those leave the inside out: llvmpipe would compute it for every pixel).
// Wrinkles' inner feet (v_facet > 0, paper 4's shading fix): the crease between two bumps would
// be averaged away by the vertex normals, so there the skin is lit again with the triangle's own
// normal (from the screen derivatives of the position) and blended in by the interpolated facet
// weight. That part is compiled only with WRINKLES defined: llvmpipe runs both sides of a
// per-pixel branch on every pixel (the lanes of a SIMD batch are masked, not skipped), so the
// relighting would cost every pixel of the face as much as the rest of the shader. FaceRenderer
// draws the triangles with a wrinkle weight at a corner with the WRINKLES program and all the
// others with the plain one; the pixels are the ones a single program gives.

#include "common.glsl"
#include "skin_light.glsl"
#include "inside.glsl"
#include "brow_hair.glsl"

in vec4 v_shade;
in vec3 v_brow_shade;
in vec2 v_brow;
in float v_facet;
in vec3 v_position;
in vec4 v_tint;
in vec3 v_rest;

out vec4 f_colour;

void main() {
    vec3 skin = v_shade.rgb;
    vec3 brow_shade = v_brow_shade;
#ifdef WRINKLES
    vec3 dx = dFdx(v_position);     // outside any branch: derivatives need uniform control flow
    vec3 dy = dFdy(v_position);
    if (v_facet > 0.002 && gl_FrontFacing) {
        vec3 to_camera = u_camera_pos - v_position;
        vec3 own = normalize(cross(dx, dy));
        own = dot(own, to_camera) < 0.0 ? -own : own;       // a front face faces the camera
        vec3 s, b;
        skin_shade(own, normalize(to_camera), v_tint, s, b);
        float w = clamp(v_facet, 0.0, 1.0);
        skin = mix(skin, s, w);
        brow_shade = mix(brow_shade, b, w);
    }
#endif
    // The brows as strands of hair and the lash lines, per pixel from the interpolated brow
    // coordinates and rest position (brow_hair.glsl).
    // NO_BROW: for triangles the band cannot reach (FaceRenderer), where brow would be 0.
#ifdef NO_BROW
    vec3 front = tone_map(skin);
#else
    vec3 front = tone_map(mix(skin, brow_shade, brow_cover(v_brow, v_rest)));
#endif
#ifdef WRINKLES
    vec3 c = gl_FrontFacing ? front : inside_colour(v_position, v_shade.a);
#else
    vec3 c = front;
#endif
    f_colour = vec4(encode_srgb(c), 1.0);
}
