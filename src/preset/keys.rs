//! Every preset key, once: the single source of truth for what a key is
//! called, which field of [`Preset`] it is, which values it accepts, and how
//! the viewer shows it.
//!
//! ```text
//!  TOP_LEVEL + SECTIONS (this file): one Key per leaf of the JSON document
//!
//!  Key { name, kind: Field + valid range + slider, symbol, label, tooltip }
//!         │           │       │             │       │       │      │
//!         │           │       │             │       └───────┴──────┴─ the overlay's labels
//!         │           │       │             │                           and hover text (app/ui.rs)
//!         │           │       │             └─ the overlay's sliders (app/params.rs)
//!         │           │       └─ Preset::validate (preset/validate.rs): every file,
//!         │           │          `--set`, URL and built-in is checked here
//!         │           └─ typed get / get_mut: validate, the overlay's controls
//!         └─ the dotted key of preset files, `--set KEY=VALUE`, the
//!            URL hash (app/url.rs) and the overlay's hover text
//! ```
//!
//! A key's dotted name (`curl.rotations`) is written here and nowhere else
//! in `src/`: code that holds a field and needs its key asks [`key_of`];
//! code that holds a key asks [`key`]. The JSON shape itself comes from the
//! serde derives on [`Preset`]; `tests/presets.rs` checks that this table
//! names every serde leaf once and that each accessor reaches the field its
//! name says.
//!
//! The valid range is what a preset may hold (a typo is refused, an
//! extreme look is not); the slider's range is the narrower span worth
//! exploring by hand, always inside the valid one.

use super::look::{
    Preset, ShadingModel, MAX_CLUMP_GRID, MAX_CUTICLE_TILT, MAX_EXPONENT, MAX_FREQUENCY,
    MAX_LENGTH, MAX_SEGMENTS, MAX_STRANDS, MAX_SUBSTEPS, MIN_ROUGHNESS,
};
use std::ops::RangeInclusive;

/// Typed access to the field of [`Preset`] behind a key.
pub struct Field<T: 'static> {
    pub get: fn(&Preset) -> &T,
    pub get_mut: fn(&mut Preset) -> &mut T,
}

/// `field!(curl.rotations)`: the [`Field`] that reads and writes
/// `preset.curl.rotations`.
macro_rules! field {
    ($($part:ident).+) => {
        Field {
            get: |preset| &preset.$($part).+,
            get_mut: |preset| &mut preset.$($part).+,
        }
    };
}

/// A slider of the overlay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slider<T> {
    pub min: T,
    pub max: T,
    /// Moves logarithmically (for ranges over orders of magnitude).
    pub logarithmic: bool,
}

const fn linear<T>(min: T, max: T) -> Slider<T> {
    Slider {
        min,
        max,
        logarithmic: false,
    }
}

const fn log<T>(min: T, max: T) -> Slider<T> {
    Slider {
        min,
        max,
        logarithmic: true,
    }
}

/// What a key holds, how it is checked, and (for numbers) its slider.
pub enum Kind {
    /// The format version: one this code reads.
    Version(Field<u32>),
    /// A built-in hair mesh name or a path to a hair mesh file: never empty.
    HairMesh(Field<String>),
    /// A real number within `valid`.
    Real {
        field: Field<f32>,
        valid: RangeInclusive<f32>,
        slider: Slider<f32>,
    },
    /// A whole number within `valid` (`None`: any `u32`).
    Count {
        field: Field<u32>,
        valid: Option<RangeInclusive<u32>>,
        slider: Slider<u32>,
    },
    /// An sRGB colour, each component within `valid`.
    Rgb {
        field: Field<[f32; 3]>,
        valid: RangeInclusive<f32>,
    },
    /// An sRGB colour that may be absent: `null` removes it.
    OptionalRgb {
        field: Field<Option<[f32; 3]>>,
        valid: RangeInclusive<f32>,
    },
    /// The shading model, one of [`ShadingModel::NAMES`].
    Model(Field<ShadingModel>),
    /// On or off (`true` or `false`).
    Switch(Field<bool>),
}

