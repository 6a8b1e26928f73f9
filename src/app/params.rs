//! The editable parameters, as data: one [`ParamSpec`] per preset key with
//! the label, range and tooltip the viewer shows, and typed access to the
//! field behind each key. Sections are named like the preset sections and
//! the files in `src/style/` (Fuzz <-> `fuzz` <-> fuzz.rs <-> fuzz.wgsl).

use crate::preset::Preset;

/// How a parameter is edited.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real {
        min: f32,
        max: f32,
        logarithmic: bool,
    },
    Count {
        min: u32,
        max: u32,
        logarithmic: bool,
    },
}

/// One control of the overlay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// The preset key (`curl.rotations`), shared with files, `--set` and URLs.
    pub key: &'static str,
    pub label: &'static str,
    /// The symbol in the supplement's Table 1, if the parameter is one of its.
    pub symbol: &'static str,
    pub kind: Kind,
    pub tooltip: &'static str,
}

/// A section of the overlay: a heading and its parameters.
pub struct Section {
    /// The preset section (`curl`), also what "reset" restores.
    pub name: &'static str,
    pub title: &'static str,
    pub params: &'static [ParamSpec],
}

const fn real(
    key: &'static str,
    label: &'static str,
    symbol: &'static str,
    min: f32,
    max: f32,
    tooltip: &'static str,
) -> ParamSpec {
    ParamSpec {
        key,
        label,
        symbol,
        kind: Kind::Real {
            min,
            max,
            logarithmic: false,
        },
        tooltip,
    }
}

const fn count(
    key: &'static str,
    label: &'static str,
    symbol: &'static str,
    min: u32,
    max: u32,
    logarithmic: bool,
    tooltip: &'static str,
) -> ParamSpec {
    ParamSpec {
        key,
        label,
        symbol,
        kind: Kind::Count {
            min,
            max,
            logarithmic,
        },
        tooltip,
    }
}

/// Every section, in overlay order.
pub const SECTIONS: &[Section] = &[
    Section {
        name: "strands",
        title: "Strands",
        params: &[
            count("strands.count", "Count", "", 1000, 400_000, true, "Number of strands generated over the whole hair mesh."),
            count("strands.segments", "Segments", "", 2, 64, false, "Segments per strand; vertices = segments + 1. Powers of two keep level of detail exact."),
            count("strands.seed", "Seed", "", 0, 9999, false, "Seed of root positions and per-strand random numbers."),
            real("strands.width", "Width (cm)", "", 0.002, 0.05, "Strand width at the root in cm; it tapers toward the tip."),
        ],
    },
    Section {
        name: "fuzz",
        title: "Fuzz",
        params: &[
            real("fuzz.amplitude", "Amplitude (cm)", "a_fuzz", 0.0, 3.0, "Random offset of each strand at its tip, in cm, one direction per strand."),
            real("fuzz.amplitude_exponent", "Amplitude exponent", "b_fuzz", 0.0, 6.0, "How the offset grows from root to tip: w^b (higher keeps roots tidy)."),
            real("fuzz.distribution_exponent", "Distribution exponent", "c_fuzz", 0.0, 8.0, "Shapes how fuzz is spread over strands: xi^c (higher: a few strays, most tidy)."),
        ],
    },
    Section {
        name: "frizz",
        title: "Frizz",
        params: &[
            real("frizz.amplitude", "Amplitude (cm)", "a_frizz", 0.0, 3.0, "Scale of a noise direction sampled at each strand's root and applied to the whole strand."),
            real("frizz.amplitude_exponent", "Amplitude exponent", "b_frizz", 0.0, 6.0, "How frizz grows from root to tip: w^b."),
            real("frizz.frequency", "Frequency", "f_frizz", 0.0, 120.0, "Noise frequency over the scalp's uv: higher makes neighbouring strands frizz apart."),
        ],
    },
    Section {
        name: "kink",
        title: "Kink",
        params: &[
            real("kink.amplitude", "Amplitude (cm)", "a_kink", 0.0, 3.0, "Scale of a noise direction sampled at every vertex: irregular bends along the strand."),
            real("kink.amplitude_exponent", "Amplitude exponent", "b_kink", 0.0, 6.0, "How kink grows from root to tip: w^b."),
            real("kink.frequency_uv", "Frequency across (uv)", "f_kink^uv", 0.0, 120.0, "Noise frequency across the scalp: how differently neighbouring strands kink."),
            real("kink.frequency_w", "Frequency along (w)", "f_kink^w", 0.0, 40.0, "Noise frequency along the strand: roughly the number of kinks per strand."),
        ],
    },
    Section {
        name: "curl",
        title: "Curl",
        params: &[
            real("curl.amplitude", "Amplitude (cm)", "a_curl", 0.0, 3.0, "Radius of the spiral at the tip, in cm."),
            real("curl.amplitude_exponent", "Amplitude exponent", "b_curl", 0.0, 6.0, "How the spiral's radius grows from root to tip: w^b."),
            real("curl.distribution_exponent", "Distribution exponent", "c_curl", 0.0, 4.0, "Shifts the rotations toward the tip (above 1) or the root (below 1)."),
            real("curl.frequency", "Phase frequency", "f_curl", 0.0, 60.0, "Frequency of the noise that shifts each strand's spiral phase."),
            real("curl.rotations", "Rotations", "r_curl", -30.0, 30.0, "Number of spiral turns from root to tip; the sign sets the direction."),
        ],
    },
    Section {
        name: "clump",
        title: "Clumping",
        params: &[
            real("clump.thickness", "Thickness (cm)", "a_clump", 0.0, 3.0, "Radius of a clump at the tip, in cm; 0 pulls its tips into one point."),
            real("clump.exponent", "Exponent", "b_clump", 0.0, 6.0, "How clumping grows from root to tip: w^b."),
            real("clump.noise_amount", "Noise amount", "n_clump", 0.0, 0.2, "Noise offset of the uv before the clump lookup: breaks up the grid of clumps."),
            real("clump.noise_frequency", "Noise frequency", "f_clump", 0.0, 60.0, "Frequency of that noise offset."),
            count("clump.grid", "Grid (m x m)", "m_clump", 1, 128, false, "Clump centres per side of the uv square: more means more, thinner clumps."),
            real("clump.percentage", "Percentage", "p_clump", 0.0, 1.0, "Fraction of strands that join a clump."),
            real("clump.variation", "Variation", "v_clump", 0.0, 1.0, "0: a clump's strands share frizz and kink and move as one lock; 1: each keeps its own."),
        ],
    },
    Section {
        name: "shading",
        title: "Shading",
        params: &[
            real("shading.melanin", "Melanin", "", 0.0, 1.0, "Pigment of the fibre: 0 white, 0.25 blond, 0.5 light brown, 0.75 brown, 1 black (ignored while a direct colour is set)."),
            real("shading.melanin_redness", "Redness", "", 0.0, 1.0, "Share of red pheomelanin in the pigment: 0 ash, 1 red."),
            real("shading.roughness", "Roughness", "", 0.1, 1.0, "Longitudinal roughness: how wide the highlights spread along the hair (β_R = roughness²)."),
            real("shading.cuticle_tilt", "Cuticle tilt (°)", "", 0.0, 10.0, "Tilt of the cuticle scales: moves the white highlight toward the root and the coloured one toward the tip."),
            real("shading.specular", "Specular", "", 0.0, 4.0, "Strength of the highlights (R and TRT; 1 is physical)."),
            real("shading.variation", "Colour variation", "", 0.0, 1.0, "How much strands differ in colour from one another."),
        ],
    },
];

