//! Scenes on the CPU: crowds, their variety, and the animation of hair meshes.

use hairmesh::head::outside_distance;
use hairmesh::preset::builtin_preset;
use hairmesh::scene::{animate, Motion, Scene};

#[test]
fn a_crowd_has_its_own_looks_and_meshes() {
    let base = builtin_preset("wavy").unwrap();
    let crowd = Scene::crowd(100, &base).unwrap();
    assert_eq!(crowd.characters.len(), 100);
    assert_eq!(
        crowd.characters[0].preset, base,
        "character 0 wears the base look"
    );
    let colours: std::collections::BTreeSet<String> = crowd
        .characters
        .iter()
        .map(|c| {
            format!(
                "{:?}",
                (c.preset.shading.melanin, c.preset.shading.melanin_redness)
            )
        })
        .collect();
    let meshes: std::collections::BTreeSet<&str> = crowd
        .characters
        .iter()
        .map(|c| c.mesh.name.as_str())
        .collect();
    let seeds: std::collections::BTreeSet<u32> = crowd
        .characters
        .iter()
        .map(|c| c.preset.strands.seed)
        .collect();
    assert!(colours.len() > 20, "only {} hair colours", colours.len());
    assert!(meshes.len() >= 3, "hair meshes {meshes:?}");
    assert_eq!(seeds.len(), 100, "characters share strand seeds");
    // All share the strand layout, and every mesh is valid and outside the head.
    for c in &crowd.characters {
        assert_eq!(c.preset.strands.count, base.strands.count);
        assert_eq!(c.preset.strands.segments, base.strands.segments);
        c.mesh.validate().unwrap();
        for layer in &c.mesh.layers[1..] {
            for p in &layer.positions {
                assert!(
                    outside_distance(*p) > 0.0,
                    "{} has a vertex inside the head",
                    c.mesh.name
                );
            }
        }
    }
    // Characters stand apart.
    for (i, a) in crowd.characters.iter().enumerate() {
        for b in &crowd.characters[i + 1..] {
            assert!(a.placement.position.distance(b.placement.position) > 20.0);
        }
    }
    assert!(Scene::crowd(0, &base).is_err());
    assert!(Scene::crowd(100_000, &base)
        .unwrap_err()
        .to_string()
        .contains("1..="));
}

#[test]
fn still_motion_leaves_the_mesh_at_rest_and_roots_on_the_scalp() {
    let base = builtin_preset("wavy").unwrap();
    let scene = Scene::single(&base).unwrap();
    let rest = &scene.characters[0].mesh;
    assert_eq!(&scene.posed_mesh(0, 3.7, Motion::STILL), rest);
    let swayed = animate(rest, 1.1, Motion::DEFAULT, 0.0);
    assert_eq!(
        swayed.layers[0].positions, rest.layers[0].positions,
        "sway moved the roots"
    );
    let moved: f32 = swayed
        .layers
        .last()
        .unwrap()
        .positions
        .iter()
        .zip(&rest.layers.last().unwrap().positions)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f32::max);
    assert!(moved > 0.5 && moved < 3.0, "tips moved {moved} cm");
    for layer in &swayed.layers[1..] {
        for p in &layer.positions {
            assert!(outside_distance(*p) > 0.0, "sway pushed hair into the head");
        }
    }
    swayed.validate().unwrap();
}

#[test]
fn the_head_turn_moves_roots_rigidly_with_the_head() {
    let base = builtin_preset("straight").unwrap();
    let scene = Scene::single(&base).unwrap();
    let rest = &scene.characters[0].mesh;
    let motion = Motion {
        head_turn_degrees: 20.0,
        sway_cm: 0.0,
    };
    for time in [0.5f32, 1.75, 4.0] {
        let head = scene.head_transform(0, time, motion);
        let posed = scene.posed_mesh(0, time, motion);
        for (p, q) in posed.layers[0]
            .positions
            .iter()
            .zip(&rest.layers[0].positions)
        {
            assert!(p.distance(head.transform_point3(*q)) < 1e-4);
        }
    }
    // It does turn.
    let a = scene.posed_mesh(0, 0.5, motion);
    let b = scene.posed_mesh(0, 2.0, motion);
    assert!(a.layers[0].positions[0].distance(b.layers[0].positions[0]) > 0.5);
}
