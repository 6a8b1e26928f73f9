//! Every shader parsed and validated by naga (no GPU needed); every WGSL
//! struct that Rust mirrors (`hairmesh::layout`) checked member by member
//! against naga's layout; every binding checked against the one table the
//! Rust binds by (`hairmesh::gpu::bindings`).

use hairmesh::gpu::bindings;
use hairmesh::gpu::shaders::{resolve, ENTRY_POINTS, SOURCES};
use hairmesh::layout::{
    CharacterGpu, ClumpTexel, DrawUniform, DrawnBundle, FallbackStrands, FrameUniforms,
    GenerateParams, GenerateUniforms, HeadInstance, HeadVertex, MeshVertex, SimCharacter,
    SimDistance, SimFrame, SimParticle, SimPrism, SimUniforms, StrandRecord, StrandVertex,
};
use std::mem::{offset_of, size_of};

fn parse(path: &str) -> naga::Module {
    naga::front::wgsl::parse_str(&resolve(path))
        .unwrap_or_else(|e| panic!("{path}: {}", e.emit_to_string(&resolve(path))))
}

#[test]
fn every_entry_shader_validates() {
    for path in ENTRY_POINTS {
        let module = parse(path);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{path}: {}", e.emit_to_string(&resolve(path))));
        assert!(!module.entry_points.is_empty(), "{path} has entry points");
    }
}

#[test]
fn compute_workgroup_sizes_are_the_dispatch_constant() {
    // The dispatch divides by WORKGROUP_SIZE: every kernel must declare it.
    let module = parse("generate.wgsl");
    let kernels: Vec<_> = module
        .entry_points
        .iter()
        .filter(|e| e.stage == naga::ShaderStage::Compute)
        .collect();
    assert!(kernels.len() >= 3, "generate, select, write limit");
    for kernel in kernels {
        assert_eq!(
            kernel.workgroup_size,
            [hairmesh::gpu::generator::WORKGROUP_SIZE, 1, 1],
            "{}",
            kernel.name
        );
    }
}

#[test]
fn every_shader_file_is_embedded_and_used() {
    // Each file in shaders/ is listed in SOURCES, and each listed file is
    // reached from some entry shader.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");
    let mut on_disk = Vec::new();
    for sub in ["", "shared/", "styling/", "shading/"] {
        for entry in std::fs::read_dir(format!("{dir}/{sub}")).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            if name.ends_with(".wgsl") {
                on_disk.push(format!("{sub}{name}"));
            }
        }
    }
    for path in &on_disk {
        assert!(
            SOURCES.iter().any(|(p, _)| p == path),
            "{path} is not embedded"
        );
    }
    let all: String = ENTRY_POINTS.iter().map(|p| resolve(p)).collect();
    for (path, text) in SOURCES {
        let first_fn = text
            .lines()
            .find(|l| l.starts_with("fn ") || l.starts_with("struct "));
        if let Some(line) = first_fn {
            assert!(all.contains(line), "{path} is never imported");
        }
    }
}

/// Members (name, offset) and size of a WGSL struct, from naga's layout.
fn wgsl_layout(path: &str, name: &str) -> (Vec<(String, u32)>, u32) {
    let module = parse(path);
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name) {
            if let naga::TypeInner::Struct { members, span } = &ty.inner {
                let members = members
                    .iter()
                    .map(|m| (m.name.clone().unwrap(), m.offset))
                    .collect();
                return (members, *span);
            }
        }
    }
    panic!("struct {name} not found in {path}");
}

