//! The viewer's state and every change a user can make to it, free of any
//! GPU or browser code so that it is tested natively. Every change either
//! applies whole or leaves the state as it was with a one-line notice.

use super::url;
use crate::hairmesh::builtin;
use crate::preset::{builtin_preset, Preset, DEFAULT_PRESET};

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
        }
    }
}

/// A look the browser can show: its hair mesh must be built in (a browser
/// page cannot read a path on the user's disk).
fn check_web_look(preset: &Preset) -> Result<(), String> {
    if builtin::builtin(&preset.hair_mesh).is_none() {
        return Err(format!(
            "hair_mesh {:?} is not a built-in hair mesh ({})",
            preset.hair_mesh,
            builtin::NAMES.join(", ")
        ));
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
            match check_web_look(&look.preset) {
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
    pub fn load_json(&mut self, text: &str) -> Result<(), String> {
        let result = Preset::from_json(text)
            .map_err(|e| e.to_string())
            .and_then(|preset| check_web_look(&preset).map(|()| preset));
        match result {
            Ok(preset) => {
                self.preset = preset;
                self.notice = None;
                Ok(())
            }
            Err(e) => {
                let message = format!("preset not loaded: {e}");
                self.notice = Some(message.clone());
                Err(message)
            }
        }
    }

    /// Chooses a built-in hair mesh.
    pub fn choose_hair_mesh(&mut self, name: &str) {
        if builtin::builtin(name).is_some() {
            self.preset.hair_mesh = name.into();
        }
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
