#version 330 core
// Skin, per pixel: a broad, weak specular (normalised Blinn-Phong with exponent 32, about GGX
// roughness 0.5, skin's F0 0.028 folded into the per-vertex weight) from the key and the back
// light, added to the per-vertex diffuse, then the sRGB encoding. The half vectors use the
// camera's direction rather than the per-pixel one (the head spans a few degrees of view).
// Back faces (the inside of the head) take the mouth-interior shade here too, so the program is
// correct on its own with culling off; FaceRenderer draws them with interior.frag instead.

#include "common.glsl"

in vec3 v_normal;
in vec3 v_diffuse;
in float v_specular;
in float v_facing;

uniform vec3 u_interior;    // linear colour of the mouth interior

out vec4 f_colour;

float lobe(vec3 n, vec3 h) {
    float k = max(dot(n, h), 0.0);
    k *= k; k *= k; k *= k; k *= k; k *= k;   // ^32
    return k * (40.0 / (8.0 * PI));           // (n + 8) / (8 pi) normalisation
}

void main() {
    vec3 n = v_normal * inversesqrt(max(dot(v_normal, v_normal), 1e-12));
    if (!gl_FrontFacing) {
        // Inside of the head: darker where the inner wall is seen at a grazing angle.
        f_colour = vec4(encode_srgb(u_interior * (0.5 + 0.5 * v_facing)), 1.0);
        return;
    }
    vec3 spec = lobe(n, u_light_half[0]) * u_light_colour[0] + lobe(n, u_light_half[2]) * u_light_colour[2];
    f_colour = vec4(encode_srgb(tone_map(v_diffuse + 0.028 * v_specular * spec)), 1.0);
}
