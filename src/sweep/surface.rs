//! The seed's kinematic surface: W, the spin axis and the wheel angles over a (λ, rack) grid.

use super::table::Table;
use crate::columns::Col;
use crate::design::Axle;
use crate::kinematics::{caster_deg, kpi_deg, toe_deg, ArmPose, Corner, PoseError, SteeringConstants, LAMBDA_SEARCH};
use crate::math::{deg, rad, Point3, Real, Vector3};
use rayon::prelude::*;
use wide::{f64x4, CmpGe, CmpLt};

/// One grid point of the surface.
#[derive(Debug, Clone, Copy, Default)]
pub struct SurfacePoint {
    pub lambda_deg: Real,
    pub rack_mm: Real,
    pub tau_deg: Real,
    pub rho_deg: Real,
    pub wheel_center: Point3,
    /// W_z − W_z(design).
    pub travel_mm: Real,
    pub spin_axis: Vector3,
    pub camber_deg: Real,
    pub toe_deg: Real,
    pub steer_deg: Real,
    pub caster_deg: Real,
    pub kpi_deg: Real,
}

/// Column names of the surface (catalogue columns), in output order.
pub const SURFACE_COLUMNS: [&str; 16] = [
    Col::Lambda.name(),
    Col::Rack.name(),
    Col::Tau.name(),
    Col::Rho.name(),
    Col::WheelCenterX.name(),
    Col::WheelCenterY.name(),
    Col::WheelCenterZ.name(),
    Col::Travel.name(),
    Col::SpinAxisX.name(),
    Col::SpinAxisY.name(),
    Col::SpinAxisZ.name(),
    Col::Camber.name(),
    Col::Toe.name(),
    Col::Steer.name(),
    Col::Caster.name(),
    Col::Kpi.name(),
];

/// The surface on a λ × rack grid; points ordered by rack, then λ.
///
/// Stored compactly (what depends on λ alone once per λ; travel and steer derived on reading), and
/// by column within each rack's row, as the vectorised kernel writes it.
#[derive(Debug, Clone)]
pub struct Surface {
    pub lambdas_deg: Vec<Real>,
    pub racks: Vec<Real>,
    /// Per λ: τ, caster, KPI (degrees).
    per_lambda: Vec<[Real; 3]>,
    /// Per rack, [`CELL_COLUMNS`] columns of one value per λ, one after the other.
    cells: Vec<Real>,
    z0: Real,
    toe0: Real,
}

/// What depends on both λ and rack, in the order of the columns of a row of `Surface::cells`:
/// ρ, W, the spin axis, camber and toe.
const CELL_COLUMNS: usize = 9;
const RHO: usize = 0;
const W: usize = 1;
const A: usize = 4;
const CAMBER: usize = 7;
const TOE: usize = 8;

/// How many λ the kernel solves side by side.
const LANES: usize = 4;

/// Stage 1 at [`LANES`] λ side by side (structure of arrays): ΣTK's x and y axes, k (its z), KO.
#[derive(Debug, Clone, Copy)]
struct ArmLanes {
    tk_x: [f64x4; 3],
    tk_y: [f64x4; 3],
    k: [f64x4; 3],
    ko: [f64x4; 3],
}

impl ArmLanes {
    /// Up to [`LANES`] arm poses; a short chunk repeats its last pose (solved, never written).
    fn new(chunk: &[ArmPose]) -> ArmLanes {
        let lane = |f: &dyn Fn(&ArmPose) -> Real| f64x4::new(std::array::from_fn(|i| f(&chunk[i.min(chunk.len() - 1)])));
        let col = |c: usize| -> [f64x4; 3] { std::array::from_fn(|r| lane(&|a| a.kingpin_frame().0[(r, c)])) };
        ArmLanes { tk_x: col(0), tk_y: col(1), k: col(2), ko: std::array::from_fn(|r| lane(&|a| a.kingpin_frame().1[r])) }
    }
}

