//! A scene's shapes as triangles: positions, normals and colours, ready for a vertex buffer.
//!
//! Closed shapes are wound counter-clockwise seen from outside (so translucent ones can cull
//! their back faces); each triangle is oriented by its vertex normals, which every shape knows
//! exactly.

use crate::math::{Point3, Real, UnitVector3, Vector3};
use crate::scene::{Part, Rgba, Shape};
use std::f64::consts::TAU;

/// One vertex as the shaders read it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 4],
}

/// A triangle list as indexed triangles: the vertices it repeats stored once, and for each
/// vertex of the list its index, so the device shades a vertex shared by several triangles once
/// (a tube's or a sphere's grid shares each vertex among six). A shape's shared vertices follow
/// each other closely, so a direct-mapped table of the last vertices seen finds them at a hash
/// and a compare each (1–1.6 ms for an animation frame's 119 k vertices, where a hash map of all
/// took 4–6 ms); the few it misses are stored twice, which costs nothing but their bytes. The same
/// list gives the same indices.
pub fn weld(vertices: &[Vertex]) -> (Vec<Vertex>, Vec<u32>) {
    const SLOTS: usize = 1 << 12;
    let mut table = vec![u32::MAX; SLOTS];
    let mut unique: Vec<Vertex> = Vec::with_capacity(vertices.len() / 3);
    let indices = vertices
        .iter()
        .map(|v| {
            let key: [u32; 10] = bytemuck::cast(*v);
            let h = key.iter().fold(0u64, |h, &k| (h.rotate_left(5) ^ k as u64).wrapping_mul(0x517c_c1b7_2722_0a95));
            let slot = (h >> (64 - 12)) as usize;
            match table[slot] {
                i if i != u32::MAX && bytemuck::bytes_of(&unique[i as usize]) == bytemuck::bytes_of(v) => i,
                _ => {
                    unique.push(*v);
                    table[slot] = (unique.len() - 1) as u32;
                    table[slot]
                }
            }
        })
        .collect();
    (unique, indices)
}

/// Segments around a tube, a sphere's meridians, a wheel's circumference, at full detail (a
/// glTF, or a picture large enough to need them), and the fewest a picture gets.
const TUBE_SEGMENTS: (usize, usize) = (6, 16);
const SPHERE_SEGMENTS: (usize, usize) = (8, 20);
const WHEEL_SEGMENTS: (usize, usize) = (24, 72);

/// How far (pixels) a chord of a drawn circle may stray inside the circle: an eighth of a pixel,
/// under what the 2 × 2 supersampling resolves (its samples are half a pixel apart), so a silhouette drawn with
/// fewer segments looks the same.
const CHORD_PX: Real = 0.125;

/// Segments around a circle of `radius` mm drawn at `px_per_mm` (∞: full detail): the fewest
/// whose chords stray at most [`CHORD_PX`] from the circle on screen, within `(min, max)`.
fn segments(radius: Real, px_per_mm: Real, (min, max): (usize, usize)) -> usize {
    let r = radius * px_per_mm;
    if r.is_nan() || r <= CHORD_PX {
        return min;
    }
    // A chord of n segments strays r (1 − cos(π/n)) inside the circle.
    let n = (std::f64::consts::PI / (1.0 - CHORD_PX / r).acos()).ceil();
    if n.is_finite() {
        (n as usize).clamp(min, max)
    } else {
        max
    }
}

/// Whether a shape is closed (its back faces are never seen from outside).
pub fn closed(shape: &Shape) -> bool {
    !matches!(shape, Shape::Shell { .. } | Shape::Mesh { .. })
}

struct Out<'a> {
    v: &'a mut Vec<Vertex>,
    color: Rgba,
}

