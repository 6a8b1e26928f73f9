//! `presets`, `meshes`, `preset` and `info`: what is built in, the look as
//! JSON, and its size as a hair mesh beside its strands'.

use super::args::LookArgs;
use super::error::CliError;
use crate::hairmesh::builtin;
use crate::preset::builtin_presets;
use std::fmt::Write;

/// `hairmesh presets`: one built-in preset a line.
pub fn presets() -> String {
    let mut out = String::new();
    for (name, description) in builtin_presets() {
        let _ = writeln!(out, "{name:<10} {description}");
    }
    out
}

/// `hairmesh meshes`: one built-in hair mesh a line.
pub fn meshes() -> String {
    let mut out = String::new();
    for name in builtin::NAMES {
        let _ = writeln!(out, "{name:<10} {}", builtin::describe(name).unwrap_or(""));
    }
    out
}

/// `hairmesh preset`: the resolved look as JSON.
pub fn preset(look: &LookArgs) -> Result<String, CliError> {
    let preset = look.resolve()?;
    // A look is whole only with its hair mesh: a name that is no built-in
    // mesh and no file is refused here, not when the look is first drawn.
    crate::formats::preset_hair_mesh(&preset)?;
    Ok(format!("{}\n", preset.to_json_pretty()))
}

/// `hairmesh info`: the hair mesh's size next to its strands'.
pub fn info(look: &LookArgs) -> Result<String, CliError> {
    // Writing to a String cannot fail: the results are dropped.
    let mut out = String::new();
    let preset = look.resolve()?;
    let mesh = crate::formats::preset_hair_mesh(&preset)?;
    let points = preset.strands.count as u64 * (preset.strands.segments as u64 + 1);
    let mesh_bytes = mesh.byte_size() as u64;
    let explicit_bytes = points * 12;
    let _ = writeln!(
        out,
        "hair mesh        {} ({} layers)",
        mesh.name,
        mesh.layer_count()
    );
    let _ = writeln!(out, "hair mesh vertices {}", mesh.vertex_count());
    let _ = writeln!(out, "hair mesh faces  {}", mesh.faces.len());
    let _ = writeln!(out, "hair mesh bytes  {mesh_bytes}");
    let _ = writeln!(out, "strands          {}", preset.strands.count);
    let _ = writeln!(out, "strand vertices  {points}");
    let _ = writeln!(
        out,
        "explicit bytes   {explicit_bytes} (positions only, 12 bytes a point; a .hair export adds 16 for thickness and colour)"
    );
    let ratio = explicit_bytes as f64 / mesh_bytes as f64;
    let _ = if ratio >= 1.0 {
        let digits = if ratio < 10.0 { 1 } else { 0 };
        writeln!(
            out,
            "ratio            {ratio:.digits$}x smaller as a hair mesh"
        )
    } else {
        writeln!(
            out,
            "ratio            {:.1}x larger as a hair mesh (it has more vertices than its strands)",
            1.0 / ratio
        )
    };
    Ok(out)
}
