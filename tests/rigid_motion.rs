//! The styling frame is derived from the hair mesh: moving the mesh rigidly
//! moves every styled strand with it.

mod common;

use glam::{Affine3A, Quat, Vec3};
use hairmesh::generate::{generate, GeneratorInputs};

#[test]
fn rotating_and_translating_the_hair_mesh_moves_every_styled_strand_rigidly() {
    let motion = Affine3A::from_rotation_translation(
        Quat::from_euler(glam::EulerRot::YXZ, 0.9, -0.4, 0.25),
        Vec3::new(12.0, -3.0, 7.5),
    );
    for name in ["wavy", "curly", "coily", "clumped", "frizzy", "ponytail"] {
        let preset = common::small(name, 600);
        let mesh = hairmesh::formats::preset_hair_mesh(&preset).unwrap();
        let moved_mesh = mesh.transformed(motion);
        let original = generate(&GeneratorInputs::new(&mesh, &preset));
        let moved = generate(&GeneratorInputs::new(&moved_mesh, &preset));
        let scale = mesh.bounding_box_diagonal();
        let mut worst = 0.0f32;
        for (a, b) in original.iter().zip(&moved) {
            let expected = motion.transform_point3(Vec3::from(a.position));
            worst = worst.max(expected.distance(Vec3::from(b.position)));
            let tangent = motion.transform_vector3(Vec3::from(a.tangent));
            assert!(
                tangent.dot(Vec3::from(b.tangent)) > 0.999,
                "{name}: tangent did not follow"
            );
        }
        // Positions ~40 cm from the origin in f32 round to ~4e-6. Clumping
        // amplifies that where a strand passes close to its reference strand:
        // eq. 6 places it h a away along the direction p_c - p, whose
        // rounding error grows as 1 / |p_c - p| (seen: 5e-4 cm on the bob).
        // 5e-5 of the diagonal (2 thousandths of a millimetre here) is still
        // far below any styling amplitude, so a frame that did not follow the
        // mesh would fail by orders of magnitude.
        assert!(
            worst < 5e-5 * scale,
            "{name}: off by {worst} (diagonal {scale})"
        );
    }
}
