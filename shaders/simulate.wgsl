// The hair mesh's dynamics: the twin of `Simulation::substep`
// (src/dynamics.rs), phase for phase and colour for colour. One workgroup
// steps one character through every substep of a 60 Hz step; a barrier
// separates the phases, and the colours of the face edges and prisms
// (constraints of one colour share no moving particle, so its lanes may
// solve them at once, as the CPU's loop solves them one by one).
//
//   0 uniforms       Improved Noise permutation (the wind)     (uniform)
//   1 particles      x, v, previous per particle               (read_write)
//   2 rest           the authored pose in the head's frame
//   3 distances      bends, column segments, face edges (coloured)
//   4 prisms         prisms between layers (coloured)
//   5 colour_starts  where each colour begins (absolute indices), and ends
//   6 characters     layout and this step's parameters (SimCharacter)
//   7 frames         colliders at each substep's end, the step's start first
//
// Floating point is f32 on both sides but not bit for bit: WGSL's atan2,
// asin, exp and sin_cos are not Rust's, and drivers may fuse a multiply
// and an add. The GPU test states how far the two drift apart.

#import shared/math.wgsl
#import shared/noise.wgsl
#import shared/head_shape.wgsl

struct SimUniforms {
    permutation: array<vec4<u32>, 64>,
}

struct Particle {
    x: vec4<f32>,
    v: vec4<f32>,
    previous: vec4<f32>,
}

struct Distance {
    a: u32,
    b: u32,
    rest: f32,
    _pad: u32,
}

struct Prism {
    corners: array<u32, 6>,
    rest: f32,
    _pad: u32,
}

struct SimCharacter {
    first_particle: u32,
    particle_count: u32,
    per_layer: u32,
    layers: u32,
    first_bend: u32,
    first_column: u32,
    first_edge_colour: u32,
    edge_colours: u32,
    first_prism_colour: u32,
    prism_colours: u32,
    first_frame: u32,
    substeps: u32,
    h: f32,
    bend_alpha: f32,
    edge_alpha: f32,
    shape_alpha: f32,
    volume_alpha: f32,
    keep: f32,
    friction: f32,
    gravity: f32,
    wind_strength: f32,
    wind_x: f32,
    wind_z: f32,
    wind_turbulence: f32,
}

