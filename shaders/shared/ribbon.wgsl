// Ribbon expansion, one for both hair pipelines: the main renderer's
// (strands.wgsl, strands pulled from storage) and the WebGL2 fallback's
// (fallback.wgsl, segments from vertex buffers). A strand point becomes an
// edge vertex of a ribbon that faces the viewer (the camera, or the
// light), tapered toward the tip and never narrower than
// `frame.min_pixel_width` pixels; whatever is drawn wider than the strand
// counts as partial coverage, the fragments' alpha.

#import shared/math.wgsl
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

// The most a joint's offset grows to keep its segments' width (a mitre
// limit, as 1 / cos of the bend): past it a strand folding back on itself
// would throw a spike. 4 is SVG's default mitre limit; it keeps the full
// width through bends of up to 75 degrees between tangent and segment.
const RIBBON_MITRE_LIMIT: f32 = 4.0;

// The edge vertex on `side` (-1 or 1) of the strand point at `position`,
// `w` along its strand (0 root, 1 tip), `root_width` its width at the
// root (cm); `segment` runs along one of the strand's segments at the
// point, `other_segment` along the other (or the same one at an end).
// `min_width_scale` scales the minimum width: a strand fading in under
// LOD fades that too (1 otherwise).
//
// The edge vertices lie across the point's tangent (the central
// difference of its neighbours), which at a bend is not across its
// segments: a quad between two such joints is narrower across its segment
// than the strand by the cosine of the angle between them, as seen by the
// viewer. A coil drawn with a few points a turn bends 60-80 degrees at
// every point, and lost a fifth to a half of its coverage that way
// (measured beside Cycles: coily's and afro's halos let 4-5% more of the
// backdrop through). So the offset grows by 1 / that cosine (a mitre
// join), up to RIBBON_MITRE_LIMIT; the coverage stays the strand's width
// over the drawn one, measured across the segment.
//
// Where the segments are as short as the ribbon is wide (a coil at whole-
// head size: about a pixel a segment, bending 60-80 degrees), the mitred
// quads fold over each other on the bend's inside: each joint's inner edge
// runs back along the segment by about D tan θ (D the drawn width, θ the
// bend), and the fold is drawn twice at the strand's alpha. The halos of
// `afro` and `coily` came out twice as opaque as the strands are (backdrop
// let through at 128 px: 0.014 against 0.031 from the polylines sampled
// 32x32 at their widths), and the coverage fell with the drawn width. So
// the coverage is scaled by the share of the drawn length that is not
// folded, 2l / (l + D tan θ), with l about pi/4 (RIBBON_UNFOLDED_SHARE,
// the share that matched the polylines' coverage) of the shorter of the
// point's two world segments (`other_segment`, the one before it; the
// same segment where the point has one) and θ from the world tangent:
// backdrop let through 0.032 (afro) and 0.032 (coily), and at 2 px wide
// ribbons 0.026.
const RIBBON_UNFOLDED_SHARE: f32 = 0.785;
fn ribbon_edge(position: vec3<f32>, tangent: vec3<f32>, segment: vec3<f32>, other_segment: vec3<f32>, w: f32, side: f32, view: RibbonView, root_width: f32, min_width_scale: f32) -> RibbonEdge {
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
    // A tangent pointing at the viewer has no direction on screen: there the
    // ribbon's across direction is a fallback, and no joint to mitre.
    var mitre = 1.0;
    var unfolded = 1.0;
    if (across_length >= 1e-3) {
        let seen_tangent = normalize(tangent - view.to_viewer * dot(tangent, view.to_viewer));
        let seen_segment = normalize_or(segment - view.to_viewer * dot(segment, view.to_viewer), seen_tangent);
        mitre = 1.0 / max(abs(dot(seen_tangent, seen_segment)), 1.0 / RIBBON_MITRE_LIMIT);
        let unfolded_length = RIBBON_UNFOLDED_SHARE * min(length(segment), length(other_segment));
        let cos_world = max(abs(dot(tangent, normalize_or(segment, tangent))), 1.0 / RIBBON_MITRE_LIMIT);
        let folded_length = drawn * sqrt(max(1.0 - cos_world * cos_world, 0.0)) / cos_world;
        unfolded = min(1.0, 2.0 * unfolded_length / max(unfolded_length + folded_length, 1e-12));
    }
    return RibbonEdge(position + across * (0.5 * side * drawn * mitre), width / drawn * unfolded);
}
