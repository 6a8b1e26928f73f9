//! The viewer's state and every change a user can make to it, free of any
//! GPU or browser code so that it is tested natively. Every change either
//! applies whole or leaves the state as it was with a one-line notice.

use super::url;
use crate::formats::groom::Groom;
use crate::formats::FileKind;
use crate::hairmesh::{builtin, HairMesh};
use crate::preset::{builtin_preset, Preset, DEFAULT_PRESET};

crate::message_error!(
    /// Why the viewer refused something (a file, a look, a fit): the
    /// notice it shows, naming the file or key.
    ViewerError
);

/// The camera as the user steers it: orbit angles, zoom and pan (in units of
/// the framing radius).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewControls {
    pub yaw: f32,
    pub pitch: f32,
    pub zoom: f32,
    pub pan: [f32; 2],
}

impl Default for ViewControls {
    fn default() -> Self {
        ViewControls {
            yaw: 35.0,
            pitch: 10.0,
            zoom: 1.0,
            pan: [0.0, 0.0],
        }
    }
}

impl ViewControls {
    /// Orbit by a drag of (dx, dy) points.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw = (self.yaw - dx * 0.4).rem_euclid(360.0);
        self.pitch = (self.pitch + dy * 0.3).clamp(-80.0, 80.0);
    }

    /// Zoom by a factor (> 1 moves closer).
    pub fn zoom_by(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.zoom = (self.zoom * factor).clamp(0.3, 12.0);
        }
    }

    /// Pan by a drag of (dx, dy) points in a view `height` points tall.
    pub fn pan_by(&mut self, dx: f32, dy: f32, height: f32) {
        let scale = 2.0 / (height.max(1.0) * self.zoom);
        self.pan[0] = (self.pan[0] - dx * scale).clamp(-2.0, 2.0);
        self.pan[1] = (self.pan[1] + dy * scale).clamp(-2.0, 2.0);
    }
}

/// The look being edited and how it is shown.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewerState {
    pub preset: Preset,
    /// The built-in preset the look started from; the URL lists differences from it.
    pub base: String,
    pub view: ViewControls,
    /// `embed=1`: only the canvas and an "open in viewer" link.
    pub embed: bool,
    /// One character or a crowd, LOD, animation, explicit strands.
    pub scene: url::SceneControls,
    /// The latest one-line notice (a bad file, URL pairs that were skipped).
    pub notice: Option<String>,
    /// A hair mesh loaded from a file (dropped or picked): `preset.hair_mesh`
    /// names it by its file name while it is chosen.
    pub custom_mesh: Option<(String, HairMesh)>,
    /// A groom read from a file, shown instead of the generated look (its
    /// strands are given: only the shading applies).
    pub groom: Option<LoadedGroom>,
    /// Counts loaded files, so that a new file of an old name still rebuilds.
    pub loads: u32,
}

/// A groom file shown in the viewer.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedGroom {
    pub name: String,
    /// Placed in Y-up centimetres.
    pub groom: Groom,
    /// What was read and how it was placed (one line).
    pub report: String,
}

/// What a loaded file turned out to be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Loaded {
    Preset,
    HairMesh,
    Groom,
}

impl Default for ViewerState {
    fn default() -> Self {
        ViewerState {
            preset: builtin_preset(DEFAULT_PRESET).expect("default preset"),
            base: DEFAULT_PRESET.into(),
            view: ViewControls::default(),
            embed: false,
            scene: url::SceneControls::default(),
            notice: None,
            custom_mesh: None,
            groom: None,
            loads: 0,
        }
    }
}

/// A look the browser can show: its hair mesh must be built in, or the one
/// loaded from a file (`custom`; a browser page cannot read a path on the
/// user's disk).
fn check_web_look(preset: &Preset, custom: Option<&str>) -> Result<(), ViewerError> {
    if builtin::builtin(&preset.hair_mesh).is_none() && custom != Some(preset.hair_mesh.as_str()) {
        return Err(format!(
            "hair_mesh {:?} is not a built-in hair mesh ({})",
            preset.hair_mesh,
            builtin::NAMES.join(", ")
        )
        .into());
    }
    Ok(())
}

