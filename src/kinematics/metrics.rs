//! Every quantity of SPEC §3 at a pose, with exactly its definition and sign.
//!
//! Derivatives with respect to travel hold the rack: along the seed's λ at fixed rack,
//! d/dtravel = (d/dλ) / (dW_z/dλ), by fourth-order central differences of the closed form (one-sided
//! second order at the edge of the reachable range).

use super::actuation::{ActuationMetrics, PartRates};
use super::corner::{Corner, Pose, PoseError};
use crate::design::Axle;
use crate::math::{deg, up, Point3, Real, UnitVector3, Vector3};

/// The wheel's ground geometry at one pose.
#[derive(Debug, Clone, Copy)]
pub struct Ground {
    /// C, the lowest point of the wheel's circle.
    pub contact: Point3,
    /// h = unit(a × ẑ), the wheel's heading.
    pub heading: Vector3,
    /// l = ẑ × h, horizontal, outboard.
    pub lateral: Vector3,
    /// G, where the kingpin line meets the ground.
    pub kingpin_ground: Point3,
}

/// Contact point, heading and kingpin ground point of a pose.
pub fn ground(pose: &Pose, radius: Real) -> Ground {
    let a = pose.spin_axis.into_inner();
    let down_in_plane = -(up() - a * a.z).normalize();
    let contact = pose.wheel_center + down_in_plane * radius;
    let heading = a.cross(&up()).normalize();
    let lateral = up().cross(&heading);
    let k = pose.kingpin.into_inner();
    let kingpin_ground = pose.lower_ball + k * ((contact.z - pose.lower_ball.z) / k.z);
    Ground { contact, heading, lateral, kingpin_ground }
}

/// camber = −asin(a_z), degrees: positive with the wheel's top leaning outboard.
pub fn camber_deg(a: &UnitVector3) -> Real {
    deg(-a.z.clamp(-1.0, 1.0).asin())
}

/// toe = atan2(a_x, a_y), degrees: positive toe-in.
pub fn toe_deg(a: &UnitVector3) -> Real {
    deg(a.x.atan2(a.y))
}

/// caster = atan2(−k_x, k_z), degrees: positive with the kingpin's top rearward.
pub fn caster_deg(k: &UnitVector3) -> Real {
    deg((-k.x).atan2(k.z))
}

/// KPI = atan2(−k_y, k_z), degrees: positive with the kingpin's top inboard.
pub fn kpi_deg(k: &UnitVector3) -> Real {
    deg((-k.y).atan2(k.z))
}

/// All of SPEC §3 (and the extras engineers expect beside it) at one pose.
#[derive(Debug, Clone, Copy)]
pub struct Metrics {
    pub pose: Pose,
    pub travel_mm: Real,
    pub rack_mm: Real,
    pub lambda_deg: Real,
    pub tau_deg: Real,
    pub rho_deg: Real,
    pub wheel_center: Point3,
    pub camber_deg: Real,
    pub toe_deg: Real,
    pub steer_deg: Real,
    pub caster_deg: Real,
    pub kpi_deg: Real,
    pub scrub_radius_mm: Real,
    /// Along the wheel's ground line (the ground-plane trail).
    pub trail_mm: Real,
    /// trail · cos(caster): the lever arm normal to the kingpin, which some tools call mechanical trail.
    pub trail_normal_mm: Real,
    pub contact: Point3,
    pub kingpin_offset_wc_mm: Real,
    pub camber_gain_deg_per_mm: Real,
    pub bump_steer_deg_per_mm: Real,
    pub roll_center_z_mm: Real,
    pub roll_center_geometric_z_mm: Real,
    pub anti_dive_pct: Option<Real>,
    pub anti_squat_pct: Option<Real>,
    pub ackermann_pct: Option<Real>,
    /// d steer / d rack, travel held (front).
    pub steer_ratio_deg_per_mm: Option<Real>,
    pub half_track_change_mm: Real,
    pub wheelbase_change_mm: Real,
    pub spin_axis: Vector3,
    pub upper_ball: Point3,
    pub lower_ball: Point3,
    pub tie_rod_outer: Point3,
    pub tie_rod_inner: Point3,
    /// The spring and damper (SPEC §5), when the design has them.
    pub actuation: Option<ActuationMetrics>,
}