/// Stage 2 of the seed ([`Corner::wheel`] and the angles of [`crate::kinematics::camber_deg`] and [`toe_deg`]) for one
/// rack over every λ, [`LANES`] at a time, with the same operations in the same order: ρ by the
/// half-angle substitution, cos ρ and sin ρ rationally from t = tan(ρ/2), then ΣTC. Only the three
/// output angles (ρ, camber, toe) take an inverse trigonometric function, a vectorised one
/// (`wide`, after Agner Fog's vector class library) where the scalar path calls libm's. `row`
/// holds [`CELL_COLUMNS`] columns of `n` values; an unreachable point is NaN in each. Returns
/// whether every point was reachable.
fn wheel_row(arms: &[ArmLanes], c: &SteeringConstants, rack: Real, n: usize, row: &mut [Real]) -> bool {
    let s = f64x4::splat;
    let (zero, one, two) = (s(0.0), s(1.0), s(2.0));
    let (m2r, rr, ltlt) = (s(-2.0 * c.steer_radius), s(c.steer_radius * c.steer_radius), s(c.tie_rod_length * c.tie_rod_length));
    let sigma = s(c.rho_branch);
    let rounding = s(-crate::math::trig::DEAD_CENTRE_ROUNDING);
    // RAT moved by the rack.
    let rat = [s(c.tie_rod_inner.x + 0.0), s(c.tie_rod_inner.y + rack), s(c.tie_rod_inner.z + 0.0)];
    let (w_tc, a_tc) = (c.w_tc.map(s), c.a_tc.map(s));
    let mut reachable = true;
    for (b, a) in arms.iter().enumerate() {
        // ρ: AA cos ρ + BB sin ρ + CC = 0 with q = ΣTKᵀ (RAT − KO) (docs/method.md eq. 3.17).
        let v = [rat[0] - a.ko[0], rat[1] - a.ko[1], rat[2] - a.ko[2]];
        let dot = |e: &[f64x4; 3]| e[0] * v[0] + e[1] * v[1] + e[2] * v[2];
        let (qx, qy, qz) = (dot(&a.tk_x), dot(&a.tk_y), dot(&a.k));
        let (aa, bb, cc) = (m2r * qx, m2r * qy, rr + (qx * qx + qy * qy + qz * qz) - ltlt);
        // trig::solve_half_angle.
        let r2 = aa * aa + bb * bb;
        let d = r2 - cc * cc;
        let mut ok = d.is_finite() & !d.cmp_lt(rounding * r2);
        let d = d.cmp_lt(zero).blend(zero, d);
        let root = sigma * d.sqrt();
        let (den1, den2) = (cc - aa, -bb - root);
        // The form with the larger denominator, chosen before the one division.
        let use_den1 = den1.abs().cmp_ge(den2.abs());
        let t = use_den1.blend(-bb + root, aa + cc) / use_den1.blend(den1, den2);
        ok &= !t.is_nan();
        // trig::cos_sin_of_half_angle: t = ±∞ is ρ = π.
        let half = t * t;
        let dd = one + half;
        let pi = t.is_nan() | t.abs().cmp_ge(s(crate::math::trig::T_AT_PI));
        let (cos, sin) = (pi.blend(s(-1.0), (one - half) / dd), pi.blend(zero, (two * t) / dd));
        // ΣTC: x along the steering radius, z = k, y = z × x (docs/method.md eq. 3.19, 3.20).
        let x: [f64x4; 3] = std::array::from_fn(|i| a.tk_x[i] * cos + a.tk_y[i] * sin);
        let z = &a.k;
        let y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]];
        let in_tc = |p: &nalgebra::Vector3<f64x4>, i: usize| x[i] * p.x + y[i] * p.y + z[i] * p.z;
        let spin: [f64x4; 3] = std::array::from_fn(|i| in_tc(&a_tc, i));
        let values: [f64x4; CELL_COLUMNS] = [
            (two * t.atan()).to_degrees(),
            a.ko[0] + in_tc(&w_tc, 0),
            a.ko[1] + in_tc(&w_tc, 1),
            a.ko[2] + in_tc(&w_tc, 2),
            spin[0],
            spin[1],
            spin[2],
            (-spin[2].max(s(-1.0)).min(one).asin()).to_degrees(),
            spin[0].atan2(spin[1]).to_degrees(),
        ];
        let first = b * LANES;
        let m = LANES.min(n - first);
        reachable &= ok.move_mask() & ((1 << m) - 1) == (1 << m) - 1;
        for (j, v) in values.iter().enumerate() {
            let v = ok.blend(*v, s(Real::NAN)).to_array();
            let out = &mut row[j * n + first..j * n + first + m];
            // A whole block as one fixed-size store (a slice copy of a variable length is a call
            // to memcpy: a third of the time, measured).
            match <&mut [Real; LANES]>::try_from(&mut *out) {
                Ok(block) => *block = v,
                Err(_) => out.copy_from_slice(&v[..m]),
            }
        }
    }
    reachable
}

