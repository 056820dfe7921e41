#version 330 core
// Eyeball: white, slightly pink sclera with faint veins that thicken and redden towards the
// edge, an iris of radial fibres with a lighter collarette and a dark limbal ring, a black
// pupil, and the cornea: a smaller sphere bulging over the iris whose normals carry a sharp
// highlight of the key light and a faint reflection of the room. The socket and upper lid shade
// the ball (it sits behind the eyelids). Colours in linear RGB, sRGB at the end.

#include "common.glsl"

in vec3 v_local;
in vec3 v_world;
in vec3 v_normal;

uniform mat3 u_rotation;
uniform float u_iris_sin;      // iris radius / eyeball radius
uniform float u_pupil;         // pupil radius / iris radius
uniform float u_cornea_z;      // cornea sphere centre on the local z axis (eyeball radii)
uniform vec3 u_iris_inner;     // linear colours
uniform vec3 u_iris_outer;
uniform vec3 u_limbus;
uniform vec3 u_sclera;
uniform vec3 u_forward;        // head forward (world), for the socket shading
uniform float u_seed;          // different veins and fibres per eye

out vec4 f_colour;

void main() {
    vec3 p = normalize(v_local);
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_camera_pos - v_world);

    // Sclera: pinker and veined towards the edge of what the lids show.
    float away = 1.0 - p.z;
    float vn = noise3(p * 7.0 + u_seed) * 0.6 + noise3(p * 19.0 - u_seed) * 0.4;
    float vein = (1.0 - smoothstep(0.0, 0.045, abs(vn - 0.5))) * smoothstep(0.3, 1.1, away);
    vec3 sclera = u_sclera * mix(vec3(1.0), vec3(1.0, 0.80, 0.78), smoothstep(0.25, 1.2, away));
    sclera = mix(sclera, vec3(0.50, 0.07, 0.06), 0.45 * vein);

    // Iris: rho 0 at the centre, 1 at the limbus; phi around the axis.
    float rho = length(p.xy) / u_iris_sin;
    float aa = max(fwidth(rho), 1e-3);
    float phi = atan(p.y, p.x);
    vec2 ring = vec2(cos(phi), sin(phi));
    float fibres = noise3(vec3(ring * 24.0, rho * 2.0 + u_seed)) * 0.55
                 + noise3(vec3(ring * 65.0, rho * 4.0 - u_seed)) * 0.45;
    vec3 iris = mix(u_iris_inner, u_iris_outer, smoothstep(u_pupil + 0.12, 0.8, rho));
    iris *= 0.45 + 1.1 * fibres;
    iris *= 1.0 + 0.35 * exp(-pow((rho - (u_pupil + 0.18)) * 9.0, 2.0));  // collarette
    iris = mix(iris, u_limbus, smoothstep(0.70, 0.97, rho));
    iris = mix(vec3(0.004), iris, smoothstep(u_pupil - aa, u_pupil + aa, rho));
    float in_iris = step(0.0, p.z) * (1.0 - smoothstep(1.0 - aa, 1.0 + aa, rho));
    vec3 albedo = mix(sclera, iris, in_iris);

    // Socket and lid shading: darker away from the opening and under the upper lid.
    float socket = mix(0.3, 1.0, smoothstep(-0.1, 0.8, dot(n, u_forward)));
    float lid = 1.0 - 0.5 * smoothstep(0.05, 0.45, n.y);
    float occlusion = socket * lid;

    // The cornea: a sphere over the iris, blended into the ball just outside the limbus.
    vec3 nc_local = normalize(p - vec3(0.0, 0.0, u_cornea_z));
    float on_cornea = step(0.0, p.z) * (1.0 - smoothstep(1.0, 1.15, rho));
    vec3 nc = normalize(mix(n, u_rotation * nc_local, on_cornea));

    vec3 colour = albedo * hemisphere(n) * occlusion;
    for (int i = 0; i < 3; ++i) {
        vec3 l = u_light_dir[i];
        float wrapped = clamp((dot(n, l) + 0.25) / 1.25, 0.0, 1.0);
        colour += u_light_colour[i] * albedo * wrapped * occlusion;
    }
    // Wet surface: a sharp corneal highlight of the key light, a broader one on the sclera.
    vec3 h = normalize(u_light_dir[0] + v);
    float sharp = pow(max(dot(nc, h), 0.0), 900.0) * 14.0 * on_cornea;
    float broad = pow(max(dot(n, h), 0.0), 90.0) * 0.25;
    vec3 hf = normalize(u_light_dir[1] + v);
    sharp += pow(max(dot(nc, hf), 0.0), 900.0) * 3.0 * on_cornea;
    float fres = 0.02 + 0.98 * pow(1.0 - max(dot(nc, v), 0.0), 5.0);
    colour += (sharp + broad * (1.0 - on_cornea)) * u_light_colour[0] * mix(1.0, lid, 0.8);
    colour += fres * u_sky * 1.5 * lid;

    f_colour = vec4(encode_srgb(tone_map(colour)), 1.0);
}
