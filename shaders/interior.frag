#version 330 core
// Back faces of the skin, the inside of the head seen through the mouth or the eye openings:
// a dark, slightly warm mouth-interior shade, never the background. Seen through an eye opening
// (the view ray passes near an eye centre) it is the pink of the caruncle and the conjunctiva,
// which fill the inner canthus past the eyeball, where a dark wedge showed.

#include "common.glsl"

in float v_facing;
in vec3 v_position;

uniform vec3 u_interior;    // linear colour of the mouth interior
uniform vec3 u_caruncle;    // linear colour of the caruncle
uniform vec3 u_eye_right;   // eye centres (far away for a mesh without eyes)
uniform vec3 u_eye_left;

out vec4 f_colour;

float ray_distance(vec3 centre, vec3 dir) {
    return length(cross(centre - u_camera_pos, dir));
}

void main() {
    vec3 dir = normalize(v_position - u_camera_pos);
    float d = min(ray_distance(u_eye_right, dir), ray_distance(u_eye_left, dir));
    float eye = 1.0 - smoothstep(1.9, 2.5, d);
    vec3 mouth = u_interior * (0.5 + 0.5 * v_facing);
    vec3 caruncle = u_caruncle * (0.6 + 0.4 * v_facing);
    vec3 c = gl_FrontFacing ? vec3(0.0) : mix(mouth, caruncle, eye);
    f_colour = vec4(encode_srgb(c), 1.0);
}
