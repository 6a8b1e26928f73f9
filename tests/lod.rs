//! Level of detail on the CPU: coverage kept, no popping, staggered
//! bundles, morphing that lands on the coarser level, frame plans.

use glam::Vec3;
use hairmesh::camera::OrbitCamera;
use hairmesh::generate::allocate_strands;
use hairmesh::hairmesh::builtin;
use hairmesh::lod::{
    bundle_extents, bundle_lod, bundle_offset, level_count, plan_frame, CharacterView, LodSettings,
    ViewInfo, MAX_LEVELS,
};

/// Drawn width of a bundle, in strands' worth: every strand at the width
/// scale, the last one faded.
fn covered(full: u32, detail: f32, delta: f32) -> f32 {
    let lod = bundle_lod(full, detail, delta, 4);
    lod.width_scale * ((lod.strands - 1) as f32 + lod.last_width)
}

#[test]
fn drawn_width_sums_to_the_full_bundle_at_every_detail() {
    for full in [1u32, 7, 300, 1200] {
        for i in 0..=200 {
            let detail = i as f32 / 200.0;
            if detail == 0.0 {
                continue;
            }
            let c = covered(full, detail, 0.37);
            assert!(
                (c - full as f32).abs() <= full as f32 * 1e-4 + 1e-3,
                "{full} strands at L = {detail}: drawn width {c}"
            );
        }
    }
}

#[test]
fn strands_come_in_one_at_a_time_and_fade_in() {
    let full = 500;
    let mut previous = bundle_lod(full, 0.01, 0.5, 4);
    for i in 1..=20_000 {
        let detail = 0.01 + 0.99 * i as f32 / 20_000.0;
        let lod = bundle_lod(full, detail, 0.5, 4);
        assert!(
            lod.strands >= previous.strands,
            "strand count went down as L grew"
        );
        assert!(
            lod.strands - previous.strands <= 1,
            "more than one strand appeared at once"
        );
        if lod.strands == previous.strands + 1 && lod.strands < full {
            // The new strand starts (nearly) invisible: no pop.
            let new_width = lod.width_scale * lod.last_width;
            assert!(
                new_width < 0.05 * lod.width_scale + 1e-3,
                "new strand appeared at width {new_width}"
            );
        }
        previous = lod;
    }
    assert_eq!(previous.strands, full);
}

#[test]
fn bundle_offsets_stagger_the_steps() {
    let deltas: Vec<f32> = (0..200).map(|f| bundle_offset(3, f)).collect();
    assert!(deltas.iter().all(|d| (0.0..1.0).contains(d)));
    let mean = deltas.iter().sum::<f32>() / deltas.len() as f32;
    assert!(
        (mean - 0.5).abs() < 0.08,
        "offsets are not spread over [0, 1): mean {mean}"
    );
    // Bundles of the same size gain their 152nd strand at different L.
    let thresholds: std::collections::BTreeSet<u32> = deltas
        .iter()
        .map(|&d| {
            (0..4000)
                .find(|&i| bundle_lod(300, 0.5 + i as f32 * 2.5e-6, d, 4).strands >= 152)
                .unwrap()
        })
        .collect();
    assert!(
        thresholds.len() > 50,
        "bundles change together: {} distinct steps",
        thresholds.len()
    );
    // And a character's offsets differ from another's.
    assert_ne!(bundle_offset(3, 10), bundle_offset(4, 10));
}

#[test]
fn vertex_levels_halve_and_morph_continuously() {
    assert_eq!(level_count(32), 4); // 32, 16, 8, 4
    assert_eq!(level_count(16), 3);
    assert_eq!(level_count(12), 2); // 12, 6
    assert_eq!(level_count(7), 1);
    assert!(level_count(256) as usize <= MAX_LEVELS);
    // Full detail: level 0 without morph. Lower detail: coarser levels.
    let full = bundle_lod(100, 1.0, 0.0, 4);
    assert_eq!((full.level, full.morph), (0, 0.0));
    let mut previous = (0u32, 0.0f32);
    for i in (1..=1000).rev() {
        let lod = bundle_lod(100, i as f32 / 1000.0, 0.0, 4);
        let continuous = lod.level as f32 + lod.morph;
        let before = previous.0 as f32 + previous.1;
        assert!(continuous >= before - 1e-6, "detail grew as L fell");
        assert!(
            continuous - before < 0.05,
            "the level jumped from {before} to {continuous}"
        );
        assert!((0.0..1.0).contains(&lod.morph));
        previous = (lod.level, lod.morph);
    }
    assert_eq!(
        previous.0, 3,
        "the lowest detail reaches the coarsest level"
    );
}

