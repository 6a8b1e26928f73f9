// The built-in bust (src/head.rs, the same numbers): the head's radius
// per direction, the neck's round cone, the torso, their smooth blends,
// the signed outside distances, and the constants of the strand
// generator's push out of the bust (`pushed_outside_posed` in
// generate.wgsl). Imported by the simulation's collisions and the strand
// generator.

#import shared/math.wgsl

// src/head.rs: the neck and the jaw's fillet.
const NECK_TOP: vec3<f32> = vec3<f32>(0.0, -4.0, -1.6);
const NECK_TOP_RADIUS: f32 = 5.1;
const NECK_BOTTOM: vec3<f32> = vec3<f32>(0.0, -23.0, -3.6);
const NECK_BOTTOM_RADIUS: f32 = 5.8;
const JAW_BLEND: f32 = 1.4;

// src/head.rs: the torso (body frame) and its blends.
const SHOULDER_LINE_Z: f32 = -3.5;
const SHOULDERS_MIDDLE: vec3<f32> = vec3<f32>(0.0, -20.5, SHOULDER_LINE_Z);
const SHOULDER_TIP: vec3<f32> = vec3<f32>(15.0, -25.5, SHOULDER_LINE_Z);
const SHOULDER_RADIUS: f32 = 4.6;
const ARM_END: vec3<f32> = vec3<f32>(17.0, -44.0, -3.9);
const ARM_END_RADIUS: f32 = 4.0;
const ARM_BLEND: f32 = 2.0;
const CHEST_CENTRE: vec3<f32> = vec3<f32>(0.0, -41.0, -3.4);
const CHEST_RADII: vec3<f32> = vec3<f32>(14.5, 17.5, 9.6);
const CHEST_BLEND: f32 = 5.0;
const BUST_BOTTOM_Y: f32 = -42.0;
const TRAPEZIUS_BLEND: f32 = 6.0;

// src/head.rs: `smooth_min` (its value).
fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    let h = clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
    return b + (a - b) * h - k * h * (1.0 - h);
}

// src/head.rs: `round_cone_distance`.
fn round_cone_distance(p: vec3<f32>, a: vec3<f32>, b: vec3<f32>, ra: f32, rb: f32) -> f32 {
    let ba = b - a;
    let l2 = dot(ba, ba);
    let rr = ra - rb;
    let a2 = l2 - rr * rr;
    let pa = p - a;
    let y = dot(pa, ba);
    let z = y - l2;
    let q = pa * l2 - ba * y;
    let x2 = dot(q, q);
    let y2 = y * y * l2;
    let z2 = z * z * l2;
    let k = sign(rr) * rr * rr * x2;
    if (sign(z) * a2 * z2 > k) {
        return sqrt(x2 + z2) / l2 - rb;
    }
    if (sign(y) * a2 * y2 < k) {
        return sqrt(x2 + y2) / l2 - ra;
    }
    return (sqrt(x2 * a2 / l2) + y * rr) / l2 - ra;
}

// src/head.rs: `ellipsoid_distance`.
fn ellipsoid_distance(p: vec3<f32>, radii: vec3<f32>) -> f32 {
    let k0 = length(p / radii);
    let k1 = length(p / (radii * radii));
    if (k1 > 0.0) {
        return k0 * (k0 - 1.0) / k1;
    }
    return -min(radii.x, min(radii.y, radii.z));
}

// src/head.rs: `torso_distance` (body frame).
fn torso_distance(p: vec3<f32>) -> f32 {
    let side = vec3<f32>(abs(p.x), p.y, p.z);
    let axis = SHOULDER_TIP - SHOULDERS_MIDDLE;
    let t = clamp(dot(side - SHOULDERS_MIDDLE, axis) / dot(axis, axis), 0.0, 1.0);
    let shoulder = distance(side, SHOULDERS_MIDDLE + axis * t) - SHOULDER_RADIUS;
    let arm = round_cone_distance(side, SHOULDER_TIP, ARM_END, SHOULDER_RADIUS, ARM_END_RADIUS);
    let shoulders = smooth_min(shoulder, arm, ARM_BLEND);
    let chest = ellipsoid_distance(p - CHEST_CENTRE, CHEST_RADII);
    return max(smooth_min(shoulders, chest, CHEST_BLEND), BUST_BOTTOM_Y - p.y);
}

// ---- The built-in head (src/head.rs, the same numbers) ----

// A direction's (yaw, pitch) about +z.
fn angles_of(d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(atan2(d.x, d.z), asin(clamp(d.y, -1.0, 1.0)));
}

