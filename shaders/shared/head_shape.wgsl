// The built-in head and neck (src/head.rs, the same numbers): its radius
// per direction, the neck's cylinder, the signed outside distance, and
// `pushed_outside` (what the strand generator keeps strand points with).
// Imported by the simulation's collisions and the strand generator.

#import shared/math.wgsl

// src/head.rs: the neck.
const NECK_TOP: vec3<f32> = vec3<f32>(0.0, -4.0, -1.6);
const NECK_BOTTOM: vec3<f32> = vec3<f32>(0.0, -27.0, -2.8);
const NECK_RADIUS: f32 = 5.4;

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

fn neck_outside_distance(p: vec3<f32>) -> f32 {
    let axis = NECK_BOTTOM - NECK_TOP;
    let t = clamp(dot(p - NECK_TOP, axis) / dot(axis, axis), 0.0, 1.0);
    let radial = length(p - (NECK_TOP + axis * t)) - NECK_RADIUS;
    let along = dot(p - NECK_TOP, axis) / length(axis);
    if (along < 0.0 || along > length(axis)) {
        return max(radial, 0.01);
    }
    return radial;
}

fn outside_distance(p: vec3<f32>) -> f32 {
    return min(head_outside_distance(p), neck_outside_distance(p));
}

// The head's part of outside_distance: radial, without the neck.
fn head_outside_distance(p: vec3<f32>) -> f32 {
    let len = length(p);
    if (len > 0.0) {
        return len - head_radius(p / len);
    }
    return -head_radius(vec3<f32>(0.0, 1.0, 0.0));
}

// The way out of the neck at `p`: away from its axis.
fn neck_normal(p: vec3<f32>) -> vec3<f32> {
    let axis = NECK_BOTTOM - NECK_TOP;
    let t = clamp(dot(p - NECK_TOP, axis) / dot(axis, axis), 0.0, 1.0);
    return normalize_or(p - (NECK_TOP + axis * t), vec3<f32>(1.0, 0.0, 0.0));
}

// src/head.rs: MAX_HEAD_RADIUS.
const MAX_HEAD_RADIUS: f32 = 12.5;

// src/head.rs: PUSH_STEPS.
const PUSH_STEPS: u32 = 6u;

// src/head.rs: `p` (head frame) moved to lie about `clearance` outside the
// head and neck (at least 0.9 of it), or `p` itself when it already does:
// Newton steps out of the deeper of head and neck, taken anew each step.
// The CPU's cheap bound is a shortcut with the same answer; past
// MAX_HEAD_RADIUS only the neck needs asking.
fn pushed_outside(p: vec3<f32>, clearance: f32) -> vec3<f32> {
    if (length(p) >= MAX_HEAD_RADIUS + clearance && neck_outside_distance(p) >= clearance) {
        return p;
    }
    var d = outside_distance(p);
    if (d >= clearance) {
        return p;
    }
    let e = 0.01;
    var out = p;
    for (var i = 0u; i < PUSH_STEPS; i++) {
        // Out of whichever is deeper (src/head.rs).
        var normal: vec3<f32>;
        if (neck_outside_distance(out) < head_outside_distance(out)) {
            normal = neck_normal(out);
        } else {
            let gradient = vec3<f32>(
                head_outside_distance(out + vec3<f32>(e, 0.0, 0.0)) - head_outside_distance(out - vec3<f32>(e, 0.0, 0.0)),
                head_outside_distance(out + vec3<f32>(0.0, e, 0.0)) - head_outside_distance(out - vec3<f32>(0.0, e, 0.0)),
                head_outside_distance(out + vec3<f32>(0.0, 0.0, e)) - head_outside_distance(out - vec3<f32>(0.0, 0.0, e)),
            );
            normal = normalize_or(gradient, vec3<f32>(0.0, 1.0, 0.0));
        }
        out += normal * (clearance - d);
        d = outside_distance(out);
        if (d >= 0.9 * clearance) {
            break;
        }
    }
    return out;
}
