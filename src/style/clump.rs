//! Clumping (supplement eq. 6 and the text after it): strands are drawn
//! toward a reference strand per cell of an m x m grid over uv.
//!
//! `d = (p_c - p) (1 - h a / |p_c - p|) (w)^b`
//!
//! * The cell of a strand is looked up at its root uv plus a noise offset
//!   (`noise_amount * Psi(uv * noise_frequency).xy`), which breaks up the
//!   grid. The reference strand of a cell is the one whose *offset* uv is the
//!   cell centre.
//! * Finding that strand is precomputed into the **tip texture** (one texel
//!   per cell, [`build_tip_texture`]): the tip-layer faces are finely
//!   tessellated, each tessellation vertex is moved to its offset uv, and the
//!   little triangles are rasterized into the m x m grid; a texel records
//!   which face and which point of it (face-local coordinates) lies under its
//!   centre, plus that point's original uv. Empty texels copy a filled
//!   neighbour. The generator then evaluates the reference strand exactly
//!   like any other strand, at every w, so `p_c` is its object-space point.
//!   (The layers share the root uv, so rasterizing the tip layer by uv is the
//!   same as rasterizing the root layer.)
//! * `h` is the uv distance from the strand's offset uv to the cell centre
//!   divided by the cell's half width, clamped to [0, 1], so `a` is the
//!   clump's radius at the tip: at w = 1 a strand ends exactly `h a` from its
//!   reference strand.
//! * A strand clumps when its random number is below `percentage`.
//! * The styling frame of a clumped point is blended toward the reference
//!   strand's by the same fraction as its position, so the perturbations of
//!   a clump are applied in the frame where the clump actually is.
//! * Frizz and kink of a clumped strand use `mix(centre uv, own uv, variation)`,
//!   curl the centre's uv: with variation 0 a clump moves as one lock.
//!
//! Mirrors `shaders/styling/clump.wgsl`.

use crate::hairmesh::evaluate::{blend_uv, face_corner_weights, HairMeshArrays};
pub use crate::layout::ClumpTexel;
use crate::math::pow_safe;
use crate::noise::noise_gradient;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Clump {
    /// `a_clump`: clump radius at the tip, in cm (0 pulls tips together).
    pub thickness: f32,
    /// `b_clump`: how clumping grows along the strand (`w^b`).
    pub exponent: f32,
    /// `n_clump`: uv offset before the cell lookup (fraction of uv space).
    pub noise_amount: f32,
    /// `f_clump`: frequency of that offset's noise.
    pub noise_frequency: f32,
    /// `m_clump`: clumps per side of the uv square (m x m cells).
    pub grid: u32,
    /// `p_clump`: fraction of strands that clump, in [0, 1].
    pub percentage: f32,
    /// `v_clump`: 0 gives a clump's strands the centre's frizz and kink, 1 their own.
    pub variation: f32,
}

impl Default for Clump {
    fn default() -> Self {
        Clump {
            thickness: 0.2,
            exponent: 1.0,
            noise_amount: 0.0,
            noise_frequency: 8.0,
            grid: 16,
            percentage: 0.0,
            variation: 0.0,
        }
    }
}

/// The uv of a strand as the clump grid sees it.
#[inline]
pub fn clump_offset_uv(params: &Clump, uv: Vec2) -> Vec2 {
    let gradient = noise_gradient((uv * params.noise_frequency).extend(0.0));
    uv + Vec2::new(gradient.x, gradient.y) * params.noise_amount
}

/// The grid cell (x, y) of an offset uv, clamped into the grid.
#[inline]
pub fn clump_cell(grid: u32, offset_uv: Vec2) -> (u32, u32) {
    let m = grid as f32;
    let cell = (offset_uv * m)
        .floor()
        .clamp(Vec2::ZERO, Vec2::splat(m - 1.0));
    (cell.x as u32, cell.y as u32)
}

/// `h`: distance of an offset uv from its cell centre over the half cell width.
#[inline]
pub fn clump_distance(grid: u32, offset_uv: Vec2, cell: (u32, u32)) -> f32 {
    let m = grid as f32;
    let centre = (Vec2::new(cell.0 as f32, cell.1 as f32) + 0.5) / m;
    (offset_uv.distance(centre) * 2.0 * m).min(1.0)
}

/// The fraction of the way from `p` to `p_c` that eq. 6 moves a point:
/// `(1 - h a / |p_c - p|) w^b` (0 when the two coincide).
#[inline]
pub fn clump_fraction(params: &Clump, distance: f32, h: f32, w: f32) -> f32 {
    if distance <= 0.0 {
        return 0.0;
    }
    (1.0 - h * params.thickness / distance) * pow_safe(w, params.exponent)
}

/// Eq. 6: offset that moves `p` toward the reference point `p_c` at `w`.
#[inline]
pub fn clump(params: &Clump, p: Vec3, p_c: Vec3, h: f32, w: f32) -> Vec3 {
    let to_centre = p_c - p;
    to_centre * clump_fraction(params, to_centre.length(), h, w)
}