/// Finite-difference weights: (offset in steps, weight); divide by the step.
const CENTRAL: [(Real, Real); 4] = [(-2.0, 1.0 / 12.0), (-1.0, -8.0 / 12.0), (1.0, 8.0 / 12.0), (2.0, -1.0 / 12.0)];
const FORWARD: [(Real, Real); 3] = [(0.0, -1.5), (1.0, 2.0), (2.0, -0.5)];
const BACKWARD: [(Real, Real); 3] = [(0.0, 1.5), (-1.0, -2.0), (-2.0, 0.5)];

/// Poses around a pose along one coordinate, with the weights of a first derivative.
struct Stencil {
    poses: Vec<(Real, Pose)>,
}

impl Stencil {
    /// Around `x` with step `h`, posing by `at`; falls back to one-sided stencils near an edge.
    fn new(x: Real, h: Real, at: impl Fn(Real) -> Option<Pose>) -> Option<Stencil> {
        for scheme in [&CENTRAL[..], &FORWARD[..], &BACKWARD[..]] {
            let poses: Option<Vec<(Real, Pose)>> = scheme.iter().map(|&(o, w)| at(x + o * h).map(|p| (w / h, p))).collect();
            if let Some(poses) = poses {
                return Some(Stencil { poses });
            }
        }
        None
    }

    fn d(&self, f: impl Fn(&Pose) -> Real) -> Real {
        self.poses.iter().map(|(w, p)| w * f(p)).sum()
    }

    fn dv(&self, f: impl Fn(&Pose) -> Vector3) -> Vector3 {
        self.poses.iter().map(|(w, p)| f(p) * *w).sum()
    }
}

/// λ step for travel derivatives (rad) and rack step (mm): small enough that the fourth-order
/// truncation is far below 1e-8 relative, large enough that rounding is too.
const H_LAMBDA: Real = 1e-4;
const H_RACK: Real = 1e-2;

impl Metrics {
    /// The same metrics labelled with the travel that was asked for: W_z is solved to it to the
    /// last bit, but W_z − W_z(design) in floating point may differ from it in the last digits
    /// (SPEC §3: `travel_mm` is the requested value).
    pub fn at_travel(mut self, travel: Real) -> Metrics {
        self.travel_mm = travel;
        self
    }
}

impl Corner {
    /// Every quantity at wheel travel `travel` (mm) and `rack` (mm).
    pub fn metrics_at(&self, travel: Real, rack: Real) -> Result<Metrics, PoseError> {
        let pose = self.pose_at_travel(travel, rack)?;
        Ok(self.metrics(&pose).at_travel(travel))
    }

    /// Heading angle (rad, positive to the left) of the left wheel at (travel, rack).
    fn heading_rad_at(&self, travel: Real, rack: Real) -> Result<Real, PoseError> {
        let a = self.pose_at_travel(travel, rack)?.spin_axis;
        Ok(-a.x.atan2(a.y))
    }

