#version 330 core
// Crowns of both dental arches in one draw, the lower ones moved by the jaw's rigid motion, lit
// per vertex (see mouth.vert for why). Ivory enamel: warmer and a
// little darker at the neck (dentine shows through the thinner enamel there), translucent and
// faintly blue-grey at the biting edge (``in_shade`` runs from the neck, 0, to the edge, 1), a
// soft wrap diffuse for the light scattered inside the tooth, the warm light thrown back by
// the mouth's walls, and a weak highlight of wet enamel. Teeth sit in the dark of the mouth:
// their light dies away behind the opening like the mucosa's (rest positions: the lower teeth
// stay near the opening as the jaw carries them and the lower lip down together). Per vertex,
// encoded to sRGB here: see mouth.vert.

#include "common.glsl"

in vec3 in_position;
in vec3 in_normal;
in float in_shade;
in float in_jaw;               // 1: a lower tooth, moved by the jaw

uniform mat4 u_view_proj;
uniform mat4 u_jaw;
uniform vec3 u_enamel;         // linear
uniform vec3 u_neck;
uniform vec3 u_edge;
uniform vec3 u_bounce;         // warm light thrown back by the mouth's walls
uniform float u_open_z;
uniform float u_reach;

out vec3 v_colour;

void main() {
    mat4 model = in_jaw > 0.5 ? u_jaw : mat4(1.0);
    vec4 world = model * vec4(in_position, 1.0);
    vec3 n = normalize(mat3(model) * in_normal);
    vec3 v = normalize(u_camera_pos - world.xyz);
    float behind = max(u_open_z - in_position.z, 0.0) / u_reach;
    float light = 1.0 / (1.0 + behind * behind * 1.5);
    vec3 albedo = mix(u_neck, u_enamel, smoothstep(0.0, 0.45, in_shade));
    albedo = mix(albedo, u_edge, smoothstep(0.78, 1.0, in_shade) * 0.6);
    float facing = clamp(dot(n, v), 0.0, 1.0);
    vec3 c = albedo * (hemisphere(n) * 2.0 + u_bounce);
    for (int i = 0; i < 2; ++i) {
        float wrapped = clamp((dot(n, u_light_dir[i]) + 0.35) / 1.35, 0.0, 1.0);
        c += u_light_colour[i] * albedo * wrapped * 0.8;
    }
    c *= (0.45 + 0.55 * facing) * light;
    float s = max(dot(n, normalize(u_light_dir[0] + v)), 0.0);
    s *= s; s *= s; s *= s; s *= s; s *= s;                    // ^32
    v_colour = encode_srgb(tone_map(c + 0.35 * s * light * u_light_colour[0]));
    gl_Position = u_view_proj * world;
}
