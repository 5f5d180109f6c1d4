#version 330 core
// Lambert shading with a fixed ambient term, and anti-aliased grid lines one pixel wide.

in vec2 v_plane;
in vec3 v_world;

uniform vec3 u_normal;
uniform vec3 u_light_direction;  // unit, towards the light
uniform vec3 u_camera;           // eye position (m)
uniform vec4 u_colour;
uniform vec4 u_grid_colour;
uniform float u_grid_spacing;    // m; 0 for no grid

out vec4 frag_colour;

void main() {
    vec3 n = dot(u_camera - v_world, u_normal) < 0.0 ? -u_normal : u_normal;
    float diffuse = max(dot(n, u_light_direction), 0.0);
    vec3 colour = u_colour.rgb * (0.4 + 0.6 * diffuse);
    if (u_grid_spacing > 0.0) {
        vec2 g = v_plane / u_grid_spacing;
        vec2 width = fwidth(g);  // grid cells per pixel
        // Distance to the nearest line, in pixels.
        vec2 d = abs(fract(g + 0.5) - 0.5) / max(width, vec2(1e-6));
        float line = 1.0 - min(min(d.x, d.y), 1.0);
        // Where cells shrink below a few pixels the lines would alias into moire: fade them.
        line *= 1.0 - smoothstep(0.15, 0.35, max(width.x, width.y));
        colour = mix(colour, u_grid_colour.rgb, line * u_grid_colour.a);
    }
    frag_colour = vec4(colour, 1.0);
}
