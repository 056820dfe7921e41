#version 330 core
// Back faces of the skin, the inside of the head seen through the mouth or the eye openings:
// a dark, slightly warm mouth-interior shade, never the background; through the eye openings
// the caruncle's pink (inside.glsl).

#include "common.glsl"
#include "inside.glsl"

in float v_facing;
in vec3 v_position;

out vec4 f_colour;

void main() {
    vec3 c = gl_FrontFacing ? vec3(0.0) : inside_colour(v_position, v_facing);
    f_colour = vec4(encode_srgb(c), 1.0);
}
