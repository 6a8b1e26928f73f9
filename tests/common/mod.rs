//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hairmesh::generate::{generate, GeneratorInputs, StrandVertex};
use hairmesh::preset::Preset;

/// A preset with a small strand count, for fast tests.
pub fn small(preset: &str, count: u32) -> Preset {
    let mut p = hairmesh::preset::builtin_preset(preset).expect("built-in preset");
    p.strands.count = count;
    p
}

/// Generates the strands of `preset` on the CPU.
pub fn strands_of(preset: &Preset) -> (GeneratorInputs, Vec<StrandVertex>) {
    let mesh = hairmesh::formats::preset_hair_mesh(preset).expect("hair mesh");
    let inputs = GeneratorInputs::new(&mesh, preset);
    let vertices = generate(&inputs);
    (inputs, vertices)
}

/// The same look with every amplitude 0 and no clumping.
pub fn unstyled(preset: &Preset) -> Preset {
    let mut p = preset.clone();
    p.fuzz.amplitude = 0.0;
    p.frizz.amplitude = 0.0;
    p.kink.amplitude = 0.0;
    p.curl.amplitude = 0.0;
    p.clump.percentage = 0.0;
    p
}
