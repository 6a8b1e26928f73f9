//! The egui overlay: a window with one section per styling operation
//! (Fuzz, Frizz, Kink, Curl, Clumping) plus Strands, Shading, the hair mesh
//! and the presets, and the scene (one character or a crowd, LOD,
//! animation, stored strands); every control is labelled, bounded and
//! explained in its tooltip, and every section can be reset to its preset's
//! values. Sections, labels, symbols, slider ranges and tooltips are read
//! from the preset key table ([`crate::preset::keys`], through
//! [`super::params`]); nothing here spells a preset key.

use super::detail::Detail;
use super::downloads::DownloadKind;
use super::params::{field_mut, sections, FieldMut, Kind, ParamSpec, Section};
use super::state::ViewerState;
use super::url::{DEFAULT_CROWD, MAX_CROWD};
use crate::hairmesh::builtin;
use crate::lighting::{LightingRig, ViewTransform};
use crate::preset::keys::{self, Key};
use crate::preset::{builtin_presets, linear_to_srgb, Preset, ShadingModel};

/// Figures shown in the corner of the viewer.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub frame_ms: f32,
    pub strands: u32,
    pub vertices: u64,
    pub characters: u32,
    /// Hair draws per pass (one per level of detail).
    pub draws: u32,
    pub adapter: String,
    /// A strand download being generated: its progress, 0..1.
    pub download_progress: Option<f32>,
    /// Drawn by the WebGL2 fallback (no WebGPU in this browser).
    pub fallback: bool,
    /// What the frame shown drew, when the adapter adapts it
    /// ([`super::detail`]): `None` where every frame is full.
    pub detail: Option<Detail>,
    /// Most vertices a full frame draws on this adapter (`None`: no cap).
    pub full_vertex_cap: Option<u64>,
    /// Milliseconds the last frame's dynamics took, while they play
    /// (apart from the frame's: they run on the CPU before it).
    pub simulation_ms: Option<f32>,
    /// The dynamics did not fit the frame's budget: the motion plays slower.
    pub simulation_slowed: bool,
}

/// What the overlay did this frame: the user's actions and the part of the
/// canvas its window covers (`None` while it is collapsed).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Overlay {
    pub actions: Actions,
    pub covers: Option<egui::Rect>,
}

/// Canvases narrower than this (in points) start with the overlay
/// collapsed: open, it would cover the character.
pub const NARROW_CANVAS_POINTS: f32 = 700.0;

/// Where the camera puts the character on the canvas: centred in the part
/// the overlay leaves free, and far enough back to fit that part's width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// The picture's shift across the canvas, in normalized device
    /// coordinates (see [`crate::camera::OrbitCamera::lens_shift`]).
    pub lens_shift_x: f32,
    /// The camera's distance relative to the usual framing's (at least 1).
    pub distance_scale: f32,
}

impl Framing {
    /// The whole canvas is free.
    pub const CENTRED: Framing = Framing {
        lens_shift_x: 0.0,
        distance_scale: 1.0,
    };

    /// The framing for a `canvas` whose part `covers` is under the overlay:
    /// the character in the middle of the wider side left free. Centred
    /// when nothing covers the canvas, or what is left is under a third of
    /// its width (there the overlay starts collapsed).
    pub fn beside(canvas: egui::Rect, covers: Option<egui::Rect>) -> Framing {
        let Some(covers) = covers else {
            return Framing::CENTRED;
        };
        let left = (covers.left() - canvas.left()).max(0.0);
        let right = (canvas.right() - covers.right()).max(0.0);
        let (free_from, free_to) = if right >= left {
            (covers.right().max(canvas.left()), canvas.right())
        } else {
            (canvas.left(), covers.left().min(canvas.right()))
        };
        let free = free_to - free_from;
        if free < canvas.width() / 3.0 || free >= canvas.width() || canvas.height() <= 0.0 {
            return Framing::CENTRED;
        }
        let centre = 0.5 * (free_from + free_to);
        Framing {
            lens_shift_x: (centre - canvas.center().x) / (0.5 * canvas.width()),
            // The usual framing fits the character's bounding sphere in the
            // canvas's height; a free part narrower than that moves the
            // camera back, by less than the sphere asks (the character is
            // narrower than its sphere).
            distance_scale: (canvas.height() / free).sqrt().clamp(1.0, 1.3),
        }
    }
}