/// Tessellation of each face per side when rasterizing the tip texture: fine
/// enough that the noise offset is followed smoothly.
const TESSELLATION: usize = 12;

/// Builds the m x m tip texture (see the module docs), row-major in v.
pub fn build_tip_texture(mesh: &HairMeshArrays, params: &Clump) -> Vec<ClumpTexel> {
    let m = params.grid.max(1) as usize;
    let mut texels: Vec<Option<ClumpTexel>> = vec![None; m * m];
    let uv_of = |face: usize, local: Vec2| -> Vec2 {
        let face = &mesh.faces[face];
        blend_uv(mesh, face, face_corner_weights(face, local))
    };
    for face in 0..mesh.faces.len() {
        let step = 1.0 / TESSELLATION as f32;
        for j in 0..TESSELLATION {
            for i in 0..TESSELLATION {
                let locals = [
                    Vec2::new(i as f32, j as f32) * step,
                    Vec2::new(i as f32 + 1.0, j as f32) * step,
                    Vec2::new(i as f32 + 1.0, j as f32 + 1.0) * step,
                    Vec2::new(i as f32, j as f32 + 1.0) * step,
                ];
                let uvs = locals.map(|local| uv_of(face, local));
                let offset = uvs.map(|uv| clump_offset_uv(params, uv) * m as f32);
                for tri in [[0, 1, 2], [0, 2, 3]] {
                    rasterize_triangle(m, tri.map(|k| offset[k]), |texel, barycentric| {
                        if texels[texel].is_none() {
                            let blend = |values: &[Vec2; 4]| -> Vec2 {
                                tri.iter()
                                    .zip(barycentric)
                                    .map(|(&k, b)| values[k] * b)
                                    .sum()
                            };
                            texels[texel] = Some(ClumpTexel {
                                uv: blend(&uvs).to_array(),
                                face_local: blend(&locals).to_array(),
                                face: face as u32,
                                _pad: 0,
                            });
                        }
                    });
                }
            }
        }
        // Faces smaller than a texel still get a clump where their centre falls.
        let centre_local = Vec2::splat(0.5);
        let centre_uv = uv_of(face, centre_local);
        let (x, y) = clump_cell(m as u32, clump_offset_uv(params, centre_uv));
        let texel = y as usize * m + x as usize;
        if texels[texel].is_none() {
            texels[texel] = Some(ClumpTexel {
                uv: centre_uv.to_array(),
                face_local: centre_local.to_array(),
                face: face as u32,
                _pad: 0,
            });
        }
    }
    fill_from_neighbours(m, &mut texels);
    texels.into_iter().map(|t| t.unwrap_or_default()).collect()
}

/// Calls `visit(texel, barycentric)` for every texel centre of an m x m grid
/// inside the triangle `corners` (given in texel units).
fn rasterize_triangle(m: usize, corners: [Vec2; 3], mut visit: impl FnMut(usize, [f32; 3])) {
    let [a, b, c] = corners;
    let area = (b - a).perp_dot(c - a);
    if area.abs() < 1e-12 {
        return;
    }
    let min = a.min(b).min(c);
    let max = a.max(b).max(c);
    let x0 = (min.x - 0.5).ceil().max(0.0) as usize;
    let y0 = (min.y - 0.5).ceil().max(0.0) as usize;
    let x1 = ((max.x - 0.5).floor()).min(m as f32 - 1.0);
    let y1 = ((max.y - 0.5).floor()).min(m as f32 - 1.0);
    if x1 < 0.0 || y1 < 0.0 {
        return;
    }
    for y in y0..=y1 as usize {
        for x in x0..=x1 as usize {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let wa = (b - p).perp_dot(c - p) / area;
            let wb = (c - p).perp_dot(a - p) / area;
            let wc = 1.0 - wa - wb;
            if wa >= 0.0 && wb >= 0.0 && wc >= 0.0 {
                visit(y * m + x, [wa, wb, wc]);
            }
        }
    }
}

/// Fills empty texels from their filled 4-neighbours, ring by ring, in a
/// fixed neighbour order (left, right, below, above) so the result is
/// deterministic.
fn fill_from_neighbours(m: usize, texels: &mut [Option<ClumpTexel>]) {
    loop {
        let previous = texels.to_vec();
        let mut changed = false;
        for y in 0..m {
            for x in 0..m {
                if previous[y * m + x].is_some() {
                    continue;
                }
                let neighbours = [
                    (x > 0).then(|| y * m + x - 1),
                    (x + 1 < m).then(|| y * m + x + 1),
                    (y > 0).then(|| (y - 1) * m + x),
                    (y + 1 < m).then(|| (y + 1) * m + x),
                ];
                if let Some(value) = neighbours.into_iter().flatten().find_map(|n| previous[n]) {
                    texels[y * m + x] = Some(value);
                    changed = true;
                }
            }
        }
        if !changed {
            return;
        }
    }
}
