#version 330 core
// The face drawn at a lower render scale, brought up to the frame's size with a Catmull-Rom
// (bicubic, a = -0.5) filter: sharper than bilinear (which blurs a 0.75 scale visibly) without
// ringing a viewer notices at skin contrasts. Nine bilinear fetches give the sixteen taps: the
// two middle taps of each axis have weights of one sign, so one bilinear fetch between them
// at the ratio of their weights returns their weighted sum (the usual trick, e.g. in TAA
// resolves). The destination pixel's centre maps to the source by the size ratio, so the
// filter needs no vertex data and the scissor box limits it to the face's rectangle.
// BILINEAR: one fetch instead of nine, for software rasterisers, where each texture read over
// the face's rectangle costs about as much as drawing the face (scripts/profile_skin.py).

uniform sampler2D u_image;
uniform vec2 u_src_size;    // the scaled texture, texels
uniform vec2 u_dst_size;    // the destination, pixels

out vec4 f_colour;

void main() {
#ifdef BILINEAR
    f_colour = vec4(texture(u_image, gl_FragCoord.xy / u_dst_size).rgb, 1.0);
    return;
#endif
    vec2 pos = gl_FragCoord.xy / u_dst_size * u_src_size;
    vec2 tc1 = floor(pos - 0.5) + 0.5;
    vec2 f = pos - tc1;
    vec2 w0 = f * (-0.5 + f * (1.0 - 0.5 * f));
    vec2 w1 = 1.0 + f * f * (-2.5 + 1.5 * f);
    vec2 w2 = f * (0.5 + f * (2.0 - 1.5 * f));
    vec2 w3 = f * f * (-0.5 + 0.5 * f);
    vec2 w12 = w1 + w2;
    vec2 t0 = (tc1 - 1.0) / u_src_size;
    vec2 t3 = (tc1 + 2.0) / u_src_size;
    vec2 t12 = (tc1 + w2 / w12) / u_src_size;
    vec3 c = (texture(u_image, vec2(t0.x, t0.y)).rgb * w0.x
              + texture(u_image, vec2(t12.x, t0.y)).rgb * w12.x
              + texture(u_image, vec2(t3.x, t0.y)).rgb * w3.x) * w0.y
           + (texture(u_image, vec2(t0.x, t12.y)).rgb * w0.x
              + texture(u_image, vec2(t12.x, t12.y)).rgb * w12.x
              + texture(u_image, vec2(t3.x, t12.y)).rgb * w3.x) * w12.y
           + (texture(u_image, vec2(t0.x, t3.y)).rgb * w0.x
              + texture(u_image, vec2(t12.x, t3.y)).rgb * w12.x
              + texture(u_image, vec2(t3.x, t3.y)).rgb * w3.x) * w3.y;
    f_colour = vec4(clamp(c, 0.0, 1.0), 1.0);
}