impl Surface {
    /// Solves every grid point in closed form: τ and the kingpin once per λ, then ρ per rack, for
    /// [`LANES`] λ at a time.
    /// Bytes a surface of `n_lambda` × `n_rack` points holds at once, about: each λ's arm pose
    /// (stage 1, a few hundred bytes) and each point's cells.
    pub fn estimated_bytes(n_lambda: usize, n_rack: usize) -> u64 {
        let per_lambda = (std::mem::size_of::<(ArmPose, Real, Real)>() + std::mem::size_of::<ArmLanes>() / LANES + 16) as u64;
        let per_point = (CELL_COLUMNS * std::mem::size_of::<Real>()) as u64;
        (n_lambda as u64)
            .saturating_mul(per_lambda)
            .saturating_add((n_lambda as u64).saturating_mul(n_rack as u64).saturating_mul(per_point))
    }

    pub fn compute(corner: &Corner, lambdas_deg: &[Real], racks: &[Real]) -> Result<Surface, PoseError> {
        Surface::compute_reusing(corner, lambdas_deg, racks, Vec::new())
    }

    /// [`Surface::compute`] into this surface, reusing its cells' memory: the same numbers, without
    /// the page faults of fresh memory (a 1000 × 1000 grid is 72 MB of cells, whose first touch
    /// costs the kernel's time as much as solving them does) when surfaces of a size are computed
    /// one after another. On an error the surface is left empty.
    pub fn recompute(&mut self, corner: &Corner, lambdas_deg: &[Real], racks: &[Real]) -> Result<(), PoseError> {
        let cells = std::mem::take(&mut self.cells);
        *self = Surface::compute_reusing(corner, lambdas_deg, racks, cells)?;
        Ok(())
    }

    fn compute_reusing(corner: &Corner, lambdas_deg: &[Real], racks: &[Real], buffer: Vec<Real>) -> Result<Surface, PoseError> {
        if let Some(&rack) = racks.iter().find(|&&r| corner.axle == Axle::Rear && r != 0.0) {
            return Err(PoseError::RackOnRear { rack });
        }
        // Stage 1 once per λ (the arms, the kingpin and its angles); stage 2 per (λ, rack). The arms
        // solve on their own branch beyond the reachable range: the range check below decides.
        let arms: Vec<(ArmPose, Real, Real)> = lambdas_deg
            .par_iter()
            .map(|&l| corner.arms(rad(l)).map(|a| (a, caster_deg(&a.kingpin), kpi_deg(&a.kingpin))))
            .collect::<Result<_, _>>()?;
        let design = corner.design_pose();
        let (z0, toe0) = (design.wheel_center.z, toe_deg(&design.spin_axis));
        // Only λ connected to the design position counts as reachable: the grid's λ and the design
        // λ₀ in order, with no gap wider than a degree left unsampled, must all be reachable.
        let lambda0 = design.lambda;
        let mut ordered: Vec<Real> = arms.iter().map(|(a, _, _)| a.lambda).chain([lambda0]).collect();
        ordered.sort_by(Real::total_cmp);
        let step = 1.0_f64.to_radians();
        let probes: Vec<Real> = ordered
            .windows(2)
            .flat_map(|w| {
                let n = ((w[1] - w[0]) / step).floor() as usize;
                (1..=n).map(move |i| w[0] + (w[1] - w[0]) * i as Real / (n + 1) as Real)
            })
            .chain([lambda0])
            .collect();
        let within = |l: Real| (l - lambda0).abs() <= LAMBDA_SEARCH;
        racks.par_iter().try_for_each(|&rack| {
            if ordered.iter().all(|&l| within(l)) && probes.iter().all(|&l| corner.reachable(l, rack)) {
                return Ok(());
            }
            Err(match corner.lambda_range(rack) {
                None => corner.rack_error(rack),
                Some((lo, hi)) => {
                    let far = arms.iter().map(|(a, _, _)| a.lambda).find(|&l| l < lo || l > hi).unwrap_or(lo);
                    PoseError::Lambda { lambda_deg: deg(far), rack, min_deg: deg(lo), max_deg: deg(hi) }
                }
            })
        })?;
        let poses: Vec<ArmPose> = arms.iter().map(|(a, _, _)| *a).collect();
        let cells = solve_grid(corner, &poses, racks, buffer);
        let n_lambda = arms.len();
        if let Some(i) = cells.as_ref().err() {
            // A grid point beyond the reachable interval: name it, with the range.
            let (rack, lambda) = (racks[i / n_lambda], arms[i % n_lambda].0.lambda);
            return Err(corner.pose(lambda, rack).err().unwrap_or(PoseError::Lambda {
                lambda_deg: deg(lambda),
                rack,
                min_deg: deg(lambda),
                max_deg: deg(lambda),
            }));
        }
        let per_lambda = arms.iter().map(|(a, caster, kpi)| [deg(a.tau), *caster, *kpi]).collect();
        Ok(Surface { lambdas_deg: lambdas_deg.to_vec(), racks: racks.to_vec(), per_lambda, cells: cells.unwrap_or_default(), z0, toe0 })
    }

