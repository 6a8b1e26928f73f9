//! The CPU reference strand generator, shaped like the GPU kernel
//! (`shaders/generate.wgsl`): plain arrays in ([`GeneratorInputs`]), plain
//! arrays out ([`StrandVertex`]), one strand per "invocation", no allocation
//! per vertex. The WGSL port is tested against this code.
//!
//! ```text
//!  HairMesh ──prepare──> HairMeshArrays (per layer vertex: point+w, frames+uv; faces)
//!                        first_strand[F+1]  (strands per face ∝ area)
//!                        tip texture        (clumping, m x m texels)
//!                        GenerateParams     (counts + every style parameter)
//!         ──generate_strand(i)──> segments+1 StrandVertex, root first
//! ```
//!
//! **Roots.** Face f owns strands `first_strand[f] .. first_strand[f+1]`,
//! a count proportional to its root-layer area (largest remainder, so the
//! total is exact). The j-th strand of a face sits at point j of the R2
//! low-discrepancy sequence (Roberts 2018, in 32-bit fixed point so CPU and
//! GPU agree bit for bit), rotated per face by a hash of the seed
//! (Cranley-Patterson): every prefix of a face's strands is well spread,
//! which is what strand level of detail draws. Quads map the unit square
//! bilinearly, triangles through the area-preserving square-root warp.
//!
//! **Along w.** Each corner column is a Catmull-Rom curve through its layer
//! positions with its own w values as knots (phantom end points mirrored),
//! so the curve is parametrized by w itself. A strand point is the bilinear/barycentric blend of its face's
//! corner curves. Vertices are at uniform steps of w: vertex k of s segments
//! has w = k / s (s = 2^e gives vertex LOD its halvings).
//!
//! **Styling frame.** Per layer vertex, u-hat and v-hat are the area-weighted
//! average of the adjacent faces' d(position)/du and d(position)/dv. At a
//! strand point, w-hat is the direction of the unstyled strand (d position /
//! d w, from the hair mesh), u-hat is the interpolated mesh u-hat made
//! orthogonal to it (Gram-Schmidt) and v-hat = w-hat x u-hat. We take w-hat
//! along the hair rather than u-hat x v-hat (the layer normal), because for
//! hair that falls along its layers the layer normal is not the hair
//! direction, and [cos, sin, 0] must circle the hair for curl to be a spiral
//! around it. Everything is derived from the current hair mesh and the fixed
//! uv, so styling follows the mesh when it moves or deforms.
//!
//! **Deformed hair.** A hair mesh the dynamics moved is not an authored
//! one: styling computed from it directly would follow every shear and
//! twist of its layers. A clump's pull toward a reference strand in
//! another bundle changes length as the bundles part, and a curl's turns
//! gain or lose the twist of the styling frame; measured over a turn, the
//! wavy look's strands changed length by up to 12% where the unstyled ones
//! changed 1.7%. So a deformed mesh is generated with its rest pose
//! ([`GeneratorInputs::deformed`]): each strand is styled on the rest mesh,
//! and the offset of each styled point from the unstyled strand is carried
//! onto the deformed unstyled strand by a frame that starts as the rotation
//! between the two root frames and then turns, vertex to vertex, by the
//! least rotation that takes the rest strand's direction onto the deformed
//! one's (parallel transport, as a rotation-minimizing frame; Wang et al.,
//! "Computation of Rotation Minimizing Frames", TOG 2008). The strand keeps
//! its styled shape about its own axis, as a real lock does, and its length
//! follows the unstyled strand's. Where the deformed strand bends where the
//! rest one did not, a carried offset still swings (a clump's pull across
//! a tight curl); so, last, each segment is given its rest length, in the
//! direction the carried point lies, root to tip ("follow the leader":
//! Müller, Kim and Chentanez, "Fast Simulation of Inextensible Hair and
//! Fur", VRIPHYS 2012): hair does not stretch. And hair does not enter
//! the head: a point the carried offsets put inside the head or neck (a
//! curl's turn dipping under the scalp; the authored wavy look has 78
//! such points at rest, up to 2.2 cm deep) is pushed out along the
//! surface's normal to [`STRAND_CLEARANCE_CM`] outside the bust
//! ([`crate::head::pushed_outside_posed`]: head and shoulders) and its segment
//! given its rest length again, so the strands that follow start from
//! outside. The dynamics keep the hair mesh's particles outside too, but
//! a strand's styling reaches past its bundle.
//!
//! **Tangents.** Central differences of the styled points; at both ends the
//! neighbouring tangent reflected about the end segment.

