//! The hair mesh model: validation errors, the JSON format, the built-ins,
//! strand roots and the fit to the head.

mod common;

use glam::{Vec2, Vec3};
use hairmesh::generate::{allocate_strands, strand_root};
use hairmesh::hairmesh::evaluate::HairMeshArrays;
use hairmesh::hairmesh::{builtin, file, HairMesh, Layer, MeshError, Tie, NO_CORNER};
use hairmesh::head;

/// A small valid mesh: one quad and one triangle, three layers.
fn tiny() -> (Vec<[u32; 4]>, Vec<Vec2>, Vec<Layer>) {
    let base = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 0.5),
    ];
    let uv = base.iter().map(|p| Vec2::new(p.x / 2.0, p.z)).collect();
    let layers = (0..3)
        .map(|k| Layer {
            positions: base.iter().map(|p| *p + Vec3::Y * k as f32).collect(),
            w: vec![k as f32 / 2.0; 5],
        })
        .collect();
    (vec![[0, 1, 2, 3], [1, 4, 2, NO_CORNER]], uv, layers)
}

fn build(
    edit: impl FnOnce(&mut Vec<[u32; 4]>, &mut Vec<Vec2>, &mut Vec<Layer>),
) -> Result<HairMesh, MeshError> {
    let (mut faces, mut uv, mut layers) = tiny();
    edit(&mut faces, &mut uv, &mut layers);
    HairMesh::new("tiny", faces, uv, layers)
}

#[test]
fn a_valid_mesh_with_quads_and_triangles_is_accepted() {
    let mesh = build(|_, _, _| {}).unwrap();
    assert_eq!(mesh.vertex_count(), 15);
}

#[test]
fn each_invalid_mesh_is_rejected_with_the_culprit_named() {
    let cases: Vec<(Result<HairMesh, MeshError>, &str)> = vec![
        (build(|_, _, l| l.truncate(2)), "2 layer(s)"),
        (
            build(|_, _, l| {
                l[2].positions.pop();
                l[2].w.pop();
            }),
            "layer 2 has 4 vertices, but the root layer has 5",
        ),
        (build(|f, _, _| f[1][1] = 9), "face 1 refers to vertex 9"),
        (build(|f, _, _| f[0][2] = 0), "face 0 uses vertex 0 twice"),
        (
            build(|_, _, l| {
                l[1].positions[4] = Vec3::new(1.0, 1.0, 0.0) * 1.0 + Vec3::new(0.0, 0.0, 0.0)
            }),
            "degenerate",
        ),
        (
            build(|_, _, l| l[1].positions[3].x = f32::NAN),
            "position of vertex 3 in layer 1 is not finite",
        ),
        (
            build(|_, uv, _| {
                uv.pop();
            }),
            "uv has 4 entries, but the root layer has 5 vertices: it takes one uv per root vertex",
        ),
        (
            build(|_, uv, _| uv[2] = Vec2::new(f32::INFINITY, 0.0)),
            "uv of vertex 2 is not finite",
        ),
        (
            build(|_, _, l| l[1].w[0] = 0.0),
            "w must be 0 on the root layer",
        ),
        (
            build(|_, uv, _| {
                for p in uv.iter_mut() {
                    p.y = 0.0;
                }
            }),
            "degenerate in uv",
        ),
        (build(|f, _, _| f.clear()), "no faces"),
        (
            build(|_, _, l| l[1].w[2] = 1e-7),
            "w of vertex 2 steps by 1e-7 from layer 0 to layer 1: each step must be at least 0.001",
        ),
        (
            build(|f, _, _| f[0] = [0, 2, 1, 3]),
            "face 0 crosses itself in uv",
        ),
        (
            build(|_, _, l| l[1].w[3] = 0.002),
            "column 3 between layers 1 and 2 can stray",
        ),
        (
            build(|_, _, l| l[2].positions[4].y = 1e20),
            "position of vertex 4 in layer 2 is [2.0, 1e20, 0.5]: coordinates must lie within ±10000 cm",
        ),
        (
            build(|_, _, l| {
                for layer in l.iter_mut() {
                    for p in layer.positions.iter_mut() {
                        *p *= 1e6;
                    }
                }
            }),
            "within ±10000 cm",
        ),
        (
            build(|_, uv, _| uv[1] = Vec2::new(3e6, 0.0)),
            "uv of vertex 1 is [3000000.0, 0.0]: uv must lie within ±1000",
        ),
    ];
    for (result, expected) in cases {
        let message = result.expect_err(expected).to_string();
        assert!(
            message.contains(expected),
            "{message:?} should mention {expected:?}"
        );
        assert!(!message.contains('\n'), "one line: {message:?}");
    }
}