fn check(path: &str, name: &str, rust_size: usize, rust_members: &[(&str, usize)]) {
    let (members, span) = wgsl_layout(path, name);
    assert_eq!(span as usize, rust_size, "{name}: size");
    let named: Vec<&(String, u32)> = members
        .iter()
        .filter(|(n, _)| !n.starts_with('_'))
        .collect();
    assert_eq!(named.len(), rust_members.len(), "{name}: member count");
    for ((wgsl_name, wgsl_offset), (rust_name, rust_offset)) in named.iter().zip(rust_members) {
        assert_eq!(wgsl_name, rust_name, "{name}: member order");
        assert_eq!(
            *wgsl_offset as usize, *rust_offset,
            "{name}.{wgsl_name}: offset"
        );
    }
}

macro_rules! members {
    ($ty:ty { $($field:ident),* $(,)? }) => {
        &[$((stringify!($field), offset_of!($ty, $field))),*]
    };
}

#[test]
fn wgsl_structs_match_their_rust_mirrors() {
    check(
        "simulate.wgsl",
        "SimUniforms",
        size_of::<SimUniforms>(),
        members!(SimUniforms { permutation }),
    );
    check(
        "simulate.wgsl",
        "Particle",
        size_of::<SimParticle>(),
        members!(SimParticle { x, v, previous }),
    );
    check(
        "simulate.wgsl",
        "Distance",
        size_of::<SimDistance>(),
        members!(SimDistance { a, b, rest }),
    );
    check(
        "simulate.wgsl",
        "Prism",
        size_of::<SimPrism>(),
        members!(SimPrism { corners, rest }),
    );
    check(
        "simulate.wgsl",
        "SimCharacter",
        size_of::<SimCharacter>(),
        members!(SimCharacter {
            first_particle,
            particle_count,
            per_layer,
            layers,
            first_bend,
            first_column,
            first_edge_colour,
            edge_colours,
            first_prism_colour,
            prism_colours,
            first_frame,
            substeps,
            h,
            bend_alpha,
            edge_alpha,
            shape_alpha,
            volume_alpha,
            keep,
            friction,
            gravity,
            wind_strength,
            wind_x,
            wind_z,
            wind_turbulence,
        }),
    );
    check(
        "simulate.wgsl",
        "SimFrame",
        size_of::<SimFrame>(),
        members!(SimFrame {
            head,
            body,
            to_head,
            to_body,
            time,
        }),
    );
    check(
        "generate.wgsl",
        "GenerateParams",
        size_of::<GenerateParams>(),
        members!(GenerateParams {
            strand_count,
            segments,
            seed,
            face_count,
            layer_count,
            vertices_per_layer,
            clump_grid,
            first_strand_offset,
            fuzz_amplitude,
            fuzz_amplitude_exponent,
            fuzz_distribution_exponent,
            frizz_amplitude,
            frizz_amplitude_exponent,
            frizz_frequency,
            kink_amplitude,
            kink_amplitude_exponent,
            kink_frequency_uv,
            kink_frequency_w,
            curl_amplitude,
            curl_amplitude_exponent,
            curl_distribution_exponent,
            curl_frequency,
            curl_rotations,
            clump_thickness,
            clump_exponent,
            clump_noise_amount,
            clump_noise_frequency,
            clump_percentage,
            clump_variation,
        }),
    );
    check(
        "generate.wgsl",
        "GenerateUniforms",
        size_of::<GenerateUniforms>(),
        members!(GenerateUniforms {
            counts,
            permutation
        }),
    );
    check(
        "generate.wgsl",
        "MeshVertex",
        size_of::<MeshVertex>(),
        members!(MeshVertex {
            point,
            frame_u,
            frame_v
        }),
    );
    check(
        "generate.wgsl",
        "ClumpTexel",
        size_of::<ClumpTexel>(),
        members!(ClumpTexel {
            uv,
            face_local,
            face
        }),
    );
    check(
        "generate.wgsl",
        "StrandVertex",
        size_of::<StrandVertex>(),
        members!(StrandVertex {
            position,
            w,
            tangent,
            shade
        }),
    );
    check(
        "generate.wgsl",
        "Character",
        size_of::<CharacterGpu>(),
        members!(CharacterGpu {
            params,
            mesh_base,
            face_base,
            first_strand_base,
            tip_base,
            strand_base,
            head_x,
            head_y,
            head_z,
            sigma_a,
            specular,
            root_width,
            color_variation,
            roughness,
            cuticle_tilt,
            shading_model,
            rest_mesh_base,
            roughness_variation,
            hair_shell_radius,
            cuticle_tilt_variation,
            world_to_head,
            world_to_body,
        }),
    );
    check(
        "generate.wgsl",
        "DrawnBundle",
        size_of::<DrawnBundle>(),
        members!(DrawnBundle {
            first_strand,
            character,
            face,
            vertex_base,
            segments,
            width_scale,
            last_width,
            morph,
            first_in_face
        }),
    );
    for shader in ["generate.wgsl", "strands.wgsl"] {
        check(
            shader,
            "StrandRecord",
            size_of::<StrandRecord>(),
            members!(StrandRecord {
                vertex_base,
                character,
                width,
                morph
            }),
        );
    }
    check(
        "strands.wgsl",
        "DrawUniform",
        size_of::<DrawUniform>(),
        members!(DrawUniform {
            first_strand,
            end_strand,
            stride,
            segments,
            vertex_step
        }),
    );
    check(
        "fallback.wgsl",
        "FallbackStrands",
        size_of::<FallbackStrands>(),
        members!(FallbackStrands {
            sigma_a,
            root_width,
            specular,
            variation,
            roughness,
            cuticle_tilt,
            shading_model,
            roughness_variation,
            hair_shell_radius,
            cuticle_tilt_variation,
            head,
        }),
    );
    // The render shaders import shared/camera.wgsl; check the struct as each sees it.
    for shader in ["strands.wgsl", "head.wgsl", "fallback.wgsl"] {
        check(
            shader,
            "FrameUniforms",
            size_of::<FrameUniforms>(),
            members!(FrameUniforms {
                view_proj,
                light_view_proj,
                rim_view_proj,
                eye,
                encode_srgb,
                light_dir,
                light_intensity,
                skin_color,
                nearest_hair_distance,
                opacity_layers,
                opacity_layers_far,
                pixel_size,
                light_texel_size,
                tip_width_fraction,
                strand_opacity,
                min_pixel_width,
                oit_depth_scale,
                light_depth_range,
                view_transform,
                sky_radiance,
                lighting,
                rim_dir,
                light_layer,
                rim_texel_size,
            }),
        );
    }
}

