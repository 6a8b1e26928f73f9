//! Scenes: one character or a crowd, each character a look (preset), a hair
//! mesh and a placement, and the animation that moves the hair mesh.
//!
//! ```text
//!  Scene ── characters[i]: preset + rest hair mesh + placement + phase
//!        ── pose(time) ──> world-space hair mesh per character (head turn,
//!                          sway of the layers), from the small mesh only
//! ```
//!
//! **Animation.** A character turns its head (a slow yaw and a slight nod
//! about the top of the neck) and its hair sways: layer l of L is pushed
//! sideways and back by a travelling sine weighted by (l / (L - 1))², so roots
//! stay on the scalp and tips move most. Only the few hundred hair mesh
//! vertices are animated; the strands are regenerated from the moved mesh,
//! and since roots, random numbers and styling are all functions of the
//! face, the strand's index and uv (never of the pose), the same strands
//! follow the mesh: the styling stays attached. A swayed vertex that would
//! enter the head is pushed back out along the head's radius.
//!
//! **Crowds.** `Scene::crowd(n, base)` lays characters out on a jittered
//! grid, rows receding from the camera. Character 0 wears `base` itself;
//! the others cycle through the built-in presets with their own seed, a hair
//! colour from a palette of natural shades, and hair mesh lengths scaled by
//! 0.85-1.15 (a variation of the mesh, fitted back outside the head). All
//! characters share `base`'s strand count, segments and width: one kernel
//! generates them together, and vertex LOD halves one common segment count.

use crate::formats::preset_hair_mesh;
use crate::hairmesh::{builtin, HairMesh};
use crate::hash::{hash2, unit_float};
use crate::preset::{builtin_preset, Preset, PresetError};
use glam::{Affine3A, Quat, Vec3};

/// Why a scene could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error(transparent)]
    Preset(#[from] PresetError),
    #[error("a crowd has 1..={MAX_CHARACTERS} characters, not {0}")]
    CrowdSize(u32),
}

/// Where a character stands: position of its head's origin, turn about +y
/// (radians) and uniform scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub position: Vec3,
    pub yaw: f32,
    pub scale: f32,
}

impl Placement {
    pub const ORIGIN: Placement = Placement {
        position: Vec3::ZERO,
        yaw: 0.0,
        scale: 1.0,
    };

    pub fn transform(&self) -> Affine3A {
        Affine3A::from_scale_rotation_translation(
            Vec3::splat(self.scale),
            Quat::from_rotation_y(self.yaw),
            self.position,
        )
    }
}

/// One character of a scene.
#[derive(Clone, Debug)]
pub struct Character {
    pub preset: Preset,
    /// The hair mesh at rest, in the head's frame.
    pub mesh: HairMesh,
    pub placement: Placement,
    /// Animation phase offset (radians), so a crowd does not move in step.
    pub phase: f32,
}

/// A character as drawn this frame, posed from outside the scene's own
/// scripted motion (the dynamics, `crate::dynamics::scene`).
#[derive(Clone, Debug)]
pub struct CharacterPose {
    /// The hair mesh, world space.
    pub mesh: HairMesh,
    /// The head's world transform.
    pub head: Affine3A,
    /// The body's world transform (the head turns on it).
    pub body: Affine3A,
}

/// Animation amplitudes; `Motion::STILL` leaves every mesh at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Peak head turn, degrees.
    pub head_turn_degrees: f32,
    /// Peak sideways displacement of the tip layer, cm.
    pub sway_cm: f32,
}

impl Motion {
    pub const STILL: Motion = Motion {
        head_turn_degrees: 0.0,
        sway_cm: 0.0,
    };
    pub const DEFAULT: Motion = Motion {
        head_turn_degrees: 22.0,
        sway_cm: 2.0,
    };
}

/// The pivot of the head turn, at the top of the neck (head frame, cm).
use crate::head::NECK_PIVOT;
/// Seconds per head-turn cycle and per sway cycle.
const TURN_PERIOD_S: f32 = 7.0;
const SWAY_PERIOD_S: f32 = 2.6;
/// Most characters a scene holds (the kernel indexes them with u32, this
/// keeps a crowd's static data within a few megabytes).
pub const MAX_CHARACTERS: u32 = 1024;

