//! The look as data: the preset's sections (strands, the five styling
//! operations of `crate::style`, shading), their defaults and the limits
//! every value is checked against ([`super::keys`] names them per key).

use crate::shading::srgb_to_linear;
use crate::style::{Clump, Curl, Frizz, Fuzz, Kink};
use serde::{Deserialize, Serialize};

/// The preset format version this code writes and the newest it reads.
pub const PRESET_VERSION: u32 = 1;
/// The oldest preset format version this code reads (the first one).
pub const MIN_PRESET_VERSION: u32 = 1;

/// The largest strand count accepted (the paper's models are 100 000).
pub const MAX_STRANDS: u32 = 4_000_000;
/// The most segments per strand.
pub const MAX_SEGMENTS: u32 = 256;
/// Upper bound on strands x vertices, i.e. 4 GiB of generated vertices: past
/// this, neither the GPU buffers nor an export fit a machine.
pub const MAX_TOTAL_VERTICES: u64 = 1 << 27;
/// Largest clump grid (m x m texels in the tip texture).
pub const MAX_CLUMP_GRID: u32 = 256;
/// Largest length parameter, in cm: anything longer is a typo, not a look.
pub const MAX_LENGTH: f32 = 100.0;
/// Largest exponent and frequency accepted.
pub const MAX_EXPONENT: f32 = 64.0;
pub const MAX_FREQUENCY: f32 = 1000.0;
/// Narrowest highlight: below this the Gaussian lobes are narrower than a
/// real cuticle's scatter and alias.
pub const MIN_ROUGHNESS: f32 = 0.1;
/// Largest cuticle tilt, degrees (human hair: about 2 to 4).
pub const MAX_CUTICLE_TILT: f32 = 10.0;

/// Strand generation parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Strands {
    /// Number of strands over the whole hair mesh.
    pub count: u32,
    /// Segments per strand (vertices = segments + 1); a power of two keeps
    /// vertex level of detail exact.
    pub segments: u32,
    /// Seed of root positions and per-strand random numbers.
    pub seed: u32,
    /// Strand width at the root, in cm (it tapers toward the tip).
    pub width: f32,
}

impl Default for Strands {
    fn default() -> Self {
        Strands {
            count: 100_000,
            segments: 32,
            seed: 1,
            width: 0.008,
        }
    }
}

/// Which fibre shading model draws the hair.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadingModel {
    /// R, TT and TRT lobes plus multiple scattering (src/shading.rs).
    #[default]
    Physical,
    /// Kajiya-Kay with Scheuermann's two shifted highlights, kept for comparison.
    KajiyaKay,
}

impl ShadingModel {
    pub const NAMES: [&'static str; 2] = ["physical", "kajiya_kay"];
}

/// How the hair is shaded (rendering only: it never changes the strands).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Shading {
    /// `physical` (the default) or `kajiya_kay`.
    pub model: ShadingModel,
    /// Pigment: 0 white, about 0.25 blond, 0.5 light brown, 0.75 brown, 1 black.
    pub melanin: f32,
    /// Share of the melanin that is red pheomelanin, in [0, 1].
    pub melanin_redness: f32,
    /// A dye on top of the melanin, sRGB in [0, 1] (white: none).
    pub tint: [f32; 3],
    /// Longitudinal roughness: width of the highlights (β_R = roughness²).
    pub roughness: f32,
    /// Tilt of the cuticle scales, degrees: shifts the two highlights apart.
    pub cuticle_tilt: f32,
    /// A direct hair colour (sRGB), which replaces melanin and tint when
    /// set: older presets set it. It becomes the absorption that gives a
    /// volume of hair this colour (Chiang et al. 2016).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<[f32; 3]>,
    /// Strength of the highlights (1 is natural, 0 is matte).
    pub specular: f32,
    /// Strand-to-strand colour variation in [0, 1].
    pub variation: f32,
    /// Strand-to-strand roughness variation in [0, 1] (Cycles' "Random
    /// Roughness"): each strand's roughness is scaled by 1 + (2ξ - 1)·this,
    /// ξ its own random number, so highlights break from strand to strand.
    pub roughness_variation: f32,
    /// Strand-to-strand cuticle tilt variation in [0, 1]: each strand's
    /// tilt is scaled by 1 + (2ξ - 1)·this, ξ a random number of its own
    /// (independent of its roughness's), so its two highlights sit at its
    /// own height and break across the hair as real ones do.
    pub cuticle_tilt_variation: f32,
}