use crate::hairmesh::evaluate::{
    blend_uv, evaluate_point, face_corner_weights, HairMeshArrays, MeshPoint,
};
use crate::hairmesh::HairMesh;
use crate::hash::{hash2, pcg_hash, strand_random, unit_float, Stream};
pub use crate::layout::{GenerateParams, MeshVertex, StrandVertex};
use crate::preset::Preset;
use crate::style::{self, clump::ClumpTexel};
use glam::{Affine3A, Mat3, Vec2, Vec3};

/// How far outside the head a deformed strand's points are kept, cm: a
/// tenth of a millimetre more than the segment's renewed length can take
/// back.
pub const STRAND_CLEARANCE_CM: f32 = 0.1;

/// How many times a deformed strand's point is pushed out of the head and
/// put back at its segment's length ([`HeadCollider`]).
pub const KEEP_OUTSIDE_ROUNDS: u32 = 4;

/// The bust a deformed hair mesh's strands are kept outside of: the
/// transforms from world to its head's frame and to its body's (the same
/// numbers on CPU and GPU).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadCollider {
    pub to_head: Affine3A,
    pub to_body: Affine3A,
}

impl HeadCollider {
    /// The bust with its head at `head` and its body at `body` (world
    /// transforms).
    pub fn new(head: Affine3A, body: Affine3A) -> Self {
        HeadCollider {
            to_head: head.inverse(),
            to_body: body.inverse(),
        }
    }

    fn pushed(&self, p: Vec3) -> Vec3 {
        crate::head::pushed_outside_posed(p, &self.to_head, &self.to_body, STRAND_CLEARANCE_CM)
    }

    /// `p` (world) kept [`STRAND_CLEARANCE_CM`] outside the bust at
    /// `length` from `previous`: pushed out, put back at `length` toward
    /// where it was pushed, and again while that takes it back inside (a
    /// segment along a surface that curves away), at most
    /// [`KEEP_OUTSIDE_ROUNDS`] times; then pushed out a last time, and the
    /// segment keeps what little it is longer: outside comes first.
    fn keep_outside(&self, p: Vec3, previous: Vec3, length: f32) -> Vec3 {
        let mut out = p;
        for _ in 0..KEEP_OUTSIDE_ROUNDS {
            let pushed = self.pushed(out);
            if pushed == out {
                return out;
            }
            out = previous + (pushed - previous).normalize_or_zero() * length;
        }
        self.pushed(out)
    }
}

/// R2 sequence increments, 1/phi2 and 1/phi2^2 (phi2 the plastic number) in
/// 0.32 fixed point.
pub const R2_STEP_X: u32 = 3_242_174_889;
pub const R2_STEP_Y: u32 = 2_447_445_413;

/// The orthonormal styling frame (u-hat, v-hat, w-hat) at a mesh point.
#[inline]
pub fn styling_frame(point: &MeshPoint) -> (Vec3, Vec3, Vec3) {
    let mesh_normal = point.frame_u.cross(point.frame_v);
    let w_hat = point.along.normalize_or(mesh_normal.normalize_or(Vec3::Y));
    let mut u_hat = (point.frame_u - w_hat * point.frame_u.dot(w_hat)).normalize_or_zero();
    if u_hat == Vec3::ZERO {
        // u-hat runs along the hair here: take the direction v-hat implies.
        u_hat = point
            .frame_v
            .cross(w_hat)
            .normalize_or(w_hat.any_orthonormal_vector());
    }
    let v_hat = w_hat.cross(u_hat);
    (u_hat, v_hat, w_hat)
}