    /// The number of grid points.
    pub fn len(&self) -> usize {
        self.lambdas_deg.len() * self.racks.len()
    }

    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell column `j` of point `i`.
    fn cell(&self, i: usize, j: usize) -> Real {
        let n = self.lambdas_deg.len();
        self.cells[(i / n) * CELL_COLUMNS * n + j * n + i % n]
    }

    /// Point `i` in output order (by rack, then λ).
    pub fn point(&self, i: usize) -> SurfacePoint {
        let n = self.lambdas_deg.len();
        let (il, ir) = (i % n, i / n);
        let c = |j: usize| self.cell(i, j);
        let [tau_deg, caster_deg, kpi_deg] = self.per_lambda[il];
        let wheel_center = Point3::new(c(W), c(W + 1), c(W + 2));
        SurfacePoint {
            lambda_deg: self.lambdas_deg[il],
            rack_mm: self.racks[ir],
            tau_deg,
            rho_deg: c(RHO),
            wheel_center,
            travel_mm: wheel_center.z - self.z0,
            spin_axis: Vector3::new(c(A), c(A + 1), c(A + 2)),
            camber_deg: c(CAMBER),
            toe_deg: c(TOE),
            steer_deg: self.toe0 - c(TOE),
            caster_deg,
            kpi_deg,
        }
    }

    /// Every point in output order.
    pub fn points(&self) -> impl ExactSizeIterator<Item = SurfacePoint> + '_ {
        (0..self.len()).map(|i| self.point(i))
    }

    /// The point at grid indices (λ index, rack index).
    pub fn at(&self, i_lambda: usize, i_rack: usize) -> SurfacePoint {
        self.point(i_rack * self.lambdas_deg.len() + i_lambda)
    }
}

/// Stage 2 over the grid (by rack, then λ), a rack's row per task: the cells, or the index of the
/// first point the tie rod cannot reach.
fn solve_grid(corner: &Corner, arms: &[ArmPose], racks: &[Real], buffer: Vec<Real>) -> Result<Vec<Real>, usize> {
    let n = arms.len();
    let (cells, all) = solve_cells(corner, arms, racks, buffer);
    if all {
        return Ok(cells);
    }
    let row = cells.chunks(CELL_COLUMNS * n).position(|r| r[..n].iter().any(|v| v.is_nan())).unwrap_or(0);
    let il = cells[row * CELL_COLUMNS * n..][..n].iter().position(|v| v.is_nan()).unwrap_or(0);
    Err(row * n + il)
}