impl ViewerState {
    /// The state a page opens with: the URL hash if it has a look, else the
    /// look saved in local storage (`stored`: base name and preset JSON), else
    /// the default.
    pub fn startup(hash: &str, stored: Option<(String, String)>) -> Self {
        let mut state = ViewerState::default();
        let hash = hash.trim_start_matches('#');
        let has_look = hash.split('&').filter(|pair| !pair.is_empty()).any(|pair| {
            let key = pair.split('=').next().unwrap_or("");
            !url::PAGE_KEYS.contains(&key)
        });
        if !has_look {
            if let Some((base, json)) = stored {
                if state.load_json(&json).is_ok() && builtin_preset(&base).is_some() {
                    state.base = base;
                }
                state.notice = None;
            }
        }
        state.apply_hash(hash, has_look);
        state
    }

    /// Applies a URL hash; pairs that fail are reported in one notice.
    fn apply_hash(&mut self, hash: &str, has_look: bool) {
        let look = url::decode(hash);
        self.embed = look.embed;
        self.scene = look.scene;
        if has_look {
            match check_web_look(&look.preset, None) {
                Ok(()) => {
                    self.preset = look.preset;
                    self.base = look.base;
                }
                Err(e) => self.notice = Some(format!("link not applied: {e}")),
            }
        }
        if !look.notices.is_empty() {
            self.notice = Some(format!("link: {}", look.notices.join("; ")));
        }
    }

    /// The hash that reproduces this look.
    pub fn hash(&self) -> String {
        url::encode_page(&self.preset, &self.base, self.embed, &self.scene)
    }

    /// Switches to a built-in preset.
    pub fn choose_preset(&mut self, name: &str) {
        if let Some(preset) = builtin_preset(name) {
            self.preset = preset;
            self.base = name.into();
            self.notice = None;
        }
    }

    /// Loads a preset document (a dropped or picked file). On any error the
    /// look stays as it was and the notice says why.
    pub fn load_json(&mut self, text: &str) -> Result<(), ViewerError> {
        let result = Preset::from_json(text)
            .map_err(|e| ViewerError(e.to_string()))
            .and_then(|preset| check_web_look(&preset, self.custom_name()).map(|()| preset));
        match result {
            Ok(preset) => {
                self.preset = preset;
                self.notice = None;
                Ok(())
            }
            Err(e) => {
                let message = format!("preset not loaded: {e}");
                self.notice = Some(message.clone());
                Err(message.into())
            }
        }
    }

    /// Chooses a built-in hair mesh, or the one loaded from a file.
    pub fn choose_hair_mesh(&mut self, name: &str) {
        if builtin::builtin(name).is_some() || self.custom_name() == Some(name) {
            self.preset.hair_mesh = name.into();
        }
    }

    /// The file name of the hair mesh loaded from a file, if any.
    pub fn custom_name(&self) -> Option<&str> {
        self.custom_mesh.as_ref().map(|(name, _)| name.as_str())
    }

    /// The look's hair mesh: the loaded one when chosen, else the built-in.
    pub fn hair_mesh(&self) -> Result<HairMesh, ViewerError> {
        match &self.custom_mesh {
            Some((name, mesh)) if *name == self.preset.hair_mesh => Ok(mesh.clone()),
            _ => crate::formats::preset_hair_mesh(&self.preset).map_err(|e| e.to_string().into()),
        }
    }

    /// Loads a dropped or picked file, by its name: a preset (`.json`), a
    /// hair mesh (`.json` of the hair mesh format, or `.obj`) or a groom
    /// (`.hair`, `.usda`). On any error the state stays as it was and the
    /// notice says why, naming the file.
    pub fn load_file(&mut self, name: &str, bytes: &[u8]) -> Result<Loaded, ViewerError> {
        let result = self.read_file(name, bytes);
        match &result {
            Ok(_) => self.loads += 1,
            Err(e) => self.notice = Some(e.to_string()),
        }
        result
    }