/// How many strands each face gets, as prefix sums (`faces + 1` entries):
/// proportional to root-layer area, remainders to the largest fractions.
pub fn allocate_strands(mesh: &HairMesh, strand_count: u32) -> Vec<u32> {
    let areas: Vec<f64> = (0..mesh.faces.len())
        .map(|f| mesh.face_area(f, 0) as f64)
        .collect();
    let total: f64 = areas.iter().sum();
    let exact: Vec<f64> = areas
        .iter()
        .map(|a| a / total * strand_count as f64)
        .collect();
    let mut counts: Vec<u32> = exact.iter().map(|x| x.floor() as u32).collect();
    let assigned: u32 = counts.iter().sum();
    let mut by_remainder: Vec<usize> = (0..counts.len()).collect();
    by_remainder.sort_by(|&a, &b| {
        let (ra, rb) = (exact[a] - exact[a].floor(), exact[b] - exact[b].floor());
        rb.total_cmp(&ra).then(a.cmp(&b))
    });
    for &face in by_remainder
        .iter()
        .cycle()
        .take(strand_count.saturating_sub(assigned) as usize)
    {
        counts[face] += 1;
    }
    let mut first = Vec::with_capacity(counts.len() + 1);
    let mut running = 0;
    first.push(0);
    for count in counts {
        running += count;
        first.push(running);
    }
    first
}

/// Everything the generator reads.
#[derive(Clone, Debug)]
pub struct GeneratorInputs {
    pub mesh: HairMeshArrays,
    pub first_strand: Vec<u32>,
    pub tip_texture: Vec<ClumpTexel>,
    pub params: GenerateParams,
    pub style: StyleSections,
    /// The hair mesh as authored, when `mesh` is it deformed by the
    /// dynamics: the strands are styled on it and carried onto `mesh` (the
    /// module docs, "Deformed hair").
    pub rest: Option<HairMeshArrays>,
    /// The head that strand points carried onto a deformed `mesh` are kept
    /// outside of (with `rest`).
    pub collider: Option<HeadCollider>,
}

/// The five parameter sections as the CPU functions take them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StyleSections {
    pub fuzz: style::Fuzz,
    pub frizz: style::Frizz,
    pub kink: style::Kink,
    pub curl: style::Curl,
    pub clump: style::Clump,
}

impl GeneratorInputs {
    /// Prepares a hair mesh and a (validated) preset for generation.
    pub fn new(mesh: &HairMesh, preset: &Preset) -> Self {
        Self::posed(mesh, mesh, preset)
    }

    /// Prepares `posed`, a moved copy of the hair mesh `rest`: strands are
    /// allocated over the rest mesh (so a pose never changes which strands
    /// exist) and grow from the posed one.
    pub fn posed(rest: &HairMesh, posed: &HairMesh, preset: &Preset) -> Self {
        let arrays = HairMeshArrays::new(posed);
        let first_strand = allocate_strands(rest, preset.strands.count);
        let tip_texture = style::clump::build_tip_texture(&arrays, &preset.clump);
        let (fuzz, frizz, kink, curl, clump) = (
            preset.fuzz,
            preset.frizz,
            preset.kink,
            preset.curl,
            preset.clump,
        );
        let params = GenerateParams {
            strand_count: preset.strands.count,
            segments: preset.strands.segments,
            seed: preset.strands.seed,
            face_count: rest.faces.len() as u32,
            layer_count: arrays.layer_count,
            vertices_per_layer: arrays.vertices_per_layer,
            clump_grid: clump.grid.max(1),
            first_strand_offset: 0,
            fuzz_amplitude: fuzz.amplitude,
            fuzz_amplitude_exponent: fuzz.amplitude_exponent,
            fuzz_distribution_exponent: fuzz.distribution_exponent,
            frizz_amplitude: frizz.amplitude,
            frizz_amplitude_exponent: frizz.amplitude_exponent,
            frizz_frequency: frizz.frequency,
            kink_amplitude: kink.amplitude,
            kink_amplitude_exponent: kink.amplitude_exponent,
            kink_frequency_uv: kink.frequency_uv,
            kink_frequency_w: kink.frequency_w,
            curl_amplitude: curl.amplitude,
            curl_amplitude_exponent: curl.amplitude_exponent,
            curl_distribution_exponent: curl.distribution_exponent,
            curl_frequency: curl.frequency,
            curl_rotations: curl.rotations,
            clump_thickness: clump.thickness,
            clump_exponent: clump.exponent,
            clump_noise_amount: clump.noise_amount,
            clump_noise_frequency: clump.noise_frequency,
            clump_percentage: clump.percentage,
            clump_variation: clump.variation,
            _pad: [0; 3],
        };
        GeneratorInputs {
            mesh: arrays,
            first_strand,
            tip_texture,
            params,
            style: StyleSections {
                fuzz,
                frizz,
                kink,
                curl,
                clump,
            },
            rest: None,
            collider: None,
        }
    }

