//! Waves and curls as a fit sees them: each strand's deviation from its own
//! smoothed path (a moving average [`SMOOTHING_CM`] wide along its length),
//! and three figures over the strands:
//!
//! * the amplitude: the root mean square of a strand's deviation, median
//!   over strands (a helix of radius r gives r; a planar wave of amplitude
//!   A gives A/√2);
//! * the wavelength: the lag of the first peak of the deviation's
//!   autocorrelation after it turns negative, median over the strands that
//!   have one;
//! * whether neighbours wave together: the correlation of the deviations of
//!   each strand and the strand rooted nearest it, median over strands (1
//!   for locks that wave as one, 0 for strands that wave each on its own).
//!
//! The flow a hair mesh carries is smooth over a few centimetres; what the
//! moving average removes is the styling's to carry (curl with its phase
//! noise), so these are the figures a fit of waves must match.

use glam::Vec3;

/// The moving average's width along a strand, cm.
pub const SMOOTHING_CM: f32 = 4.0;
/// The step the deviation is sampled at, cm.
const STEP_CM: f32 = 0.2;
/// At most this many strands are measured (evenly picked).
const MEASURED: usize = 1500;

/// The three figures (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Waves {
    pub amplitude_cm: f64,
    pub wavelength_cm: f64,
    pub neighbour_correlation: f64,
}

/// A strand's deviation from its moving average, at [`STEP_CM`] along its
/// length, where the whole window fits on the strand.
fn deviation(points: &[Vec3]) -> Vec<Vec3> {
    // Resample evenly along the length.
    let mut even = vec![points[0]];
    let (mut carried, mut next) = (0.0f32, STEP_CM);
    for pair in points.windows(2) {
        let length = pair[0].distance(pair[1]);
        while carried + length >= next && length > 0.0 {
            even.push(pair[0].lerp(pair[1], (next - carried) / length));
            next += STEP_CM;
        }
        carried += length;
    }
    let half = (SMOOTHING_CM / STEP_CM / 2.0).round() as usize;
    if even.len() <= 2 * half + 2 {
        return Vec::new();
    }
    let mut prefix = vec![Vec3::ZERO];
    for p in &even {
        prefix.push(*prefix.last().expect("not empty") + *p);
    }
    (half..even.len() - half)
        .map(|k| {
            let mean = (prefix[k + half + 1] - prefix[k - half]) / (2 * half + 1) as f32;
            even[k] - mean
        })
        .collect()
}

fn rms(d: &[Vec3]) -> f32 {
    (d.iter().map(|v| v.length_squared()).sum::<f32>() / d.len().max(1) as f32).sqrt()
}

/// The lag (cm) of the autocorrelation's first peak after it turns negative.
fn wavelength(d: &[Vec3]) -> Option<f32> {
    let energy: f32 = d.iter().map(|v| v.length_squared()).sum();
    if energy <= 0.0 {
        return None;
    }
    let r = |lag: usize| {
        d.iter().zip(&d[lag..]).map(|(a, b)| a.dot(*b)).sum::<f32>() / energy * d.len() as f32
            / (d.len() - lag) as f32
    };
    let most = d.len() / 2;
    let mut lag = 1;
    while lag < most && r(lag) >= 0.0 {
        lag += 1;
    }
    let (mut best, mut best_lag) = (f32::NEG_INFINITY, None);
    for l in lag..most {
        let value = r(l);
        if value > best {
            (best, best_lag) = (value, Some(l));
        } else if best > 0.0 && value < best - 0.2 {
            break;
        }
    }
    best_lag.filter(|_| best > 0.0).map(|l| l as f32 * STEP_CM)
}

/// The correlation of two deviations over their common length.
fn correlation(a: &[Vec3], b: &[Vec3]) -> f32 {
    let n = a.len().min(b.len());
    let (ab, aa, bb) = (0..n).fold((0.0f32, 0.0f32, 0.0f32), |(ab, aa, bb), k| {
        (
            ab + a[k].dot(b[k]),
            aa + a[k].length_squared(),
            bb + b[k].length_squared(),
        )
    });
    if aa <= 0.0 || bb <= 0.0 {
        0.0
    } else {
        ab / (aa * bb).sqrt()
    }
}

fn median(mut values: Vec<f32>) -> f64 {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f32::total_cmp);
    f64::from(values[values.len() / 2])
}

/// The figures of `strands` (each a polyline, root first).
pub fn measure(strands: &[&[Vec3]]) -> Waves {
    let step = (strands.len() / MEASURED).max(1);
    let picked: Vec<&[Vec3]> = strands.iter().step_by(step).copied().collect();
    let deviations: Vec<Vec<Vec3>> = picked.iter().map(|s| deviation(s)).collect();
    let amplitude = median(
        deviations
            .iter()
            .filter(|d| !d.is_empty())
            .map(|d| rms(d))
            .collect(),
    );
    let wavelength = median(deviations.iter().filter_map(|d| wavelength(d)).collect());
    let roots: Vec<Vec3> = picked.iter().map(|s| s[0]).collect();
    let correlations = (0..picked.len())
        .filter(|&i| !deviations[i].is_empty())
        .filter_map(|i| {
            let nearest = (0..picked.len())
                .filter(|&j| j != i && !deviations[j].is_empty())
                .min_by(|&a, &b| {
                    roots[i]
                        .distance_squared(roots[a])
                        .total_cmp(&roots[i].distance_squared(roots[b]))
                })?;
            Some(correlation(&deviations[i], &deviations[nearest]))
        })
        .collect();
    Waves {
        amplitude_cm: amplitude,
        wavelength_cm: wavelength,
        neighbour_correlation: median(correlations),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_helix_and_a_planar_wave_measure_as_they_are() {
        let helix: Vec<Vec3> = (0..400)
            .map(|k| {
                let s = k as f32 * 0.1;
                let a = s / 3.0 * std::f32::consts::TAU;
                Vec3::new(0.5 * a.cos(), -s, 0.5 * a.sin())
            })
            .collect();
        let waves = measure(&[&helix]);
        assert!((waves.amplitude_cm - 0.5).abs() < 0.05, "{waves:?}");
        // Along the strand, a turn is sqrt(3² + (2π 0.5)²) long.
        let turn = (9.0 + (std::f64::consts::PI).powi(2)).sqrt();
        assert!((waves.wavelength_cm - turn).abs() < 0.3, "{waves:?}");
        let planar: Vec<Vec3> = (0..400)
            .map(|k| {
                let s = k as f32 * 0.1;
                Vec3::new(0.8 * (s / 2.5 * std::f32::consts::TAU).sin(), -s, 0.0)
            })
            .collect();
        let waves = measure(&[&planar]);
        // Of an 0.8 cm wave, the 4 cm average leaves a deviation of the
        // wave's order (part of a 2.5 cm wave survives a 4 cm box).
        assert!((0.3..0.8).contains(&waves.amplitude_cm), "{waves:?}");
        // Along the strand a period is longer than its 2.5 cm of axis.
        let period: f64 = (0..1000)
            .map(|k| {
                let slope = 0.8 * std::f64::consts::TAU / 2.5
                    * (std::f64::consts::TAU * k as f64 / 1000.0).cos();
                (1.0 + slope * slope).sqrt() * 2.5 / 1000.0
            })
            .sum();
        assert!(
            (waves.wavelength_cm - period).abs() < 0.5,
            "{waves:?} against {period}"
        );
        let straight: Vec<Vec3> = (0..100).map(|k| Vec3::new(0.0, -(k as f32), 0.0)).collect();
        assert!(measure(&[&straight]).amplitude_cm < 1e-4);
    }
}
