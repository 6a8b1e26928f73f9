//! Level of detail: which strands of which bundle a frame draws, with how
//! many vertices, planned on the CPU from the (few hundred vertex) hair
//! meshes and handed to the kernel as a table of drawn bundles.
//!
//! Per bundle (face column) b of a character:
//!
//! ```text
//!  h_px  = h · R / (2 d tan θ)          h: the bundle's cross-section (cm), d: its distance,
//!                                       R: image height (px), θ: half the vertical field of view
//!  L     = min(1, h_px / α)             α: the bundle size (px) that gets every strand
//!  c     = L · (N + δ)                  N: the bundle's strands, δ ∈ [0, 1) hashed per bundle
//!  drawn = clamp(ceil(c), 1, N)         a prefix of the bundle's low-discrepancy roots
//!  width = N / c for every drawn strand, the last one × (c - (drawn - 1))
//! ```
//!
//! so the drawn width sums to exactly N strands' worth at every L (coverage
//! is kept), and as L grows the next strand fades in from zero width rather
//! than popping (the renderer's minimum ribbon width fades with it). Where
//! strands are thinner than that minimum even when widened, the minimum
//! decides and fewer strands cover less, except where hair overlaps, which
//! in a head of hair is nearly everywhere (tests/gpu.rs measures it). δ staggers the distances at which bundles gain a strand.
//!
//! Vertices: a level j draws S / 2^j segments (S the strands' segment count,
//! halved while it stays even and at least [`MIN_SEGMENTS`]). The continuous
//! level `j + m = -log2(L) · VERTEX_RATE` picks j, and m ∈ [0, 1) morphs the
//! odd vertices of level j toward the midpoint of their neighbours (in the
//! vertex shader); at m = 1 they lie on the coarser polyline, which is level
//! j + 1, so dropping them changes nothing. Bundles are culled when neither
//! they nor the shadow they cast (swept away from the light across the
//! scene) touch the view frustum: hair outside the picture still shadows
//! hair in it. Bundles are grouped by level so that each level
//! is one draw: a frame has at most [`MAX_LEVELS`] draws per pass, whatever
//! the number of characters.

use crate::hairmesh::{face_corners, HairMesh};
use crate::hash::{hash2, unit_float};
pub use crate::layout::DrawnBundle;
use glam::{Mat4, Vec3, Vec4};

crate::message_error!(
    /// Why a frame cannot be planned: it does not fit its buffer.
    PlanError
);

/// Fewest segments vertex LOD goes down to.
pub const MIN_SEGMENTS: u32 = 4;
/// Most vertex levels (32 segments: 32, 16, 8, 4).
pub const MAX_LEVELS: usize = 8;
/// Halvings of the vertex count per halving of L.
pub const VERTEX_RATE: f32 = 0.75;
/// Default α: a bundle this many pixels across gets all its strands.
pub const DEFAULT_LOD_PIXELS: f32 = 24.0;
/// Styling reaches this far (cm) out of a bundle's hair mesh prism; culling
/// keeps a bundle whose grown sphere touches the view.
const CULL_MARGIN_CM: f32 = 3.0;

/// Level-of-detail settings of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LodSettings {
    /// α, in pixels.
    pub pixels: f32,
}

impl Default for LodSettings {
    fn default() -> Self {
        LodSettings {
            pixels: DEFAULT_LOD_PIXELS,
        }
    }
}

/// The detail of one bundle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BundleLod {
    pub strands: u32,
    pub width_scale: f32,
    pub last_width: f32,
    pub level: u32,
    pub morph: f32,
}

/// Number of vertex levels for `segments` (1: no vertex LOD).
pub fn level_count(segments: u32) -> u32 {
    let mut levels = 1;
    let mut s = segments;
    while s.is_multiple_of(2) && s / 2 >= MIN_SEGMENTS && (levels as usize) < MAX_LEVELS {
        s /= 2;
        levels += 1;
    }
    levels
}

/// The detail of a bundle of `full` strands at detail `detail` (L), with
/// its offset `delta` (δ) and `levels` vertex levels.
pub fn bundle_lod(full: u32, detail: f32, delta: f32, levels: u32) -> BundleLod {
    let detail = detail.clamp(0.0, 1.0);
    let c = detail * (full as f32 + delta);
    let (strands, width_scale, last_width) = if c >= full as f32 {
        (full, 1.0, 1.0)
    } else {
        let drawn = (c.ceil() as u32).clamp(1, full.max(1));
        let c = c.max(1e-6);
        (
            drawn,
            full as f32 / c,
            (c - (drawn - 1) as f32).clamp(0.0, 1.0),
        )
    };
    let continuous = if detail > 0.0 {
        (-detail.log2() * VERTEX_RATE).clamp(0.0, (levels - 1) as f32)
    } else {
        (levels - 1) as f32
    };
    let level = (continuous.floor() as u32).min(levels - 1);
    let morph = if level + 1 >= levels {
        0.0
    } else {
        continuous - level as f32
    };
    BundleLod {
        strands,
        width_scale,
        last_width,
        level,
        morph,
    }
}

