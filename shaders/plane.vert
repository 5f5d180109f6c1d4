#version 330 core
// A square on a plane: the unit square's corners scaled along the plane's two axes.

layout(location = 0) in vec2 a_corner;  // (+-1, +-1)

uniform mat4 u_view_projection;
uniform vec3 u_point;      // centre (m)
uniform vec3 u_axis_u;     // unit, in the plane
uniform vec3 u_axis_v;     // unit, in the plane
uniform float u_half_size; // m

out vec2 v_plane;  // position in the plane from the centre (m)
out vec3 v_world;

void main() {
    v_plane = a_corner * u_half_size;
    v_world = u_point + u_axis_u * v_plane.x + u_axis_v * v_plane.y;
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}