/// A morphed odd vertex at m = 1 lies on the coarser polyline: the switch
/// to the next level changes no point (mirrors `strand_point` in strands.wgsl).
#[test]
fn a_fully_morphed_level_is_the_next_coarser_one() {
    let points: Vec<Vec3> = (0..=8)
        .map(|k| {
            let t = k as f32 / 8.0;
            Vec3::new(t.sin(), t * t, (3.0 * t).cos())
        })
        .collect();
    let morphed = |m: f32| -> Vec<Vec3> {
        (0..points.len())
            .map(|k| {
                if k % 2 == 1 {
                    points[k].lerp((points[k - 1] + points[k + 1]) * 0.5, m)
                } else {
                    points[k]
                }
            })
            .collect()
    };
    let full = morphed(1.0);
    let coarse: Vec<Vec3> = points.iter().step_by(2).copied().collect();
    // Sampling the coarse polyline at the fine vertices gives the morphed points.
    for (k, p) in full.iter().enumerate() {
        let q = if k % 2 == 0 {
            coarse[k / 2]
        } else {
            (coarse[k / 2] + coarse[k / 2 + 1]) * 0.5
        };
        assert!(p.distance(q) < 1e-6);
    }
    // At m = 0 nothing moves.
    assert_eq!(morphed(0.0), points);
}

/// A built-in hair mesh with its strands allocated, as the planner sees it.
struct Planned {
    mesh: hairmesh::hairmesh::HairMesh,
    first: Vec<u32>,
    extents: Vec<hairmesh::lod::BundleExtent>,
}

impl Planned {
    fn new(name: &str, strands: u32) -> Self {
        let mesh = builtin::builtin(name).unwrap();
        let first = allocate_strands(&mesh, strands);
        let extents = bundle_extents(&mesh);
        Planned {
            mesh,
            first,
            extents,
        }
    }

    fn views(&self) -> [CharacterView<'_>; 1] {
        [CharacterView {
            first_strand: &self.first,
            extents: &self.extents,
        }]
    }

    fn bounds(&self) -> (Vec3, Vec3) {
        hairmesh::camera::scene_bounds(&self.mesh)
    }
}

fn view_of(camera: &OrbitCamera, height: u32) -> ViewInfo {
    ViewInfo {
        eye: camera.eye(),
        view_proj: camera.projection(1.0) * camera.view(),
        height: height as f32,
        tan_half_fov: (camera.fov_y_degrees.to_radians() * 0.5).tan(),
        light_dir: Vec3::Y,
        shadow_reach: 0.0,
    }
}

#[test]
fn culling_keeps_hair_whose_shadow_falls_in_view() {
    let planned = Planned::new("long", 20_000);
    let views = planned.views();
    // Looking at the floor below the hair, lit from straight above: no
    // hair is in the picture, but all of it shadows what is.
    let camera = OrbitCamera {
        target: Vec3::new(0.0, -70.0, 0.0),
        yaw_degrees: 0.0,
        pitch_degrees: 0.0,
        distance: 20.0,
        fov_y_degrees: 30.0,
        lens_shift: [0.0; 2],
    };
    let lod = Some(LodSettings::default());
    let unlit = plan_frame(&views, 32, &view_of(&camera, 300), lod, u64::MAX).unwrap();
    let lit_from_above = ViewInfo {
        light_dir: Vec3::Y,
        shadow_reach: 80.0,
        ..view_of(&camera, 300)
    };
    let lit = plan_frame(&views, 32, &lit_from_above, lod, u64::MAX).unwrap();
    let faces = |plan: &hairmesh::lod::FramePlan| plan.bundles.len() - 1;
    assert_eq!(
        faces(&unlit),
        0,
        "hair out of view, casting no shadow into it, was drawn"
    );
    assert_eq!(
        faces(&lit),
        planned.mesh.faces.len(),
        "bundles above the view that shadow it were culled"
    );
}

