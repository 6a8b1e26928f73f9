// Resolves the hair's weighted blended order-independent transparency
// (McGuire and Bavoil 2013) over the opaque image (backdrop and heads):
//
//   colour = (Σ c α w / Σ α w) · (1 - Π (1 - α)) + opaque · Π (1 - α)
//
// with c each fragment's tone-mapped colour, drawn as one full-screen
// triangle whose output is blended onto the opaque colour (src α = 1 -
// revealage). It runs per MSAA sample, each sample's sums over the same
// sample's opaque colour, before the resolve: hair edges against the head
// then resolve as the head's own edges do. Without MSAA the renderer swaps
// the multisampled textures for plain ones (src/gpu/renderer/composite.rs);
// the WebGL2 fallback's composite is in fallback.wgsl.

#import shared/fullscreen.wgsl

@group(0) @binding(0) var accumulation: texture_multisampled_2d<f32>;
@group(0) @binding(1) var revealage: texture_multisampled_2d<f32>;

@vertex
fn vs_composite(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    return fullscreen_clip(index, 0.0);
}

@fragment
fn fs_composite(@builtin(position) position: vec4<f32>, @builtin(sample_index) sample: u32) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(position.xy);
    let sum = textureLoad(accumulation, texel, i32(sample));
    let covered = 1.0 - textureLoad(revealage, texel, i32(sample)).r;
    if (sum.a <= 1e-7 || covered <= 0.0) {
        discard;
    }
    // The fragments were tone mapped (and encoded, for the web) already.
    return vec4<f32>(sum.rgb / sum.a, clamp(covered, 0.0, 1.0));
}
