#version 330 core
// The inside of the mouth: the colour mouth.vert lit and encoded per vertex (on llvmpipe every
// operation per fragment counts, and the mouth's surfaces are small, dark and smooth).

in vec3 v_colour;

out vec4 f_colour;

void main() {
    f_colour = vec4(v_colour, 1.0);
}