/// A set of characters rendered together.
#[derive(Clone, Debug)]
pub struct Scene {
    pub characters: Vec<Character>,
}

/// Natural hair colours (sRGB) the crowd draws from.
/// Natural hair shades as (melanin, redness): from black through browns,
/// auburn and red to blond.
const PALETTE: [[f32; 2]; 8] = [
    [0.95, 0.1],
    [0.8, 0.2],
    [0.65, 0.25],
    [0.55, 0.5],
    [0.4, 0.3],
    [0.25, 0.3],
    [0.5, 0.9],
    [0.9, 0.05],
];
/// Looks the crowd cycles through after character 0.
const CROWD_PRESETS: [&str; 7] = [
    "wavy", "straight", "curly", "ponytail", "clumped", "coily", "frizzy",
];

impl Scene {
    /// One character at the origin wearing `preset`.
    pub fn single(preset: &Preset) -> Result<Scene, PresetError> {
        Ok(Self::single_with(preset, preset_hair_mesh(preset)?))
    }

    /// One character at the origin wearing `preset` on `mesh` (a hair mesh
    /// the viewer loaded from a file rather than one `preset` can name).
    pub fn single_with(preset: &Preset, mesh: HairMesh) -> Scene {
        Scene {
            characters: vec![Character {
                mesh,
                preset: preset.clone(),
                placement: Placement::ORIGIN,
                phase: 0.0,
            }],
        }
    }

    /// `count` characters on a grid (see the module docs); the first wears `base`.
    pub fn crowd(count: u32, base: &Preset) -> Result<Scene, SceneError> {
        Self::crowd_with(count, base, preset_hair_mesh(base)?)
    }

    /// [`Scene::crowd`], the first character wearing `base` on `base_mesh`.
    pub fn crowd_with(count: u32, base: &Preset, base_mesh: HairMesh) -> Result<Scene, SceneError> {
        if count == 0 || count > MAX_CHARACTERS {
            return Err(SceneError::CrowdSize(count));
        }
        let columns = (count as f32).sqrt().ceil() as u32;
        let mut characters = Vec::with_capacity(count as usize);
        for i in 0..count {
            let key = hash2(0x00c0_ffee, i);
            let random = |stream: u32| unit_float(hash2(key, stream));
            let (row, column) = (i / columns, i % columns);
            // Rows alternate half a spacing so heads do not hide each other.
            let shift = if row % 2 == 1 { 0.5 } else { 0.0 };
            let position = Vec3::new(
                (column as f32 + shift - (columns as f32 - 1.0) * 0.5) * 48.0
                    + (random(1) - 0.5) * 10.0,
                (random(2) - 0.5) * 8.0,
                -(row as f32) * 60.0 + (random(3) - 0.5) * 10.0,
            );
            let placement = Placement {
                position,
                yaw: (random(4) - 0.5) * 0.9,
                scale: 0.94 + 0.12 * random(5),
            };
            let (preset, mesh) = if i == 0 {
                (base.clone(), base_mesh.clone())
            } else {
                let name = CROWD_PRESETS[(i as usize - 1) % CROWD_PRESETS.len()];
                let mut preset = builtin_preset(name).expect("crowd presets are built in");
                preset.strands = base.strands;
                preset.strands.seed = hash2(base.strands.seed, i);
                let [melanin, redness] = PALETTE[(hash2(key, 6) % PALETTE.len() as u32) as usize];
                let jitter = 0.94 + 0.12 * random(7);
                preset.shading.melanin = (melanin * jitter).min(1.0);
                preset.shading.melanin_redness = redness;
                preset.shading.color = None;
                let rest = builtin::builtin(&preset.hair_mesh).expect("built-in mesh");
                let mesh = vary_length(&rest, 0.85 + 0.3 * random(8));
                (preset, mesh)
            };
            characters.push(Character {
                preset,
                mesh,
                placement,
                phase: random(9) * std::f32::consts::TAU,
            });
        }
        Ok(Scene { characters })
    }