    fn read_file(&mut self, name: &str, bytes: &[u8]) -> Result<Loaded, ViewerError> {
        // A gzip'd hair mesh or preset (`fit` writes NAME.hair-mesh.json.gz)
        // is read as what it holds.
        let inflated;
        let bytes = if FileKind::is_gzipped(name) {
            inflated = crate::files::inflated(bytes.to_vec(), crate::files::MAX_INPUT_BYTES)
                .map_err(|e| format!("{name} not loaded: {e}"))?;
            inflated.as_slice()
        } else {
            bytes
        };
        // A UTF-8 byte order mark (some editors write one) is not content;
        // files read from disk lose it in `files::read_text`.
        let text_bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
        let text = || {
            std::str::from_utf8(text_bytes)
                .map_err(|_| format!("{name} not loaded: not UTF-8 text"))
        };
        match FileKind::of_name(name) {
            Some(FileKind::Json) if !text()?.contains(crate::hairmesh::file::FORMAT) => {
                self.load_json(text()?)
                    .map_err(|e| format!("{name}: {e}"))?;
                self.groom = None;
                Ok(Loaded::Preset)
            }
            Some(FileKind::Json | FileKind::Obj) => {
                let mesh = crate::formats::hair_mesh_from_text(name, text()?)
                    .map_err(|e| format!("{name} not loaded: {e}"))?;
                self.custom_mesh = Some((name.to_string(), mesh));
                self.preset.hair_mesh = name.to_string();
                self.groom = None;
                self.notice = Some(format!(
                    "hair mesh {name} loaded (a link cannot carry it: it names the file)"
                ));
                Ok(Loaded::HairMesh)
            }
            Some(kind) if kind.is_groom() => {
                let mut groom = crate::formats::groom_from_bytes(kind, bytes.to_vec(), &Default::default())
                    .map_err(|e| format!("{name} not loaded: {e}"))?;
                let placement = groom
                    .place(None, None)
                    .map_err(|e| format!("{name} not loaded: {e}"))?;
                let report = groom.describe(&placement);
                self.notice = Some(format!("{name}: {report}"));
                self.groom = Some(LoadedGroom {
                    name: name.to_string(),
                    groom,
                    report,
                });
                Ok(Loaded::Groom)
            }
            _ => Err(format!(
                "{name} not loaded: drop a preset (.json), a hair mesh (.json, .obj) or a groom (.hair, .usda)"
            )
            .into()),
        }
    }

    /// Fits a hair mesh and a preset to the groom shown ("Fit hair mesh"):
    /// the fitted look replaces it, its styling live. Returns the report line.
    pub fn fit_groom(&mut self) -> Result<String, ViewerError> {
        let Some(loaded) = &self.groom else {
            return Err("no groom to fit: drop a .hair or .usda file first".into());
        };
        let stem = loaded
            .name
            .rsplit_once('.')
            .map_or(loaded.name.as_str(), |(stem, _)| stem);
        let mesh_name = format!("{stem}-fit.obj");
        let fitted = crate::fit::fit(
            &loaded.groom,
            &crate::fit::FitOptions::default(),
            &mesh_name,
            0,
        )
        .map_err(|e| format!("{} not fitted: {e}", loaded.name))?;
        let r = &fitted.report;
        let report = format!(
            "{} fitted: {} faces, {} layers; error {:.2}% of the diagonal, roots {:.2}%, turning {:.3} rad/cm (groom {:.3})",
            loaded.name,
            r.faces,
            r.layers,
            r.error * 100.0,
            r.root_error * 100.0,
            r.fitted_turning_per_cm,
            r.groom_turning_per_cm
        );
        self.custom_mesh = Some((mesh_name, fitted.mesh));
        self.preset = fitted.preset;
        self.groom = None;
        self.loads += 1;
        self.notice = Some(report.clone());
        Ok(report)
    }

    /// Leaves a shown groom for the generated look.
    pub fn close_groom(&mut self) {
        self.groom = None;
        self.notice = None;
    }

    /// Restores one section from the base preset.
    pub fn reset_section(&mut self, section: &str) {
        let base = builtin_preset(&self.base).unwrap_or_default();
        super::params::copy_section(&mut self.preset, &base, section);
    }

    /// The look as a JSON document, as `hairmesh preset` prints it.
    pub fn preset_json(&self) -> String {
        self.preset.to_json_pretty()
    }
}
