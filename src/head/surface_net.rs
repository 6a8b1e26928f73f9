//! A closed surface's triangle mesh from its implicit function: naive
//! surface nets (Gibson, "Constrained Elastic Surface Nets", 1998, in the
//! form of Lysenko's "Smooth Voxel Terrain", 2012), each vertex then
//! projected onto the surface itself.
//!
//! The function is sampled on a grid of cubes. Every cube whose corners
//! differ in sign (the surface passes through it) gets one vertex, at the
//! mean of where the surface crosses its edges; every grid edge that the
//! surface crosses gets a quad joining the four cubes around it, facing
//! from the inside (negative) out. The result is watertight and manifold
//! wherever the grid resolves the surface, needs no case tables, and its
//! vertices, Newton-projected onto the zero set, lie on the surface to
//! rounding: the mesh is then as exact as its function where it matters
//! for drawing and for testing against the inside test it came from.

use glam::Vec3;

/// Vertices on the surface and triangles (three indices each, front faces
/// counter-clockwise seen from outside).
pub struct SurfaceNet {
    pub positions: Vec<Vec3>,
    pub indices: Vec<u32>,
}

/// Newton steps that bring a vertex onto the surface.
const PROJECTION_STEPS: usize = 4;

/// A rectilinear grid: the sample planes along each axis, increasing, at
/// any spacing. A uniform grid is the common case; a graded one spends
/// its cells where the surface has detail (the bust's face) and saves them
/// where it is smooth (its shoulders), and stays one grid, so the net is
/// as watertight across the change of spacing as anywhere else.
pub struct Grid {
    pub axes: [Vec<f32>; 3],
}

impl Grid {
    /// Planes every `cell` from `min` until `max` is covered.
    #[cfg(test)]
    pub fn uniform(min: Vec3, max: Vec3, cell: f32) -> Grid {
        let axis = |lo: f32, hi: f32| {
            let cells = ((hi - lo) / cell).ceil() as usize;
            (0..=cells).map(|i| lo + i as f32 * cell).collect()
        };
        Grid {
            axes: [axis(min.x, max.x), axis(min.y, max.y), axis(min.z, max.z)],
        }
    }

    /// The widest spacing on any axis.
    pub fn widest_cell(&self) -> f32 {
        (self.axes.iter())
            .flat_map(|axis| axis.windows(2).map(|w| w[1] - w[0]))
            .fold(0.0, f32::max)
    }
}

/// The surface `f = 0` inside the box `min`..`max` (which must hold all of
/// it), sampled every `cell`. `f` is negative inside.
#[cfg(test)]
pub fn surface_net(f: &dyn Fn(Vec3) -> f32, min: Vec3, max: Vec3, cell: f32) -> SurfaceNet {
    surface_net_on(f, &Grid::uniform(min, max, cell))
}

/// The surface `f = 0` sampled at the points of `grid` (which must hold
/// all of it). `f` is negative inside.
pub fn surface_net_on(f: &dyn Fn(Vec3) -> f32, grid: &Grid) -> SurfaceNet {
    let [xs, ys, zs] = &grid.axes;
    let n = [xs.len(), ys.len(), zs.len()];
    let sample = |i: usize, j: usize, k: usize| (k * n[1] + j) * n[0] + i;
    let at = |i: usize, j: usize, k: usize| Vec3::new(xs[i], ys[j], zs[k]);
    let mut values = vec![0.0f32; n[0] * n[1] * n[2]];
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                values[sample(i, j, k)] = f(at(i, j, k));
            }
        }
    }
    // One vertex per cube the surface passes through.
    let cubes = [n[0] - 1, n[1] - 1, n[2] - 1];
    let cube = |i: usize, j: usize, k: usize| (k * cubes[1] + j) * cubes[0] + i;
    let mut vertex_of = vec![u32::MAX; cubes[0] * cubes[1] * cubes[2]];
    let mut positions = Vec::new();
    for k in 0..cubes[2] {
        for j in 0..cubes[1] {
            for i in 0..cubes[0] {
                let corner = |c: usize| [i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)];
                let value = |c: usize| {
                    let [a, b, d] = corner(c);
                    values[sample(a, b, d)]
                };
                let (mut sum, mut crossings) = (Vec3::ZERO, 0);
                for (c0, c1) in CUBE_EDGES {
                    let (v0, v1) = (value(c0), value(c1));
                    if (v0 < 0.0) != (v1 < 0.0) {
                        let t = v0 / (v0 - v1);
                        let [a0, b0, d0] = corner(c0);
                        let [a1, b1, d1] = corner(c1);
                        sum += at(a0, b0, d0).lerp(at(a1, b1, d1), t);
                        crossings += 1;
                    }
                }
                if crossings > 0 {
                    vertex_of[cube(i, j, k)] = positions.len() as u32;
                    positions.push(sum / crossings as f32);
                }
            }
        }
    }
    // A quad for every grid edge the surface crosses, joining the four
    // cubes around it: with (b, c) the next two axes after a (so that
    // b x c = a), the cubes at (0, 0), (-1, 0), (-1, -1), (0, -1) in (b, c)
    // go counter-clockwise seen from +a.
    let mut indices = Vec::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let here = [i, j, k];
                for a in 0..3 {
                    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                    if here[a] + 1 >= n[a] || here[b] == 0 || here[c] == 0 {
                        continue;
                    }
                    if here[b] >= cubes[b] || here[c] >= cubes[c] {
                        continue;
                    }
                    let mut next = here;
                    next[a] += 1;
                    let inside = values[sample(i, j, k)] < 0.0;
                    if inside == (values[sample(next[0], next[1], next[2])] < 0.0) {
                        continue;
                    }
                    let around = [(0, 0), (1, 0), (1, 1), (0, 1)].map(|(db, dc)| {
                        let mut q = here;
                        q[b] -= db;
                        q[c] -= dc;
                        vertex_of[cube(q[0], q[1], q[2])]
                    });
                    // Inside below: the surface faces +a.
                    let quad = if inside {
                        around
                    } else {
                        [around[0], around[3], around[2], around[1]]
                    };
                    add_quad(&mut indices, &positions, quad);
                }
            }
        }
    }
    let cell = grid.widest_cell();
    for p in &mut positions {
        *p = projected(f, *p, cell);
    }
    SurfaceNet { positions, indices }
}

