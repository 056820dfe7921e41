// The skin's lighting, shared by skin.vert (per vertex, everywhere) and skin.frag (per pixel,
// only at the wrinkles' inner feet, shaded with their triangle's own normal: paper 4's fix).
// Linear RGB: hemisphere ambient; per-channel wrap diffuse for the key and fill lights (red
// light wraps furthest into the shadow: a cheap subsurface look with a reddish terminator); the
// back light where it grazes the edges, and a rim; a broad, weak GGX specular (roughness ~0.5,
// skin's F0 0.028, Schlick Fresnel), glossier on the lips, matte on the brows. Needs common.glsl.

uniform vec3 u_skin;        // linear albedos
uniform vec3 u_flush;       // redder skin of cheeks, nose, ears
uniform vec3 u_lip;
uniform vec3 u_brow;
uniform vec3 u_wrap;        // per-channel wrap, red widest
uniform float u_roughness;  // GGX roughness of skin
uniform float u_specular;   // specular strength
uniform float u_rim;        // rim strength

float ggx_specular(vec3 n, vec3 v, vec3 l, float rough) {
    float n_dot_l = max(dot(n, l), 0.0);
    float n_dot_v = max(dot(n, v), 1e-3);
    vec3 h = normalize(l + v);
    float n_dot_h = max(dot(n, h), 0.0);
    float a = rough * rough;
    float a2 = a * a;
    float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    float k = (rough + 1.0) * (rough + 1.0) / 8.0;
    float g = n_dot_l / (n_dot_l * (1.0 - k) + k) * n_dot_v / (n_dot_v * (1.0 - k) + k);
    float e = 1.0 - max(dot(h, v), 0.0);
    float fresnel = 0.028 + 0.972 * e * e * e * e * e;
    return a2 / (PI * d * d) * g * fresnel / (4.0 * n_dot_v) ;  // times n.l / (4 n.l n.v)
}

// Radiance of the skin (skin) and of the brow (brow) at unit normal n, unit view direction v,
// for the tint (lip weight, brow across, brow beyond, flush weight).
void skin_shade(vec3 n, vec3 v, vec4 tint, out vec3 skin, out vec3 brow_shade) {
    vec3 albedo = mix(mix(u_skin, u_flush, tint.w), u_lip, tint.x);
    float brow = 1.0 - smoothstep(0.6, 1.0, length(tint.yz));
    float rough = mix(mix(u_roughness, 0.35, tint.x), 0.8, brow);
    float spec = u_specular * (1.0 + 0.6 * tint.x - 0.8 * brow);

    // Light arriving (diffuse, without albedo) and reflected specularly, so that the skin and
    // the brow radiance share one evaluation of the lights.
    vec3 diffuse = hemisphere(n);
    vec3 specular = vec3(0.0);
    for (int i = 0; i < 2; ++i) {   // key and fill wrap around the terminator
        vec3 l = u_light_dir[i];
        vec3 wrapped = clamp((vec3(dot(n, l)) + u_wrap) / (1.0 + u_wrap), 0.0, 1.0);
        diffuse += u_light_colour[i] * wrapped * wrapped;
        specular += u_light_colour[i] * ggx_specular(n, v, l, rough);
    }
    // The back light only grazes the edges it can reach (plain Lambert), plus the rim.
    vec3 lb = u_light_dir[2];
    diffuse += u_light_colour[2] * max(dot(n, lb), 0.0);
    specular += u_light_colour[2] * ggx_specular(n, v, lb, rough);
    float edge = 1.0 - clamp(dot(n, v), 0.0, 1.0);
    float back = clamp(dot(n, lb) + 0.4, 0.0, 1.0);
    vec3 rim = u_rim * edge * edge * edge * back * u_light_colour[2];

    skin = albedo * diffuse + spec * specular + rim * mix(vec3(1.0), 2.0 * albedo, 0.4);
    brow_shade = u_brow * diffuse + spec * specular + rim * mix(vec3(1.0), 2.0 * u_brow, 0.4);
}
