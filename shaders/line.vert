#version 330 core
// Line segments (springs): endpoints in world space, a colour per segment.

layout(location = 0) in vec3 a_position;  // world (m)
layout(location = 1) in uint a_colour;    // 0xRRGGBBAA

uniform mat4 u_view_projection;

out vec4 v_colour;

void main() {
    v_colour = vec4(float((a_colour >> 24u) & 255u), float((a_colour >> 16u) & 255u),
                    float((a_colour >> 8u) & 255u), float(a_colour & 255u)) / 255.0;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