/// The overshoot bound holds on the curve itself: over random columns
/// (random positions, random w steps), every point of a column that
/// passes the check lies within `MAX_COLUMN_OVERSHOOT` longest segments of
/// its layers' bounding box, and the columns refused include ones that
/// stray farther.
#[test]
fn a_column_that_passes_the_overshoot_check_stays_near_its_layers() {
    use hairmesh::hairmesh::evaluate::{catmull_rom_span, column_span, span_overshoot};
    use hairmesh::hairmesh::MAX_COLUMN_OVERSHOOT;
    let mut state = 0x9e37_79b9u32;
    let mut random = || {
        state = hairmesh::hash::pcg_hash(state);
        state as f32 / u32::MAX as f32
    };
    let (mut worst_kept, mut worst_refused, mut refused) = (0.0f32, 0.0f32, 0);
    for _ in 0..3000 {
        let layers = 3 + (random() * 4.0) as usize;
        // Steps over three decades, so that some columns are refused.
        let steps: Vec<f32> = (1..layers).map(|_| 10f32.powf(-3.0 * random())).collect();
        let total: f32 = steps.iter().sum();
        let mut w = vec![0.0f32];
        for step in &steps {
            w.push(w.last().unwrap() + step / total);
        }
        *w.last_mut().unwrap() = 1.0;
        let points: Vec<Vec3> = (0..layers)
            .map(|_| Vec3::new(random(), random(), random()) * 10.0)
            .collect();
        let point = |i: u32| (points[i as usize], w[i as usize]);
        let longest = points
            .windows(2)
            .map(|p| p[0].distance(p[1]))
            .fold(0.0, f32::max);
        let kept = (1..layers).all(|k| {
            let (_, span) = column_span(layers as u32, (w[k - 1] + w[k]) / 2.0, point);
            span_overshoot(&span) <= MAX_COLUMN_OVERSHOOT * longest
        });
        let (lo, hi) = points.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
        let mut worst = 0.0f32;
        for k in 0..=400 {
            let t = k as f32 / 400.0;
            let (_, span) = column_span(layers as u32, t, point);
            let (p, _) = catmull_rom_span(&span, t);
            worst = worst.max((lo - p).max(p - hi).max(Vec3::ZERO).length() / longest);
        }
        if kept {
            worst_kept = worst_kept.max(worst);
        } else {
            refused += 1;
            worst_refused = worst_refused.max(worst);
        }
    }
    assert!(
        worst_kept <= MAX_COLUMN_OVERSHOOT,
        "a column that passed left its layers' box by {worst_kept} of its longest segment"
    );
    assert!(
        refused > 100 && worst_refused > 2.0 * MAX_COLUMN_OVERSHOOT,
        "{refused} refused, worst {worst_refused}"
    );
}

#[test]
fn a_small_face_in_a_large_mesh_is_not_degenerate() {
    // A 1 mm face 90 m from the others: small against the mesh's size, but
    // a proper quad. Degeneracy is judged against the face's own edges.
    let mesh = build(|_, _, l| {
        for layer in l.iter_mut() {
            layer.positions[4].x = 9000.0;
        }
    });
    assert!(mesh.is_ok(), "{mesh:?}");
    let small = build(|_, _, l| {
        for layer in l.iter_mut() {
            for p in layer.positions.iter_mut() {
                *p *= 1e-3;
            }
        }
    });
    assert!(small.is_ok(), "{small:?}");
}