const fn real(field: Field<f32>, valid: RangeInclusive<f32>, slider: Slider<f32>) -> Kind {
    Kind::Real {
        field,
        valid,
        slider,
    }
}

const fn count(field: Field<u32>, valid: Option<RangeInclusive<u32>>, slider: Slider<u32>) -> Kind {
    Kind::Count {
        field,
        valid,
        slider,
    }
}

/// Components of an sRGB colour: in [0, 1].
const UNIT: RangeInclusive<f32> = 0.0..=1.0;

/// One preset key.
pub struct Key {
    /// The dotted name (`curl.rotations`) shared by files, `--set` and URLs.
    pub name: &'static str,
    pub kind: Kind,
    /// Its symbol in the supplement's Table 1 (`r_curl`), or "" when the
    /// parameter is not one of its.
    pub symbol: &'static str,
    /// What the overlay calls it.
    pub label: &'static str,
    /// What the overlay says about it on hover.
    pub tooltip: &'static str,
}

impl Kind {
    /// The address of the field this kind reads in `preset`.
    fn address(&self, preset: &Preset) -> *const () {
        fn at<T>(value: &T) -> *const () {
            value as *const T as *const ()
        }
        match self {
            Kind::Version(field) | Kind::Count { field, .. } => at((field.get)(preset)),
            Kind::HairMesh(field) => at((field.get)(preset)),
            Kind::Real { field, .. } => at((field.get)(preset)),
            Kind::Rgb { field, .. } => at((field.get)(preset)),
            Kind::OptionalRgb { field, .. } => at((field.get)(preset)),
            Kind::Model(field) => at((field.get)(preset)),
            Kind::Switch(field) => at((field.get)(preset)),
        }
    }
}

impl Key {
    /// The overlay draws it as a slider (the numbers) rather than a control
    /// of its own (the hair mesh, the model, the colours).
    pub fn is_slider(&self) -> bool {
        matches!(self.kind, Kind::Real { .. } | Kind::Count { .. })
    }

    /// A JSON array of numbers (in a URL: comma-separated).
    pub fn is_array(&self) -> bool {
        matches!(self.kind, Kind::Rgb { .. } | Kind::OptionalRgb { .. })
    }

    /// May be absent, and is set to `null` to remove it.
    pub fn is_optional(&self) -> bool {
        matches!(self.kind, Kind::OptionalRgb { .. })
    }
}

/// A section of a preset (`curl`): a JSON object of keys, one styling
/// operation (named like its file in `src/style/`) or strands or shading.
pub struct Section {
    /// The JSON object's name, the prefix of its keys.
    pub name: &'static str,
    /// The overlay's heading.
    pub title: &'static str,
    /// How the hair is drawn, never which strands: it applies to a stored
    /// groom too, and is checked first by [`Preset::validate`].
    pub rendering_only: bool,
    /// Open when the overlay first shows.
    pub open: bool,
    /// Copies this section of `from` into `to` (the overlay's reset).
    pub copy: fn(to: &mut Preset, from: &Preset),
    /// Its keys, in the order of the struct's fields.
    pub keys: &'static [Key],
}

/// The keys outside any section.
pub static TOP_LEVEL: &[Key] = &[
    Key {
        name: "version",
        kind: Kind::Version(field!(version)),
        symbol: "",
        label: "Version",
        tooltip: "The preset format version the document was written for.",
    },
    Key {
        name: "hair_mesh",
        kind: Kind::HairMesh(field!(hair_mesh)),
        symbol: "",
        label: "Hair mesh",
        tooltip:
            "The hair mesh the strands grow in (or drop an .obj or hair mesh .json on the page).",
    },
];