impl Out<'_> {
    fn vert(&self, p: &Point3, n: &Vector3, color: Rgba) -> Vertex {
        Vertex { position: [p.x as f32, p.y as f32, p.z as f32], normal: [n.x as f32, n.y as f32, n.z as f32], color }
    }

    /// A triangle with per-vertex normals, turned to face along them.
    fn tri_c(&mut self, p: [(Point3, Vector3); 3], colors: [Rgba; 3]) {
        let face = (p[1].0 - p[0].0).cross(&(p[2].0 - p[0].0));
        let avg = p[0].1 + p[1].1 + p[2].1;
        let order = if face.dot(&avg) < 0.0 { [0, 2, 1] } else { [0, 1, 2] };
        for i in order {
            let v = self.vert(&p[i].0, &p[i].1, colors[i]);
            self.v.push(v);
        }
    }

    fn tri(&mut self, p: [(Point3, Vector3); 3]) {
        let c = self.color;
        self.tri_c(p, [c, c, c]);
    }

    /// A quad a-b-c-d (in order around it).
    fn quad(&mut self, a: (Point3, Vector3), b: (Point3, Vector3), c: (Point3, Vector3), d: (Point3, Vector3)) {
        self.tri([a, b, c]);
        self.tri([a, c, d]);
    }

    /// A flat polygon fan with one normal.
    fn flat(&mut self, pts: &[Point3], n: Vector3) {
        for i in 1..pts.len().saturating_sub(1) {
            self.tri([(pts[0], n), (pts[i], n), (pts[i + 1], n)]);
        }
    }
}

/// Two unit vectors ⟂ `axis` and each other.
fn perpendiculars(axis: &Vector3) -> (Vector3, Vector3) {
    let a = axis.normalize();
    let helper = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let u = a.cross(&helper).normalize();
    (u, a.cross(&u))
}

/// Appends the triangles of `part` to `out`, at full detail.
pub fn tessellate(part: &Part, out: &mut Vec<Vertex>) {
    tessellate_at(part, out, Real::INFINITY);
}

/// Appends the triangles of `part` to `out` for a picture that draws it at `px_per_mm` pixels a
/// millimetre at most (∞: full detail): round shapes get as many segments as their size on screen
/// needs ([`segments`]), so a small picture shades fewer triangles and looks the same.
pub fn tessellate_at(part: &Part, out: &mut Vec<Vertex>, px_per_mm: Real) {
    let mut o = Out { v: out, color: part.color };
    let around = |radius: Real, range| segments(radius, px_per_mm, range);
    match &part.shape {
        Shape::Tube { a, b, radius } => tube(&mut o, a, b, *radius, *radius, around(*radius, TUBE_SEGMENTS)),
        Shape::Cone { base, tip, radius } => tube(&mut o, base, tip, *radius, 0.0, around(*radius, TUBE_SEGMENTS)),
        // Meridians in pairs: a sphere has half as many rings.
        Shape::Sphere { center, radius } => sphere(&mut o, center, *radius, around(*radius, SPHERE_SEGMENTS).next_multiple_of(2)),
        Shape::Cuboid { center, half } => cuboid(&mut o, center, half),
        Shape::Plate { corners, thickness } => plate(&mut o, corners, *thickness),
        Shape::Ring { center, axis, radius, tube_radius } => {
            revolve(&mut o, center, axis, around(radius + tube_radius, WHEEL_SEGMENTS), 6, |t| {
                let (s, c) = (t * TAU).sin_cos();
                ((radius + tube_radius * c, tube_radius * s), (c, s))
            });
        }
        Shape::Shell { center, axis, radius, width } => {
            let (u, v) = perpendiculars(axis);
            let a = axis.into_inner();
            let n = around(*radius, WHEEL_SEGMENTS);
            for i in 0..n {
                let ring = |k: usize| {
                    let (s, c) = (TAU * k as Real / n as Real).sin_cos();
                    u * c + v * s
                };
                let (r0, r1) = (ring(i), ring(i + 1));
                let h = a * (width / 2.0);
                let p = |r: Vector3, sign: Real| (center + r * *radius + h * sign, r);
                o.quad(p(r0, -1.0), p(r1, -1.0), p(r1, 1.0), p(r0, 1.0));
            }
        }
        Shape::Tyre { center, axis, radius, inner_radius, width } => {
            // The section: a superellipse (exponent 4) between the rim and the tread.
            let (rc, ra, wa) = ((radius + inner_radius) / 2.0, (radius - inner_radius) / 2.0, width / 2.0);
            let e = 4.0;
            revolve(&mut o, center, axis, around(*radius, WHEEL_SEGMENTS), 16, |t| {
                let (s, c) = (t * TAU).sin_cos();
                let pw = |x: Real| x.signum() * x.abs().powf(2.0 / e);
                let (x, y) = (ra * pw(c), wa * pw(s));
                // ∇ of (x/ra)^e + (y/wa)^e.
                let g = |v: Real, a: Real| v.signum() * (v.abs() / a).powf(e - 1.0) / a;
                let (nx, ny) = (g(x, ra), g(y, wa));
                let l = (nx * nx + ny * ny).sqrt().max(1e-12);
                ((rc + x, y), (nx / l, ny / l))
            });
        }
        Shape::Mesh { positions, colors, triangles } => {
            // Smooth normals: the area-weighted sum of the faces at each vertex.
            let mut normals = vec![Vector3::zeros(); positions.len()];
            for t in triangles {
                let [a, b, c] = t.map(|i| positions[i as usize]);
                let n = (b - a).cross(&(c - a));
                t.iter().for_each(|&i| normals[i as usize] += n);
            }
            for t in triangles {
                let [a, b, c] = t.map(|i| i as usize);
                // Keep the mesh's own winding (it is open: both sides are lit).
                for i in [a, b, c] {
                    let n = normals[i].try_normalize(1e-12).unwrap_or(Vector3::z());
                    let v = o.vert(&positions[i], &n, colors[i]);
                    o.v.push(v);
                }
            }
        }
    }
}

