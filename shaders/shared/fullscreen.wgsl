// The full-screen triangle: `draw(0..3)` with no vertex buffer, one
// triangle that covers the whole viewport. Drawn by the backdrop
// (head.wgsl) and by both composites (composite.wgsl, fallback.wgsl).

// Vertex `index` (0, 1, 2) at (0, 0), (2, 0), (0, 2): the viewport is
// uv [0, 1]², (0, 0) at its bottom left.
fn fullscreen_uv(index: u32) -> vec2<f32> {
    return vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
}

// Vertex `index`'s clip position, at `depth` (0 near, 1 far).
fn fullscreen_clip(index: u32, depth: f32) -> vec4<f32> {
    let uv = fullscreen_uv(index);
    return vec4<f32>(uv * 2.0 - 1.0, depth, 1.0);
}