/// What the user asked for this frame, beyond edits of the state itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Actions {
    /// The look changed: regenerate and redraw.
    pub look_changed: bool,
    /// The scene's make-up changed (crowd size, explicit strands): rebuild it.
    pub scene_changed: bool,
    /// How it is drawn changed (LOD, animation): redraw.
    pub view_changed: bool,
    pub save: bool,
    pub load: bool,
    pub copy_link: bool,
    /// Download the look's strands or its hair mesh.
    pub download: Option<DownloadKind>,
    /// Leave the groom shown for the generated look.
    pub close_groom: bool,
    /// Fit a hair mesh and a preset to the groom shown.
    pub fit_groom: bool,
    /// Start the motion again from rest.
    pub reset_motion: bool,
    /// Shake the heads: the hair flies and settles.
    pub shake: bool,
}

/// Why styling controls are greyed out while a groom is shown.
pub const GROOM_STYLING_NOTE: &str =
    "Styling does not apply to a stored groom: its strands are drawn as the file has them. Shading applies.";

fn param_control(ui: &mut egui::Ui, state: &mut ViewerState, spec: &ParamSpec) -> bool {
    let label = if spec.symbol.is_empty() {
        spec.label.to_string()
    } else {
        format!("{}  ({})", spec.label, spec.symbol)
    };
    ui.label(label).on_hover_text(spec.tooltip);
    let hover = format!("{}\nkey: {}", spec.tooltip, spec.key);
    let changed = match (field_mut(&mut state.preset, spec.key), spec.kind) {
        (
            Some(FieldMut::Real(value)),
            Kind::Real {
                min,
                max,
                logarithmic,
            },
        ) => bounded_slider(ui, value, min..=max, logarithmic, &hover),
        (
            Some(FieldMut::Count(value)),
            Kind::Count {
                min,
                max,
                logarithmic,
            },
        ) => bounded_slider(ui, value, min..=max, logarithmic, &hover),
        _ => {
            ui.label("?");
            false
        }
    };
    ui.end_row();
    changed
}

/// A slider that never leaves its range (typed values are clamped too).
fn bounded_slider<T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    value: &mut T,
    range: std::ops::RangeInclusive<T>,
    logarithmic: bool,
    hover: &str,
) -> bool {
    ui.add(
        egui::Slider::new(value, range)
            .logarithmic(logarithmic)
            .clamping(egui::SliderClamping::Always),
    )
    .on_hover_text(hover)
    .changed()
}