#[test]
fn json_round_trip_preserves_the_mesh() {
    for name in builtin::NAMES {
        let mesh = builtin::builtin(name).unwrap();
        let text = file::to_json(&mesh);
        let back = file::from_json(&text).unwrap();
        assert_eq!(back, mesh, "{name}");
    }
    let tiny = build(|_, _, _| {}).unwrap();
    assert_eq!(file::from_json(&file::to_json(&tiny)).unwrap(), tiny);
}

#[test]
fn json_w_defaults_to_uniform_steps() {
    let text = r#"{"format":"hairmesh/hair-mesh","version":1,"faces":[[0,1,2]],
        "uv":[[0,0],[1,0],[0,1]],
        "layers":[{"positions":[[0,0,0],[1,0,0],[0,0,1]]},
                  {"positions":[[0,1,0],[1,1,0],[0,1,1]]},
                  {"positions":[[0,2,0],[1,2,0],[0,2,1]]}]}"#;
    let mesh = file::from_json(text).unwrap();
    assert_eq!(mesh.layers[1].w, vec![0.5; 3]);
}

#[test]
fn broken_mesh_files_give_one_line_errors() {
    let good = file::to_json(&build(|_, _, _| {}).unwrap());
    let cases = [
        ("{", "malformed"),
        (
            &good.replace("\"version\": 1", "\"version\": 7") as &str,
            "version 7",
        ),
        (
            &good.replace("hairmesh/hair-mesh", "something-else"),
            "not a hair mesh file",
        ),
        (
            &good.replacen("\"faces\"", "\"extra\": 1, \"faces\"", 1),
            "unknown field `extra`",
        ),
        (&good.replace("\"uv\"", "\"uvs\""), "unknown field `uvs`"),
        (
            &good.replace("\"version\": 1", "\"version\": 0") as &str,
            "version 0 is not supported: this hairmesh reads version 1..=1",
        ),
        (
            &good.replacen("\"version\": 1", "\"version\": 1, \"version\": 1", 1),
            "duplicate field `version`",
        ),
        (
            &good.replacen("[1,4,2]", "[1,4,2,4294967295]", 1),
            "face 1 refers to vertex 4294967295, but layers have only 5 vertices",
        ),
        (
            &good.replacen(
                "\"faces\"",
                "\"ties\": [{\"centre\": [0, 1, 0], \"axis\": [0, 1, 0], \"radius\": -1}], \"faces\"",
                1,
            ),
            "tie 0: radius is -1, it must be in (0, 30] cm",
        ),
        (
            &good.replacen(
                "\"faces\"",
                "\"ties\": [{\"centre\": [0, 1, 0], \"axis\": [0, 0, 0], \"radius\": 1}], \"faces\"",
                1,
            ),
            "tie 0: axis must not be zero",
        ),
    ];
    for (text, expected) in cases {
        let message = file::from_json(text).unwrap_err().to_string();
        assert!(
            message.contains(expected),
            "{message:?} should mention {expected:?}"
        );
        assert!(!message.contains('\n'));
    }
    let missing = file::load(std::path::Path::new("/nonexistent/mesh.json"))
        .unwrap_err()
        .to_string();
    assert!(missing.contains("/nonexistent/mesh.json"));
}

#[test]
fn built_in_meshes_are_small_distinct_and_valid() {
    let mut extents = Vec::new();
    for name in builtin::NAMES {
        let mesh = builtin::builtin(name).unwrap();
        mesh.validate().unwrap();
        // Hundreds of vertices, as the paper's (the ponytail, combed round
        // the head to its tie and out along the tail, has the most layers).
        assert!(
            mesh.vertex_count() < 700,
            "{name} has {} vertices",
            mesh.vertex_count()
        );
        assert!(mesh.layer_count() >= 3);
        let (min, max) = mesh.bounds();
        extents.push((name, max - min, min));
        assert!(builtin::describe(name).is_some());
    }
    // Long hair reaches far below the chin; the bob does not; volume is wide.
    let by_name = |n: &str| extents.iter().find(|e| e.0 == n).unwrap();
    assert!(by_name("long").2.y < -25.0);
    assert!(by_name("bob").2.y > -20.0);
    assert!(by_name("volume").1.x > by_name("bob").1.x + 5.0);
    assert!(
        by_name("ponytail").2.z < -14.0,
        "the tail hangs behind the head"
    );
    let afro = by_name("afro").1;
    assert!(afro.x > 28.0, "the afro is {} cm wide", afro.x);
    assert!(
        (afro.x - afro.y).abs() < 0.3 * afro.x,
        "and round: {afro:?}"
    );
    assert!(
        by_name("bangs").2.y > -20.0,
        "the bob with bangs stops at the jaw"
    );
    // Only the ponytail is tied.
    for name in builtin::NAMES {
        assert_eq!(
            builtin::builtin(name).unwrap().ties.is_empty(),
            name != "ponytail",
            "{name}"
        );
    }
    // Deterministic: built twice, bit for bit the same.
    assert_eq!(builtin::builtin("long"), builtin::builtin("long"));
}