/// The per-bundle offset δ ∈ [0, 1).
pub fn bundle_offset(character: u32, face: u32) -> f32 {
    unit_float(hash2(
        0x10d0_5eed ^ character.wrapping_mul(0x9e37_79b9),
        face,
    ))
}

/// A bundle's extent in world space: centre and radius (for culling and
/// distance) and cross-section size h (for L).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BundleExtent {
    pub centre: Vec3,
    pub radius: f32,
    pub size: f32,
}

/// The extents of every bundle of `mesh` (world space).
pub fn bundle_extents(mesh: &HairMesh) -> Vec<BundleExtent> {
    mesh.faces
        .iter()
        .map(|face| {
            let corners = face_corners(face);
            let mut centre = Vec3::ZERO;
            let mut count = 0.0;
            for layer in &mesh.layers {
                for &c in corners {
                    centre += layer.positions[c as usize];
                    count += 1.0;
                }
            }
            centre /= count;
            let mut radius: f32 = 0.0;
            let mut size: f32 = 0.0;
            for layer in &mesh.layers {
                for (i, &a) in corners.iter().enumerate() {
                    let pa = layer.positions[a as usize];
                    radius = radius.max(pa.distance(centre));
                    for &b in &corners[i + 1..] {
                        size = size.max(pa.distance(layer.positions[b as usize]));
                    }
                }
            }
            BundleExtent {
                centre,
                radius: radius + CULL_MARGIN_CM,
                size,
            }
        })
        .collect()
}

/// What the camera sees: for L and culling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewInfo {
    pub eye: Vec3,
    pub view_proj: Mat4,
    /// Image height in pixels.
    pub height: f32,
    /// tan of half the vertical field of view.
    pub tan_half_fov: f32,
    /// Unit direction toward the key light, and how far shadows reach (the
    /// scene's diameter): culling keeps bundles whose shadows are in view.
    pub light_dir: Vec3,
    pub shadow_reach: f32,
}

impl ViewInfo {
    /// No view (for plans without LOD, which neither cull nor measure).
    pub const NONE: ViewInfo = ViewInfo {
        eye: Vec3::ZERO,
        view_proj: Mat4::IDENTITY,
        height: 1.0,
        tan_half_fov: 1.0,
        light_dir: Vec3::Y,
        shadow_reach: 0.0,
    };

    /// The six frustum planes (inward normals) of a [0, 1]-depth projection.
    fn planes(&self) -> [Vec4; 6] {
        let m = self.view_proj.transpose();
        let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
        [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| p / p.truncate().length())
    }
}

/// One character as the planner sees it.
pub struct CharacterView<'a> {
    /// Strands per face, prefix sums (`first_strand[f]..first_strand[f+1]`).
    pub first_strand: &'a [u32],
    /// Per face, where it is (see [`bundle_extents`]); read only with LOD,
    /// so a plan without LOD may pass none.
    pub extents: &'a [BundleExtent],
}

/// One level's strands: a contiguous range of drawn strands, one draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LevelRange {
    pub segments: u32,
    pub first_strand: u32,
    pub end_strand: u32,
    /// Halvings from the full segment count (the explicit baseline's vertex step is 2^level).
    pub level: u32,
    /// Bundles in the range.
    pub bundles: u32,
}

/// A frame's drawn bundles, grouped by level.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FramePlan {
    /// Drawn bundles, level by level, then a sentinel whose `first_strand`
    /// is the number of drawn strands.
    pub bundles: Vec<DrawnBundle>,
    pub levels: Vec<LevelRange>,
    pub strands: u32,
    pub vertices: u64,
    /// The α actually used (raised when the frame had to fit a budget).
    pub lod_pixels: Option<f32>,
}

impl FramePlan {
    /// Splits a plan of one level (every strand at full detail, as
    /// `SceneData::full_plan`) into plans of at most `max_vertices`
    /// vertices each, in order: generating them one after the other yields
    /// the same strands as the whole plan, for a look that does not fit one
    /// buffer. A face whose strands straddle two plans appears in both, the
    /// second part starting at `first_in_face`.
    pub fn split(&self, max_vertices: u64) -> Result<Vec<FramePlan>, PlanError> {
        let mut plans = Vec::new();
        let mut chunk = FramePlan::default();
        let finish = |chunk: &mut FramePlan, plans: &mut Vec<FramePlan>| {
            let mut done = std::mem::take(chunk);
            done.bundles.push(DrawnBundle {
                first_strand: done.strands,
                ..Default::default()
            });
            done.levels = vec![LevelRange {
                segments: done.bundles[0].segments,
                first_strand: 0,
                end_strand: done.strands,
                level: 0,
                bundles: done.bundles.len() as u32 - 1,
            }];
            plans.push(done);
        };
        for pair in self.bundles.windows(2) {
            let (bundle, next) = (pair[0], pair[1]);
            let per_strand = bundle.segments as u64 + 1;
            if per_strand > max_vertices {
                return Err(format!(
                    "one strand has {per_strand} vertices, more than one buffer holds ({max_vertices})"
                ).into());
            }
            let mut first = bundle.first_in_face;
            let end = bundle.first_in_face + (next.first_strand - bundle.first_strand);
            while first < end {
                let room = ((max_vertices - chunk.vertices) / per_strand) as u32;
                if room == 0 {
                    finish(&mut chunk, &mut plans);
                    continue;
                }
                let strands = room.min(end - first);
                chunk.bundles.push(DrawnBundle {
                    first_strand: chunk.strands,
                    vertex_base: chunk.vertices as u32,
                    first_in_face: first,
                    ..bundle
                });
                chunk.strands += strands;
                chunk.vertices += strands as u64 * per_strand;
                first += strands;
            }
        }
        if !chunk.bundles.is_empty() {
            finish(&mut chunk, &mut plans);
        }
        Ok(plans)
    }
}