    /// Prepares `now`, the hair mesh `rest` deformed by the dynamics while
    /// the head is at `head` and the body at `body` (world transforms): the
    /// strands are styled on `rest` and carried onto `now` (the module
    /// docs, "Deformed hair"), so that a bend does not stretch a curl or
    /// tear a clump apart, and kept outside the bust.
    pub fn deformed(
        rest: &HairMesh,
        now: &HairMesh,
        head: Affine3A,
        body: Affine3A,
        preset: &Preset,
    ) -> Self {
        let mut inputs = Self::posed(rest, now, preset);
        inputs.rest = Some(HairMeshArrays::new(rest));
        inputs.collider = Some(HeadCollider::new(head, body));
        inputs
    }

    pub fn vertices_per_strand(&self) -> usize {
        self.params.segments as usize + 1
    }
}

/// Where a strand grows: its face, face-local root coordinates, and the key
/// its random numbers are hashed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrandRoot {
    pub face: u32,
    pub local: Vec2,
    pub key: u32,
}

/// The root of strand `strand` (see the module docs on roots).
pub fn strand_root(first_strand: &[u32], seed: u32, strand: u32) -> StrandRoot {
    let face = first_strand.partition_point(|&first| first <= strand) - 1;
    let index_in_face = strand - first_strand[face];
    let face_hash = hash2(seed, face as u32);
    let x = face_hash.wrapping_add(index_in_face.wrapping_mul(R2_STEP_X));
    let y = pcg_hash(face_hash).wrapping_add(index_in_face.wrapping_mul(R2_STEP_Y));
    StrandRoot {
        face: face as u32,
        local: Vec2::new(unit_float(x), unit_float(y)),
        key: hash2(face_hash, index_in_face),
    }
}

/// The root uv of strand `strand` (what clumping and the noises read; the
/// exports' `st`).
pub fn strand_root_uv(inputs: &GeneratorInputs, strand: u32) -> Vec2 {
    let root = strand_root(&inputs.first_strand, inputs.params.seed, strand);
    let face = inputs.mesh.faces[root.face as usize];
    blend_uv(&inputs.mesh, &face, face_corner_weights(&face, root.local))
}

/// What a strand's styling reads at every w: its face and root weights,
/// its random numbers, its clump (reference face, weights and h) and the
/// uvs its noises and curl read.
struct StrandStyling {
    face: [u32; 4],
    weights: [f32; 4],
    xi_amplitude: f32,
    xi_angle: f32,
    reference: Option<([u32; 4], [f32; 4], f32)>,
    noise_uv: Vec2,
    curl_uv: Vec2,
}