/// Mutable access to the field behind a key.
pub enum FieldMut<'a> {
    Real(&'a mut f32),
    Count(&'a mut u32),
}

/// The field of `preset` that `key` names, if it is a number.
pub fn field_mut<'a>(preset: &'a mut Preset, key: &str) -> Option<FieldMut<'a>> {
    use FieldMut::{Count, Real};
    Some(match key {
        "strands.count" => Count(&mut preset.strands.count),
        "strands.segments" => Count(&mut preset.strands.segments),
        "strands.seed" => Count(&mut preset.strands.seed),
        "strands.width" => Real(&mut preset.strands.width),
        "fuzz.amplitude" => Real(&mut preset.fuzz.amplitude),
        "fuzz.amplitude_exponent" => Real(&mut preset.fuzz.amplitude_exponent),
        "fuzz.distribution_exponent" => Real(&mut preset.fuzz.distribution_exponent),
        "frizz.amplitude" => Real(&mut preset.frizz.amplitude),
        "frizz.amplitude_exponent" => Real(&mut preset.frizz.amplitude_exponent),
        "frizz.frequency" => Real(&mut preset.frizz.frequency),
        "kink.amplitude" => Real(&mut preset.kink.amplitude),
        "kink.amplitude_exponent" => Real(&mut preset.kink.amplitude_exponent),
        "kink.frequency_uv" => Real(&mut preset.kink.frequency_uv),
        "kink.frequency_w" => Real(&mut preset.kink.frequency_w),
        "curl.amplitude" => Real(&mut preset.curl.amplitude),
        "curl.amplitude_exponent" => Real(&mut preset.curl.amplitude_exponent),
        "curl.distribution_exponent" => Real(&mut preset.curl.distribution_exponent),
        "curl.frequency" => Real(&mut preset.curl.frequency),
        "curl.rotations" => Real(&mut preset.curl.rotations),
        "clump.thickness" => Real(&mut preset.clump.thickness),
        "clump.exponent" => Real(&mut preset.clump.exponent),
        "clump.noise_amount" => Real(&mut preset.clump.noise_amount),
        "clump.noise_frequency" => Real(&mut preset.clump.noise_frequency),
        "clump.grid" => Count(&mut preset.clump.grid),
        "clump.percentage" => Real(&mut preset.clump.percentage),
        "clump.variation" => Real(&mut preset.clump.variation),
        "shading.melanin" => Real(&mut preset.shading.melanin),
        "shading.melanin_redness" => Real(&mut preset.shading.melanin_redness),
        "shading.roughness" => Real(&mut preset.shading.roughness),
        "shading.cuticle_tilt" => Real(&mut preset.shading.cuticle_tilt),
        "shading.specular" => Real(&mut preset.shading.specular),
        "shading.variation" => Real(&mut preset.shading.variation),
        _ => return None,
    })
}

/// Copies preset section `section` of `from` into `to` (the per-section reset).
pub fn copy_section(to: &mut Preset, from: &Preset, section: &str) {
    match section {
        "strands" => to.strands = from.strands,
        "fuzz" => to.fuzz = from.fuzz,
        "frizz" => to.frizz = from.frizz,
        "kink" => to.kink = from.kink,
        "curl" => to.curl = from.curl,
        "clump" => to.clump = from.clump,
        "shading" => to.shading = from.shading,
        _ => {}
    }
}