    /// Every quantity at a pose.
    pub fn metrics(&self, pose: &Pose) -> Metrics {
        let g = ground(pose, self.radius);
        let design = self.design_pose();
        let g0 = ground(design, self.radius);
        let travel = pose.wheel_center.z - design.wheel_center.z;
        let toe = toe_deg(&pose.spin_axis);
        let camber = camber_deg(&pose.spin_axis);
        let caster = caster_deg(&pose.kingpin);
        let k = pose.kingpin.into_inner();
        let kp_at_w = pose.lower_ball + k * ((pose.wheel_center.z - pose.lower_ball.z) / k.z);
        let trail = (g.kingpin_ground - g.contact).dot(&g.heading);

        // Along λ, rack held.
        let along = Stencil::new(pose.lambda, H_LAMBDA, |l| self.pose(l, pose.rack).ok());
        let p_design = pose.knuckle.inverse_transform_point(&g.contact);
        let (camber_gain, bump_steer, v_contact, v_wheel) = match &along {
            Some(s) => {
                let dz = s.d(|p| p.wheel_center.z);
                (
                    s.d(|p| camber_deg(&p.spin_axis)) / dz,
                    s.d(|p| toe_deg(&p.spin_axis)) / dz,
                    s.dv(|p| p.knuckle_point(p_design).coords) / dz,
                    s.dv(|p| p.wheel_center.coords) / dz,
                )
            }
            None => (0.0, 0.0, Vector3::z(), Vector3::z()),
        };
        let roll_center = g.contact.y * v_contact.y / v_contact.z;

        let actuation = self.actuation().zip(pose.actuation).map(|(linkage, at)| {
            let rates = match &along {
                Some(s) => {
                    let dz = s.d(|p| p.wheel_center.z);
                    let joint = linkage.part_joint0();
                    PartRates { lambda: 1.0 / dz, tau: s.d(|p| p.tau) / dz, knuckle_joint: s.dv(|p| p.knuckle_point(joint).coords) / dz }
                }
                None => PartRates::default(),
            };
            linkage.metrics(&at, &rates)
        });

        let vehicle = self.vehicle;
        let (anti_dive, anti_squat) = match (self.axle, vehicle) {
            (Axle::Front, Some(v)) => {
                (Some(100.0 * (v_contact.x / v_contact.z) * v.wheelbase / v.cg_height * v.brake_front_fraction), None)
            }
            (Axle::Rear, Some(v)) => (None, Some(100.0 * (-v_wheel.x / v_wheel.z) * v.wheelbase / v.cg_height)),
            _ => (None, None),
        };

        let steer_ratio = (self.axle == Axle::Front).then(|| {
            // d steer/d rack at fixed travel = ∂s/∂r − ∂s/∂λ · (∂W_z/∂r)/(∂W_z/∂λ).
            let across = Stencil::new(pose.rack, H_RACK, |r| self.pose(pose.lambda, r).ok());
            match (&along, across) {
                (Some(al), Some(ac)) => {
                    let steer = |p: &Pose| -toe_deg(&p.spin_axis);
                    ac.d(steer) - al.d(steer) * ac.d(|p| p.wheel_center.z) / al.d(|p| p.wheel_center.z)
                }
                _ => 0.0,
            }
        });

        let ackermann = match (self.axle, vehicle) {
            (Axle::Front, Some(v)) => self.ackermann_pct(travel, pose.rack, 2.0 * g0.contact.y / v.wheelbase),
            _ => None,
        };

        Metrics {
            pose: *pose,
            travel_mm: travel,
            rack_mm: pose.rack,
            lambda_deg: deg(pose.lambda),
            tau_deg: deg(pose.tau),
            rho_deg: deg(pose.rho),
            wheel_center: pose.wheel_center,
            camber_deg: camber,
            toe_deg: toe,
            steer_deg: toe_deg(&design.spin_axis) - toe,
            caster_deg: caster,
            kpi_deg: kpi_deg(&pose.kingpin),
            scrub_radius_mm: (g.contact - g.kingpin_ground).dot(&g.lateral),
            trail_mm: trail,
            trail_normal_mm: trail * caster.to_radians().cos(),
            contact: g.contact,
            kingpin_offset_wc_mm: (pose.wheel_center - kp_at_w).dot(&g.lateral),
            camber_gain_deg_per_mm: camber_gain,
            bump_steer_deg_per_mm: bump_steer,
            roll_center_z_mm: roll_center,
            roll_center_geometric_z_mm: self.geometric_roll_center(pose, &g.contact),
            anti_dive_pct: anti_dive,
            anti_squat_pct: anti_squat,
            ackermann_pct: ackermann,
            steer_ratio_deg_per_mm: steer_ratio,
            half_track_change_mm: g.contact.y - g0.contact.y,
            wheelbase_change_mm: g.contact.x - g0.contact.x,
            spin_axis: pose.spin_axis.into_inner(),
            upper_ball: pose.upper_ball,
            lower_ball: pose.lower_ball,
            tie_rod_outer: pose.tie_rod_outer,
            tie_rod_inner: pose.tie_rod_inner,
            actuation,
        }
    }

