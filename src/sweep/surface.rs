//! The seed's kinematic surface: W, the spin axis and the wheel angles over a (λ, rack) grid.

use super::table::Table;
use crate::design::Axle;
use crate::kinematics::{camber_deg, caster_deg, kpi_deg, toe_deg, ArmPose, Corner, PoseError};
use crate::math::{deg, rad, Point3, Real, Vector3};
use rayon::prelude::*;

/// One grid point of the surface.
#[derive(Debug, Clone, Copy)]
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

/// Column names of the surface, in output order.
pub const SURFACE_COLUMNS: [&str; 16] = [
    "lambda_deg",
    "rack_mm",
    "tau_deg",
    "rho_deg",
    "wheel_center_x_mm",
    "wheel_center_y_mm",
    "wheel_center_z_mm",
    "travel_mm",
    "spin_axis_x",
    "spin_axis_y",
    "spin_axis_z",
    "camber_deg",
    "toe_deg",
    "steer_deg",
    "caster_deg",
    "kpi_deg",
];

/// The surface on a λ × rack grid; points ordered by rack, then λ.
#[derive(Debug, Clone)]
pub struct Surface {
    pub lambdas_deg: Vec<Real>,
    pub racks: Vec<Real>,
    pub points: Vec<SurfacePoint>,
}

impl Surface {
    /// Solves every grid point in closed form: τ and the kingpin once per λ, then ρ per rack.
    pub fn compute(corner: &Corner, lambdas_deg: &[Real], racks: &[Real]) -> Result<Surface, PoseError> {
        if let Some(&rack) = racks.iter().find(|&&r| corner.axle == Axle::Rear && r != 0.0) {
            return Err(PoseError::RackOnRear { rack });
        }
        let arms: Vec<ArmPose> = lambdas_deg.par_iter().map(|&l| corner.arms(rad(l))).collect::<Result<_, _>>()?;
        // (The arms solve on their own branch far beyond the reachable range; the check below is
        // what decides.)
        let design = corner.design_pose();
        let (z0, toe0) = (design.wheel_center.z, toe_deg(&design.spin_axis));
        // Only the λ interval connected to the design position counts as reachable.
        let ranges = racks
            .par_iter()
            .map(|&rack| corner.lambda_range(rack).ok_or(()).or_else(|_| corner.at_rack(rack).map(|_| (0.0, 0.0))))
            .collect::<Result<Vec<_>, _>>()?;
        let points = racks
            .par_iter()
            .zip(ranges.par_iter())
            .flat_map_iter(|(&rack, &(lo, hi))| {
                arms.iter().map(move |a| {
                    let outside = || PoseError::Lambda { lambda_deg: deg(a.lambda), rack, min_deg: deg(lo), max_deg: deg(hi) };
                    if a.lambda < lo || a.lambda > hi {
                        return Err(outside());
                    }
                    let p = corner.knuckle(a, rack).ok_or_else(outside)?;
                    let toe = toe_deg(&p.spin_axis);
                    Ok(SurfacePoint {
                        lambda_deg: deg(p.lambda),
                        rack_mm: rack,
                        tau_deg: deg(p.tau),
                        rho_deg: deg(p.rho),
                        wheel_center: p.wheel_center,
                        travel_mm: p.wheel_center.z - z0,
                        spin_axis: p.spin_axis.into_inner(),
                        camber_deg: camber_deg(&p.spin_axis),
                        toe_deg: toe,
                        steer_deg: toe0 - toe,
                        caster_deg: caster_deg(&p.kingpin),
                        kpi_deg: kpi_deg(&p.kingpin),
                    })
                })
            })
            .collect::<Result<Vec<_>, PoseError>>()?;
        Ok(Surface { lambdas_deg: lambdas_deg.to_vec(), racks: racks.to_vec(), points })
    }

    /// The point at grid indices (λ index, rack index).
    pub fn at(&self, i_lambda: usize, i_rack: usize) -> &SurfacePoint {
        &self.points[i_rack * self.lambdas_deg.len() + i_lambda]
    }
}

impl Table for Surface {
    fn header(&self) -> Vec<&'static str> {
        SURFACE_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.points.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        let p = &self.points[i];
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
