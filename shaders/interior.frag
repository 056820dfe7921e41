#version 330 core
// Back faces of the skin, the inside of the head seen through the mouth or the eye openings:
// a dark, slightly warm mouth-interior shade, never the background.

#include "common.glsl"

in float v_facing;

uniform vec3 u_interior;    // linear colour of the mouth interior

out vec4 f_colour;

void main() {
    vec3 c = gl_FrontFacing ? vec3(0.0) : u_interior * (0.5 + 0.5 * v_facing);
    f_colour = vec4(encode_srgb(c), 1.0);
}