    /// v = dP/d travel (rack held) of the knuckle point P that sits at the contact point in `pose`:
    /// the velocity `roll_center_z_mm` uses, by the same stencil; `None` where λ has no stencil.
    pub fn contact_velocity(&self, pose: &Pose) -> Option<Vector3> {
        let s = Stencil::new(pose.lambda, H_LAMBDA, |l| self.pose(l, pose.rack).ok())?;
        let p_design = pose.knuckle.inverse_transform_point(&ground(pose, self.radius).contact);
        Some(s.dv(|p| p.knuckle_point(p_design).coords) / s.d(|p| p.wheel_center.z))
    }

    /// The front-view instant centre from the arm planes (each holds its pivot axis and ball
    /// joint), cut at x = C_x; the line C→IC meets y = 0 at the returned height above C_z.
    fn geometric_roll_center(&self, pose: &Pose, c: &Point3) -> Real {
        let (upper, lower) = self.arm_frames();
        let plane = |f: &super::frames::ArmFrame, ball: Point3| {
            let n = f.axes.column(0).cross(&(ball - f.origin)).normalize();
            (n, n.dot(&f.origin.coords))
        };
        let (nu, cu) = plane(upper, pose.upper_ball);
        let (nl, cl) = plane(lower, pose.lower_ball);
        let det = nu.y * nl.z - nu.z * nl.y;
        if det.abs() < 1e-12 {
            // Parallel in front view: the line through C along them.
            return c.y * nu.y / nu.z;
        }
        let (ru, rl) = (cu - nu.x * c.x, cl - nl.x * c.x);
        let ic_y = (ru * nl.z - nu.z * rl) / det;
        let ic_z = (nu.y * rl - ru * nl.y) / det;
        (ic_z - c.z) * (-c.y) / (ic_y - c.y)
    }

    /// Ackermann % at (travel, rack); `track_over_wheelbase` = 2·C_y(design) / wheelbase.
    ///
    /// Steer angles are the wheels' heading change from rack 0 *at the same travel*, so that bump
    /// steer (equal and opposite on the two sides) is not mistaken for steering. The right wheel is
    /// the mirror of the left at −rack, so its steer (positive turning left) is −δ_L(−rack). At
    /// rack 0 the ratio is 0/0 and we give its limit, 100 · δ_L″ / (δ_L′² · track/wheelbase)
    /// (radians, derivatives along the rack, travel held).
    fn ackermann_pct(&self, travel: Real, rack: Real, track_over_wheelbase: Real) -> Option<Real> {
        let straight = self.heading_rad_at(travel, 0.0).ok()?;
        let steer = |r: Real| self.heading_rad_at(travel, r).ok().map(|h| h - straight);
        let limit = || {
            // Central differences at h and h/2, Richardson-extrapolated (O(h⁴)): a step of 1 mm
            // keeps the rounding of δ″ near 1e-16/h² (the design sensitivities difference this
            // value again); 0.05 mm where ±1 mm of rack is out of reach.
            let s0 = steer(0.0)?;
            let diffs = |h: Real| Some(((steer(h)? - steer(-h)?) / (2.0 * h), (steer(h)? - 2.0 * s0 + steer(-h)?) / (h * h)));
            let (d1, d2) = match (diffs(1.0), diffs(0.5)) {
                (Some((a1, a2)), Some((b1, b2))) => ((4.0 * b1 - a1) / 3.0, (4.0 * b2 - a2) / 3.0),
                _ => diffs(0.05)?,
            };
            Some(100.0 * d2 / (d1 * d1 * track_over_wheelbase))
        };
        if rack.abs() < 1e-9 {
            return limit();
        }
        let left = steer(rack)?;
        let right = -steer(-rack)?;
        let (inner, outer) = if left + right >= 0.0 { (left, right) } else { (-right, -left) };
        let ideal = outer.sin().atan2(outer.cos() - outer.sin() * track_over_wheelbase);
        let den = ideal - outer;
        if den.abs() < 1e-12 {
            return limit();
        }
        Some(100.0 * (inner - outer) / den)
    }
}
