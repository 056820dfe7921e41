#version 330 core
// Skin, per pixel: a broad, weak specular (normalised Blinn-Phong with exponent 32, about GGX
// roughness 0.5, skin's F0 0.028 folded into the per-vertex weight) from the key and the back
// light, added to the per-vertex diffuse, then the sRGB encoding. The half vectors use the
// camera's direction rather than the per-pixel one (the head spans a few degrees of view).
// Back faces (the inside of the head) take the mouth-interior shade here too, so the program is
// correct on its own with culling off; FaceRenderer draws them with interior.frag instead.
// Wrinkles' inner feet (v_facet > 0, paper 4's shading fix): the triangle's own normal, from the
// screen derivatives of the position, is blended in by the interpolated facet weight and the
// diffuse is recomputed with it, so the crease between two bumps shows instead of being averaged
// away. Elsewhere (almost every pixel) this costs one comparison.

#include "common.glsl"
#include "skin_light.glsl"

in vec3 v_normal;
in vec3 v_diffuse;
in float v_specular;
in float v_facing;
in vec3 v_position;
in vec3 v_albedo;
in float v_facet;

uniform vec3 u_interior;    // linear colour of the mouth interior

out vec4 f_colour;

float lobe(vec3 n, vec3 h) {
    float k = max(dot(n, h), 0.0);
    k *= k; k *= k; k *= k; k *= k; k *= k;   // ^32
    return k * (40.0 / (8.0 * PI));           // (n + 8) / (8 pi) normalisation
}

void main() {
    vec3 n = v_normal * inversesqrt(max(dot(v_normal, v_normal), 1e-12));
    vec3 dx = dFdx(v_position);     // outside any branch: derivatives need uniform control flow
    vec3 dy = dFdy(v_position);
    if (!gl_FrontFacing) {
        // Inside of the head: darker where the inner wall is seen at a grazing angle.
        f_colour = vec4(encode_srgb(u_interior * (0.5 + 0.5 * v_facing)), 1.0);
        return;
    }
    vec3 diffuse = v_diffuse;
    if (v_facet > 0.002) {
        vec3 to_camera = u_camera_pos - v_position;
        vec3 own = normalize(cross(dx, dy));
        own = dot(own, to_camera) < 0.0 ? -own : own;       // a front face faces the camera
        float w = clamp(v_facet, 0.0, 1.0);
        diffuse = mix(v_diffuse, skin_diffuse(own, normalize(to_camera), v_albedo), w);
        n = normalize(mix(n, own, w));
    }
    vec3 spec = lobe(n, u_light_half[0]) * u_light_colour[0] + lobe(n, u_light_half[2]) * u_light_colour[2];
    f_colour = vec4(encode_srgb(tone_map(diffuse + 0.028 * v_specular * spec)), 1.0);
}
