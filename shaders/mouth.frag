#version 330 core
// Mucosa, gums and tongue: wet, red and dark. Light reaches the inside of a mouth only through
// its opening, so everything is darkened with its distance behind the lips (u_open_z, the
// seam's depth; measured before the jaw's motion, which carries lower parts and lower lip
// together) and, on the cavity walls, with how deep into the bag it lies; the lips' inner
// surface next to the seam keeps the lip colour. A tight specular lobe of the key light gives
// the wet sheen. Both faces are lit (the cavity is seen from inside).

#include "common.glsl"

in vec3 v_world;
in vec3 v_rest;
in vec3 v_normal;
in float v_depth;

uniform vec3 u_albedo;         // linear
uniform vec3 u_rim_albedo;     // the lips' inner surface, at depth 0
uniform float u_gloss;         // strength of the wet highlight
uniform float u_open_z;        // z of the mouth opening
uniform float u_reach;         // cm behind the opening over which light dies away

out vec4 f_colour;

void main() {
    vec3 n = normalize(gl_FrontFacing ? v_normal : -v_normal);
    vec3 v = normalize(u_camera_pos - v_world);
    float behind = max(u_open_z - v_rest.z, 0.0) / u_reach;
    float light = 1.0 / (1.0 + behind * behind * 1.5);
    light *= 1.0 - 0.75 * smoothstep(0.05, 0.7, v_depth);
    vec3 albedo = mix(u_rim_albedo, u_albedo, smoothstep(0.0, 0.22, v_depth));
    float facing = clamp(dot(n, v), 0.0, 1.0);
    float key = clamp((dot(n, u_light_dir[0]) + 0.4) / 1.4, 0.0, 1.0);
    vec3 c = albedo * (0.25 + 0.55 * facing + 0.35 * key * u_light_colour[0]) * light;
    vec3 h = normalize(u_light_dir[0] + v);
    float s = max(dot(n, h), 0.0);
    s *= s; s *= s; s *= s; s *= s; s *= s; s *= s;          // ^64
    c += u_gloss * s * u_light_colour[0] * light * light;
    f_colour = vec4(encode_srgb(tone_map(c)), 1.0);
}
