// The skin's diffuse terms, shared by skin.vert (per vertex, everywhere) and skin.frag (per
// pixel, only where a wrinkle's inner foot is shaded with its triangle's normal, paper 4):
// hemisphere ambient, per-channel wrap diffuse for key, fill and back light (red light wraps
// furthest into the shadow: a cheap subsurface look with a reddish terminator) and the rim.
// Needs common.glsl.

uniform vec3 u_skin;        // linear albedos
uniform vec3 u_lip;
uniform vec3 u_brow;
uniform vec3 u_wrap;        // per-channel wrap, red widest
uniform float u_rim;        // rim strength

vec3 skin_albedo(vec2 tint) {
    return mix(mix(u_skin, u_lip, tint.x), u_brow, tint.y);
}

vec3 skin_diffuse(vec3 n, vec3 v, vec3 albedo) {
    vec3 colour = albedo * hemisphere(n);
    for (int i = 0; i < 3; ++i) {
        vec3 wrapped = clamp((vec3(dot(n, u_light_dir[i])) + u_wrap) / (1.0 + u_wrap), 0.0, 1.0);
        colour += u_light_colour[i] * albedo * wrapped * wrapped;
    }
    float edge = 1.0 - clamp(dot(n, v), 0.0, 1.0);
    float back = clamp(dot(n, u_light_dir[2]) + 0.4, 0.0, 1.0);
    colour += u_rim * edge * edge * edge * back * u_light_colour[2] * mix(vec3(1.0), 2.0 * albedo, 0.4);
    return colour;
}
