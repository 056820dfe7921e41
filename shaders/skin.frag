#version 330 core
// Skin, per pixel: the per-vertex linear radiance, tone-mapped and encoded to sRGB at the end.
// Back faces (the inside of the head) take the mouth-interior shade, so the program is also
// correct drawn with culling off; FaceRenderer draws them with interior.frag instead, only
// where an opening shows them.

#include "common.glsl"

in vec4 v_shade;
in vec3 v_brow_shade;
in vec2 v_brow;

uniform vec3 u_interior;    // linear colour of the mouth interior

out vec4 f_colour;

void main() {
    // The brow band, per pixel from the interpolated brow coordinate: a soft edge, thinning
    // hairs towards it (a cheap stripe pattern across the band breaks up the flat colour).
    float hairs = 0.85 + 0.15 * sin(gl_FragCoord.x * 2.3 + 7.0 * v_brow.x + 3.0 * sin(gl_FragCoord.y * 0.9));
    float brow = (1.0 - smoothstep(0.4, 1.0, length(v_brow))) * hairs;
    vec3 c = gl_FrontFacing ? tone_map(mix(v_shade.rgb, v_brow_shade, brow))
                            : u_interior * (0.5 + 0.5 * v_shade.a);
    f_colour = vec4(encode_srgb(c), 1.0);
}
