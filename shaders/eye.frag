#version 330 core
// Eyeball: white, slightly pink sclera with faint veins that thicken and redden towards the
// edge, an iris of radial fibres with a lighter collarette and a dark limbal ring, a black
// pupil, and the cornea: a smaller sphere bulging over the iris whose normals carry a sharp
// highlight of the key light and a faint reflection of the room. The socket and upper lid shade
// the ball (it sits behind the eyelids). Colours in linear RGB, sRGB at the end.
// Written for llvmpipe: no atan or pow (powers by repeated squaring), two noise lookups.

#include "common.glsl"

in vec3 v_local;

uniform mat3 u_rotation;       // gaze rotation (head space)
uniform vec3 u_centre;         // eye centre, cm
uniform float u_radius;        // eyeball radius, cm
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

float pow64(float x) {
    x *= x; x *= x; x *= x; x *= x; x *= x; return x * x;
}

float pow1024(float x) {
    x = pow64(x); x *= x; x *= x; x *= x; return x * x;
}

void main() {
    vec3 p = normalize(v_local);
    vec3 n = u_rotation * p;
    vec3 v = normalize(u_camera_pos - (u_centre + u_radius * n));
    float front = step(0.0, p.z);

    // Iris coordinates: rho 0 at the centre, 1 at the limbus; ring the direction around the axis.
    float r_xy = length(p.xy);
    float rho = r_xy / u_iris_sin;
    float aa = max(fwidth(rho), 1e-3);
    vec2 ring = p.xy / max(r_xy, 1e-6);

    // One noise lookup serves both: radial fibres in the iris (fast around, slow outwards),
    // thin veins in the sclera (the noise's 0.5 level set, on the ball's surface).
    vec3 q = mix(p * 8.0 + u_seed, vec3(ring * 26.0, rho * 2.2 + u_seed), step(rho, 1.1) * front);
    float nz = noise3(q) * 0.6 + noise3(q * 2.7 + 5.0) * 0.4;

    float away = 1.0 - p.z;
    float vein = (1.0 - smoothstep(0.0, 0.05, abs(nz - 0.5))) * smoothstep(0.3, 1.1, away);
    vec3 sclera = u_sclera * mix(vec3(1.0), vec3(1.0, 0.80, 0.78), smoothstep(0.25, 1.2, away));
    sclera = mix(sclera, vec3(0.50, 0.07, 0.06), 0.4 * vein);

    vec3 iris = mix(u_iris_inner, u_iris_outer, smoothstep(u_pupil + 0.12, 0.8, rho));
    iris *= 0.45 + 1.1 * nz;
    float collar = (rho - u_pupil - 0.18) * 9.0;
    iris *= 1.0 + 0.35 / (1.0 + collar * collar);                       // lighter collarette
    iris = mix(iris, u_limbus, smoothstep(0.70, 0.97, rho));           // limbal ring
    iris = mix(vec3(0.004), iris, smoothstep(u_pupil - aa, u_pupil + aa, rho));
    float in_iris = front * (1.0 - smoothstep(1.0 - aa, 1.0 + aa, rho));
    vec3 albedo = mix(sclera, iris, in_iris);

    // Socket and lid shading: darker away from the opening and under the upper lid, whose
    // shadow falls on the top of the ball and the top of the iris. Towards the corners the
    // shadowed ball turns to the warm pink of the conjunctiva.
    float open_to_room = smoothstep(0.0, 0.85, dot(n, u_forward));
    float lid = 1.0 - 0.65 * smoothstep(-0.05, 0.4, n.y);
    vec3 occlusion = mix(vec3(0.32, 0.15, 0.13), vec3(1.0), open_to_room) * lid;

    // The cornea: a sphere over the iris, blended into the ball just outside the limbus.
    float on_cornea = front * (1.0 - smoothstep(1.0, 1.15, rho));
    vec3 nc = normalize(mix(n, u_rotation * normalize(p - vec3(0.0, 0.0, u_cornea_z)), on_cornea));

    vec3 colour = albedo * hemisphere(n) * occlusion;
    for (int i = 0; i < 2; ++i) {
        float wrapped = clamp((dot(n, u_light_dir[i]) + 0.25) / 1.25, 0.0, 1.0);
        colour += u_light_colour[i] * albedo * wrapped * occlusion * 0.8;
    }
    // Wet surface: a sharp corneal glint of the key (and a smaller one of the fill), a broad
    // sheen on the sclera.
    float hk = max(dot(nc, normalize(u_light_dir[0] + v)), 0.0);
    float hf = max(dot(nc, normalize(u_light_dir[1] + v)), 0.0);
    float f1024 = pow1024(hf);
    float glint = pow1024(hk) * 14.0 + f1024 * f1024 * 2.0;                 // ^1024, ^2048
    float sheen = pow64(max(dot(n, normalize(u_light_dir[0] + v)), 0.0)) * 0.25;
    float e = 1.0 - max(dot(nc, v), 0.0);
    float fresnel = 0.02 + 0.98 * e * e * e * e * e;
    colour += (glint * on_cornea + sheen * (1.0 - on_cornea)) * u_light_colour[0] * mix(1.0, lid, 0.8);
    colour += fresnel * u_sky * 1.5 * lid * open_to_room;

    f_colour = vec4(encode_srgb(tone_map(colour)), 1.0);
}
