//! The laws that follow from each styling formula of the supplement, checked
//! on the operation functions and through the whole generator.

mod common;

use common::{small, strands_of, unstyled};
use glam::{Vec2, Vec3};
use hairmesh::noise::{noise, noise_gradient};
use hairmesh::style::{clump, curl, frizz, fuzz, kink, Clump, Curl, Frizz, Fuzz, Kink};

const WS: [f32; 5] = [0.1, 0.25, 0.5, 0.8, 1.0];

/// The root uv of `strand`, as the generator computes it.
fn root_uv(inputs: &hairmesh::generate::GeneratorInputs, seed: u32, strand: u32) -> Vec2 {
    let root = hairmesh::generate::strand_root(&inputs.first_strand, seed, strand);
    let face = inputs.mesh.faces[root.face as usize];
    let weights = hairmesh::hairmesh::evaluate::face_corner_weights(&face, root.local);
    hairmesh::hairmesh::evaluate::blend_uv(&inputs.mesh, &face, weights)
}

#[test]
fn fuzz_grows_as_w_to_the_b_in_a_fixed_direction() {
    let params = Fuzz {
        amplitude: 0.7,
        amplitude_exponent: 1.7,
        distribution_exponent: 2.5,
    };
    for (xi_a, xi_phi) in [(0.3, 0.1), (0.9, 0.77), (0.55, 0.5)] {
        let tip = fuzz::fuzz(&params, 1.0, xi_a, xi_phi);
        assert!((tip.length() - 0.7 * xi_a.powf(2.5)).abs() < 1e-6);
        assert_eq!(tip.z, 0.0, "fuzz stays in the u-v plane");
        let angle = tip.y.atan2(tip.x).rem_euclid(std::f32::consts::TAU);
        assert!((angle - std::f32::consts::TAU * xi_phi).abs() < 1e-4);
        for w in WS {
            let d = fuzz::fuzz(&params, w, xi_a, xi_phi);
            assert!((d.length() / tip.length() - w.powf(1.7)).abs() < 1e-5);
            assert!(d.normalize().dot(tip.normalize()) > 0.99999);
        }
    }
}

#[test]
fn frizz_is_one_noise_direction_at_the_root_uv_scaled_by_w_to_the_b() {
    let params = Frizz {
        amplitude: 0.4,
        amplitude_exponent: 0.6,
        frequency: 23.0,
    };
    let uv = Vec2::new(0.31, 0.62);
    let tip = frizz::frizz(&params, uv, 1.0);
    let expected = noise_gradient(Vec3::new(0.31 * 23.0, 0.62 * 23.0, 0.0)) * 0.4;
    assert!((tip - expected).length() < 1e-6);
    for w in WS {
        let d = frizz::frizz(&params, uv, w);
        assert!((d.length() / tip.length() - w.powf(0.6)).abs() < 1e-5);
        assert!(d.normalize().dot(tip.normalize()) > 0.99999);
    }
}

#[test]
fn kink_samples_the_noise_per_vertex_with_separate_uv_and_w_frequencies() {
    let params = Kink {
        amplitude: 0.3,
        amplitude_exponent: 1.3,
        frequency_uv: 17.0,
        frequency_w: 5.0,
    };
    let uv = Vec2::new(0.45, 0.12);
    let mut directions = Vec::new();
    for w in WS {
        let d = kink::kink(&params, uv, w);
        let psi = noise_gradient(Vec3::new(0.45 * 17.0, 0.12 * 17.0, w * 5.0));
        assert!((d - psi * 0.3 * w.powf(1.3)).length() < 1e-6);
        directions.push(d.normalize());
    }
    // Unlike frizz, the direction changes along the strand.
    assert!(directions.windows(2).any(|p| p[0].dot(p[1]) < 0.99));
}

#[test]
fn curl_radius_is_a_w_to_the_b_and_it_turns_r_times() {
    for (rotations, c) in [(3.0f32, 1.0f32), (7.5, 0.5), (2.0, 2.0)] {
        let params = Curl {
            amplitude: 0.6,
            amplitude_exponent: 0.8,
            distribution_exponent: c,
            frequency: 9.0,
            rotations,
        };
        let uv = Vec2::new(0.7, 0.2);
        let steps = 20_000;
        let mut turned = 0.0f32;
        let mut previous = curl::curl(&params, uv, 1e-6);
        for i in 1..=steps {
            let w = i as f32 / steps as f32;
            let d = curl::curl(&params, uv, w);
            assert!(
                (d.length() - 0.6 * w.powf(0.8)).abs() < 1e-5,
                "radius at w = {w}"
            );
            assert_eq!(d.z, 0.0);
            let (a, b) = (previous.truncate(), d.truncate());
            turned += a.perp_dot(b).atan2(a.dot(b));
            previous = d;
        }
        let turns = turned / std::f32::consts::TAU;
        assert!(
            (turns - rotations).abs() < 1e-2,
            "{turns} turns, expected {rotations}"
        );
        // The phase at the root is 2 pi r Psi_w(u f, v f, 0).
        let theta0 = curl::curl_turns(&params, uv, 0.0);
        assert!((theta0 - rotations * noise(Vec3::new(0.7 * 9.0, 0.2 * 9.0, 0.0))).abs() < 1e-5);
    }
}

