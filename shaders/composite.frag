#version 330 core
// Resolve and composite in one pass: the mean of this pixel's samples of the face (colour
// premultiplied by coverage, since uncovered samples were cleared to transparent black; alpha
// the fraction covered), blended over the backdrop already in the framebuffer with
// ONE, ONE_MINUS_SRC_ALPHA. Same result as resolving face and backdrop samples together.

uniform sampler2DMS u_samples_tex;
uniform int u_samples;

out vec4 f_colour;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < u_samples; ++i) {
        sum += texelFetch(u_samples_tex, pixel, i);
    }
    f_colour = sum / float(u_samples);
}