/// A capped frustum from `a` (radius `ra`) to `b` (radius `rb`; 0 makes a cone), `n` segments around.
fn tube(o: &mut Out, a: &Point3, b: &Point3, ra: Real, rb: Real, n: usize) {
    let axis = b - a;
    let len = axis.norm();
    if len < 1e-12 {
        return;
    }
    let d = axis / len;
    let (u, v) = perpendiculars(&d);
    // The side's normal tilts along the axis for a cone.
    let slope = (ra - rb) / len;
    let ring = |k: usize| {
        let (s, c) = (TAU * k as Real / n as Real).sin_cos();
        u * c + v * s
    };
    for i in 0..n {
        let (r0, r1) = (ring(i), ring(i + 1));
        let n0 = (r0 + d * slope).normalize();
        let n1 = (r1 + d * slope).normalize();
        if rb > 0.0 {
            o.quad((a + r0 * ra, n0), (a + r1 * ra, n1), (b + r1 * rb, n1), (b + r0 * rb, n0));
            o.tri([(*b, d), (b + r0 * rb, d), (b + r1 * rb, d)]);
        } else {
            let nm = (n0 + n1).normalize();
            o.tri([(a + r0 * ra, n0), (a + r1 * ra, n1), (*b, nm)]);
        }
        o.tri([(*a, -d), (a + r1 * ra, -d), (a + r0 * ra, -d)]);
    }
}

/// A sphere of `n` meridians (even) and n/2 rings.
fn sphere(o: &mut Out, c: &Point3, r: Real, n: usize) {
    let rings = n / 2;
    let dir = |i: usize, j: usize| {
        let theta = std::f64::consts::PI * i as Real / rings as Real;
        let phi = TAU * j as Real / n as Real;
        Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
    };
    for i in 0..rings {
        for j in 0..n {
            let (a, b, cc, d) = (dir(i, j), dir(i + 1, j), dir(i + 1, j + 1), dir(i, j + 1));
            let p = |n: Vector3| (c + n * r, n);
            if i == 0 {
                o.tri([p(a), p(b), p(cc)]);
            } else if i == rings - 1 {
                o.tri([p(a), p(b), p(d)]);
            } else {
                o.quad(p(a), p(b), p(cc), p(d));
            }
        }
    }
}

fn cuboid(o: &mut Out, c: &Point3, h: &Vector3) {
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut n = Vector3::zeros();
            n[axis] = sign;
            let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |si: Real, sj: Real| {
                let mut p = *c;
                p[axis] += sign * h[axis];
                p[i] += si * h[i];
                p[j] += sj * h[j];
                p
            };
            o.flat(&[corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)], n);
        }
    }
}