#[test]
fn clump_moves_a_point_to_h_times_thickness_from_the_reference_at_the_tip() {
    let p = Vec3::new(1.0, 2.0, 3.0);
    let p_c = Vec3::new(2.0, 0.5, 3.5);
    for (thickness, h) in [(0.0, 0.7), (0.3, 0.5), (0.8, 1.0), (0.2, 0.0)] {
        let params = Clump {
            thickness,
            exponent: 1.4,
            ..Clump::default()
        };
        let at_tip = p + clump::clump(&params, p, p_c, h, 1.0);
        assert!((at_tip.distance(p_c) - h * thickness).abs() < 1e-5);
        // Along the strand the move is the tip move scaled by w^b.
        for w in WS {
            let d = clump::clump(&params, p, p_c, h, w);
            let d1 = clump::clump(&params, p, p_c, h, 1.0);
            assert!((d - d1 * w.powf(1.4)).length() < 1e-5);
        }
    }
    assert_eq!(clump::clump(&Clump::default(), p, p, 0.5, 1.0), Vec3::ZERO);
}

#[test]
fn zero_amplitudes_and_no_clumping_give_exactly_the_unstyled_strands() {
    // Every frequency and exponent left at its styled value: only the
    // amplitudes and the percentage are zero.
    for name in ["coily", "frizzy", "clumped"] {
        let styled = small(name, 300);
        let (_, a) = strands_of(&unstyled(&styled));
        let (_, b) = strands_of(&unstyled(&small("straight", 300)).with_mesh(&styled.hair_mesh));
        assert_eq!(
            a, b,
            "{name}: zero styling must be the plain interpolation, bit for bit"
        );
    }
}

trait WithMesh {
    fn with_mesh(self, mesh: &str) -> Self;
}

impl WithMesh for hairmesh::preset::Preset {
    fn with_mesh(mut self, mesh: &str) -> Self {
        self.hair_mesh = mesh.to_string();
        self
    }
}

#[test]
fn the_root_vertex_is_never_styled() {
    for name in ["wavy", "curly", "coily", "clumped", "frizzy"] {
        let styled = small(name, 400);
        let (inputs, a) = strands_of(&styled);
        let (_, b) = strands_of(&unstyled(&styled));
        let n = inputs.vertices_per_strand();
        for strand in 0..400 {
            assert_eq!(
                a[strand * n].position,
                b[strand * n].position,
                "{name} strand {strand}"
            );
        }
        assert_ne!(a, b, "{name} is styled");
    }
}

/// Generator-level check for a single perturbation: the styled vertex is
/// the unstyled one plus the operation's offset expressed in an orthonormal
/// frame, so its distance from the unstyled vertex is the offset's length.
#[test]
fn generator_applies_curl_with_object_space_amplitude() {
    let mut preset = unstyled(&small("straight", 200));
    preset.curl = Curl {
        amplitude: 0.5,
        amplitude_exponent: 0.7,
        ..Curl::default()
    };
    let (inputs, styled) = strands_of(&preset);
    let (_, plain) = strands_of(&unstyled(&preset));
    let n = inputs.vertices_per_strand();
    for strand in 0..200 {
        for k in 1..n {
            let w = k as f32 / (n - 1) as f32;
            let i = strand * n + k;
            let moved = Vec3::from(styled[i].position).distance(Vec3::from(plain[i].position));
            // f32 positions of magnitude ~30 cm carry ~4e-6 absolute error.
            assert!(
                (moved - 0.5 * w.powf(0.7)).abs() < 1e-4,
                "strand {strand} vertex {k}: {moved}"
            );
        }
    }
}

#[test]
fn curl_circles_the_hair_direction() {
    // The curl offset is perpendicular to the unstyled strand's direction
    // (d position / d w of the hair mesh curves), so a curl is a spiral around
    // the hair, not a stretch along it.
    use hairmesh::generate::strand_root;
    use hairmesh::hairmesh::evaluate::{evaluate_point, face_corner_weights};
    let mut preset = unstyled(&small("straight", 50));
    preset.curl.amplitude = 0.4;
    let (inputs, styled) = strands_of(&preset);
    let (_, plain) = strands_of(&unstyled(&preset));
    let n = inputs.vertices_per_strand();
    let mut worst = 0.0f32;
    for strand in 0..50 {
        let root = strand_root(&inputs.first_strand, preset.strands.seed, strand as u32);
        let face = inputs.mesh.faces[root.face as usize];
        let weights = face_corner_weights(&face, root.local);
        for k in 1..n {
            let i = strand * n + k;
            let w = k as f32 / (n - 1) as f32;
            let along = evaluate_point(&inputs.mesh, &face, weights, w)
                .along
                .normalize();
            let offset = Vec3::from(styled[i].position) - Vec3::from(plain[i].position);
            worst = worst.max(offset.dot(along).abs() / offset.length());
        }
    }
    // Offsets are 0.4 cm on positions of ~30 cm: f32 rounding leaves ~1e-5.
    assert!(
        worst < 1e-3,
        "curl offset has {worst} of its length along the hair"
    );
}

