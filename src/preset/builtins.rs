//! The built-in presets, as data: each is a JSON overlay on the default
//! preset (`builtins/NAME.json`, only the keys that make the look
//! different), read by the same parser as users' preset files
//! ([`Preset::from_json`]). `tests/presets.rs` checks that every overlay
//! names valid keys, and only keys whose value differs from the default.

use super::look::Preset;

/// The preset used when none is named.
pub const DEFAULT_PRESET: &str = "wavy";

/// A built-in preset: name, description and its overlay on the default.
struct Builtin {
    name: &'static str,
    description: &'static str,
    overlay: &'static str,
}

/// In listing order (`hairmesh presets`, the overlay's buttons).
static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "straight",
        description: "long straight dark-blond hair, no styling: the plain hair mesh interpolation",
        overlay: include_str!("builtins/straight.json"),
    },
    Builtin {
        name: "wavy",
        description: "long hair in soft, loose waves",
        overlay: include_str!("builtins/wavy.json"),
    },
    // Curl follows the clump centre's uv (the supplement), so a clump of
    // strands spirals as one lock: a ringlet.
    Builtin {
        name: "curly",
        description: "bob of defined ringlets (type 3B: locks that curl together, ~1.6 cm loops)",
        overlay: include_str!("builtins/curly.json"),
    },
    Builtin {
        name: "coily",
        description: "voluminous tight coils",
        overlay: include_str!("builtins/coily.json"),
    },
    // Straight and heavy: a little clumping so the cut edge reads in
    // locks, barely any fuzz.
    Builtin {
        name: "bangs",
        description: "a sleek black chin-length bob with full bangs cut straight above the brow",
        overlay: include_str!("builtins/bangs.json"),
    },
    // Coils of 7 mm, 14 turns: the most the 32 segments resolve and still
    // within the anti-aliasing bounds at 256 px (tighter coils, finer
    // frizz: -3.5% darker than supersampled). Picked out: a few loose
    // clumps only, the halo stays even.
    Builtin {
        name: "afro",
        description: "a round afro of tight type 4 coils, picked out into a soft halo",
        overlay: include_str!("builtins/afro.json"),
    },
    Builtin {
        name: "clumped",
        description: "long hair gathered into distinct locks",
        overlay: include_str!("builtins/clumped.json"),
    },
    Builtin {
        name: "frizzy",
        description: "bob with dry, flyaway frizz",
        overlay: include_str!("builtins/frizzy.json"),
    },
    // Auburn: light enough that the dark tie shows against it.
    Builtin {
        name: "ponytail",
        description: "auburn hair combed back into a round, gently waved ponytail held by a tie",
        overlay: include_str!("builtins/ponytail.json"),
    },
];

/// The built-in presets as (name, description), in listing order.
pub fn builtin_presets() -> impl Iterator<Item = (&'static str, &'static str)> {
    BUILTINS.iter().map(|b| (b.name, b.description))
}

/// The JSON overlay on the default that built-in preset `name` is.
pub fn builtin_overlay(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|b| b.name == name).map(|b| b.overlay)
}

/// The built-in preset `name`.
pub fn builtin_preset(name: &str) -> Option<Preset> {
    builtin_overlay(name).map(|overlay| {
        Preset::from_json(overlay)
            .unwrap_or_else(|e| panic!("built-in preset {name}: {e} (see tests/presets.rs)"))
    })
}
