//! The WGSL sources, embedded at build time, and a tiny `#import` resolver.
//!
//! A line `#import path.wgsl` is replaced by that file's text (itself
//! resolved), once per module: shared code lives in `shaders/shared/` (the
//! frame's uniforms, the ribbon's expansion, the full-screen triangle), the
//! styling operations in `shaders/styling/`, the fibre's shading (physical
//! and Kajiya-Kay) in `shaders/shading/`, and each entry shader names what
//! it uses, the main and the WebGL2 fallback pipelines importing the same
//! files. Paths are relative to `shaders/`.

/// Every WGSL file, by its path under `shaders/`.
pub const SOURCES: &[(&str, &str)] = &[
    (
        "shared/types.wgsl",
        include_str!("../../shaders/shared/types.wgsl"),
    ),
    (
        "shared/math.wgsl",
        include_str!("../../shaders/shared/math.wgsl"),
    ),
    (
        "shared/hash.wgsl",
        include_str!("../../shaders/shared/hash.wgsl"),
    ),
    (
        "shared/noise.wgsl",
        include_str!("../../shaders/shared/noise.wgsl"),
    ),
    (
        "shared/hair_mesh.wgsl",
        include_str!("../../shaders/shared/hair_mesh.wgsl"),
    ),
    (
        "shared/head_shape.wgsl",
        include_str!("../../shaders/shared/head_shape.wgsl"),
    ),
    (
        "shared/camera.wgsl",
        include_str!("../../shaders/shared/camera.wgsl"),
    ),
    (
        "shared/ribbon.wgsl",
        include_str!("../../shaders/shared/ribbon.wgsl"),
    ),
    (
        "shared/fullscreen.wgsl",
        include_str!("../../shaders/shared/fullscreen.wgsl"),
    ),
    (
        "styling/fuzz.wgsl",
        include_str!("../../shaders/styling/fuzz.wgsl"),
    ),
    (
        "styling/frizz.wgsl",
        include_str!("../../shaders/styling/frizz.wgsl"),
    ),
    (
        "styling/kink.wgsl",
        include_str!("../../shaders/styling/kink.wgsl"),
    ),
    (
        "styling/curl.wgsl",
        include_str!("../../shaders/styling/curl.wgsl"),
    ),
    (
        "styling/clump.wgsl",
        include_str!("../../shaders/styling/clump.wgsl"),
    ),
    (
        "shading/rig.wgsl",
        include_str!("../../shaders/shading/rig.wgsl"),
    ),
    (
        "shading/fibre.wgsl",
        include_str!("../../shaders/shading/fibre.wgsl"),
    ),
    (
        "shading/kajiya_kay.wgsl",
        include_str!("../../shaders/shading/kajiya_kay.wgsl"),
    ),
    ("generate.wgsl", include_str!("../../shaders/generate.wgsl")),
    ("strands.wgsl", include_str!("../../shaders/strands.wgsl")),
    ("head.wgsl", include_str!("../../shaders/head.wgsl")),
    ("simulate.wgsl", include_str!("../../shaders/simulate.wgsl")),
    (
        "composite.wgsl",
        include_str!("../../shaders/composite.wgsl"),
    ),
    ("fallback.wgsl", include_str!("../../shaders/fallback.wgsl")),
];

/// The shaders that are compiled into pipelines (the rest are imported).
pub const ENTRY_POINTS: &[&str] = &[
    "generate.wgsl",
    "strands.wgsl",
    "head.wgsl",
    "simulate.wgsl",
    "composite.wgsl",
    "fallback.wgsl",
];

fn source(path: &str) -> &'static str {
    SOURCES
        .iter()
        .find(|(name, _)| *name == path)
        .map(|(_, text)| *text)
        .unwrap_or_else(|| panic!("no shader source {path}"))
}

/// The full text of `path` with every `#import` resolved.
pub fn resolve(path: &str) -> String {
    let mut out = String::new();
    let mut seen = Vec::new();
    append(path, &mut out, &mut seen);
    out
}

fn append(path: &str, out: &mut String, seen: &mut Vec<String>) {
    if seen.iter().any(|p| p == path) {
        return;
    }
    seen.push(path.to_string());
    for line in source(path).lines() {
        match line.trim().strip_prefix("#import ") {
            Some(import) => append(import.trim(), out, seen),
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
}
