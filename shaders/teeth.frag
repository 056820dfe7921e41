#version 330 core
// Ivory enamel: warmer and a little darker at the neck (dentine shows through the thinner
// enamel there), translucent and faintly blue-grey at the biting edge, a soft wrap diffuse for
// the light scattered inside the tooth, and a sharp, weak highlight of wet enamel. Teeth sit in
// the dark of the mouth: their light dies away behind the lips (u_open_z) like the mucosa's,
// and the gaps between crowns darken by how much their normal turns away from the viewer.
// Positions for the depth are taken before the jaw's motion (the lower teeth stay near the
// opening as the jaw carries them and the lower lip down together).

#include "common.glsl"

in vec3 v_world;
in vec3 v_rest;
in vec3 v_normal;
in float v_shade;

uniform vec3 u_enamel;         // linear
uniform vec3 u_neck;
uniform vec3 u_edge;
uniform float u_open_z;
uniform float u_reach;
uniform vec3 u_bounce;         // warm light thrown back by the mouth's walls

out vec4 f_colour;

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_camera_pos - v_world);
    float behind = max(u_open_z - v_rest.z, 0.0) / u_reach;
    float light = 1.0 / (1.0 + behind * behind * 1.5);
    vec3 albedo = mix(u_neck, u_enamel, smoothstep(0.0, 0.45, v_shade));
    albedo = mix(albedo, u_edge, smoothstep(0.78, 1.0, v_shade) * 0.6);
    float facing = clamp(dot(n, v), 0.0, 1.0);
    vec3 c = albedo * (hemisphere(n) * 2.0 + u_bounce);
    for (int i = 0; i < 2; ++i) {
        float wrapped = clamp((dot(n, u_light_dir[i]) + 0.35) / 1.35, 0.0, 1.0);
        c += u_light_colour[i] * albedo * wrapped * 0.8;
    }
    c *= (0.45 + 0.55 * facing) * light;
    vec3 h = normalize(u_light_dir[0] + v);
    float s = max(dot(n, h), 0.0);
    s *= s; s *= s; s *= s; s *= s; s *= s; s *= s; s *= s;   // ^128
    c += 0.5 * s * u_light_colour[0] * light;
    f_colour = vec4(encode_srgb(tone_map(c)), 1.0);
}
