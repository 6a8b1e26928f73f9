//! An orbit camera that frames a bounding box, shared by the CLI renderer,
//! the tests and the viewer. Pure math (no GPU).

use crate::hairmesh::HairMesh;
use glam::{Mat4, Vec3};

crate::message_error!(
    /// A command line or URL value that does not parse: what was expected,
    /// and what was given.
    ArgumentError
);

/// The middle of the built-in head's face, where close-ups look.
const FACE: Vec3 = Vec3::new(0.0, 1.0, 0.0);

/// The box around the built-in head (and its neck), cm.
pub const HEAD_BOUNDS: (Vec3, Vec3) = (Vec3::new(-8.0, -24.0, -11.0), Vec3::new(8.0, 12.5, 12.0));

/// The box around a hair mesh and the built-in head, with a margin for
/// styling that reaches out of the mesh.
pub fn scene_bounds(mesh: &HairMesh) -> (Vec3, Vec3) {
    let (min, max) = mesh.bounds();
    let (head_min, head_max) = HEAD_BOUNDS;
    (min.min(head_min) - 1.0, max.max(head_max) + 1.0)
}

/// A perspective camera orbiting `target` (yaw around +y from the +z axis,
/// pitch above the horizontal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub yaw_degrees: f32,
    pub pitch_degrees: f32,
    pub distance: f32,
    pub fov_y_degrees: f32,
    /// Moves the picture on the image plane by this much, in normalized
    /// device coordinates (2 is the image's width or height), without
    /// turning the camera: the viewer centres the character in the part of
    /// the canvas its overlay leaves free, and orbiting still turns about it.
    pub lens_shift: [f32; 2],
}

impl OrbitCamera {
    /// A camera at (yaw, pitch) that fits the sphere around `bounds` in view,
    /// `zoom` times closer than the fitting distance.
    pub fn framing(bounds: (Vec3, Vec3), yaw_degrees: f32, pitch_degrees: f32, zoom: f32) -> Self {
        let (min, max) = bounds;
        let centre = (min + max) * 0.5;
        let radius = (max - min).length() * 0.5;
        let fov_y_degrees: f32 = 30.0;
        let fit = radius / (fov_y_degrees.to_radians() * 0.5).sin();
        OrbitCamera {
            target: centre,
            yaw_degrees,
            pitch_degrees,
            distance: fit * 0.92 / zoom.max(1e-3),
            fov_y_degrees,
            lens_shift: [0.0; 2],
        }
    }

    /// [`OrbitCamera::framing`], drifting toward the face as it zooms in (a
    /// close-up is of the head, not of the middle of long hair).
    pub fn focused(bounds: (Vec3, Vec3), yaw_degrees: f32, pitch_degrees: f32, zoom: f32) -> Self {
        let mut camera = Self::framing(bounds, yaw_degrees, pitch_degrees, zoom);
        camera.target = camera.target.lerp(FACE, (1.0 - 1.0 / zoom).clamp(0.0, 1.0));
        camera
    }

    /// Moves the target in the screen plane by `pan`, in units of the
    /// radius of `bounds`.
    pub fn pan(&mut self, pan: [f32; 2], bounds: (Vec3, Vec3)) {
        let forward = (self.target - self.eye()).normalize();
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let radius = (bounds.1 - bounds.0).length() * 0.5;
        self.target += (right * pan[0] + up * pan[1]) * radius;
    }

    pub fn eye(&self) -> Vec3 {
        self.target + orbit_direction(self.yaw_degrees, self.pitch_degrees) * self.distance
    }

    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 0.02).max(0.1);
        let [shift_x, shift_y] = self.lens_shift;
        // The shift after the projection: x' = x + shift w, as a shifted lens.
        Mat4::from_translation(Vec3::new(shift_x, shift_y, 0.0))
            * glam::camera::rh::proj::directx::perspective(
                self.fov_y_degrees.to_radians(),
                aspect,
                near,
                self.distance * 4.0 + 100.0,
            )
    }

    /// World-space size of one pixel at unit distance, for `height` pixels.
    pub fn pixel_size_at_unit_distance(&self, height: u32) -> f32 {
        2.0 * (self.fov_y_degrees.to_radians() * 0.5).tan() / height as f32
    }
}

/// Direction of the key light, in the orbit camera's angles: yaw 0, pitch
/// 0 is light from straight in front of the face (where the `front` camera
/// looks from); yaw turns toward the character's left, pitch raises it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightDirection {
    pub yaw_degrees: f32,
    pub pitch_degrees: f32,
}

impl Default for LightDirection {
    /// Above, to the character's right and in front: a classic key light
    /// that models the face from the three-quarter camera on the other side.
    fn default() -> Self {
        LightDirection {
            yaw_degrees: -35.0,
            pitch_degrees: 35.0,
        }
    }
}

/// The unit vector `yaw` degrees around from +z toward +x and `pitch`
/// degrees up: where the orbit camera and the key light sit.
fn orbit_direction(yaw_degrees: f32, pitch_degrees: f32) -> Vec3 {
    let (yaw, pitch) = (yaw_degrees.to_radians(), pitch_degrees.to_radians());
    Vec3::new(
        yaw.sin() * pitch.cos(),
        pitch.sin(),
        yaw.cos() * pitch.cos(),
    )
}

/// `YAW,PITCH`, as [`LightDirection::parse`] reads it (the CLI default and
/// the URL pair).
impl std::fmt::Display for LightDirection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{}", self.yaw_degrees, self.pitch_degrees)
    }
}

impl LightDirection {
    /// The unit vector toward the light.
    pub fn to_vector(self) -> Vec3 {
        orbit_direction(self.yaw_degrees, self.pitch_degrees)
    }

    /// Parses `YAW,PITCH` in degrees (negative numbers welcome); pitch
    /// within ±90.
    pub fn parse(text: &str) -> Result<Self, ArgumentError> {
        let numbers: Result<Vec<f32>, _> =
            text.split(',').map(|s| s.trim().parse::<f32>()).collect();
        match numbers.as_deref() {
            Ok([yaw, pitch]) if yaw.is_finite() && (-90.0..=90.0).contains(pitch) => {
                Ok(LightDirection {
                    yaw_degrees: *yaw,
                    pitch_degrees: *pitch,
                })
            }
            _ => Err(
                format!("expected YAW,PITCH in degrees (pitch within ±90), got {text:?}").into(),
            ),
        }
    }
}