#[test]
fn plans_group_levels_and_lay_out_vertices() {
    let planned = Planned::new("long", 20_000);
    let (mesh, first) = (&planned.mesh, &planned.first);
    let bounds = planned.bounds();
    let views = planned.views();
    let camera = OrbitCamera::framing(bounds, 30.0, 10.0, 0.4);
    let plan = plan_frame(
        &views,
        32,
        &view_of(&camera, 300),
        Some(LodSettings::default()),
        u64::MAX,
    )
    .unwrap();
    assert!(
        plan.strands > 0 && plan.strands < 20_000,
        "LOD drew {} of 20000",
        plan.strands
    );
    assert!(plan.levels.len() <= MAX_LEVELS);
    // Levels are contiguous, in order, and hold whole bundles.
    let mut next = 0;
    for level in &plan.levels {
        assert_eq!(level.first_strand, next);
        assert_eq!(level.segments, 32 >> level.level);
        next = level.end_strand;
    }
    assert_eq!(next, plan.strands);
    let sentinel = plan.bundles.last().unwrap();
    assert_eq!(sentinel.first_strand, plan.strands);
    let mut vertices = 0u64;
    for pair in plan.bundles.windows(2) {
        let (b, next) = (pair[0], pair[1]);
        let count = next.first_strand - b.first_strand;
        assert!(count >= 1 && count <= first[b.face as usize + 1] - first[b.face as usize]);
        assert_eq!(b.vertex_base as u64, vertices);
        vertices += count as u64 * (b.segments as u64 + 1);
    }
    assert_eq!(vertices, plan.vertices);

    // Without LOD: every strand, full detail, in face order.
    let full = plan_frame(&views, 32, &view_of(&camera, 300), None, u64::MAX).unwrap();
    assert_eq!(full.strands, 20_000);
    assert_eq!(full.levels.len(), 1);
    assert_eq!(full.vertices, 20_000 * 33);
    let faces: Vec<u32> = full.bundles[..full.bundles.len() - 1]
        .iter()
        .map(|b| b.face)
        .collect();
    assert_eq!(faces, (0..mesh.faces.len() as u32).collect::<Vec<_>>());
}

#[test]
fn detail_falls_with_distance_and_culling_drops_what_is_not_seen() {
    let planned = Planned::new("bob", 20_000);
    let bounds = planned.bounds();
    let views = planned.views();
    let strands_at = |zoom: f32| {
        let camera = OrbitCamera::framing(bounds, 0.0, 10.0, zoom);
        plan_frame(
            &views,
            32,
            &view_of(&camera, 400),
            Some(LodSettings::default()),
            u64::MAX,
        )
        .unwrap()
        .strands
    };
    let counts: Vec<u32> = [2.0, 1.0, 0.5, 0.25, 0.1]
        .iter()
        .map(|&z| strands_at(z))
        .collect();
    assert!(
        counts.windows(2).all(|w| w[0] >= w[1]),
        "counts {counts:?} do not fall with distance"
    );
    assert!(counts[4] * 3 < counts[0], "far away still draws {counts:?}");

    // Looking away from the head: nothing is drawn.
    let base = OrbitCamera::framing(bounds, 0.0, 10.0, 1.0);
    let outward = (base.eye() - base.target).normalize();
    let camera = OrbitCamera {
        yaw_degrees: 180.0,
        pitch_degrees: -10.0,
        target: base.target + outward * (2.0 * base.distance),
        ..base
    };
    assert!(
        camera.eye().distance(base.eye()) < 1e-3,
        "the camera should stand where it stood"
    );
    let plan = plan_frame(
        &views,
        32,
        &view_of(&camera, 400),
        Some(LodSettings::default()),
        u64::MAX,
    )
    .unwrap();
    assert_eq!(plan.strands, 0, "bundles behind the camera were drawn");
}

#[test]
fn a_frame_over_budget_lowers_detail_or_says_why() {
    let planned = Planned::new("long", 50_000);
    let views = planned.views();
    let camera = OrbitCamera::framing(planned.bounds(), 0.0, 0.0, 1.0);
    let view = view_of(&camera, 2000);
    let budget = 200_000;
    let plan = plan_frame(&views, 32, &view, Some(LodSettings::default()), budget).unwrap();
    assert!(plan.vertices <= budget);
    assert!(plan.lod_pixels.unwrap() > LodSettings::default().pixels);
    let error = plan_frame(&views, 32, &view, None, budget).unwrap_err();
    assert!(error.contains("turn on LOD"), "{error}");
}