#[test]
fn the_ponytail_passes_through_its_tie_and_the_bangs_stop_above_the_brow() {
    let mut preset = common::small("straight", 4000);
    preset.hair_mesh = "ponytail".into();
    let tie: Tie = hairmesh::formats::preset_hair_mesh(&preset).unwrap().ties[0];
    let (inputs, vertices) = common::strands_of(&preset);
    let points = inputs.params.segments as usize + 1;
    for (index, strand) in vertices.chunks(points).enumerate() {
        // Every strand, as drawn (a polyline), passes through the band:
        // within its outer edge of the tie's centre (hidden in the band
        // where the polyline cuts the corner of the hair's fast convergence).
        let closest = strand
            .windows(2)
            .map(|pair| {
                let (a, b) = (Vec3::from(pair[0].position), Vec3::from(pair[1].position));
                let t = ((tie.centre - a).dot(b - a) / (b - a).length_squared().max(1e-12))
                    .clamp(0.0, 1.0);
                a.lerp(b, t).distance(tie.centre)
            })
            .fold(f32::INFINITY, f32::min);
        assert!(
            closest <= tie.radius + head::TIE_THICKNESS,
            "strand {index} passes {closest:.2} cm from the tie's centre, outside its {} cm band",
            tie.radius + head::TIE_THICKNESS
        );
    }
    // Bangs: every strand in front of the face ends above the brow ridge
    // (about 2 cm up), none hangs in front of the eyes.
    let mut preset = common::small("bangs", 4000);
    preset.strands.count = 4000;
    let (inputs, vertices) = common::strands_of(&preset);
    let points = inputs.params.segments as usize + 1;
    let mut bangs = 0;
    for strand in vertices.chunks(points) {
        let tip = Vec3::from(strand[points - 1].position);
        if tip.z > 8.0 && tip.x.abs() < 4.0 {
            bangs += 1;
            assert!(
                tip.y > 2.2,
                "a strand of the bangs ends at y = {:.2}, over the eyes",
                tip.y
            );
        }
    }
    assert!(
        bangs > 200,
        "only {bangs} strands end in front of the forehead"
    );
}

