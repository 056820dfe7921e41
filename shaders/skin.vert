#version 330 core
// Skin, lit per vertex (skin_light.glsl); the fragment shader only tone-maps and encodes sRGB,
// except at the wrinkles' inner feet (in_facet > 0), where it lights again with the triangle's
// own normal (paper 4's shading fix, see skin.frag).
//
// Why per vertex: on llvmpipe the cost of a 4x MSAA frame at 1280x720 is dominated by per-
// triangle setup and per-pixel work, both of which grow with what the fragment stage needs;
// the head's ~2,700 vertices make every lighting term here nearly free, and one interpolated
// colour keeps the live app above 120 fps. The terms are smooth over a triangle of the head
// (the specular lobe is broad), so Gouraud interpolation shows no facets.

#include "common.glsl"
#include "skin_light.glsl"

in vec3 in_position;
in vec3 in_normal;
in float in_facet;      // 0..1: how much of its triangle's own normal this corner takes (wrinkles)
in vec4 in_tint;        // lip weight, brow across, brow beyond (FaceMesh.tint), flush weight (complexion.py)
in vec3 in_rest;        // rest x, y (cm) and the brow strands' weight (brow_hair.glsl; FaceRenderer)

uniform mat4 u_view_proj;

out vec4 v_shade;       // rgb: linear radiance of the skin; a: |n.v| (shades the inside of the head)
out vec3 v_brow_shade;  // linear radiance with the brow's albedo
out vec2 v_brow;        // brow coordinates: the band is drawn per pixel where their length < 1
out float v_facet;      // the facet weight, and what skin.frag needs to light a crease:
out vec3 v_position;    // world position (its screen derivatives give the triangle's normal)
out vec4 v_tint;
out vec3 v_rest;

void main() {
    vec3 n = normalize(in_normal);
    vec3 v = normalize(u_camera_pos - in_position);
    vec3 skin, brow;
    skin_shade(n, v, in_tint, skin, brow);
    v_shade = vec4(skin, abs(dot(n, v)));
    v_brow_shade = brow;
    v_brow = in_tint.yz;
    v_facet = in_facet;
    v_position = in_position;
    v_tint = in_tint;
    v_rest = in_rest;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
