// Shared by the skin and eye shaders: the light rig's uniforms, sRGB output, small noise.
// Everything is lit in linear RGB; encode_srgb is the last step of every fragment shader.

uniform vec3 u_light_dir[3];     // key, fill, back: world directions towards the lights
uniform vec3 u_light_colour[3];  // linear colour times intensity
uniform vec3 u_sky;              // hemisphere ambient from above
uniform vec3 u_ground;           // and from below
uniform vec3 u_camera_pos;       // world position of the camera

const float PI = 3.14159265;

// Linear to sRGB without pow (three square roots, within half an 8-bit step of the exact
// curve; Ian Taylor's fit): pow costs llvmpipe a few ms per frame at 1280x720.
vec3 encode_srgb(vec3 linear) {
    vec3 c = clamp(linear, 0.0, 1.0);
    vec3 s1 = sqrt(c);
    vec3 s2 = sqrt(s1);
    vec3 s3 = sqrt(s2);
    return clamp(0.662002687 * s1 + 0.684122060 * s2 - 0.323583601 * s3 - 0.0225411470 * c, 0.0, 1.0);
}

// Gentle shoulder so bright highlights roll off instead of clipping to flat white.
vec3 tone_map(vec3 c) {
    return c / (1.0 + 0.25 * max(max(c.r, c.g), c.b));
}

vec3 hemisphere(vec3 n) {
    return mix(u_ground, u_sky, 0.5 + 0.5 * n.y);
}

float hash13(vec3 p) {
    p = fract(p * 0.1031);
    p += dot(p, p.zyx + 31.32);
    return fract((p.x + p.y) * p.z);
}

// Value noise in 0..1, smooth, one octave.
float noise3(vec3 p) {
    vec3 i = floor(p);
    vec3 f = fract(p);
    f = f * f * (3.0 - 2.0 * f);
    float a = mix(hash13(i), hash13(i + vec3(1, 0, 0)), f.x);
    float b = mix(hash13(i + vec3(0, 1, 0)), hash13(i + vec3(1, 1, 0)), f.x);
    float c = mix(hash13(i + vec3(0, 0, 1)), hash13(i + vec3(1, 0, 1)), f.x);
    float d = mix(hash13(i + vec3(0, 1, 1)), hash13(i + vec3(1, 1, 1)), f.x);
    return mix(mix(a, b, f.y), mix(c, d, f.y), f.z);
}
