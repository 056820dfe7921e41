#version 330 core
// Skin, lit per vertex for the slowly varying terms: hemisphere ambient, per-channel wrap
// diffuse for key, fill and back light (red light wraps furthest into the shadow: a cheap
// subsurface look with a reddish terminator) and the rim. These change little across a
// triangle of the head, and computing them here leaves the fragment shader only the specular,
// which is what keeps 1280x720 with 4x MSAA fast on llvmpipe. Positions and normals arrive in
// world space (the solver's output); the tint is static.

#include "common.glsl"

in vec3 in_position;
in vec3 in_normal;
in vec2 in_tint;        // lip weight, brow weight (FaceMesh.tint)

uniform mat4 u_view_proj;
uniform vec3 u_skin;        // linear albedos
uniform vec3 u_lip;
uniform vec3 u_brow;
uniform vec3 u_wrap;        // per-channel wrap, red widest
uniform float u_specular;   // specular strength
uniform float u_rim;        // rim strength

out vec3 v_normal;
out vec3 v_diffuse;     // linear radiance of everything but the specular
out float v_specular;   // specular weight: strength, lip gloss, brow matte, Fresnel
out float v_facing;     // |n.v|, shades the inside of the head when seen through an opening

void main() {
    vec3 n = normalize(in_normal);
    vec3 v = normalize(u_camera_pos - in_position);
    vec3 albedo = mix(mix(u_skin, u_lip, in_tint.x), u_brow, in_tint.y);
    vec3 colour = albedo * hemisphere(n);
    for (int i = 0; i < 3; ++i) {
        vec3 wrapped = clamp((vec3(dot(n, u_light_dir[i])) + u_wrap) / (1.0 + u_wrap), 0.0, 1.0);
        colour += u_light_colour[i] * albedo * wrapped * wrapped;
    }
    float n_dot_v = clamp(dot(n, v), 0.0, 1.0);
    float edge = 1.0 - n_dot_v;
    float back = clamp(dot(n, u_light_dir[2]) + 0.4, 0.0, 1.0);
    colour += u_rim * edge * edge * edge * back * u_light_colour[2] * mix(vec3(1.0), 2.0 * albedo, 0.4);

    float e2 = edge * edge;
    float fresnel = 0.028 + 0.972 * e2 * e2 * edge;
    v_specular = u_specular * (fresnel / 0.028) * (1.0 + 0.8 * in_tint.x - 0.7 * in_tint.y);
    v_diffuse = colour;
    v_facing = abs(dot(n, v));
    v_normal = in_normal;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