/// Every section, in the order of [`Preset`]'s fields (the overlay's order).
pub static SECTIONS: &[Section] = &[
    Section {
        name: "strands",
        title: "Strands",
        rendering_only: false,
        open: false,
        copy: |to, from| to.strands = from.strands,
        keys: STRANDS,
    },
    Section {
        name: "fuzz",
        title: "Fuzz",
        rendering_only: false,
        open: false,
        copy: |to, from| to.fuzz = from.fuzz,
        keys: FUZZ,
    },
    Section {
        name: "frizz",
        title: "Frizz",
        rendering_only: false,
        open: false,
        copy: |to, from| to.frizz = from.frizz,
        keys: FRIZZ,
    },
    Section {
        name: "kink",
        title: "Kink",
        rendering_only: false,
        open: false,
        copy: |to, from| to.kink = from.kink,
        keys: KINK,
    },
    Section {
        name: "curl",
        title: "Curl",
        rendering_only: false,
        open: true,
        copy: |to, from| to.curl = from.curl,
        keys: CURL,
    },
    Section {
        name: "clump",
        title: "Clumping",
        rendering_only: false,
        open: true,
        copy: |to, from| to.clump = from.clump,
        keys: CLUMP,
    },
    Section {
        name: "shading",
        title: "Shading",
        rendering_only: true,
        open: false,
        copy: |to, from| to.shading = from.shading,
        keys: SHADING,
    },
    Section {
        name: "dynamics",
        title: "Dynamics",
        rendering_only: false,
        open: false,
        copy: |to, from| to.dynamics = from.dynamics,
        keys: DYNAMICS,
    },
];

static STRANDS: &[Key] = &[
    Key {
        name: "strands.count",
        kind: count(field!(strands.count), Some(1..=MAX_STRANDS), log(1000, 400_000)),
        symbol: "",
        label: "Count",
        tooltip: "Number of strands generated over the whole hair mesh.",
    },
    Key {
        name: "strands.segments",
        kind: count(field!(strands.segments), Some(1..=MAX_SEGMENTS), linear(2, 64)),
        symbol: "",
        label: "Segments",
        tooltip: "Segments per strand; vertices = segments + 1. Powers of two keep level of detail exact.",
    },
    Key {
        name: "strands.seed",
        kind: count(field!(strands.seed), None, linear(0, 9999)),
        symbol: "",
        label: "Seed",
        tooltip: "Seed of root positions and per-strand random numbers.",
    },
    Key {
        name: "strands.width",
        kind: real(field!(strands.width), 0.0..=MAX_LENGTH, linear(0.002, 0.05)),
        symbol: "",
        label: "Width (cm)",
        tooltip: "Strand width at the root in cm; it tapers toward the tip.",
    },
];

static FUZZ: &[Key] = &[
    Key {
        name: "fuzz.amplitude",
        kind: real(field!(fuzz.amplitude), 0.0..=MAX_LENGTH, linear(0.0, 3.0)),
        symbol: "a_fuzz",
        label: "Amplitude (cm)",
        tooltip: "Random offset of each strand at its tip, in cm, one direction per strand.",
    },
    Key {
        name: "fuzz.amplitude_exponent",
        kind: real(
            field!(fuzz.amplitude_exponent),
            0.0..=MAX_EXPONENT,
            linear(0.0, 6.0),
        ),
        symbol: "b_fuzz",
        label: "Amplitude exponent",
        tooltip: "How the offset grows from root to tip: w^b (higher keeps roots tidy).",
    },
    Key {
        name: "fuzz.distribution_exponent",
        kind: real(
            field!(fuzz.distribution_exponent),
            0.0..=MAX_EXPONENT,
            linear(0.0, 8.0),
        ),
        symbol: "c_fuzz",
        label: "Distribution exponent",
        tooltip: "Shapes how fuzz is spread over strands: xi^c (higher: a few strays, most tidy).",
    },
];

static FRIZZ: &[Key] = &[
    Key {
        name: "frizz.amplitude",
        kind: real(field!(frizz.amplitude), 0.0..=MAX_LENGTH, linear(0.0, 3.0)),
        symbol: "a_frizz",
        label: "Amplitude (cm)",
        tooltip: "Scale of a noise direction sampled at each strand's root and applied to the whole strand.",
    },
    Key {
        name: "frizz.amplitude_exponent",
        kind: real(field!(frizz.amplitude_exponent), 0.0..=MAX_EXPONENT, linear(0.0, 6.0)),
        symbol: "b_frizz",
        label: "Amplitude exponent",
        tooltip: "How frizz grows from root to tip: w^b.",
    },
    Key {
        name: "frizz.frequency",
        kind: real(field!(frizz.frequency), 0.0..=MAX_FREQUENCY, linear(0.0, 120.0)),
        symbol: "f_frizz",
        label: "Frequency",
        tooltip: "Noise frequency over the scalp's uv: higher makes neighbouring strands frizz apart.",
    },
];

