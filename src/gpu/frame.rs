//! One frame of a scene, start to end, shared by the CLI, the benchmark,
//! the tests and the viewer:
//!
//! ```text
//!  pose (CPU, hair meshes only) ─> plan LOD (CPU, bundles) ─> upload
//!  ─> generate (1 dispatch) ─> shadows + camera (≤ 1 draw per level per pass, 1 head draw per bust level)
//! ```
//!
//! On the fly, every frame regenerates the drawn strands from the posed
//! hair meshes. The explicit baseline bakes every strand once (at the pose
//! of its first frame) and its frames only select and draw stored strands.

use super::generator::{vertex_budget, CharacterInputs, SceneData, StrandMode};
use super::renderer::{DrawnStrands, FrameTargets, FrameUniforms, HeadInstance};
use super::{GpuContext, GpuError, GpuGenerator, GpuStrands, RenderSettings, Renderer};
use crate::camera::OrbitCamera;
use crate::generate::GeneratorInputs;
use crate::hairmesh::evaluate::HairMeshArrays;
use crate::lod::{
    bundle_extents, plan_frame, BundleExtent, CharacterView, FramePlan, LodSettings, ViewInfo,
};
use crate::scene::{CharacterPose, Motion, Scene};

/// How a frame is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameOptions {
    /// Seconds into the animation.
    pub time: f32,
    pub motion: Motion,
    /// `None`: every strand at full detail.
    pub lod: Option<LodSettings>,
}

/// What the last prepared frame draws.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub strands: u32,
    pub vertices: u64,
    pub bundles: u32,
    /// Compute dispatches, hair draws and head draws recorded for the last
    /// frame (all passes), for the whole scene; and the hair draws of each
    /// pass (one per level of detail).
    pub dispatches: u32,
    pub hair_draws: u32,
    pub head_draws: u32,
    pub hair_draws_per_pass: u32,
    /// The α used (raised above the requested one when the frame had to fit).
    pub lod_pixels: Option<f32>,
}

/// A scene on the GPU with its frame buffers.
pub struct SceneFrame {
    pub scene: Scene,
    pub data: SceneData,
    pub strands: GpuStrands,
    group: Option<wgpu::BindGroup>,
    /// The scripted pose uploaded last (time, motion) and its bundles'
    /// extents; a NaN time when the poses were given ([`SceneFrame::set_poses`]).
    pose: (f32, Motion),
    /// The heads' and bodies' world transforms of the poses given from
    /// outside (the dynamics), which replace the scripted motion until
    /// [`SceneFrame::clear_poses`].
    given_heads: Option<Vec<(glam::Affine3A, glam::Affine3A)>>,
    extents: Vec<Vec<BundleExtent>>,
    scalp_channels: Vec<u32>,
    pub stats: FrameStats,
    /// Most vertices a frame with LOD draws (α is raised until it fits);
    /// `u64::MAX` unless [`SceneFrame::cap_vertices`] lowered it.
    vertex_cap: u64,
}

impl SceneFrame {
    /// Caps the vertices a frame with LOD draws at `cap`: LOD's α rises
    /// until the frame fits. The web viewer does this on a slow adapter
    /// (`app::detail`), where a full-detail frame takes minutes.
    pub fn cap_vertices(&mut self, cap: u64) {
        self.vertex_cap = cap;
    }

