#version 330 core
// Skin that reads as skin on llvmpipe at 120 fps: per-channel wrap diffuse (light bleeds
// further into the shadow in red, a cheap stand-in for subsurface scattering), a broad, weak GGX
// specular (roughness ~0.5, skin's F0 ~0.028), a rim from the back light, hemisphere ambient.
// Back faces are the inside of the head seen through the mouth or the eye openings: a dark,
// warm mouth-interior shade, never the background.

#include "common.glsl"

in vec3 v_position;
in vec3 v_normal;
in vec2 v_tint;

uniform vec3 u_skin;        // linear albedo of skin
uniform vec3 u_lip;         // linear albedo of lips
uniform vec3 u_brow;        // linear albedo of brow hair
uniform vec3 u_interior;    // linear colour of the mouth interior
uniform vec3 u_wrap;        // per-channel wrap, red widest
uniform float u_roughness;
uniform float u_specular;   // specular strength
uniform float u_rim;        // rim strength

out vec4 f_colour;

float ggx(float n_dot_h, float n_dot_l, float n_dot_v, float rough) {
    float a = rough * rough;
    float a2 = a * a;
    float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    float k = (rough + 1.0) * (rough + 1.0) / 8.0;
    float g = n_dot_l / (n_dot_l * (1.0 - k) + k) * n_dot_v / (n_dot_v * (1.0 - k) + k);
    return a2 / (PI * d * d) * g / max(4.0 * n_dot_l * n_dot_v, 1e-3);
}

void main() {
    vec3 v = normalize(u_camera_pos - v_position);
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) {
        // Inside of the head: darker where we look deeper in (grazing), lighter near the opening.
        float facing = abs(dot(n, v));
        f_colour = vec4(encode_srgb(u_interior * (0.45 + 0.55 * facing)), 1.0);
        return;
    }
    vec3 albedo = mix(u_skin, u_lip, v_tint.x);
    albedo = mix(albedo, u_brow, v_tint.y);
    float rough = mix(mix(u_roughness, 0.38, v_tint.x), 0.75, v_tint.y);
    float spec_strength = u_specular * (1.0 + 0.8 * v_tint.x - 0.7 * v_tint.y);

    float n_dot_v = max(dot(n, v), 1e-3);
    vec3 colour = albedo * hemisphere(n);
    for (int i = 0; i < 3; ++i) {
        vec3 l = u_light_dir[i];
        float n_dot_l = dot(n, l);
        vec3 wrapped = clamp((vec3(n_dot_l) + u_wrap) / (1.0 + u_wrap), 0.0, 1.0);
        vec3 diffuse = albedo * wrapped * wrapped;
        float nl = max(n_dot_l, 0.0);
        vec3 h = normalize(l + v);
        float f = 0.028 + 0.972 * pow(1.0 - max(dot(h, v), 0.0), 5.0);
        float spec = nl > 0.0 ? ggx(max(dot(n, h), 0.0), nl, n_dot_v, rough) * f * nl : 0.0;
        colour += u_light_colour[i] * (diffuse + spec_strength * spec);
    }
    // Rim: a thin bright edge where the back light grazes the silhouette.
    float fres = pow(1.0 - n_dot_v, 3.0);
    float back = clamp(dot(n, u_light_dir[2]) + 0.4, 0.0, 1.0);
    colour += u_rim * fres * back * u_light_colour[2] * mix(vec3(1.0), albedo * 2.0, 0.4);

    f_colour = vec4(encode_srgb(tone_map(colour)), 1.0);
}
