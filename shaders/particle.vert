#version 330 core
// Particles as point sprites: one vertex per particle, sized in world space.

layout(location = 0) in vec3 a_position;  // world (m)
layout(location = 1) in float a_size;     // world diameter (m)
layout(location = 2) in uint a_colour;    // 0xRRGGBBAA
layout(location = 3) in float a_softness; // rim fade, fraction of the radius
layout(location = 4) in uint a_frame;     // flipbook frame (textured sprites)

uniform mat4 u_view;
uniform mat4 u_projection;
// Pixels per metre at eye distance 1: viewport height / 2 * projection[1][1].
uniform float u_pixels_per_metre;
uniform float u_max_point_size;  // px
uniform float u_near;            // m

out vec4 v_colour;
out float v_softness;
flat out uint v_frame;

vec4 unpack_rgba8(uint c) {
    return vec4(float((c >> 24u) & 255u), float((c >> 16u) & 255u), float((c >> 8u) & 255u),
                float(c & 255u)) / 255.0;
}

void main() {
    vec4 eye = u_view * vec4(a_position, 1.0);
    vec4 clip = u_projection * eye;
    // Depth of the sphere's nearest point rather than its centre, so that a particle resting on
    // a floor is not cut in half by it. Kept in front of the near plane.
    float radius = 0.5 * a_size;
    vec4 front = u_projection * vec4(eye.xy, min(eye.z + radius, -u_near), 1.0);
    clip.z = front.z / front.w * clip.w;
    gl_Position = clip;

    // Perspective: diameter in px = size * focal * (height / 2) / distance, distance = -eye.z.
    float diameter_px = a_size * u_pixels_per_metre / max(-eye.z, u_near);
    v_colour = unpack_rgba8(a_colour);
    // Below a pixel, draw one pixel and fade it by the area it would cover, so that a cloud of
    // tiny particles keeps its brightness as the camera moves away.
    v_colour.a *= clamp(diameter_px * diameter_px, 0.0, 1.0);
    gl_PointSize = clamp(diameter_px, 1.0, u_max_point_size);
    v_softness = a_softness;
    v_frame = a_frame;
}