impl Default for Shading {
    fn default() -> Self {
        Shading {
            model: ShadingModel::Physical,
            melanin: 0.55,
            melanin_redness: 0.3,
            tint: [1.0, 1.0, 1.0],
            roughness: 0.35,
            cuticle_tilt: 2.0,
            color: None,
            specular: 1.0,
            variation: 0.3,
            roughness_variation: 0.0,
            cuticle_tilt_variation: 0.0,
        }
    }
}

impl Shading {
    /// The fibre's absorption per unit radius (linear RGB): from `color`
    /// when set, else melanin plus the dye.
    pub fn sigma_a(&self) -> glam::Vec3 {
        use crate::shading::{sigma_a_from_colour, sigma_a_from_melanin};
        let linear = |c: [f32; 3]| glam::Vec3::from_array(c.map(srgb_to_linear));
        match self.color {
            Some(colour) => sigma_a_from_colour(linear(colour)),
            None => {
                sigma_a_from_melanin(self.melanin, self.melanin_redness)
                    + sigma_a_from_colour(linear(self.tint))
            }
        }
    }

    /// The linear colour of a volume of this hair (the scalp's tint, the
    /// Kajiya-Kay albedo).
    pub fn albedo(&self) -> glam::Vec3 {
        crate::shading::colour_from_sigma_a(self.sigma_a())
    }
}

/// How the hair mesh moves (`crate::dynamics`): the look's physical
/// behaviour, used when a motion plays (the viewer's play, `simulate`,
/// `render --motion`); it never changes the strands at rest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Dynamics {
    /// Whether the viewer's play simulates (else the scripted sway).
    pub enabled: bool,
    /// Pull toward the authored pose carried by the head, in [0, 1]: 0
    /// free, 1 rigid (0.5: a 0.6 s spring; 0.35, the default, 1.2 s).
    pub stiffness: f32,
    /// Resistance of the columns to bending, in [0, 1].
    pub bending: f32,
    /// Loss of velocity per second (1/s).
    pub damping: f32,
    /// cm/s² (981 on Earth).
    pub gravity: f32,
    /// Share of the motion along the head and shoulders that contact
    /// stops, in [0, 1].
    pub friction: f32,
    /// Where the wind blows to, degrees about +y from +z (toward the camera).
    pub wind_direction: f32,
    /// The wind's push, cm/s².
    pub wind_strength: f32,
    /// How much the wind varies over space and time, in [0, 1].
    pub wind_turbulence: f32,
    /// Substeps a frame (XPBD's small steps).
    pub substeps: u32,
}

impl Default for Dynamics {
    fn default() -> Self {
        Dynamics {
            enabled: true,
            stiffness: 0.4,
            bending: 0.5,
            damping: 3.0,
            gravity: 981.0,
            friction: 0.1,
            wind_direction: 90.0,
            wind_strength: 0.0,
            wind_turbulence: 0.3,
            substeps: 16,
        }
    }
}

/// The most substeps a frame.
pub const MAX_SUBSTEPS: u32 = 64;

/// A complete look: hair mesh, strands, the five styling operations and shading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Preset {
    pub version: u32,
    /// A built-in hair mesh name or a path to a hair mesh JSON file.
    pub hair_mesh: String,
    pub strands: Strands,
    pub fuzz: Fuzz,
    pub frizz: Frizz,
    pub kink: Kink,
    pub curl: Curl,
    pub clump: Clump,
    pub shading: Shading,
    pub dynamics: Dynamics,
}

impl Default for Preset {
    fn default() -> Self {
        Preset {
            version: PRESET_VERSION,
            hair_mesh: "long".into(),
            strands: Strands::default(),
            fuzz: Fuzz::default(),
            frizz: Frizz::default(),
            kink: Kink::default(),
            curl: Curl::default(),
            clump: Clump::default(),
            shading: Shading::default(),
            dynamics: Dynamics::default(),
        }
    }
}

/// Generated strands larger than this get a note on their memory.
pub const LARGE_STRAND_BYTES: u64 = 1 << 30;

impl Preset {
    /// Bytes the generated strands take in memory, on the CPU (export) and
    /// on the GPU (one frame's vertex buffer) alike: 32 bytes per vertex
    /// (position, w, tangent, shade), `segments + 1` vertices per strand.
    pub fn strand_bytes(&self) -> u64 {
        self.strands.count as u64
            * (self.strands.segments as u64 + 1)
            * std::mem::size_of::<crate::layout::StrandVertex>() as u64
    }
}