/// The twelve edges of a cube, as pairs of corners (bit 0: +x, 1: +y, 2: +z).
const CUBE_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// Two triangles of a quad (counter-clockwise), split along its shorter
/// diagonal: the flatter pair.
fn add_quad(indices: &mut Vec<u32>, positions: &[Vec3], [a, b, c, d]: [u32; 4]) {
    let p = |v: u32| positions[v as usize];
    if p(a).distance_squared(p(c)) <= p(b).distance_squared(p(d)) {
        indices.extend_from_slice(&[a, b, c, a, c, d]);
    } else {
        indices.extend_from_slice(&[a, b, d, b, c, d]);
    }
}

/// The gradient of `f` at `p` by central differences `h` apart.
pub fn gradient(f: &dyn Fn(Vec3) -> f32, p: Vec3, h: f32) -> Vec3 {
    Vec3::new(
        f(p + Vec3::X * h) - f(p - Vec3::X * h),
        f(p + Vec3::Y * h) - f(p - Vec3::Y * h),
        f(p + Vec3::Z * h) - f(p - Vec3::Z * h),
    ) / (2.0 * h)
}

/// `p` moved onto `f = 0` by Newton steps along the gradient, none longer
/// than a cell (a vertex stays near the cube it was made in).
fn projected(f: &dyn Fn(Vec3) -> f32, p: Vec3, cell: f32) -> Vec3 {
    let mut q = p;
    for _ in 0..PROJECTION_STEPS {
        let value = f(q);
        let g = gradient(f, q, 1e-3 * cell.max(1.0));
        let g2 = g.length_squared();
        if g2 == 0.0 || value == 0.0 {
            break;
        }
        let step = g * (value / g2);
        q -= step.clamp_length_max(cell);
    }
    q
}

/// The volume a triangle mesh encloses (positive when its faces face
/// out) and how many of its edges are not in exactly two triangles (0:
/// closed): what the tests of a net check.
#[cfg(test)]
pub fn volume_and_open_edges(positions: &[Vec3], indices: &[u32]) -> (f32, usize) {
    let mut edges = std::collections::HashMap::new();
    let mut volume = 0.0;
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|v| positions[v as usize]);
        volume += a.dot(b.cross(c)) / 6.0;
        for (u, v) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edges.entry((u.min(v), u.max(v))).or_insert(0) += 1;
        }
    }
    (volume, edges.values().filter(|&&count| count != 2).count())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sphere's net: every vertex on the sphere, every edge in two
    /// triangles (closed), faces outward (positive volume near the
    /// sphere's).
    #[test]
    fn a_sphere_is_closed_and_faces_out() {
        let sphere = |p: Vec3| p.length() - 3.0;
        let net = surface_net(&sphere, Vec3::splat(-4.0), Vec3::splat(4.0), 0.25);
        assert!(net.positions.len() > 500);
        for p in &net.positions {
            assert!((p.length() - 3.0).abs() < 1e-4, "{p} off the sphere");
        }
        let (volume, open) = volume_and_open_edges(&net.positions, &net.indices);
        assert_eq!(open, 0, "not closed");
        let exact = 4.0 / 3.0 * std::f32::consts::PI * 27.0;
        assert!(
            (volume / exact - 1.0).abs() < 0.01,
            "{volume} against {exact}"
        );
    }
}