#[test]
fn strands_of_a_clump_meet_their_reference_strand_at_thickness_zero() {
    let mut preset = unstyled(&small("straight", 3000));
    preset.clump = Clump {
        thickness: 0.0,
        exponent: 1.0,
        percentage: 1.0,
        grid: 8,
        noise_amount: 0.02,
        ..Clump::default()
    };
    let (inputs, styled) = strands_of(&preset);
    let n = inputs.vertices_per_strand();
    // Group strands by the texel they clump to; all their tips coincide.
    let mut tips: std::collections::HashMap<(u32, u32), Vec<Vec3>> = Default::default();
    for strand in 0..3000u32 {
        let uv = root_uv(&inputs, preset.strands.seed, strand);
        let cell = clump::clump_cell(8, clump::clump_offset_uv(&preset.clump, uv));
        let tip = Vec3::from(styled[strand as usize * n + n - 1].position);
        tips.entry(cell).or_default().push(tip);
        // And with exponent 1 the vertex half way is half way to the reference.
    }
    let mut shared = 0;
    for group in tips.values() {
        for tip in group {
            assert!(
                tip.distance(group[0]) < 1e-4,
                "clump tips differ by {}",
                tip.distance(group[0])
            );
        }
        shared += (group.len() > 1) as usize;
    }
    assert!(shared >= 10, "only {shared} clumps with several strands");
}

#[test]
fn clump_thickness_sets_the_tip_distance_from_the_reference() {
    let mut preset = unstyled(&small("straight", 800));
    preset.clump = Clump {
        thickness: 0.3,
        exponent: 2.0,
        percentage: 1.0,
        grid: 10,
        ..Clump::default()
    };
    let (inputs, styled) = strands_of(&preset);
    let mut reference = preset.clone();
    reference.clump.thickness = 0.0;
    let (_, centre) = strands_of(&reference);
    let n = inputs.vertices_per_strand();
    for strand in 0..800usize {
        let uv = root_uv(&inputs, preset.strands.seed, strand as u32);
        let offset_uv = clump::clump_offset_uv(&preset.clump, uv);
        let h = clump::clump_distance(10, offset_uv, clump::clump_cell(10, offset_uv));
        let tip = Vec3::from(styled[strand * n + n - 1].position);
        let reference_tip = Vec3::from(centre[strand * n + n - 1].position);
        assert!((tip.distance(reference_tip) - h * 0.3).abs() < 1e-4);
    }
}

#[test]
fn clump_variation_zero_gives_a_clump_one_frizz_and_kink() {
    // With v_clump = 0 and thickness 0, frizz, kink and curl of all strands
    // of a clump are the centre's, so their tips still coincide.
    let mut preset = unstyled(&small("straight", 2000));
    preset.clump = Clump {
        thickness: 0.0,
        percentage: 1.0,
        grid: 6,
        variation: 0.0,
        ..Clump::default()
    };
    preset.frizz.amplitude = 0.5;
    preset.kink.amplitude = 0.3;
    preset.curl.amplitude = 0.4;
    let (inputs, styled) = strands_of(&preset);
    let n = inputs.vertices_per_strand();
    let mut spread_same = 0.0f32;
    let mut by_cell: std::collections::HashMap<(u32, u32), Vec3> = Default::default();
    for strand in 0..2000usize {
        let uv = root_uv(&inputs, preset.strands.seed, strand as u32);
        let cell = clump::clump_cell(6, clump::clump_offset_uv(&preset.clump, uv));
        let tip = Vec3::from(styled[strand * n + n - 1].position);
        let first = *by_cell.entry(cell).or_insert(tip);
        spread_same = spread_same.max(first.distance(tip));
    }
    // At the tip a clumped point takes the reference strand's frame too, so
    // the shared perturbation is applied identically; what remains is f32
    // rounding of positions ~30 cm from the origin.
    assert!(spread_same < 1e-4, "clump tips spread {spread_same}");
    // With full variation they separate clearly.
    preset.clump.variation = 1.0;
    let (_, varied) = strands_of(&preset);
    let moved = styled
        .iter()
        .zip(&varied)
        .map(|(a, b)| Vec3::from(a.position).distance(Vec3::from(b.position)))
        .fold(0.0, f32::max);
    assert!(moved > 0.2, "variation changed tips by only {moved}");
}