/// The unstyled point of a strand at `w` and its styled position (the
/// root, `k == 0`, is never styled), on the hair mesh `mesh`.
fn styled_point(
    mesh: &HairMeshArrays,
    style: &StyleSections,
    strand: &StrandStyling,
    k: usize,
    w: f32,
) -> (MeshPoint, Vec3) {
    let point = evaluate_point(mesh, &strand.face, strand.weights, w);
    let mut position = point.position;
    if k == 0 {
        return (point, position);
    }
    let mut frame_point = point;
    if let Some((reference_face, reference_weights, h)) = strand.reference {
        let centre = evaluate_point(mesh, &reference_face, reference_weights, w);
        let fraction =
            style::clump::clump_fraction(&style.clump, centre.position.distance(position), h, w);
        position += (centre.position - position) * fraction;
        frame_point = MeshPoint {
            position,
            along: point.along.lerp(centre.along, fraction),
            frame_u: point.frame_u.lerp(centre.frame_u, fraction),
            frame_v: point.frame_v.lerp(centre.frame_v, fraction),
        };
    }
    let (u_hat, v_hat, w_hat) = styling_frame(&frame_point);
    let offset = style::fuzz::fuzz(&style.fuzz, w, strand.xi_amplitude, strand.xi_angle)
        + style::frizz::frizz(&style.frizz, strand.noise_uv, w)
        + style::kink::kink(&style.kink, strand.noise_uv, w)
        + style::curl::curl(&style.curl, strand.curl_uv, w);
    position += u_hat * offset.x + v_hat * offset.y + w_hat * offset.z;
    (point, position)
}

/// The styling frame at a point as a rotation (its axes as columns).
fn frame_matrix(point: &MeshPoint) -> Mat3 {
    let (u_hat, v_hat, w_hat) = styling_frame(point);
    Mat3::from_cols(u_hat, v_hat, w_hat)
}

/// The least rotation that turns the unit vector `from` onto `to`
/// (Rodrigues' formula; half a turn about an axis across `from` when they
/// are opposite). Mirrors `rotation_between` in `shaders/generate.wgsl`.
pub fn rotation_between(from: Vec3, to: Vec3) -> Mat3 {
    let c = from.dot(to);
    if c < -0.9999 {
        let n = from.any_orthonormal_vector();
        return Mat3::from_cols(n * (2.0 * n.x), n * (2.0 * n.y), n * (2.0 * n.z)) - Mat3::IDENTITY;
    }
    let v = from.cross(to);
    let cross = Mat3::from_cols(
        Vec3::new(0.0, v.z, -v.y),
        Vec3::new(-v.z, 0.0, v.x),
        Vec3::new(v.y, -v.x, 0.0),
    );
    Mat3::IDENTITY + cross + cross * cross * (1.0 / (1.0 + c))
}