    /// The hair mesh of `character` in world space at `time` seconds.
    pub fn posed_mesh(&self, character: usize, time: f32, motion: Motion) -> HairMesh {
        let c = &self.characters[character];
        let local = if motion == Motion::STILL {
            c.mesh.clone()
        } else {
            animate(&c.mesh, time, motion, c.phase)
        };
        local.transformed(c.placement.transform() * head_pose(time, motion, c.phase))
    }

    /// The head's world transform of `character` at `time`.
    pub fn head_transform(&self, character: usize, time: f32, motion: Motion) -> Affine3A {
        let c = &self.characters[character];
        c.placement.transform() * head_pose(time, motion, c.phase)
    }

    /// The body's world transform of `character`: where it is placed (the
    /// scripted motion turns the head alone).
    pub fn body_transform(&self, character: usize) -> Affine3A {
        self.characters[character].placement.transform()
    }

    /// A box around every head and hair mesh at rest (with a margin).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        for c in &self.characters {
            let (lo, hi) = crate::camera::scene_bounds(&c.mesh);
            let t = c.placement.transform();
            for corner in 0..8 {
                let p = Vec3::new(
                    if corner & 1 == 0 { lo.x } else { hi.x },
                    if corner & 2 == 0 { lo.y } else { hi.y },
                    if corner & 4 == 0 { lo.z } else { hi.z },
                );
                let q = t.transform_point3(p);
                min = min.min(q);
                max = max.max(q);
            }
        }
        (min, max)
    }
}

/// The head's turn and nod at `time`, about the top of the neck.
fn head_pose(time: f32, motion: Motion, phase: f32) -> Affine3A {
    if motion.head_turn_degrees == 0.0 {
        return Affine3A::IDENTITY;
    }
    let angle = std::f32::consts::TAU * time / TURN_PERIOD_S + phase;
    let yaw = motion.head_turn_degrees.to_radians() * angle.sin();
    let nod = 0.2 * motion.head_turn_degrees.to_radians() * (2.0 * angle).sin();
    Affine3A::from_translation(NECK_PIVOT)
        * Affine3A::from_quat(Quat::from_rotation_y(yaw) * Quat::from_rotation_x(nod))
        * Affine3A::from_translation(-NECK_PIVOT)
}

/// The sway of the layers at `time` (head frame): see the module docs.
pub fn animate(mesh: &HairMesh, time: f32, motion: Motion, phase: f32) -> HairMesh {
    let mut out = mesh.clone();
    let last = (mesh.layers.len() - 1).max(1) as f32;
    for (l, layer) in out.layers.iter_mut().enumerate().skip(1) {
        let weight = (l as f32 / last).powi(2);
        for p in &mut layer.positions {
            // A wave travelling down the hair: lower points lag behind.
            let angle = std::f32::consts::TAU * time / SWAY_PERIOD_S + phase - 0.06 * p.y;
            let offset =
                Vec3::new(angle.sin(), 0.0, -0.4 * (angle * 0.7).cos()) * (motion.sway_cm * weight);
            *p = keep_outside_head(*p + offset);
        }
    }
    out
}

/// Scales every layer's offset from its root by `factor` (longer or shorter
/// hair from the same scalp), keeping the result outside the head.
pub fn vary_length(mesh: &HairMesh, factor: f32) -> HairMesh {
    let mut out = mesh.clone();
    let roots = mesh.layers[0].positions.clone();
    for layer in out.layers.iter_mut().skip(1) {
        for (p, root) in layer.positions.iter_mut().zip(&roots) {
            *p = keep_outside_head(*root + (*p - *root) * factor);
        }
    }
    out
}

/// Clearance (cm) animated and varied vertices keep from the head; below
/// the built-in meshes' own fitting clearance, so a mesh at rest is untouched.
const HEAD_CLEARANCE: f32 = 0.3;

/// `p` moved out of the bust to [`HEAD_CLEARANCE`] along its normal, or
/// left where it is when it is clear.
fn keep_outside_head(p: Vec3) -> Vec3 {
    crate::head::pushed_outside(p, HEAD_CLEARANCE)
}