fn plate(o: &mut Out, p: &[Point3; 3], thickness: Real) {
    let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let Some(n) = n.try_normalize(1e-12) else {
        return;
    };
    let h = n * (thickness / 2.0);
    let top: Vec<Point3> = p.iter().map(|q| q + h).collect();
    let bottom: Vec<Point3> = p.iter().map(|q| q - h).collect();
    o.flat(&top, n);
    o.flat(&bottom, -n);
    let centroid = Point3::from((p[0].coords + p[1].coords + p[2].coords) / 3.0);
    for i in 0..3 {
        let k = (i + 1) % 3;
        let edge = p[k] - p[i];
        let mut side = edge.cross(&n).normalize();
        if side.dot(&(p[i] - centroid)) < 0.0 {
            side = -side;
        }
        o.flat(&[bottom[i], bottom[k], top[k], top[i]], side);
    }
}

/// A surface of revolution about `axis` through `center`, `around` segments round it:
/// `profile(t)` for t in 0–1 (closed, `steps` steps) gives ((radial, axial) position, (radial,
/// axial) normal).
fn revolve(
    o: &mut Out,
    center: &Point3,
    axis: &UnitVector3,
    around: usize,
    steps: usize,
    profile: impl Fn(Real) -> ((Real, Real), (Real, Real)),
) {
    let (u, v) = perpendiculars(axis);
    let a = axis.into_inner();
    let sec: Vec<_> = (0..=steps).map(|k| profile(k as Real / steps as Real)).collect();
    let at = |j: usize, k: usize| {
        let (s, c) = (TAU * j as Real / around as Real).sin_cos();
        let radial = u * c + v * s;
        let ((r, w), (nr, nw)) = sec[k];
        (center + radial * r + a * w, (radial * nr + a * nw).normalize())
    };
    for j in 0..around {
        for k in 0..steps {
            o.quad(at(j, k), at(j + 1, k), at(j + 1, k + 1), at(j, k + 1));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::PartKind;

    /// Full detail (∞ pixels a millimetre, as a glTF has it) is the most segments; otherwise the
    /// fewest whose chords stray at most an eighth of a pixel, so one fewer strays more. Fails if
    /// the count is not minimal or not within the bound, or a small picture is not coarser.
    #[test]
    fn segments_are_the_fewest_within_an_eighth_of_a_pixel() {
        assert_eq!(segments(7.0, Real::INFINITY, TUBE_SEGMENTS), 16);
        assert_eq!(segments(12.0, Real::INFINITY, SPHERE_SEGMENTS), 20);
        assert_eq!(segments(228.0, Real::INFINITY, WHEEL_SEGMENTS), 72);
        let stray = |r_px: Real, n: usize| r_px * (1.0 - (std::f64::consts::PI / n as Real).cos());
        for i in 0..400 {
            let r_px = 0.02 * 1.03_f64.powi(i);
            let n = segments(r_px, 1.0, (3, 100_000));
            assert!(n == 3 || stray(r_px, n) <= CHORD_PX, "r {r_px} px: {n} segments stray {}", stray(r_px, n));
            assert!(n == 3 || stray(r_px, n - 1) > CHORD_PX, "r {r_px} px: {} would do", n - 1);
        }
        // An arm (7 mm) in a report view (about 0.5 px/mm) and in a 4× larger picture.
        assert_eq!(segments(7.0, 0.5, TUBE_SEGMENTS), 12);
        assert_eq!(segments(7.0, 2.0, TUBE_SEGMENTS), 16);
        assert_eq!(segments(7.0, Real::NAN, TUBE_SEGMENTS), 6);
    }

    /// Welding keeps every triangle (each index gives back its vertex, bit for bit) and shares
    /// the vertices a sphere's and a tube's grids repeat: under a third as many remain.
    #[test]
    fn welding_keeps_the_triangles_and_shares_the_vertices() {
        let c = Point3::new(1.0, 2.0, 3.0);
        let mut v = Vec::new();
        for shape in [Shape::Sphere { center: c, radius: 5.0 }, Shape::Tube { a: c, b: c + Vector3::x() * 10.0, radius: 2.0 }] {
            tessellate(&Part { kind: PartKind::Knuckle, color: [0.5, 0.5, 0.5, 1.0], shape }, &mut v);
        }
        let (unique, indices) = weld(&v);
        assert_eq!(indices.len(), v.len());
        for (k, &i) in indices.iter().enumerate() {
            assert_eq!(bytemuck::bytes_of(&unique[i as usize]), bytemuck::bytes_of(&v[k]), "vertex {k}");
        }
        assert!(unique.len() * 3 < v.len(), "{} of {} vertices", unique.len(), v.len());
    }

    /// Closed shapes face outward: every triangle's winding normal points away from the inside of
    /// the shape (from a point inside it near the triangle to the triangle's centroid). This does
    /// not trust the vertex normals: `tri_c` orients each triangle by them, so a shape whose normals
    /// pointed inward would wind inward and still agree with its own normals.
    #[test]
    fn closed_shapes_wind_outward() {
        let c = Point3::new(10.0, 20.0, 30.0);
        let axis = UnitVector3::new_normalize(Vector3::new(0.1, 1.0, 0.05));
        let plate = [c + Vector3::x() * 50.0, c + Vector3::y() * 50.0, c - Vector3::x() * 50.0 - Vector3::y() * 5.0];
        let (tyre_r, tyre_ri) = (228.0, 160.0);
        let shapes = [
            Shape::Sphere { center: c, radius: 5.0 },
            Shape::Cuboid { center: c, half: Vector3::new(1.0, 2.0, 3.0) },
            Shape::Tube { a: c - Vector3::x() * 10.0, b: c + Vector3::x() * 10.0, radius: 2.0 },
            Shape::Cone { base: c - Vector3::z() * 10.0, tip: c + Vector3::z() * 10.0, radius: 4.0 },
            Shape::Tyre { center: c, axis, radius: tyre_r, inner_radius: tyre_ri, width: 180.0 },
            Shape::Plate { corners: plate, thickness: 4.0 },
        ];
        for shape in shapes {
            assert!(closed(&shape), "{shape:?}");
            // A point inside the shape near `g`: the centre of a convex shape; for the tyre (an
            // annulus swept round the axis), the centre of its cross-section nearest `g`.
            let inside = |g: &Point3| -> Point3 {
                match &shape {
                    Shape::Tyre { .. } => {
                        let a = axis.into_inner();
                        let radial = ((g - c) - a * (g - c).dot(&a)).normalize();
                        c + radial * ((tyre_r + tyre_ri) / 2.0)
                    }
                    Shape::Plate { corners, .. } => Point3::from((corners[0].coords + corners[1].coords + corners[2].coords) / 3.0),
                    _ => c,
                }
            };
            let part = Part { kind: PartKind::Marker, shape: shape.clone(), color: [1.0; 4] };
            let mut v = Vec::new();
            tessellate(&part, &mut v);
            assert!(!v.is_empty() && v.len() % 3 == 0);
            let mut faced = 0;
            for t in v.chunks(3) {
                let p: Vec<Point3> =
                    t.iter().map(|q| Point3::new(q.position[0] as Real, q.position[1] as Real, q.position[2] as Real)).collect();
                let face = (p[1] - p[0]).cross(&(p[2] - p[0]));
                if face.norm() < 1e-9 {
                    continue;
                }
                let g = Point3::from((p[0].coords + p[1].coords + p[2].coords) / 3.0);
                let out = g - inside(&g);
                assert!(face.normalize().dot(&out.normalize()) > 0.0, "{shape:?}: a triangle at {g} faces inward");
                // The shading normals agree with the faces too.
                let n = Vector3::new(t[0].normal[0] as Real, t[0].normal[1] as Real, t[0].normal[2] as Real);
                assert!(face.dot(&n) >= -1e-6, "{shape:?}: a triangle's normal opposes its face");
                faced += 1;
            }
            assert!(faced * 10 >= v.len() / 3 * 9, "{shape:?}: only {faced} of {} triangles are not degenerate", v.len() / 3);
        }
    }
}