static KINK: &[Key] = &[
    Key {
        name: "kink.amplitude",
        kind: real(field!(kink.amplitude), 0.0..=MAX_LENGTH, linear(0.0, 3.0)),
        symbol: "a_kink",
        label: "Amplitude (cm)",
        tooltip:
            "Scale of a noise direction sampled at every vertex: irregular bends along the strand.",
    },
    Key {
        name: "kink.amplitude_exponent",
        kind: real(
            field!(kink.amplitude_exponent),
            0.0..=MAX_EXPONENT,
            linear(0.0, 6.0),
        ),
        symbol: "b_kink",
        label: "Amplitude exponent",
        tooltip: "How kink grows from root to tip: w^b.",
    },
    Key {
        name: "kink.frequency_uv",
        kind: real(
            field!(kink.frequency_uv),
            0.0..=MAX_FREQUENCY,
            linear(0.0, 120.0),
        ),
        symbol: "f_kink^uv",
        label: "Frequency across (uv)",
        tooltip: "Noise frequency across the scalp: how differently neighbouring strands kink.",
    },
    Key {
        name: "kink.frequency_w",
        kind: real(
            field!(kink.frequency_w),
            0.0..=MAX_FREQUENCY,
            linear(0.0, 40.0),
        ),
        symbol: "f_kink^w",
        label: "Frequency along (w)",
        tooltip: "Noise frequency along the strand: roughly the number of kinks per strand.",
    },
];

static CURL: &[Key] = &[
    Key {
        name: "curl.amplitude",
        kind: real(field!(curl.amplitude), 0.0..=MAX_LENGTH, linear(0.0, 3.0)),
        symbol: "a_curl",
        label: "Amplitude (cm)",
        tooltip: "Radius of the spiral at the tip, in cm.",
    },
    Key {
        name: "curl.amplitude_exponent",
        kind: real(
            field!(curl.amplitude_exponent),
            0.0..=MAX_EXPONENT,
            linear(0.0, 6.0),
        ),
        symbol: "b_curl",
        label: "Amplitude exponent",
        tooltip: "How the spiral's radius grows from root to tip: w^b.",
    },
    Key {
        name: "curl.distribution_exponent",
        kind: real(
            field!(curl.distribution_exponent),
            0.0..=MAX_EXPONENT,
            linear(0.0, 4.0),
        ),
        symbol: "c_curl",
        label: "Distribution exponent",
        tooltip: "Shifts the rotations toward the tip (above 1) or the root (below 1).",
    },
    Key {
        name: "curl.frequency",
        kind: real(
            field!(curl.frequency),
            0.0..=MAX_FREQUENCY,
            linear(0.0, 60.0),
        ),
        symbol: "f_curl",
        label: "Phase frequency",
        tooltip: "Frequency of the noise that shifts each strand's spiral phase.",
    },
    Key {
        name: "curl.rotations",
        kind: real(
            field!(curl.rotations),
            -MAX_FREQUENCY..=MAX_FREQUENCY,
            linear(-30.0, 30.0),
        ),
        symbol: "r_curl",
        label: "Rotations",
        tooltip: "Number of spiral turns from root to tip; the sign sets the direction.",
    },
];

