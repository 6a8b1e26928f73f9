//! The lighting and view contract: how a frame is lit and how its linear
//! radiance becomes pixels, in physical terms a path tracer can rebuild
//! from the docs alone (`web/docs/shading.html`, "Lighting contract";
//! `tests/cycles_reference.py` does it in Blender's Cycles).
//!
//! Units: radiance relative to a white Lambertian surface (albedo 1). A
//! directional light of irradiance `E` makes such a surface facing it
//! `E / π`; a uniform environment of radiance `L` makes it `L` wherever
//! nothing shadows it.
//!
//! ```text
//!  rig       sun (key)                          environment                        shadows
//!  studio    irradiance 2.2π from --light       sky gradient: 0.10 (down, warm)      sun and rim: a deep opacity
//!            (a white card facing it: 2.2)      to 0.30-0.38 (up, cool),             map each; environment: the
//!                                               plus a rim: irradiance 0.5π from     hair's and head's occlusion
//!                                               behind and above the key              (both renderers alike)
//!  sun-sky   irradiance π from --light          uniform white, radiance 0.3          sun and sky shadowed
//!            (a white card facing it: 1.0)      (nothing else)
//!  furnace   none                               uniform white, radiance 1            shadowed
//! ```
//!
//! Views: `filmic` (the default) puts linear radiance through Narkowicz's
//! fit of the ACES curve (after an exposure of 1.1) and then the sRGB
//! curve; `standard` is the plain sRGB curve, clipped at 1, as Blender's
//! "Standard" view.

use crate::camera::ArgumentError;
use crate::preset::echoed;
use glam::Vec3;

/// Which lights a frame has (see the module docs for their numbers).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LightingRig {
    /// The viewer's default: a key light, a rim from behind and a studio sky.
    #[default]
    Studio,
    /// Exactly one white sun of irradiance π and a uniform white sky of
    /// radiance 0.3, both shadowed: the scene a path tracer rebuilds.
    SunSky,
    /// A uniform white sky of radiance 1 and nothing else (the white
    /// furnace: hair of no absorption returns nearly what it receives);
    /// with sun-sky, it separates the sky's share of a picture from the sun's.
    Furnace,
}

/// How linear radiance becomes a pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ViewTransform {
    /// ACES (Narkowicz's fit) after an exposure of 1.1, then sRGB.
    #[default]
    Filmic,
    /// The sRGB curve alone, clipped at 1 (Blender's "Standard").
    Standard,
}

/// A frame's lights and view transform.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lighting {
    pub rig: LightingRig,
    pub view: ViewTransform,
}

/// Radiance of a white Lambertian surface facing the sun (its irradiance / π).
pub const STUDIO_SUN_RADIANCE: f32 = 2.2;
pub const SUN_SKY_SUN_RADIANCE: f32 = 1.0;
/// The sun's angular size (both rigs): its shadows' penumbrae grow as a
/// disc this wide makes them (`LIGHT_PENUMBRA_PER_CM` in
/// shaders/shared/camera.wgsl is its tangent).
pub const SUN_ANGULAR_DIAMETER_DEGREES: f32 = 8.0;
/// The sun-sky rig's uniform sky radiance.
pub const SUN_SKY_SKY_RADIANCE: f32 = 0.3;
/// The studio sky's radiance straight up and straight down (linear RGB);
/// between them it follows `(1 + y) / 2`.
pub const STUDIO_SKY_UP: Vec3 = Vec3::new(0.30, 0.33, 0.38);
pub const STUDIO_SKY_DOWN: Vec3 = Vec3::new(0.10, 0.09, 0.085);
/// The studio rim light's irradiance / π (a white card facing it: 0.5).
pub const STUDIO_RIM_RADIANCE: f32 = 0.5;

/// Toward the studio rim for a key light toward `to_key` (unit): opposite
/// the key around the vertical, about 20 degrees up.
pub fn studio_rim_direction(to_key: Vec3) -> Vec3 {
    Vec3::new(-to_key.x, 0.35, -to_key.z).normalize()
}

impl LightingRig {
    pub const ALL: [LightingRig; 3] = [
        LightingRig::Studio,
        LightingRig::SunSky,
        LightingRig::Furnace,
    ];

    pub fn name(self) -> &'static str {
        match self {
            LightingRig::Studio => "studio",
            LightingRig::SunSky => "sun-sky",
            LightingRig::Furnace => "furnace",
        }
    }

    /// `studio`, `sun-sky` or `furnace` (the CLI's `--lighting`, the URL's `lighting=`).
    pub fn parse(text: &str) -> Result<Self, ArgumentError> {
        let name = text.trim();
        Self::ALL
            .into_iter()
            .find(|rig| rig.name() == name)
            .ok_or_else(|| {
                format!(
                    "expected studio, sun-sky or furnace, got {:?}",
                    echoed(text)
                )
                .into()
            })
    }

    /// The sun's radiance on a white Lambertian surface facing it.
    pub fn sun_radiance(self) -> f32 {
        match self {
            LightingRig::Studio => STUDIO_SUN_RADIANCE,
            LightingRig::SunSky => SUN_SKY_SUN_RADIANCE,
            LightingRig::Furnace => 0.0,
        }
    }

    /// The sky's radiance straight up (sun-sky and furnace: everywhere).
    pub fn sky_up(self) -> Vec3 {
        match self {
            LightingRig::Studio => STUDIO_SKY_UP,
            LightingRig::SunSky => Vec3::splat(SUN_SKY_SKY_RADIANCE),
            LightingRig::Furnace => Vec3::ONE,
        }
    }

    /// The sky's radiance straight down.
    pub fn sky_down(self) -> Vec3 {
        match self {
            LightingRig::Studio => STUDIO_SKY_DOWN,
            _ => self.sky_up(),
        }
    }

    /// The shaders' code for the rig (`frame.lighting`).
    pub fn code(self) -> u32 {
        self as u32
    }
}

impl ViewTransform {
    pub const ALL: [ViewTransform; 2] = [ViewTransform::Filmic, ViewTransform::Standard];

    pub fn name(self) -> &'static str {
        match self {
            ViewTransform::Filmic => "filmic",
            ViewTransform::Standard => "standard",
        }
    }

    /// `filmic` or `standard` (the CLI's `--view`, the URL's `view=`).
    pub fn parse(text: &str) -> Result<Self, ArgumentError> {
        let name = text.trim();
        Self::ALL
            .into_iter()
            .find(|view| view.name() == name)
            .ok_or_else(|| format!("expected filmic or standard, got {:?}", echoed(text)).into())
    }

    /// The shaders' code for the view (`frame.view_transform`).
    pub fn code(self) -> u32 {
        self as u32
    }
}

impl std::fmt::Display for LightingRig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::fmt::Display for ViewTransform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
