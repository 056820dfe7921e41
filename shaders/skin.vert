#version 330 core
// Skin, lit per vertex for the slowly varying terms (skin_light.glsl). These change little
// across a triangle of the head, and computing them here leaves the fragment shader only the
// specular, which is what keeps 1280x720 with 4x MSAA fast on llvmpipe. Positions and normals
// arrive in world space (the solver's output); the tint is static; the facet weight is the
// wrinkles' shading fix (0 almost everywhere, see skin.frag).

#include "common.glsl"
#include "skin_light.glsl"

in vec3 in_position;
in vec3 in_normal;
in float in_facet;      // 0..1: how much of its triangle's own normal this corner takes
in vec2 in_tint;        // lip weight, brow weight (FaceMesh.tint)

uniform mat4 u_view_proj;
uniform float u_specular;   // specular strength

out vec3 v_normal;
out vec3 v_diffuse;     // linear radiance of everything but the specular
out float v_specular;   // specular weight: strength, lip gloss, brow matte, Fresnel
out float v_facing;     // |n.v|, shades the inside of the head when seen through an opening
out vec3 v_position;    // world position, for the triangle's normal where v_facet > 0
out vec3 v_albedo;
out float v_facet;

void main() {
    vec3 n = normalize(in_normal);
    vec3 v = normalize(u_camera_pos - in_position);
    vec3 albedo = skin_albedo(in_tint);
    float edge = 1.0 - clamp(dot(n, v), 0.0, 1.0);
    float e2 = edge * edge;
    float fresnel = 0.028 + 0.972 * e2 * e2 * edge;
    v_specular = u_specular * (fresnel / 0.028) * (1.0 + 0.8 * in_tint.x - 0.7 * in_tint.y);
    v_diffuse = skin_diffuse(n, v, albedo);
    v_facing = abs(dot(n, v));
    v_normal = in_normal;
    v_position = in_position;
    v_albedo = albedo;
    v_facet = in_facet;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