struct SimFrame {
    head: mat4x4<f32>,
    body: mat4x4<f32>,
    to_head: mat4x4<f32>,
    to_body: mat4x4<f32>,
    time: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

@group(0) @binding(0) var<uniform> uniforms: SimUniforms;
@group(0) @binding(1) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(2) var<storage, read> rest: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> distances: array<Distance>;
@group(0) @binding(4) var<storage, read> prisms: array<Prism>;
@group(0) @binding(5) var<storage, read> colour_starts: array<u32>;
@group(0) @binding(6) var<storage, read> characters: array<SimCharacter>;
@group(0) @binding(7) var<storage, read> frames: array<SimFrame>;

// Lanes of a workgroup: `SIMULATION_WORKGROUP_SIZE` in src/gpu/simulation.rs.
const LANES: u32 = 64u;

// src/dynamics.rs: CLEARANCE_CM, MIN_VOLUME_FRACTION.
const CLEARANCE_CM: f32 = 0.3;
const MIN_VOLUME_FRACTION: f32 = 0.25;

fn transform_point(m: mat4x4<f32>, p: vec3<f32>) -> vec3<f32> {
    return (m * vec4<f32>(p, 1.0)).xyz;
}

fn collider_distance(p: vec3<f32>, f: SimFrame) -> f32 {
    return bust_distance(transform_point(f.to_head, p), transform_point(f.to_body, p));
}

// `collide` in src/dynamics.rs.
fn collide(x: vec3<f32>, previous: vec3<f32>, now: SimFrame, before: SimFrame, friction: f32) -> vec3<f32> {
    let d = collider_distance(x, now);
    if (d >= CLEARANCE_CM) {
        return x;
    }
    let e = 0.01;
    let gradient = vec3<f32>(
        collider_distance(x + vec3<f32>(e, 0.0, 0.0), now) - collider_distance(x - vec3<f32>(e, 0.0, 0.0), now),
        collider_distance(x + vec3<f32>(0.0, e, 0.0), now) - collider_distance(x - vec3<f32>(0.0, e, 0.0), now),
        collider_distance(x + vec3<f32>(0.0, 0.0, e), now) - collider_distance(x - vec3<f32>(0.0, 0.0, e), now),
    );
    let normal = normalize_or(gradient, vec3<f32>(0.0, 1.0, 0.0));
    var out = x + normal * (CLEARANCE_CM - d);
    for (var i = 0; i < 3; i++) {
        let again = collider_distance(out, now);
        if (again >= CLEARANCE_CM * 0.99) {
            break;
        }
        out += normal * (CLEARANCE_CM - again);
    }
    let on_head = head_and_neck_distance(transform_point(now.to_head, out))
        <= torso_distance(transform_point(now.to_body, out));
    var was = before.body;
    var to_is = now.to_body;
    if (on_head) {
        was = before.head;
        to_is = now.to_head;
    }
    let surface_moved = out - transform_point(was, transform_point(to_is, out));
    let slid = out - previous - surface_moved;
    let along = slid - normal * dot(slid, normal);
    return out - along * friction;
}

// `Simulation::wind`.
fn wind(c: SimCharacter, x: vec3<f32>, time: f32) -> vec3<f32> {
    if (c.wind_strength == 0.0) {
        return vec3<f32>(0.0);
    }
    let direction = vec3<f32>(c.wind_x, 0.0, c.wind_z);
    var gust = vec3<f32>(0.0);
    if (c.wind_turbulence > 0.0) {
        let q = x / 25.0 + direction * time * 0.7;
        gust = vec3<f32>(
            noise(q),
            noise(q + vec3<f32>(31.4, 7.1, 2.7)),
            noise(q + vec3<f32>(-5.3, 19.9, 11.3)),
        ) * (2.0 * c.wind_turbulence);
    }
    return (direction + gust) * c.wind_strength;
}

// `solve_distance`: by the particles' inverse masses (rest[i].w); held
// ones (the roots, what a tie gathers) do not move.
fn solve_distance(c: Distance, alpha: f32) {
    let wa = rest[c.a].w;
    let wb = rest[c.b].w;
    let w = wa + wb;
    if (w == 0.0) {
        return;
    }
    let xa = particles[c.a].x.xyz;
    let xb = particles[c.b].x.xyz;
    let d = xb - xa;
    let len = length(d);
    if (len <= 1e-9) {
        return;
    }
    let n = d / len;
    let lambda = (len - c.rest) / (w + alpha);
    // A root is shared by constraints of one colour: it is never written.
    if (wa > 0.0) {
        particles[c.a].x = vec4<f32>(xa + n * (wa * lambda), 0.0);
    }
    if (wb > 0.0) {
        particles[c.b].x = vec4<f32>(xb - n * (wb * lambda), 0.0);
    }
}

fn signed_volume(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, d: vec3<f32>) -> f32 {
    return dot(cross(b - a, c - a), d - a) / 6.0;
}

// `correct_volume`: one XPBD correction that grows the prism's
// (rest-oriented) volume by `growth`, at compliance `alpha`, over the
// three tetrahedra (a b c a'), (b c a' b'), (c a' b' c').
fn correct_volume(prism: Prism, growth_of: u32, alpha: f32) {
    var p: array<vec3<f32>, 6>;
    for (var k = 0u; k < 6u; k++) {
        p[k] = particles[prism.corners[k]].x.xyz;
    }
    let orientation = sign(prism.rest);
    let volume = (signed_volume(p[0], p[1], p[2], p[3]) + signed_volume(p[1], p[2], p[3], p[4])
        + signed_volume(p[2], p[3], p[4], p[5])) * orientation;
    var growth = abs(prism.rest) - volume;
    if (growth_of == AT_LEAST) {
        growth = max(MIN_VOLUME_FRACTION * abs(prism.rest) - volume, 0.0);
    }
    if (growth == 0.0) {
        return;
    }
    var g: array<vec3<f32>, 6>;
    for (var t = 0u; t < 3u; t++) {
        let a = p[t];
        let b = p[t + 1u];
        let c = p[t + 2u];
        let d = p[t + 3u];
        g[t] += cross(d - b, c - b) * (orientation / 6.0);
        g[t + 1u] += cross(c - a, d - a) * (orientation / 6.0);
        g[t + 2u] += cross(d - a, b - a) * (orientation / 6.0);
        g[t + 3u] += cross(b - a, c - a) * (orientation / 6.0);
    }
    var denominator = 0.0;
    for (var k = 0u; k < 6u; k++) {
        let w = rest[prism.corners[k]].w;
        denominator += w * dot(g[k], g[k]);
    }
    if (denominator <= 1e-12) {
        return;
    }
    let lambda = growth / (denominator + alpha);
    for (var k = 0u; k < 6u; k++) {
        let w = rest[prism.corners[k]].w;
        if (w > 0.0) {
            particles[prism.corners[k]].x = vec4<f32>(p[k] + g[k] * (w * lambda), 0.0);
        }
    }
}

// What `correct_volume` grows a prism to: its rest volume (softly), or at
// least MIN_VOLUME_FRACTION of it (hard).
const TOWARD_REST: u32 = 0u;
const AT_LEAST: u32 = 1u;

// `solve_volume`: toward the rest volume first where `toward_rest`, then
// the hard bound.
fn solve_volume(prism: Prism, toward_rest: bool, alpha: f32) {
    if (toward_rest) {
        correct_volume(prism, TOWARD_REST, alpha);
    }
    correct_volume(prism, AT_LEAST, 0.0);
}

var<workgroup> this_character: SimCharacter;

fn solve_prisms(c: SimCharacter, lane: u32, toward_rest: bool) {
    for (var colour = 0u; colour < c.prism_colours; colour++) {
        let start = colour_starts[c.first_prism_colour + colour];
        let end = colour_starts[c.first_prism_colour + colour + 1u];
        for (var j = start + lane; j < end; j += LANES) {
            solve_volume(prisms[j], toward_rest, c.volume_alpha);
        }
        storageBarrier();
    }
}

@compute @workgroup_size(64)
fn simulate(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) lane: u32) {
    if (lane == 0u) {
        this_character = characters[group.x];
    }
    let c = workgroupUniformLoad(&this_character);
    let first = c.first_particle;
    let end = first + c.particle_count;
    for (var k = 1u; k <= c.substeps; k++) {
        let now = frames[c.first_frame + k];
        let before = frames[c.first_frame + k - 1u];
        // Integrate (gravity less what the pose holds up, wind, damping);
        // held particles (the roots, what a tie gathers) follow the head.
        let down = vec3<f32>(0.0, -c.gravity, 0.0);
        let gravity = down - (now.head * vec4<f32>(down, 0.0)).xyz;
        for (var i = first + lane; i < end; i += LANES) {
            var p = particles[i];
            p.previous = p.x;
            if (rest[i].w > 0.0) {
                let a = gravity + wind(c, p.x.xyz, now.time);
                let v = (p.v.xyz + a * c.h) * c.keep;
                p.v = vec4<f32>(v, 0.0);
                p.x = vec4<f32>(p.x.xyz + v * c.h, 0.0);
            } else {
                p.x = vec4<f32>(transform_point(now.head, rest[i].xyz), 0.0);
            }
            particles[i] = p;
        }
        storageBarrier();
        // Bending along each column, root to tip.
        if (c.bend_alpha >= 0.0 && c.layers > 2u) {
            for (var v = lane; v < c.per_layer; v += LANES) {
                for (var l = 0u; l < c.layers - 2u; l++) {
                    solve_distance(distances[c.first_bend + v * (c.layers - 2u) + l], c.bend_alpha);
                }
            }
        }
        storageBarrier();
        // The layers' face edges, a colour at a time.
        for (var colour = 0u; colour < c.edge_colours; colour++) {
            let start = colour_starts[c.first_edge_colour + colour];
            let stop = colour_starts[c.first_edge_colour + colour + 1u];
            for (var j = start + lane; j < stop; j += LANES) {
                solve_distance(distances[j], c.edge_alpha);
            }
            storageBarrier();
        }
        // Shape toward the pose the head carries.
        if (c.shape_alpha >= 0.0) {
            for (var i = first + lane; i < end; i += LANES) {
                if (rest[i].w == 0.0) {
                    continue;
                }
                let target_point = transform_point(now.head, rest[i].xyz);
                let x = particles[i].x.xyz;
                particles[i].x = vec4<f32>(x - (x - target_point) / (1.0 + c.shape_alpha), 0.0);
            }
        }
        storageBarrier();
        // Column segments, out from the root and back in.
        if (c.layers > 1u) {
            let segments = c.layers - 1u;
            for (var v = lane; v < c.per_layer; v += LANES) {
                let column = c.first_column + v * segments;
                for (var l = 0u; l < segments; l++) {
                    solve_distance(distances[column + l], 0.0);
                }
                for (var l = segments; l > 0u; l--) {
                    solve_distance(distances[column + l - 1u], 0.0);
                }
            }
        }
        storageBarrier();
        solve_prisms(c, lane, true);
        // Contact, then the prisms once more, then the velocities.
        for (var i = first + lane; i < end; i += LANES) {
            if (rest[i].w == 0.0) {
                continue;
            }
            let p = particles[i];
            particles[i].x = vec4<f32>(collide(p.x.xyz, p.previous.xyz, now, before, c.friction), 0.0);
        }
        storageBarrier();
        solve_prisms(c, lane, false);
        for (var i = first + lane; i < end; i += LANES) {
            if (rest[i].w == 0.0) {
                continue;
            }
            let p = particles[i];
            particles[i].v = vec4<f32>((p.x.xyz - p.previous.xyz) / c.h, 0.0);
        }
        storageBarrier();
    }
}