    /// Uploads `scene` (and, for the explicit baseline, bakes its strands at rest).
    pub fn new(
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &mut Renderer,
        scene: Scene,
        mode: StrandMode,
    ) -> Result<Self, GpuError> {
        let inputs: Vec<CharacterInputs> = scene
            .characters
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let placed = scene.posed_mesh(i, 0.0, Motion::STILL);
                CharacterInputs {
                    inputs: GeneratorInputs::posed(&c.mesh, &placed, &c.preset),
                    shading: c.preset.shading,
                    width: c.preset.strands.width,
                    head_position: c.placement.position,
                }
            })
            .collect();
        let data = SceneData::new(ctx, &inputs)?;
        let strands = GpuStrands::new(ctx, generator, &data, mode)?;
        let (scalp_channels, meshes) = scalp_channels(&scene);
        renderer.set_scalps(ctx, &meshes);
        let extents = (0..scene.characters.len())
            .map(|i| bundle_extents(&scene.posed_mesh(i, 0.0, Motion::STILL)))
            .collect();
        Ok(SceneFrame {
            data,
            strands,
            group: None,
            pose: (0.0, Motion::STILL),
            given_heads: None,
            extents,
            scalp_channels,
            scene,
            stats: FrameStats::default(),
            vertex_cap: u64::MAX,
        })
    }

    /// Poses the characters as `poses` say (one a character, world space:
    /// the dynamics), instead of the scripted motion, until
    /// [`SceneFrame::clear_poses`]. The explicit baseline's strands stay
    /// where they were baked, so it ignores them.
    pub fn set_poses(&mut self, ctx: &GpuContext, poses: &[CharacterPose]) {
        if self.strands.mode == StrandMode::Explicit {
            return;
        }
        for (i, pose) in poses.iter().enumerate().take(self.scene.characters.len()) {
            self.data
                .write_pose(ctx, i, &HairMeshArrays::new(&pose.mesh).vertices);
            self.data.write_head(ctx, i, pose.head, pose.body);
            self.extents[i] = bundle_extents(&pose.mesh);
        }
        let heads = (0..self.scene.characters.len())
            .map(|i| match poses.get(i) {
                Some(pose) => (pose.head, pose.body),
                None => (
                    self.scene.head_transform(i, 0.0, Motion::STILL),
                    self.scene.body_transform(i),
                ),
            })
            .collect();
        self.given_heads = Some(heads);
        // Given poses are the dynamics' deformed hair meshes.
        self.data.carry_styling(ctx, true);
        // No scripted pose is uploaded now: the next one is written again.
        self.pose = (f32::NAN, Motion::STILL);
    }

    /// Back to the scripted motion of [`FrameOptions`] (the dynamics stopped).
    pub fn clear_poses(&mut self) {
        self.given_heads = None;
    }

    /// Poses the hair meshes and heads, plans the frame and uploads the plan.
    pub fn prepare(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &mut Renderer,
        settings: &RenderSettings,
        options: &FrameOptions,
    ) -> Result<FramePlan, GpuError> {
        // The explicit baseline's strands stay where they were baked.
        let motion = match self.strands.mode {
            StrandMode::OnTheFly => options.motion,
            StrandMode::Explicit => Motion::STILL,
        };
        // A still scene has one pose, whatever the clock says.
        let pose = if motion == Motion::STILL {
            (0.0, motion)
        } else {
            (options.time, motion)
        };
        // A scripted pose moves the hair meshes rigidly: styled as they are.
        if self.given_heads.is_none() {
            self.data.carry_styling(ctx, false);
        }
        // Only a new pose moves the hair meshes (and their bundles); given
        // poses are already uploaded.
        if self.given_heads.is_none() && self.pose != pose {
            for i in 0..self.scene.characters.len() {
                let mesh = self.scene.posed_mesh(i, options.time, motion);
                self.data
                    .write_pose(ctx, i, &HairMeshArrays::new(&mesh).vertices);
                self.extents[i] = bundle_extents(&mesh);
            }
            self.pose = pose;
        }
        let heads: Vec<HeadInstance> = self
            .scene
            .characters
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let (head, body) = match &self.given_heads {
                    Some(heads) => heads[i],
                    None => (
                        self.scene.head_transform(i, options.time, motion),
                        self.scene.body_transform(i),
                    ),
                };
                HeadInstance::new(body, head, &c.preset.shading, self.scalp_channels[i])
            })
            .collect();
        renderer.set_heads(ctx, &heads);

        let camera = &settings.camera;
        let aspect = settings.width as f32 / settings.height as f32;
        let view = ViewInfo {
            eye: camera.eye(),
            view_proj: camera.projection(aspect) * camera.view(),
            height: settings.height as f32,
            tan_half_fov: (camera.fov_y_degrees.to_radians() * 0.5).tan(),
            light_dir: settings.light.to_vector(),
            shadow_reach: (settings.scene_bounds.1 - settings.scene_bounds.0).length(),
        };
        let views: Vec<CharacterView> = self
            .extents
            .iter()
            .zip(&self.data.first_strands)
            .map(|(extents, first)| CharacterView {
                first_strand: first,
                extents,
            })
            .collect();
        let budget = vertex_budget(ctx);
        let plan = match plan_frame(
            &views,
            self.data.segments,
            &view,
            options.lod,
            budget.min(self.vertex_cap),
        ) {
            // A cap is a preference: a frame that cannot meet it is drawn
            // within the buffer instead.
            Err(_) if self.vertex_cap < budget => {
                plan_frame(&views, self.data.segments, &view, options.lod, budget)?
            }
            plan => plan?,
        };
        self.strands.prepare(ctx, generator, &self.data, &plan)?;
        self.group = Some(renderer.strands_bind_group(ctx, &self.strands));
        self.stats = FrameStats {
            strands: plan.strands,
            vertices: plan.vertices,
            bundles: plan.bundles.len() as u32 - 1,
            dispatches: 0,
            hair_draws: 0,
            head_draws: 0,
            hair_draws_per_pass: plan.levels.len() as u32,
            lod_pixels: plan.lod_pixels,
        };
        Ok(plan)
    }

    /// Records the prepared frame: generation (or selection), then shadows
    /// (when `update_shadows`) and the camera pass. Timestamps: 0-1 around
    /// generation, 2-3 around drawing.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &Renderer,
        encoder: &mut wgpu::CommandEncoder,
        uniforms: &FrameUniforms,
        targets: &FrameTargets,
        update_shadows: bool,
        timestamps: Option<&wgpu::QuerySet>,
    ) {
        generator.dispatch(
            encoder,
            &self.strands,
            timestamps.map(|query_set| wgpu::ComputePassTimestampWrites {
                query_set,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
        );
        self.encode_passes(
            ctx,
            renderer,
            encoder,
            uniforms,
            targets,
            update_shadows,
            timestamps,
        );
        self.count_calls(generator, renderer);
    }

    /// Records what this frame's encoding really issued.
    fn count_calls(&mut self, generator: &GpuGenerator, renderer: &Renderer) {
        self.stats.dispatches = generator.take_dispatch_count();
        (self.stats.hair_draws, self.stats.head_draws) = renderer.take_draw_counts();
    }

    /// Records the drawing alone (shadows and camera pass) of strands
    /// already generated.
    pub fn encode_draw(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
        encoder: &mut wgpu::CommandEncoder,
        uniforms: &FrameUniforms,
        targets: &FrameTargets,
    ) {
        self.encode_passes(ctx, renderer, encoder, uniforms, targets, true, None);
    }

    #[allow(clippy::too_many_arguments)]
    fn encode_passes(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
        encoder: &mut wgpu::CommandEncoder,
        uniforms: &FrameUniforms,
        targets: &FrameTargets,
        update_shadows: bool,
        timestamps: Option<&wgpu::QuerySet>,
    ) {
        let Some(group) = &self.group else {
            return;
        };
        let hair = DrawnStrands {
            strands: &self.strands,
            bind_group: group,
        };
        renderer.encode(
            ctx,
            encoder,
            hair,
            uniforms,
            targets,
            update_shadows,
            timestamps,
        );
    }

    /// Renders one frame to an RGBA8 image (rows top to bottom, sRGB).
    pub fn render_to_image(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &mut Renderer,
        settings: &RenderSettings,
        options: &FrameOptions,
    ) -> Result<Vec<u8>, GpuError> {
        self.render_keeping_shadows(ctx, generator, renderer, settings, options, false)
    }

    /// [`SceneFrame::render_to_image`], keeping the light's maps of the
    /// frame before when `keep_shadows` (as a viewer does while only the
    /// camera moves; the renderer redraws them still where they no longer
    /// hold, see [`Renderer::encode`]).
    pub fn render_keeping_shadows(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &mut Renderer,
        settings: &RenderSettings,
        options: &FrameOptions,
        keep_shadows: bool,
    ) -> Result<Vec<u8>, GpuError> {
        self.prepare(ctx, generator, renderer, settings, options)?;
        let targets = FrameTargets::new(ctx, renderer, settings.width, settings.height);
        let uniforms = renderer.frame_uniforms(settings, false);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.encode(
            ctx,
            generator,
            renderer,
            &mut encoder,
            &uniforms,
            &targets,
            !keep_shadows,
            None,
        );
        renderer.read_image(ctx, encoder, &targets)
    }
}

/// The camera that frames `scene`: the single character's close framing,
/// or the whole crowd (whose bounding sphere is mostly empty above and
/// below a flat grid, hence the closer default).
pub fn scene_camera(scene: &Scene, yaw: f32, pitch: f32, zoom: f32) -> OrbitCamera {
    if scene.characters.len() == 1 {
        OrbitCamera::focused(scene.bounds(), yaw, pitch, zoom)
    } else {
        OrbitCamera::framing(scene.bounds(), yaw, pitch, zoom * CROWD_ZOOM)
    }
}

/// How much closer than its bounding sphere a crowd is framed.
const CROWD_ZOOM: f32 = 1.45;

/// Each character's scalp channel, and the hair mesh of each channel: one
/// channel per distinct hair mesh (at most four; later ones share channel
/// 0), whose roots tint the skin of the heads of that channel.
pub fn scalp_channels(scene: &Scene) -> (Vec<u32>, Vec<&crate::hairmesh::HairMesh>) {
    let mut names: Vec<&str> = Vec::new();
    let mut meshes = Vec::new();
    let channels = scene
        .characters
        .iter()
        .map(|c| match names.iter().position(|n| *n == c.mesh.name) {
            Some(i) => i as u32,
            None if names.len() < 4 => {
                names.push(&c.mesh.name);
                meshes.push(&c.mesh);
                names.len() as u32 - 1
            }
            None => 0,
        })
        .collect();
    (channels, meshes)
}