fn feature(d: vec2<f32>, yaw: f32, pitch: f32, width: f32, tall: f32, roll: f32, height: f32) -> f32 {
    let dyaw = d.x - yaw;
    let dpitch = d.y - pitch;
    let s = sin(roll);
    let c = cos(roll);
    let across = c * dyaw + s * dpitch;
    let up = -s * dyaw + c * dpitch;
    let q = (across / width) * (across / width) + (up / tall) * (up / tall);
    if (q > 16.0) {
        return 0.0;
    }
    return height * exp(-q);
}

fn face_relief(d: vec3<f32>) -> f32 {
    if (d.z < -0.2) {
        return 0.0;
    }
    let m = angles_of(vec3<f32>(abs(d.x), d.y, d.z));
    let c = angles_of(d);
    return feature(c, 0.0, -0.04, 0.065, 0.16, 0.0, 1.3)
        + feature(c, 0.0, -0.17, 0.085, 0.075, 0.0, 1.9)
        + feature(c, 0.0, -0.215, 0.07, 0.04, 0.0, 0.4)
        + feature(m, 0.11, -0.2, 0.055, 0.045, 0.0, 0.6)
        + feature(m, 0.28, 0.2, 0.26, 0.07, -0.15, 0.55)
        + feature(m, 0.33, 0.07, 0.17, 0.1, 0.0, -1.2)
        + feature(m, 0.33, 0.065, 0.1, 0.065, 0.0, 0.75)
        + feature(m, 0.33, 0.11, 0.12, 0.025, 0.0, 0.18)
        + feature(m, 0.52, -0.06, 0.16, 0.1, 0.3, 0.55)
        + feature(m, 0.45, -0.3, 0.22, 0.18, 0.0, 0.35)
        + feature(c, 0.0, -0.32, 0.06, 0.05, 0.0, 0.25)
        + feature(c, 0.0, -0.375, 0.17, 0.035, 0.0, 0.55)
        + feature(c, 0.0, -0.44, 0.15, 0.04, 0.0, 0.45)
        + feature(c, 0.0, -0.41, 0.16, 0.008, 0.0, -0.2)
        + feature(c, 0.0, -0.66, 0.2, 0.12, 0.0, 0.8)
        + feature(m, 0.78, -0.55, 0.18, 0.14, 0.0, 0.6);
}

fn skull_radius(d: vec3<f32>) -> f32 {
    let below = max(-d.y, 0.0);
    let ax = 7.6 * (1.0 - 0.3 * below * below);
    let ay = select(11.2, 11.6, d.y > 0.0);
    let az = select(10.2, 9.4 * (1.0 - 0.08 * below), d.z > 0.0);
    let q = vec3<f32>(d.x / ax, d.y / ay, d.z / az);
    return 1.0 / sqrt(dot(q, q));
}

fn ear(d: vec3<f32>, side: f32) -> f32 {
    let e = vec3<f32>(side * d.x, d.y, d.z);
    let a = angles_of(vec3<f32>(-e.z, e.y, e.x));
    return feature(a, 0.08, -0.02, 0.09, 0.2, 0.25, 1.6) + feature(a, 0.12, 0.0, 0.05, 0.16, 0.25, 0.4);
}

fn head_radius(d: vec3<f32>) -> f32 {
    return skull_radius(d) + face_relief(d) + ear(d, 1.0) + ear(d, -1.0);
}

fn neck_distance(p: vec3<f32>) -> f32 {
    return round_cone_distance(p, NECK_TOP, NECK_BOTTOM, NECK_TOP_RADIUS, NECK_BOTTOM_RADIUS);
}

// src/head.rs: `head_and_neck_distance` (head frame).
fn head_and_neck_distance(p: vec3<f32>) -> f32 {
    return smooth_min(head_outside_distance(p), neck_distance(p), JAW_BLEND);
}

// src/head.rs: `bust_distance`: a point in the head's frame and the body's.
fn bust_distance(in_head: vec3<f32>, in_body: vec3<f32>) -> f32 {
    return smooth_min(head_and_neck_distance(in_head), torso_distance(in_body), TRAPEZIUS_BLEND);
}

// The head's part of head_and_neck_distance: radial, without the neck.
fn head_outside_distance(p: vec3<f32>) -> f32 {
    let len = length(p);
    if (len > 0.0) {
        return len - head_radius(p / len);
    }
    return -head_radius(vec3<f32>(0.0, 1.0, 0.0));
}

// src/head.rs: MAX_HEAD_RADIUS.
const MAX_HEAD_RADIUS: f32 = 12.5;

// src/head.rs: PUSH_STEPS.
const PUSH_STEPS: u32 = 6u;