/// (name, group, binding) of every global that some entry point of a
/// shader reads or writes (an import may declare bindings a shader leaves
/// unused; its pipelines need not bind them).
fn wgsl_bindings(path: &str) -> Vec<(String, u32, u32)> {
    let module = parse(path);
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap();
    module
        .global_variables
        .iter()
        .filter(|(handle, _)| {
            (0..module.entry_points.len()).any(|i| !info.get_entry_point(i)[*handle].is_empty())
        })
        .filter_map(|(_, var)| {
            let binding = var.binding.as_ref()?;
            Some((var.name.clone()?, binding.group, binding.binding))
        })
        .collect()
}

#[test]
fn bindings_match_the_table_the_rust_binds_by() {
    for (shader, table) in bindings::SHADERS {
        let bound = wgsl_bindings(shader);
        assert!(!bound.is_empty(), "{shader} binds nothing");
        for (name, group, binding) in &bound {
            let slot = table
                .iter()
                .find(|slot| slot.name == name)
                .unwrap_or_else(|| panic!("{shader}: `{name}` is not in its bindings table"));
            assert_eq!(
                (slot.group, slot.binding),
                (*group, *binding),
                "{shader}: `{name}` is bound at @group({group}) @binding({binding})"
            );
        }
    }
    // Every slot of a table is read by some shader that binds by it, and no
    // two slots of a table share a place.
    for (_, table) in bindings::SHADERS {
        for slot in *table {
            let used = bindings::SHADERS
                .iter()
                .filter(|(_, t)| std::ptr::eq(*t, *table))
                .any(|(shader, _)| wgsl_bindings(shader).iter().any(|(n, ..)| n == slot.name));
            assert!(used, "{} is bound by no shader", slot.name);
            let same_place = table
                .iter()
                .filter(|s| (s.group, s.binding) == (slot.group, slot.binding))
                .count();
            assert_eq!(same_place, 1, "{} shares its place", slot.name);
        }
    }
}

