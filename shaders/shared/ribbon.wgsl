// Ribbon expansion, one for both hair pipelines: the main renderer's
// (strands.wgsl, strands pulled from storage) and the WebGL2 fallback's
// (fallback.wgsl, segments from vertex buffers). A strand point becomes an
// edge vertex of a ribbon that faces the viewer (the camera, or the
// light), tapered toward the tip and never narrower than
// `frame.min_pixel_width` pixels; whatever is drawn wider than the strand
// counts as partial coverage, the fragments' alpha.

#import shared/camera.wgsl

// What a ribbon faces: the unit direction toward the viewer, and the world
// size of one pixel (or shadow texel) at the ribbon.
struct RibbonView {
    to_viewer: vec3<f32>,
    pixel: f32,
}

// A ribbon at `position` facing the camera, `pixel_size` the size of a
// pixel at unit distance from the eye.
fn view_from_eye(position: vec3<f32>, pixel_size: f32) -> RibbonView {
    let offset = frame.eye - position;
    let distance = length(offset);
    return RibbonView(offset / max(distance, 1e-6), pixel_size * distance);
}

// One edge vertex of a ribbon, and the fraction of its drawn width that
// the strand really covers.
struct RibbonEdge {
    world: vec3<f32>,
    coverage: f32,
}

// The edge vertex on `side` (-1 or 1) of the strand point at `position`,
// `w` along its strand (0 root, 1 tip), `root_width` its width at the
// root (cm). `min_width_scale` scales the minimum width: a strand fading
// in under LOD fades that too (1 otherwise).
fn ribbon_edge(position: vec3<f32>, tangent: vec3<f32>, w: f32, side: f32, view: RibbonView, root_width: f32, min_width_scale: f32) -> RibbonEdge {
    var across = cross(tangent, view.to_viewer);
    let across_length = length(across);
    if (across_length < 1e-6) {
        across = normalize(cross(view.to_viewer, vec3<f32>(0.0, 1.0, 0.0)) + vec3<f32>(1e-4, 0.0, 0.0));
    } else {
        across = across / across_length;
    }
    // Taper toward the tip; never thinner than the minimum pixel width
    // (itself narrowing a little toward the tip).
    let width = root_width * mix(1.0, frame.tip_width_fraction, w);
    let drawn = max(width, view.pixel * frame.min_pixel_width * mix(1.0, 0.6, w) * min_width_scale);
    return RibbonEdge(position + across * (0.5 * side * drawn), width / drawn);
}
