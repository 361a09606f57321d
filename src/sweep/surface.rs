//! The seed's kinematic surface: W, the spin axis and the wheel angles over a (λ, rack) grid.

use super::table::Table;
use crate::columns::Col;
use crate::design::Axle;
use crate::kinematics::{camber_deg, caster_deg, kpi_deg, toe_deg, ArmPose, Corner, PoseError, LAMBDA_SEARCH};
use crate::math::{deg, rad, Point3, Real, Vector3};
use rayon::prelude::*;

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
/// Stored compactly (what depends on λ alone once per λ; travel and steer derived on reading), so
/// a million-point grid costs half the memory traffic it would as [`SurfacePoint`]s.
#[derive(Debug, Clone)]
pub struct Surface {
    pub lambdas_deg: Vec<Real>,
    pub racks: Vec<Real>,
    /// Per λ: τ, caster, KPI (degrees).
    per_lambda: Vec<[Real; 3]>,
    cells: Vec<Cell>,
    z0: Real,
    toe0: Real,
}

/// What depends on both λ and rack.
#[derive(Debug, Clone, Copy, Default)]
struct Cell {
    rho_deg: Real,
    wheel_center: Point3,
    spin_axis: Vector3,
    camber_deg: Real,
    toe_deg: Real,
}

impl Surface {
    /// Solves every grid point in closed form: τ and the kingpin once per λ, then ρ per rack.
    pub fn compute(corner: &Corner, lambdas_deg: &[Real], racks: &[Real]) -> Result<Surface, PoseError> {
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
        let n_lambda = arms.len();
        let unreachable = std::sync::atomic::AtomicBool::new(false);
        let cell = |i: usize| {
            let Some(w) = corner.wheel(&arms[i % n_lambda].0, racks[i / n_lambda]) else {
                unreachable.store(true, std::sync::atomic::Ordering::Relaxed);
                return Cell::default();
            };
            Cell {
                rho_deg: deg(w.rho),
                wheel_center: w.wheel_center,
                spin_axis: w.spin_axis.into_inner(),
                camber_deg: camber_deg(&w.spin_axis),
                toe_deg: toe_deg(&w.spin_axis),
            }
        };
        let mut cells = Vec::new();
        (0..n_lambda * racks.len()).into_par_iter().map(cell).collect_into_vec(&mut cells);
        if unreachable.into_inner() {
            // A grid point beyond the reachable interval: name it, with the range.
            let i = (0..cells.len()).find(|&i| corner.wheel(&arms[i % n_lambda].0, racks[i / n_lambda]).is_none()).unwrap_or(0);
            let (rack, lambda) = (racks[i / n_lambda], arms[i % n_lambda].0.lambda);
            return Err(corner.pose(lambda, rack).err().unwrap_or(PoseError::Lambda {
                lambda_deg: deg(lambda),
                rack,
                min_deg: deg(lambda),
                max_deg: deg(lambda),
            }));
        }
        let per_lambda = arms.iter().map(|(a, caster, kpi)| [deg(a.tau), *caster, *kpi]).collect();
        Ok(Surface { lambdas_deg: lambdas_deg.to_vec(), racks: racks.to_vec(), per_lambda, cells, z0, toe0 })
    }

    /// The number of grid points.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Point `i` in output order (by rack, then λ).
    pub fn point(&self, i: usize) -> SurfacePoint {
        let n = self.lambdas_deg.len();
        let (il, ir) = (i % n, i / n);
        let c = &self.cells[i];
        let [tau_deg, caster_deg, kpi_deg] = self.per_lambda[il];
        SurfacePoint {
            lambda_deg: self.lambdas_deg[il],
            rack_mm: self.racks[ir],
            tau_deg,
            rho_deg: c.rho_deg,
            wheel_center: c.wheel_center,
            travel_mm: c.wheel_center.z - self.z0,
            spin_axis: c.spin_axis,
            camber_deg: c.camber_deg,
            toe_deg: c.toe_deg,
            steer_deg: self.toe0 - c.toe_deg,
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

impl Table for Surface {
    fn header(&self) -> Vec<&'static str> {
        SURFACE_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.cells.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        let p = self.point(i);
        out.extend(
            [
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
            ]
            .map(Some),
        );
    }
}