#[test]
fn head_vertex_matches_its_vertex_attributes() {
    // head.wgsl reads locations 0, 1, 2, 8 as vec3, vec3, vec4, f32 from one
    // buffer (wgpu::vertex_attr_array packs them at 0, 12, 24 and 40 bytes),
    // and 3-7 as five vec4 from the instance buffer.
    assert_eq!(offset_of!(HeadVertex, position), 0);
    assert_eq!(offset_of!(HeadVertex, normal), 12);
    assert_eq!(offset_of!(HeadVertex, scalp), 24);
    assert_eq!(offset_of!(HeadVertex, tie), 40);
    assert_eq!(offset_of!(HeadVertex, head_share), 44);
    assert_eq!(size_of::<HeadVertex>(), 48);
    assert_eq!(offset_of!(HeadInstance, model), 0);
    assert_eq!(offset_of!(HeadInstance, hair), 64);
    assert_eq!(offset_of!(HeadInstance, head_turn), 80);
    assert_eq!(offset_of!(HeadInstance, head_shift), 112);
    assert_eq!(size_of::<HeadInstance>(), 128);
    let module = parse("head.wgsl");
    let vs = module
        .entry_points
        .iter()
        .find(|e| e.name == "vs_head")
        .unwrap();
    assert_eq!(vs.function.arguments.len(), 2, "vertex and instance");
}

#[test]
fn imports_resolve_once_and_leave_no_directives() {
    let text = resolve("generate.wgsl");
    assert!(!text.contains("#import"));
    assert_eq!(text.matches("struct GenerateParams").count(), 1);
}

/// The WebGL2 fallback's pipelines (its hair and composite, and the head's
/// unshadowed pipeline and backdrop) translate to GLSL ES 3.00, WebGL2's
/// language, as wgpu's GL backend translates them, validated with no extra
/// capabilities; none uses a storage buffer.
#[test]
fn the_fallback_translates_to_webgl2_glsl() {
    use naga::back::glsl;
    use naga::ShaderStage::{Fragment, Vertex};
    let options = glsl::Options {
        version: glsl::Version::new_gles(300),
        ..Default::default()
    };
    let pipelines = [
        (
            "fallback.wgsl",
            [(Vertex, "vs_fallback_hair"), (Fragment, "fs_fallback_hair")],
        ),
        (
            "fallback.wgsl",
            [
                (Vertex, "vs_fallback_composite"),
                (Fragment, "fs_fallback_composite"),
            ],
        ),
        (
            "head.wgsl",
            [(Vertex, "vs_head"), (Fragment, "fs_head_unshadowed")],
        ),
        (
            "head.wgsl",
            [(Vertex, "vs_background"), (Fragment, "fs_background")],
        ),
    ];
    for (path, stages) in pipelines {
        let module = parse(path);
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{path} without extra capabilities: {e}"));
        for (stage, name) in stages {
            let mut out = String::new();
            let pipeline = glsl::PipelineOptions {
                shader_stage: stage,
                entry_point: name.into(),
                multiview: None,
            };
            glsl::Writer::new(
                &mut out,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .and_then(|mut writer| writer.write())
            .unwrap_or_else(|e| panic!("{path} {name}: {e}"));
            assert!(out.starts_with("#version 300 es"), "{name}");
            assert!(!out.contains(" buffer "), "{name} uses a storage buffer");
        }
    }
}