static CLUMP: &[Key] = &[
    Key {
        name: "clump.thickness",
        kind: real(field!(clump.thickness), 0.0..=MAX_LENGTH, linear(0.0, 3.0)),
        symbol: "a_clump",
        label: "Thickness (cm)",
        tooltip: "Radius of a clump at the tip, in cm; 0 pulls its tips into one point.",
    },
    Key {
        name: "clump.exponent",
        kind: real(field!(clump.exponent), 0.0..=MAX_EXPONENT, linear(0.0, 6.0)),
        symbol: "b_clump",
        label: "Exponent",
        tooltip: "How clumping grows from root to tip: w^b.",
    },
    Key {
        name: "clump.noise_amount",
        kind: real(field!(clump.noise_amount), 0.0..=1.0, linear(0.0, 0.2)),
        symbol: "n_clump",
        label: "Noise amount",
        tooltip: "Noise offset of the uv before the clump lookup: breaks up the grid of clumps.",
    },
    Key {
        name: "clump.noise_frequency",
        kind: real(
            field!(clump.noise_frequency),
            0.0..=MAX_FREQUENCY,
            linear(0.0, 60.0),
        ),
        symbol: "f_clump",
        label: "Noise frequency",
        tooltip: "Frequency of that noise offset.",
    },
    Key {
        name: "clump.grid",
        kind: count(field!(clump.grid), Some(1..=MAX_CLUMP_GRID), linear(1, 128)),
        symbol: "m_clump",
        label: "Grid (m x m)",
        tooltip: "Clump centres per side of the uv square: more means more, thinner clumps.",
    },
    Key {
        name: "clump.percentage",
        kind: real(field!(clump.percentage), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "p_clump",
        label: "Percentage",
        tooltip: "Fraction of strands that join a clump.",
    },
    Key {
        name: "clump.variation",
        kind: real(field!(clump.variation), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "v_clump",
        label: "Variation",
        tooltip:
            "0: a clump's strands share frizz and kink and move as one lock; 1: each keeps its own.",
    },
];

static SHADING: &[Key] = &[
    Key {
        name: "shading.model",
        kind: Kind::Model(field!(shading.model)),
        symbol: "",
        label: "Model",
        tooltip: "Physical: R, TT and TRT lobes with multiple scattering (Marschner, Karis). \
                  Kajiya-Kay: the older empirical model, for comparison.",
    },
    Key {
        name: "shading.melanin",
        kind: real(field!(shading.melanin), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Melanin",
        tooltip: "Pigment of the fibre: 0 white, 0.25 blond, 0.5 light brown, 0.75 brown, 1 black (ignored while a direct colour is set).",
    },
    Key {
        name: "shading.melanin_redness",
        kind: real(field!(shading.melanin_redness), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Redness",
        tooltip: "Share of red pheomelanin in the pigment: 0 ash, 1 red.",
    },
    Key {
        name: "shading.tint",
        kind: Kind::Rgb {
            field: field!(shading.tint),
            valid: UNIT,
        },
        symbol: "",
        label: "Dye tint",
        tooltip: "A dye colour on top of the melanin (white: none).",
    },
    Key {
        name: "shading.roughness",
        kind: real(field!(shading.roughness), MIN_ROUGHNESS..=1.0, linear(0.1, 1.0)),
        symbol: "",
        label: "Roughness",
        tooltip: "Longitudinal roughness: how wide the highlights spread along the hair (β_R = roughness²).",
    },
    Key {
        name: "shading.cuticle_tilt",
        kind: real(field!(shading.cuticle_tilt), 0.0..=MAX_CUTICLE_TILT, linear(0.0, 10.0)),
        symbol: "",
        label: "Cuticle tilt (°)",
        tooltip: "Tilt of the cuticle scales: moves the white highlight toward the root and the coloured one toward the tip.",
    },
    Key {
        name: "shading.color",
        kind: Kind::OptionalRgb {
            field: field!(shading.color),
            valid: UNIT,
        },
        symbol: "",
        label: "Direct colour",
        tooltip: "Set a hair colour directly instead of melanin and dye (older presets do); \
                  it becomes the absorption that gives a head of hair this colour.",
    },
    Key {
        name: "shading.specular",
        kind: real(field!(shading.specular), 0.0..=4.0, linear(0.0, 4.0)),
        symbol: "",
        label: "Specular",
        tooltip: "Strength of the highlights (R and TRT; 1 is physical).",
    },
    Key {
        name: "shading.variation",
        kind: real(field!(shading.variation), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Colour variation",
        tooltip: "How much strands differ in colour from one another.",
    },
    Key {
        name: "shading.roughness_variation",
        kind: real(field!(shading.roughness_variation), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Roughness variation",
        tooltip: "How much strands differ in roughness (Cycles' Random Roughness): highlights break from strand to strand.",
    },
    Key {
        name: "shading.cuticle_tilt_variation",
        kind: real(field!(shading.cuticle_tilt_variation), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Tilt variation",
        tooltip: "How much strands differ in cuticle tilt: each strand's highlights sit at their own height along the hair.",
    },
];

static DYNAMICS: &[Key] = &[
    Key {
        name: "dynamics.enabled",
        kind: Kind::Switch(field!(dynamics.enabled)),
        symbol: "",
        label: "Simulate",
        tooltip: "Play simulates the hair mesh (off: the scripted sway).",
    },
    Key {
        name: "dynamics.stiffness",
        kind: real(field!(dynamics.stiffness), 0.0..=1.0, linear(0.05, 1.0)),
        symbol: "",
        label: "Stiffness",
        tooltip: "Pull toward the styled pose carried by the head: 0 free, 1 rigid (0.35 swings back in about 1.2 s, 0.5 in 0.6 s).",
    },
    Key {
        name: "dynamics.bending",
        kind: real(field!(dynamics.bending), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Bending",
        tooltip: "How much the hair resists bending along its length.",
    },
    Key {
        name: "dynamics.damping",
        kind: real(field!(dynamics.damping), 0.0..=100.0, linear(0.0, 10.0)),
        symbol: "",
        label: "Damping (1/s)",
        tooltip: "Velocity lost per second: higher settles sooner.",
    },
    Key {
        name: "dynamics.gravity",
        kind: real(field!(dynamics.gravity), 0.0..=10_000.0, linear(0.0, 2000.0)),
        symbol: "",
        label: "Gravity (cm/s²)",
        tooltip: "981 on Earth. The styled pose is what gravity holds upright; a tilted head lets the hair fall.",
    },
    Key {
        name: "dynamics.friction",
        kind: real(field!(dynamics.friction), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Friction",
        tooltip: "Share of the sliding along the head and shoulders that contact stops.",
    },
    Key {
        name: "dynamics.wind_direction",
        kind: real(field!(dynamics.wind_direction), -360.0..=360.0, linear(-180.0, 180.0)),
        symbol: "",
        label: "Wind to (°)",
        tooltip: "Where the wind blows to, degrees about the vertical from the camera's side (90: to the character's left).",
    },
    Key {
        name: "dynamics.wind_strength",
        kind: real(field!(dynamics.wind_strength), 0.0..=10_000.0, linear(0.0, 2000.0)),
        symbol: "",
        label: "Wind (cm/s²)",
        tooltip: "The wind's push; the tips settle about (stiffness's spring) x push downwind.",
    },
    Key {
        name: "dynamics.wind_turbulence",
        kind: real(field!(dynamics.wind_turbulence), 0.0..=1.0, linear(0.0, 1.0)),
        symbol: "",
        label: "Turbulence",
        tooltip: "How much the wind varies over space and time (Perlin noise).",
    },
    Key {
        name: "dynamics.substeps",
        kind: count(field!(dynamics.substeps), Some(1..=MAX_SUBSTEPS), linear(1, 32)),
        symbol: "",
        label: "Substeps",
        tooltip: "Small steps a frame: more are stiffer and steadier, and cost more.",
    },
];

/// Every key: the top-level ones, then each section's, in [`Preset`]'s
/// field order.
pub fn keys() -> impl Iterator<Item = &'static Key> {
    TOP_LEVEL
        .iter()
        .chain(SECTIONS.iter().flat_map(|section| section.keys))
}

/// The key named `name` (`curl.rotations`).
pub fn key(name: &str) -> Option<&'static Key> {
    keys().find(|key| key.name == name)
}

/// The section named `name` (`curl`).
pub fn section(name: &str) -> Option<&'static Section> {
    SECTIONS.iter().find(|section| section.name == name)
}

/// The key of `field`, which must be a field of `preset` that a key names
/// (`key_of(p, &p.strands.count)`): found by address, so that code holding
/// a field reaches its name, label and tooltip without spelling the key.
pub fn key_of<T>(preset: &Preset, field: &T) -> &'static Key {
    let address = field as *const T as *const ();
    keys()
        .find(|key| key.kind.address(preset) == address)
        .expect("a field that a preset key names")
}