#[test]
fn no_unstyled_hair_is_inside_the_head() {
    for name in builtin::NAMES {
        let mut preset = common::small("straight", 4000);
        preset.hair_mesh = name.to_string();
        let (_, vertices) = common::strands_of(&preset);
        let (worst, at) = vertices
            .iter()
            .map(|v| Vec3::from(v.position))
            .map(|p| (head::outside_distance(p), p))
            .fold(
                (f32::INFINITY, Vec3::ZERO),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        assert!(
            worst > 0.0,
            "{name}: a strand point is {worst} cm inside the bust, at {at}"
        );
    }
}

#[test]
fn the_head_is_head_sized_and_closed_over_the_scalp() {
    let mesh = head::head_mesh();
    let extent = |keep: &dyn Fn(&Vec3) -> bool| {
        let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for p in mesh.positions.iter().filter(|p| keep(p)) {
            min = min.min(*p);
            max = max.max(*p);
        }
        (min, max)
    };
    // The head above the jaw (the ears included), then the whole bust.
    let (min, max) = extent(&|p| p.y > -6.0);
    let size = max - min;
    assert!((13.0..19.0).contains(&size.x), "head width {}", size.x);
    assert!((18.0..26.0).contains(&size.z), "head depth {}", size.z);
    let (min, max) = extent(&|_| true);
    assert!(
        (34.0..46.0).contains(&(max.x - min.x)),
        "shoulders {} across",
        max.x - min.x
    );
    assert!(min.y < -35.0, "a bust down to the chest: {}", min.y);
    // A face: the nose sticks out beyond the skull's front.
    assert!(
        head::head_radius(Vec3::new(0.0, -0.16, 1.0).normalize())
            > head::head_radius(Vec3::new(0.0, 0.3, 1.0).normalize()) + 0.5
    );
    assert_eq!(mesh.normals.len(), mesh.positions.len());
    assert!(mesh.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
}

#[test]
fn strands_per_face_follow_area_and_sum_to_the_count() {
    let mesh = builtin::builtin("bob").unwrap();
    let first = allocate_strands(&mesh, 10_007);
    assert_eq!(*first.last().unwrap(), 10_007);
    let total_area: f32 = (0..mesh.faces.len()).map(|f| mesh.face_area(f, 0)).sum();
    for f in 0..mesh.faces.len() {
        let count = (first[f + 1] - first[f]) as f32;
        let expected = 10_007.0 * mesh.face_area(f, 0) / total_area;
        assert!(
            (count - expected).abs() <= 1.0,
            "face {f}: {count} vs {expected}"
        );
    }
}

#[test]
fn roots_of_a_prefix_are_well_spread() {
    // The first n roots of a face keep a minimum distance close to that of
    // an ideal packing: no two strands of a prefix bunch together.
    let mesh = builtin::builtin("long").unwrap();
    let first = allocate_strands(&mesh, 40_000);
    let face = 5;
    let start = first[face];
    for n in [16u32, 64, 256] {
        let points: Vec<Vec2> = (0..n)
            .map(|j| strand_root(&first, 1, start + j).local)
            .collect();
        assert!(points
            .iter()
            .all(|p| p.x >= 0.0 && p.x < 1.0 && p.y >= 0.0 && p.y < 1.0));
        let mut min_distance = f32::INFINITY;
        for i in 0..points.len() {
            for j in 0..i {
                min_distance = min_distance.min(points[i].distance(points[j]));
            }
        }
        // On a torus-wrapped R2 sequence the minimum distance is about
        // 0.5 / sqrt(n); white noise would give ~0.1 / n. Half the R2 value
        // leaves room for the wrap at the square's edges.
        assert!(
            min_distance > 0.25 / (n as f32).sqrt(),
            "prefix {n}: {min_distance}"
        );
    }
    // The roots lie inside their face: the blend weights are convex.
    let arrays = HairMeshArrays::new(&mesh);
    for strand in 0..1000 {
        let root = strand_root(&first, 1, strand);
        let weights = hairmesh::hairmesh::evaluate::face_corner_weights(
            &arrays.faces[root.face as usize],
            root.local,
        );
        assert!(weights.iter().all(|w| (0.0..=1.0).contains(w)));
        assert!((weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
    }
}

#[test]
fn the_tip_texture_is_complete_and_points_at_the_cell_centres() {
    use hairmesh::style::clump::{build_tip_texture, clump_offset_uv};
    let mesh = builtin::builtin("long").unwrap();
    let arrays = HairMeshArrays::new(&mesh);
    let params = hairmesh::style::Clump {
        grid: 20,
        noise_amount: 0.02,
        noise_frequency: 6.0,
        ..Default::default()
    };
    let texels = build_tip_texture(&arrays, &params);
    assert_eq!(texels.len(), 400);
    let mut centred = 0;
    for (i, texel) in texels.iter().enumerate() {
        assert!((texel.face as usize) < mesh.faces.len());
        let centre = (Vec2::new((i % 20) as f32, (i / 20) as f32) + 0.5) / 20.0;
        // A rasterized texel's reference root has its offset uv at the cell
        // centre (up to the tessellation's linearization).
        if clump_offset_uv(&params, Vec2::from(texel.uv)).distance(centre) < 0.2 / 20.0 {
            centred += 1;
        }
    }
    // The uv square is wider than the scalp's uv (0.77 x 1), so some cells
    // are filled from neighbours; the rest must hit their centre.
    assert!(centred >= 250, "only {centred} of 400 texels centred");
}