/// Plans a frame. `lod: None` draws every strand with every vertex (and
/// culls nothing); with LOD, when the frame would need more than
/// `vertex_budget` vertices, α is raised until it fits.
pub fn plan_frame(
    characters: &[CharacterView<'_>],
    segments: u32,
    view: &ViewInfo,
    lod: Option<LodSettings>,
    vertex_budget: u64,
) -> Result<FramePlan, PlanError> {
    let Some(mut settings) = lod else {
        let plan = plan_with(characters, segments, view, None);
        if plan.vertices > vertex_budget {
            return Err(format!(
                "{} strands x {} vertices do not fit one frame's buffer ({} vertices at most): turn on LOD or draw fewer strands",
                plan.strands,
                segments + 1,
                vertex_budget
            ).into());
        }
        return Ok(plan);
    };
    for _ in 0..12 {
        let plan = plan_with(characters, segments, view, Some(settings));
        if plan.vertices <= vertex_budget {
            return Ok(plan);
        }
        let ratio = vertex_budget as f32 / plan.vertices as f32;
        settings.pixels /= ratio.sqrt().min(0.95);
    }
    Err(format!(
        "the frame does not fit its buffer ({vertex_budget} vertices) even at low detail: draw fewer characters or strands"
    ).into())
}

fn plan_with(
    characters: &[CharacterView<'_>],
    segments: u32,
    view: &ViewInfo,
    lod: Option<LodSettings>,
) -> FramePlan {
    let levels = if lod.is_some() {
        level_count(segments)
    } else {
        1
    };
    let planes = view.planes();
    let mut by_level: Vec<Vec<(DrawnBundle, u32)>> = vec![Vec::new(); levels as usize];
    for (c, character) in characters.iter().enumerate() {
        for (f, face_strands) in character.first_strand.windows(2).enumerate() {
            let full = face_strands[1] - face_strands[0];
            if full == 0 {
                continue;
            }
            let detail = match lod {
                None => BundleLod {
                    strands: full,
                    width_scale: 1.0,
                    last_width: 1.0,
                    level: 0,
                    morph: 0.0,
                },
                Some(settings) => {
                    let extent = &character.extents[f];
                    // The capsule from the bundle to where its shadow falls
                    // is outside when both ends are behind one plane.
                    let near = extent.centre.extend(1.0);
                    let far = (extent.centre - view.light_dir * view.shadow_reach).extend(1.0);
                    if planes
                        .iter()
                        .any(|p| p.dot(near) < -extent.radius && p.dot(far) < -extent.radius)
                    {
                        continue;
                    }
                    let distance = view.eye.distance(extent.centre).max(1e-3);
                    let pixels = extent.size * view.height / (2.0 * distance * view.tan_half_fov);
                    let detail = (pixels / settings.pixels).min(1.0);
                    bundle_lod(full, detail, bundle_offset(c as u32, f as u32), levels)
                }
            };
            let bundle = DrawnBundle {
                first_strand: 0,
                character: c as u32,
                face: f as u32,
                vertex_base: 0,
                segments: segments >> detail.level,
                width_scale: detail.width_scale,
                last_width: detail.last_width,
                morph: detail.morph,
                // LOD draws a prefix of each face's strands.
                first_in_face: 0,
            };
            by_level[detail.level as usize].push((bundle, detail.strands));
        }
    }
    let mut plan = FramePlan {
        lod_pixels: lod.map(|l| l.pixels),
        ..Default::default()
    };
    let (mut strand, mut vertex) = (0u32, 0u64);
    for (level, bundles) in by_level.into_iter().enumerate() {
        let first = strand;
        let bundle_count = bundles.len() as u32;
        let level_segments = segments >> level;
        for (mut bundle, count) in bundles {
            bundle.first_strand = strand;
            bundle.vertex_base = vertex as u32;
            strand += count;
            vertex += count as u64 * (level_segments as u64 + 1);
            plan.bundles.push(bundle);
        }
        if strand > first {
            plan.levels.push(LevelRange {
                segments: level_segments,
                first_strand: first,
                end_strand: strand,
                level: level as u32,
                bundles: bundle_count,
            });
        }
    }
    plan.bundles.push(DrawnBundle {
        first_strand: strand,
        ..Default::default()
    });
    plan.strands = strand;
    plan.vertices = vertex;
    plan
}