fn srgb_bytes(color: [f32; 3]) -> [u8; 3] {
    color.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// One character or a crowd, LOD, play/pause and the explicit baseline
/// (greyed out while a groom is shown: it is one stored groom), and the light.
fn scene_controls(ui: &mut egui::Ui, state: &mut ViewerState, actions: &mut Actions) {
    let generated = state.groom.is_none();
    let scene = &mut state.scene;
    ui.add_enabled_ui(generated, |ui| generated_scene_controls(ui, scene, actions))
        .response
        .on_disabled_hover_text("A groom is drawn alone, at rest, from its stored strands.");
    light_controls(ui, scene, actions);
}

fn generated_scene_controls(
    ui: &mut egui::Ui,
    scene: &mut super::url::SceneControls,
    actions: &mut Actions,
) {
    ui.horizontal(|ui| {
        ui.label("Scene")
            .on_hover_text("One character wearing the look, or a crowd around it.");
        if ui.selectable_label(scene.crowd.is_none(), "single").clicked() && scene.crowd.is_some() {
            scene.crowd = None;
            actions.scene_changed = true;
        }
        if ui
            .selectable_label(scene.crowd.is_some(), "crowd")
            .on_hover_text("Many characters, each with its own hair mesh variation and look, generated and drawn together.")
            .clicked()
            && scene.crowd.is_none()
        {
            scene.crowd = Some(DEFAULT_CROWD);
            scene.animate = true;
            actions.scene_changed = true;
        }
        // Plain words: egui's default fonts have no pause symbol.
        let label = if scene.animate { "pause" } else { "▶ play" };
        if ui
            .button(label)
            .on_hover_text("Play the motion: the hair mesh is simulated (or, where the look's dynamics are off, swayed by a scripted head turn) and the strands regenerated from it every frame.")
            .clicked()
        {
            scene.animate = !scene.animate;
            actions.view_changed = true;
        }
    });
    motion_controls(ui, scene, actions);
    if let Some(count) = &mut scene.crowd {
        ui.horizontal(|ui| {
            ui.label("Characters");
            let response = ui
                .add(egui::Slider::new(count, 2..=MAX_CROWD).clamping(egui::SliderClamping::Always))
                .on_hover_text("Characters in the crowd; all share the look's strand count.");
            // Rebuild once the drag ends, not at every step.
            if response.drag_stopped() || (response.changed() && !response.dragged()) {
                actions.scene_changed = true;
            }
        });
    }
    ui.horizontal(|ui| {
        actions.view_changed |= ui
            .checkbox(&mut scene.lod, "LOD")
            .on_hover_text("Level of detail: fewer, wider strands and fewer vertices for bundles small on screen, so the covered area stays.")
            .changed();
        if scene.lod {
            actions.view_changed |= ui
                .add(
                    egui::Slider::new(&mut scene.lod_pixels, 4.0..=200.0)
                        .logarithmic(true)
                        .clamping(egui::SliderClamping::Always)
                        .suffix(" px"),
                )
                .on_hover_text("α: a bundle this many pixels across gets all its strands.")
                .changed();
        }
    });
    actions.scene_changed |= ui
        .checkbox(&mut scene.explicit, "Stored strands (explicit baseline)")
        .on_hover_text("Generate every strand once and only draw them each frame, as engines that store grooms do (no animation).")
        .changed();
}

/// The motion *play* simulates, a reset and a shake.
fn motion_controls(
    ui: &mut egui::Ui,
    scene: &mut super::url::SceneControls,
    actions: &mut Actions,
) {
    use crate::dynamics::HeadMotion;
    ui.horizontal(|ui| {
        ui.label("Motion").on_hover_text(
            "What play simulates: the hair mesh's dynamics (the look's Dynamics section) as the head moves. Ctrl-drag (or ⌘-drag) on the hair pulls the head; the hair follows.",
        );
        egui::ComboBox::from_id_salt("hairmesh-motion")
            .selected_text(scene.motion.name())
            .show_ui(ui, |ui| {
                for motion in HeadMotion::ALL {
                    let hint = match motion {
                        HeadMotion::Still => "The head holds still.",
                        HeadMotion::Turn => "The character turns 90 degrees in half a second, then holds.",
                        HeadMotion::Nod => "Nodding, a nod a second.",
                        HeadMotion::Walk => "Walking, drawn in place: the camera follows.",
                        HeadMotion::Wind => "The head still in a gust of wind every 2 s.",
                    };
                    if ui
                        .selectable_value(&mut scene.motion, motion, motion.name())
                        .on_hover_text(hint)
                        .clicked()
                    {
                        scene.animate = true;
                        actions.reset_motion = true;
                    }
                }
            });
        if ui
            .button("reset")
            .on_hover_text("Back to rest: the motion starts again.")
            .clicked()
        {
            actions.reset_motion = true;
        }
        if ui
            .button("shake")
            .on_hover_text("Shake the head side to side: the hair flies and settles.")
            .clicked()
        {
            scene.animate = true;
            actions.shake = true;
        }
    });
}

fn light_controls(ui: &mut egui::Ui, scene: &mut super::url::SceneControls, actions: &mut Actions) {
    ui.horizontal(|ui| {
        ui.label("Light").on_hover_text(
            "Where the key light comes from, in degrees: yaw 0, pitch 0 is from the front of the face; \
             yaw turns toward the character's left. Try yaw 180 for backlit hair.",
        );
        let light = &mut scene.light;
        for (value, range, suffix) in [
            (&mut light.yaw_degrees, -180.0..=180.0, "° yaw"),
            (&mut light.pitch_degrees, -89.0..=89.0, "° pitch"),
        ] {
            actions.view_changed |= ui
                .add(
                    egui::Slider::new(value, range)
                        .clamping(egui::SliderClamping::Always)
                        .suffix(suffix),
                )
                .changed();
        }
    });
    ui.horizontal(|ui| {
        let lighting = &mut scene.lighting;
        actions.view_changed |= choice(
            ui,
            "lighting",
            &mut lighting.rig,
            &LightingRig::ALL,
            LightingRig::name,
            "studio: a key light, a rim and a studio sky. sun-sky: one white sun of irradiance π \
             and a uniform white sky of radiance 0.3, both shadowed (what a path tracer is given). \
             furnace: a uniform white sky of radiance 1 alone.",
        );
        actions.view_changed |= choice(
            ui,
            "view transform",
            &mut lighting.view,
            &ViewTransform::ALL,
            ViewTransform::name,
            "filmic: ACES tone mapping. standard: the sRGB curve alone, clipped at 1 (Blender's Standard view).",
        );
    });
}

/// A drop-down of `options` named by `name`; true when the pick changed.
fn choice<T: Copy + PartialEq>(
    ui: &mut egui::Ui,
    id: &str,
    value: &mut T,
    options: &[T],
    name: fn(T) -> &'static str,
    hover: &str,
) -> bool {
    let mut changed = false;
    egui::ComboBox::from_id_salt(id)
        .selected_text(name(*value))
        .show_ui(ui, |ui| {
            for &option in options {
                changed |= ui.selectable_value(value, option, name(option)).changed();
            }
        })
        .response
        .on_hover_text(hover);
    changed
}

/// Draws the overlay and applies the user's edits to `state`; it starts
/// collapsed on a canvas narrower than [`NARROW_CANVAS_POINTS`].
pub fn overlay(ctx: &egui::Context, state: &mut ViewerState, stats: &Stats) -> Overlay {
    let mut actions = Actions::default();
    let shown = egui::Window::new("hairmesh")
        .default_pos([12.0, 12.0])
        .default_width(330.0)
        .default_open(ctx.content_rect().width() >= NARROW_CANVAS_POINTS)
        .resizable(true)
        .collapsible(true)
        .show(ctx, |ui| {
            egui::ScrollArea::vertical()
                .max_height(ctx.content_rect().height() - 80.0)
                .show(ui, |ui| overlay_contents(ui, state, stats, &mut actions));
        });
    stats_corner(ctx, stats);
    let covers = shown.and_then(|shown| shown.inner.map(|_| shown.response.rect));
    Overlay { actions, covers }
}

/// The window's contents, top to bottom.
fn overlay_contents(
    ui: &mut egui::Ui,
    state: &mut ViewerState,
    stats: &Stats,
    actions: &mut Actions,
) {
    preset_controls(ui, state, actions);
    download_controls(ui, state, stats, actions);
    ui.separator();
    scene_controls(ui, state, actions);
    if let Some(notice) = &state.notice {
        ui.colored_label(egui::Color32::from_rgb(255, 140, 110), notice);
    }
    ui.separator();
    groom_controls(ui, state, actions);
    let styling = state.groom.is_none();
    hair_mesh_control(ui, state, styling, actions);
    for section in sections() {
        section_controls(ui, state, &section, styling, actions);
    }
}

/// The built-in presets, and saving, loading and linking the look.
fn preset_controls(ui: &mut egui::Ui, state: &mut ViewerState, actions: &mut Actions) {
    ui.label("Presets")
        .on_hover_text("Built-in looks; editing starts from the one chosen.");
    ui.horizontal_wrapped(|ui| {
        for (name, description) in builtin_presets() {
            if ui
                .selectable_label(state.base == name, name)
                .on_hover_text(description)
                .clicked()
            {
                state.choose_preset(name);
                actions.look_changed = true;
            }
        }
    });
    ui.horizontal(|ui| {
        actions.save |= ui
            .button("Save .json")
            .on_hover_text("Download the current look as a preset file.")
            .clicked();
        actions.load |= ui
            .button("Load…")
            .on_hover_text("Load a preset file (or drop one on the page).")
            .clicked();
        actions.copy_link |= ui
            .button("Copy link")
            .on_hover_text("Copy a link that opens this exact look.")
            .clicked();
    });
}

/// The groom shown instead of the look, if any: its report, fit and close.
fn groom_controls(ui: &mut egui::Ui, state: &ViewerState, actions: &mut Actions) {
    let Some(groom) = &state.groom else { return };
    ui.label(format!("Groom {}", groom.name))
        .on_hover_text(&groom.report);
    ui.label(egui::RichText::new(GROOM_STYLING_NOTE).small());
    ui.horizontal(|ui| {
        actions.fit_groom |= ui
            .button("Fit hair mesh")
            .on_hover_text("Fit a hair mesh and a look to this groom (as `hairmesh fit`): its strands are then generated, and every slider works on them.")
            .clicked();
        actions.close_groom |= ui
            .button("Back to the look")
            .on_hover_text("Draw the generated look again.")
            .clicked();
    });
}

/// The hair mesh the look grows on: the built-ins and a loaded one.
fn hair_mesh_control(
    ui: &mut egui::Ui,
    state: &mut ViewerState,
    styling: bool,
    actions: &mut Actions,
) {
    let key = keys::key_of(&state.preset, &state.preset.hair_mesh);
    ui.add_enabled_ui(styling, |ui| {
        ui.horizontal(|ui| {
            ui.label(key.label).on_hover_text(key.tooltip);
            let current = state.preset.hair_mesh.clone();
            let custom = state.custom_name().map(str::to_string);
            egui::ComboBox::from_id_salt(key.name)
                .selected_text(&current)
                .show_ui(ui, |ui| {
                    let names = builtin::NAMES.iter().map(|n| n.to_string()).chain(custom);
                    for name in names {
                        let label = ui.selectable_label(current == name, &name).on_hover_text(
                            builtin::describe(&name).unwrap_or("loaded from a file"),
                        );
                        if label.clicked() && current != name {
                            state.choose_hair_mesh(&name);
                            actions.look_changed = true;
                        }
                    }
                });
        });
    })
    .response
    .on_disabled_hover_text(GROOM_STYLING_NOTE);
}

/// One section: a collapsing grid of its sliders and other controls, and
/// its reset (greyed out while a groom is shown, unless it is shading).
fn section_controls(
    ui: &mut egui::Ui,
    state: &mut ViewerState,
    section: &Section,
    styling: bool,
    actions: &mut Actions,
) {
    let enabled = styling || section.rendering_only;
    let header = ui.add_enabled_ui(enabled, |ui| {
        egui::CollapsingHeader::new(section.title)
            .default_open(section.open)
            .show(ui, |ui| {
                egui::Grid::new(section.name)
                    .num_columns(2)
                    .striped(true)
                    .show(ui, |ui| {
                        for spec in &section.params {
                            actions.look_changed |= param_control(ui, state, spec);
                        }
                        for key in &section.other_keys {
                            actions.look_changed |= other_control(ui, &mut state.preset, key);
                        }
                    });
                if ui
                    .small_button("Reset")
                    .on_hover_text(format!(
                        "Restore {} from the preset {}.",
                        section.title, state.base
                    ))
                    .clicked()
                {
                    state.reset_section(section.name);
                    actions.look_changed = true;
                }
            })
    });
    header.response.on_disabled_hover_text(GROOM_STYLING_NOTE);
}

/// Frame time, counts, the frame's detail and the adapter, in the top
/// right corner: a figure a line, value then label, never wrapped apart.
fn stats_corner(ctx: &egui::Context, stats: &Stats) {
    egui::Area::new(egui::Id::unique("hairmesh-stats"))
        .anchor(egui::Align2::RIGHT_TOP, [-10.0, 10.0])
        .interactable(false)
        .show(ctx, |ui| {
            let line = |ui: &mut egui::Ui, text: String, colour: egui::Color32| {
                ui.add(
                    egui::Label::new(egui::RichText::new(text).monospace().color(colour)).extend(),
                );
            };
            let grey = egui::Color32::from_gray(220);
            ui.spacing_mut().item_spacing.y = 0.0;
            for text in stats_lines(stats) {
                line(ui, text, grey);
            }
            if stats.fallback {
                for text in FALLBACK_NOTE.lines() {
                    line(ui, text.to_owned(), egui::Color32::from_rgb(255, 200, 120));
                }
            }
        });
}

/// The corner's lines (see [`stats_corner`]).
pub fn stats_lines(stats: &Stats) -> Vec<String> {
    let mut lines = vec![
        format!("{:.1} ms/frame", stats.frame_ms),
        format!("{} characters", stats.characters),
        format!("{} strands", stats.strands),
        format!("{} vertices", stats.vertices),
        format!("{} draws/pass", stats.draws),
    ];
    if let Some(ms) = stats.simulation_ms {
        lines.push(format!("{ms:.1} ms/simulation"));
        if stats.simulation_slowed {
            lines.push("slow motion (over budget)".into());
        }
    }
    match stats.detail {
        Some(Detail::Preview) => lines.push("preview detail (full when still)".into()),
        Some(Detail::Full) => lines.push("full detail".into()),
        None => {}
    }
    // Browsers may keep the adapter's name to themselves.
    if !stats.adapter.is_empty() {
        lines.push(stats.adapter.clone());
    }
    if let Some(cap) = stats.full_vertex_cap {
        lines.push(format!("{cap} vertices at most (software)"));
    }
    lines
}

/// What the stats say in the WebGL2 fallback.
pub const FALLBACK_NOTE: &str = "WebGL2 fallback (no WebGPU here):\nstrands from the CPU, at most 30 000,\nno shadows, LOD or motion";

/// "Download strands (.usda / .hair)" and "Download hair mesh (.obj /
/// .json)", with the progress of a strand download being generated.
fn download_controls(ui: &mut egui::Ui, state: &ViewerState, stats: &Stats, actions: &mut Actions) {
    let busy = stats.download_progress.is_some();
    let look = state.groom.is_none();
    ui.horizontal(|ui| {
        ui.label("Download strands").on_hover_text(
            "The look's strands, generated on the CPU as `hairmesh export` writes them.",
        );
        for (label, kind) in [
            (".usda", DownloadKind::StrandsUsda),
            (".hair", DownloadKind::StrandsHair),
        ] {
            let button = ui
                .add_enabled(look && !busy, egui::Button::new(label))
                .on_hover_text("USD BasisCurves, or cyHair; points, tapering widths and colours.")
                .on_disabled_hover_text(
                    "A groom's strands are the file's own; a download is being made.",
                );
            if button.clicked() {
                actions.download = Some(kind);
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("Download hair mesh")
            .on_hover_text("The look's hair mesh, as `hairmesh mesh` writes it.");
        for (label, kind) in [
            (".obj", DownloadKind::MeshObj),
            (".json", DownloadKind::MeshJson),
        ] {
            if ui
                .add_enabled(look, egui::Button::new(label))
                .on_hover_text(
                    "OBJ: one object per layer, root to tip; JSON: hairmesh's own format.",
                )
                .clicked()
            {
                actions.download = Some(kind);
            }
        }
    });
    if let Some(progress) = stats.download_progress {
        ui.add(
            egui::ProgressBar::new(progress)
                .show_percentage()
                .text("generating strands"),
        );
    }
}

/// A key that is not a slider (the model, the dye, the optional direct
/// colour of older presets): its label and its control, one grid row.
/// Returns whether the look changed.
fn other_control(ui: &mut egui::Ui, preset: &mut Preset, key: &Key) -> bool {
    ui.label(key.label).on_hover_text(key.tooltip);
    let changed = match &key.kind {
        keys::Kind::Model(field) => model_control(ui, (field.get_mut)(preset)),
        keys::Kind::Switch(field) => ui.checkbox((field.get_mut)(preset), "").changed(),
        keys::Kind::Rgb { field, .. } => colour_control(ui, (field.get_mut)(preset)),
        keys::Kind::OptionalRgb { field, .. } => {
            // Switched on, the direct colour starts as the colour shown.
            let shown = preset.shading.albedo().to_array().map(linear_to_srgb);
            optional_colour_control(ui, (field.get_mut)(preset), shown)
        }
        _ => false,
    };
    ui.end_row();
    changed
}

fn model_control(ui: &mut egui::Ui, model: &mut ShadingModel) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        for (choice, label) in [
            (ShadingModel::Physical, "physical"),
            (ShadingModel::KajiyaKay, "Kajiya-Kay"),
        ] {
            changed |= ui.radio_value(model, choice, label).changed();
        }
    });
    changed
}

fn colour_control(ui: &mut egui::Ui, colour: &mut [f32; 3]) -> bool {
    let mut bytes = srgb_bytes(*colour);
    let changed = ui.color_edit_button_srgb(&mut bytes).changed();
    if changed {
        *colour = bytes.map(|b| b as f32 / 255.0);
    }
    changed
}

/// A checkbox that sets or removes the colour (starting from `shown`), and
/// its picker while set.
fn optional_colour_control(
    ui: &mut egui::Ui,
    colour: &mut Option<[f32; 3]>,
    shown: [f32; 3],
) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        let mut set = colour.is_some();
        if ui.checkbox(&mut set, "").changed() {
            *colour = set.then_some(shown);
            changed = true;
        }
        if let Some(colour) = colour.as_mut() {
            changed |= colour_control(ui, colour);
        }
    });
    changed
}