/// The cells of every (rack, λ), NaN where unreachable, and whether every point was reachable, in
/// `buffer`'s memory (every cell is written, so what it held does not matter; an empty buffer is
/// fresh zeroed memory, which the kernel faults in as it writes).
fn solve_cells(corner: &Corner, arms: &[ArmPose], racks: &[Real], buffer: Vec<Real>) -> (Vec<Real>, bool) {
    let n = arms.len();
    if n == 0 || racks.is_empty() {
        return (Vec::new(), true);
    }
    let lanes: Vec<ArmLanes> = arms.chunks(LANES).map(ArmLanes::new).collect();
    let constants = corner.steering_constants();
    let len = CELL_COLUMNS * n * racks.len();
    let mut cells = if buffer.capacity() >= len { buffer } else { vec![0.0; len] };
    cells.truncate(len);
    cells.resize(len, 0.0);
    let all = cells
        .par_chunks_mut(CELL_COLUMNS * n)
        .zip(racks.par_iter())
        .map(|(row, &rack)| wheel_row(&lanes, &constants, rack, n, row))
        .reduce(|| true, |a, b| a && b);
    (cells, all)
}

impl Table for Surface {
    fn header(&self) -> Vec<&'static str> {
        SURFACE_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        Surface::len(self)
    }
    /// [`Surface::point`]'s values, read straight from the cells (the writers' per-row cost).
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        let n = self.lambdas_deg.len();
        let (il, ir) = (i % n, i / n);
        let cells = &self.cells[ir * CELL_COLUMNS * n + il..];
        let c = |j: usize| cells[j * n];
        let [tau_deg, caster_deg, kpi_deg] = self.per_lambda[il];
        let z = c(W + 2);
        let values = [
            self.lambdas_deg[il],
            self.racks[ir],
            tau_deg,
            c(RHO),
            c(W),
            c(W + 1),
            z,
            z - self.z0,
            c(A),
            c(A + 1),
            c(A + 2),
            c(CAMBER),
            c(TOE),
            self.toe0 - c(TOE),
            caster_deg,
            kpi_deg,
        ];
        out.extend(values.into_iter().map(Some));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::camber_deg;

    /// The distance of `a` from `b` in units of the last place of `scale` (the column's magnitude).
    fn ulps(a: Real, b: Real, scale: Real) -> Real {
        (a - b).abs() / (scale * Real::EPSILON)
    }

    /// A surface recomputed in another's memory (larger, holding other numbers) is the freshly
    /// computed one to the bit.
    #[test]
    fn a_recomputed_surface_is_the_fresh_one() {
        let (_, corner) = crate::bundled("fsae-front.yaml");
        let l0 = deg(corner.design_pose().lambda);
        let (lambdas, racks) = (crate::sweep::linspace(l0 - 5.0, l0 + 5.0, 37), crate::sweep::linspace(-20.0, 20.0, 9));
        let mut reused = Surface::compute(&corner, &crate::sweep::linspace(l0 - 6.0, l0 + 3.0, 50), &racks).unwrap();
        reused.recompute(&corner, &lambdas, &racks).unwrap();
        let fresh = Surface::compute(&corner, &lambdas, &racks).unwrap();
        assert_eq!(reused.cells.len(), fresh.cells.len());
        assert!(reused.cells.iter().zip(&fresh.cells).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(reused.len(), fresh.len());
        assert_eq!(format!("{:?}", reused.point(100)), format!("{:?}", fresh.point(100)));
    }

    /// A table row (what the writers read) is the point's values in the columns' order, to the bit.
    #[test]
    fn a_row_is_its_point() {
        let (_, corner) = crate::bundled("fsae-front.yaml");
        let l0 = deg(corner.design_pose().lambda);
        let s = Surface::compute(&corner, &crate::sweep::linspace(l0 - 5.0, l0 + 5.0, 7), &crate::sweep::linspace(-20.0, 20.0, 5)).unwrap();
        let mut row = Vec::new();
        for (i, p) in s.points().enumerate() {
            row.clear();
            s.row(i, &mut row);
            let want = [
                p.lambda_deg,
                p.rack_mm,
                p.tau_deg,
                p.rho_deg,
                p.wheel_center.x,
                p.wheel_center.y,
                p.wheel_center.z,
                p.travel_mm,
                p.spin_axis.x,
                p.spin_axis.y,
                p.spin_axis.z,
                p.camber_deg,
                p.toe_deg,
                p.steer_deg,
                p.caster_deg,
                p.kpi_deg,
            ];
            assert_eq!(row.len(), SURFACE_COLUMNS.len());
            assert!(row.iter().zip(want).all(|(a, b)| a.map(Real::to_bits) == Some(b.to_bits())), "point {i}: {row:?} {p:?}");
        }
    }

    /// The vectorised kernel against the scalar closed form ([`Corner::wheel`], the metrics' angle
    /// functions) at every point of grids that run up to and beyond the reachable edges, in λ and
    /// in rack: equal to rounding where reachable, NaN in every column where not.
    #[test]
    fn kernel_matches_the_scalar_closed_form_to_rounding() {
        let (mut compared, mut unreachable, mut worst) = (0, 0, [0.0_f64; CELL_COLUMNS]);
        for name in ["fsae-front", "fsae-rear", "road-front"] {
            let (_, corner) = crate::bundled(&format!("{name}.yaml"));
            let l0 = corner.design_pose().lambda;
            let racks: Vec<Real> = match corner.axle {
                Axle::Rear => vec![0.0],
                Axle::Front => {
                    let (lo, hi) = corner.rack_range_at(l0).unwrap();
                    vec![lo * 1.02, lo, lo * 0.5, 0.0, 7.3, hi * 0.9, hi, hi + 1e-9, hi * 1.02]
                }
            };
            for &rack in &racks {
                // λ from just beyond to just inside both edges at this rack (at rack 0's edges
                // where this rack has none), 37 values (not a multiple of the lanes).
                let (lo, hi) = corner.lambda_range(rack).or(corner.lambda_range(0.0)).unwrap();
                let mut lambdas: Vec<Real> = (0..29).map(|i| lo + (hi - lo) * i as Real / 28.0).collect();
                for edge in [lo, hi] {
                    let out = if edge == lo { -1.0 } else { 1.0 };
                    lambdas.extend([1e-3, 1e-9, 0.0, -1e-12].map(|d| edge + out * d * (1.0 + edge.abs())));
                }
                let arms: Vec<ArmPose> = lambdas.iter().filter_map(|&l| corner.arms(l).ok()).collect();
                let (cells, _) = solve_cells(&corner, &arms, &[rack], Vec::new());
                let n = arms.len();
                for (il, a) in arms.iter().enumerate() {
                    let got: Vec<Real> = (0..CELL_COLUMNS).map(|j| cells[j * n + il]).collect();
                    let Some(w) = corner.wheel(a, rack) else {
                        assert!(got.iter().all(|v| v.is_nan()), "{name} rack {rack} λ {}: unreachable, got {got:?}", a.lambda);
                        unreachable += 1;
                        continue;
                    };
                    let (c, p) = (w.wheel_center, w.spin_axis);
                    let want = [deg(w.rho), c.x, c.y, c.z, p.x, p.y, p.z, camber_deg(&p), toe_deg(&p)];
                    // ρ and the angles are in degrees (scale 180); W in mm (its norm); a is a unit vector.
                    let scales = [180.0, c.coords.norm(), c.coords.norm(), c.coords.norm(), 1.0, 1.0, 1.0, 180.0, 180.0];
                    for j in 0..CELL_COLUMNS {
                        let e = ulps(got[j], want[j], scales[j]);
                        worst[j] = worst[j].max(e);
                        assert!(
                            e <= if matches!(j, RHO | CAMBER | TOE) { 1.0 } else { 2.0 },
                            "{name} rack {rack} λ {}: column {j}: kernel {}, scalar {} ({e} ulps)",
                            a.lambda,
                            got[j],
                            want[j]
                        );
                    }
                    compared += 1;
                }
            }
        }
        eprintln!("{compared} points compared, {unreachable} unreachable; worst ulps by column {worst:?}");
        assert!(compared > 200 && unreachable > 10, "{compared} {unreachable}");
    }
}