/// Generates strand `strand` into `out` (`segments + 1` vertices, root first).
pub fn generate_strand(inputs: &GeneratorInputs, strand: u32, out: &mut [StrandVertex]) {
    let mesh = &inputs.mesh;
    let style = &inputs.style;
    let segments = inputs.params.segments;
    let root = strand_root(&inputs.first_strand, inputs.params.seed, strand);
    let face = mesh.faces[root.face as usize];
    let weights = face_corner_weights(&face, root.local);
    let uv = blend_uv(mesh, &face, weights);
    let shade = strand_random(root.key, Stream::Shading);
    let mut styling = StrandStyling {
        face,
        weights,
        xi_amplitude: strand_random(root.key, Stream::FuzzAmplitude),
        xi_angle: strand_random(root.key, Stream::FuzzAngle),
        reference: None,
        noise_uv: uv,
        curl_uv: uv,
    };

    // Clump membership, reference strand and h: constant along the strand.
    let clumped = strand_random(root.key, Stream::ClumpMembership) < style.clump.percentage;
    if clumped {
        let grid = inputs.params.clump_grid;
        let offset_uv = style::clump::clump_offset_uv(&style.clump, uv);
        let cell = style::clump::clump_cell(grid, offset_uv);
        let texel = inputs.tip_texture[(cell.1 * grid + cell.0) as usize];
        let h = style::clump::clump_distance(grid, offset_uv, cell);
        let reference_face = mesh.faces[texel.face as usize];
        let reference_weights = face_corner_weights(&reference_face, Vec2::from(texel.face_local));
        styling.reference = Some((reference_face, reference_weights, h));
        let centre_uv = Vec2::from(texel.uv);
        styling.noise_uv = centre_uv.lerp(uv, style.clump.variation);
        styling.curl_uv = centre_uv;
    }

    // Deformed hair (see the module docs): the strand styled on the rest
    // mesh, its offsets carried along the unstyled strand by a frame that
    // turns as little as the strand's direction allows.
    // Each segment then keeps its rest length (follow the leader).
    let mut carry = Mat3::IDENTITY;
    let (mut previous, mut previous_rest) = (Vec3::ZERO, Vec3::ZERO);
    for (k, vertex) in out.iter_mut().enumerate().take(segments as usize + 1) {
        let w = k as f32 / segments as f32;
        let position = match &inputs.rest {
            None => styled_point(mesh, style, &styling, k, w).1,
            Some(rest) => {
                let (rest_point, rest_styled) = styled_point(rest, style, &styling, k, w);
                let now = evaluate_point(mesh, &face, weights, w);
                let position = if k == 0 {
                    carry = frame_matrix(&now) * frame_matrix(&rest_point).transpose();
                    now.position
                } else {
                    let from = (carry * rest_point.along).normalize_or_zero();
                    let to = now.along.normalize_or_zero();
                    if from != Vec3::ZERO && to != Vec3::ZERO {
                        carry = rotation_between(from, to) * carry;
                    }
                    let carried = now.position + carry * (rest_styled - rest_point.position);
                    let step = (carried - previous).normalize_or_zero();
                    let length = rest_styled.distance(previous_rest);
                    let position = previous + step * length;
                    match &inputs.collider {
                        Some(collider) => collider.keep_outside(position, previous, length),
                        None => position,
                    }
                };
                (previous, previous_rest) = (position, rest_styled);
                position
            }
        };
        *vertex = StrandVertex {
            position: position.to_array(),
            w,
            tangent: [0.0; 3],
            shade,
        };
    }
    write_tangents(&mut out[..segments as usize + 1]);
}

/// Central-difference tangents; the end ones reflect their neighbour about
/// the end segment.
pub fn write_tangents(vertices: &mut [StrandVertex]) {
    let n = vertices.len();
    let p = |vertices: &[StrandVertex], i: usize| Vec3::from(vertices[i].position);
    if n == 2 {
        let e = (p(vertices, 1) - p(vertices, 0))
            .normalize_or_zero()
            .to_array();
        vertices[0].tangent = e;
        vertices[1].tangent = e;
        return;
    }
    for i in 1..n - 1 {
        vertices[i].tangent = (p(vertices, i + 1) - p(vertices, i - 1))
            .normalize_or_zero()
            .to_array();
    }
    let reflect = |t: [f32; 3], segment: Vec3| {
        let (t, e) = (Vec3::from(t), segment.normalize_or_zero());
        (e * (2.0 * t.dot(e)) - t).normalize_or(e).to_array()
    };
    vertices[0].tangent = reflect(vertices[1].tangent, p(vertices, 1) - p(vertices, 0));
    vertices[n - 1].tangent = reflect(
        vertices[n - 2].tangent,
        p(vertices, n - 1) - p(vertices, n - 2),
    );
}

/// Generates every strand, strand-major. Runs on all cores; each strand is
/// independent, so the result does not depend on the thread count.
pub fn generate(inputs: &GeneratorInputs) -> Vec<StrandVertex> {
    let per_strand = inputs.vertices_per_strand();
    let count = inputs.params.strand_count as usize;
    let mut out = vec![StrandVertex::default(); count * per_strand];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    if threads <= 1 {
        // One core, or none to spawn on (wasm: spawning a thread panics there).
        for (strand, out) in out.chunks_mut(per_strand).enumerate() {
            generate_strand(inputs, strand as u32, out);
        }
        return out;
    }
    let strands_per_chunk = count.div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        for (chunk_index, chunk) in out.chunks_mut(strands_per_chunk * per_strand).enumerate() {
            scope.spawn(move || {
                let first = chunk_index * strands_per_chunk;
                for (i, strand) in chunk.chunks_mut(per_strand).enumerate() {
                    generate_strand(inputs, (first + i) as u32, strand);
                }
            });
        }
    });
    out
}
