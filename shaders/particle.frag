#version 330 core
// A soft round sprite: opaque in the middle, fading to transparent over the rim; or a textured
// square, one frame of a flipbook, times the particle's colour.

in vec4 v_colour;
in float v_softness;
flat in uint v_frame;

uniform bool u_textured;
uniform sampler2D u_texture;
uniform ivec2 u_flipbook;     // columns, rows
uniform vec2 u_texture_size;  // px

out vec4 frag_colour;

void main() {
    if (u_textured) {
        // gl_PointCoord's y runs up the image (the frame is drawn upside down, renderer.cpp),
        // and texture row 0 is the image's top: flipped, the sprite shows the image upright.
        vec2 along = vec2(gl_PointCoord.x, 1.0 - gl_PointCoord.y);
        uint columns = uint(u_flipbook.x);
        vec2 cell = vec2(float(v_frame % columns), float(v_frame / columns));
        vec2 cell_px = u_texture_size / vec2(u_flipbook);
        // Half a texel inside the frame's edge, so that bilinear filtering never reads the
        // neighbouring frame.
        vec2 texel = clamp(along * cell_px, vec2(0.5), cell_px - vec2(0.5));
        frag_colour = v_colour * texture(u_texture, (cell * cell_px + texel) / u_texture_size);
        return;
    }
    vec2 p = gl_PointCoord * 2.0 - 1.0;
    float r2 = dot(p, p);
    if (r2 > 1.0) {
        discard;
    }
    float r = sqrt(r2);
    float rim = 1.0 - smoothstep(1.0 - max(v_softness, 0.001), 1.0, r);
    frag_colour = vec4(v_colour.rgb, v_colour.a * rim);
}
