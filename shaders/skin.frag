#version 330 core
// Skin, per pixel: the per-vertex linear radiance, tone-mapped and encoded to sRGB at the end.
// Back faces (the inside of the head) take the mouth-interior shade, so the program is also
// correct drawn with culling off; FaceRenderer draws them with interior.frag instead, only
// where an opening shows them.

#include "common.glsl"

in vec4 v_shade;

uniform vec3 u_interior;    // linear colour of the mouth interior

out vec4 f_colour;

void main() {
    vec3 c = gl_FrontFacing ? tone_map(v_shade.rgb) : u_interior * (0.5 + 0.5 * v_shade.a);
    f_colour = vec4(encode_srgb(c), 1.0);
}
