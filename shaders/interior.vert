#version 330 core
// The inside of the head, drawn only where an opening shows it: position and a facing term.

in vec3 in_position;
in vec3 in_normal;

uniform mat4 u_view_proj;
uniform vec3 u_camera_pos;

out float v_facing;     // |n.v|: the inner wall is darker where it is seen at a grazing angle
out vec3 v_position;

void main() {
    v_facing = abs(dot(normalize(in_normal), normalize(u_camera_pos - in_position)));
    v_position = in_position;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
