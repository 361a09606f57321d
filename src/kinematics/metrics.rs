//! Every quantity of docs/columns.md at a pose, with exactly its definition and sign.
//!
//! Derivatives with respect to travel hold the rack, those with respect to the rack hold the travel:
//! both exact, from the velocity analysis of the closed form (src/kinematics/velocity.rs), not by
//! re-solving the pose.

use super::actuation::{ActuationMetrics, PartRates};
use super::corner::{Corner, Pose, PoseError};
use super::reach::RackSlice;
use super::velocity::{camber_rate_deg, toe_curvature_deg, toe_rate_deg, PoseRates, RackCurvature};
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

/// All of docs/columns.md (and the extras engineers expect beside it) at one pose.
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
    /// The knuckle's front-view instant centre (y, z), `None` where ω_x = 0 ([`InstantCentres`]).
    pub front_view_ic: Option<(Real, Real)>,
    /// The knuckle's side-view instant centre (x, z), `None` where ω_y = 0.
    pub side_view_ic: Option<(Real, Real)>,
    /// D·sin(toe), D = `packaging.rim_inner_diameter` or else 2·radius: toe as a length at the rim, + toe-in.
    pub toe_mm: Real,
    /// Front, with `vehicle.drive_front_fraction`.
    pub anti_lift_pct: Option<Real>,
    pub half_track_change_mm: Real,
    pub wheelbase_change_mm: Real,
    pub spin_axis: Vector3,
    pub upper_ball: Point3,
    pub lower_ball: Point3,
    pub tie_rod_outer: Point3,
    pub tie_rod_inner: Point3,
    /// The spring and damper (docs/actuation.md), when the design has them.
    pub actuation: Option<ActuationMetrics>,
    /// Both clearances (docs/packaging.md), when the design has a `packaging` section.
    pub clearance: Option<crate::kinematics::packaging::Clearance>,
}

impl Metrics {
    /// The same metrics labelled with the travel that was asked for: W_z is solved to it to the
    /// last bit, but W_z − W_z(design) in floating point may differ from it in the last digits
    /// (docs/columns.md: `travel_mm` is the requested value).
    pub fn at_travel(mut self, travel: Real) -> Metrics {
        self.travel_mm = travel;
        self
    }
}

/// A view's rotation is taken as zero (its instant centre at infinity, the column empty) where
/// |ω| ≤ this × |v| per mm: a swing arm of over 1e9 mm, ω = 0 to rounding (a parallelogram
/// linkage in that view).
pub const SWING_ARM_LIMIT_MM: Real = 1e9;

/// The knuckle's instant centres in front and side view, from the velocity v of the knuckle point
/// at C and the knuckle's angular velocity ω (both per mm of travel): a knuckle point P moves at
/// ω × (P − IC) in a view, so in front view (y, z) = C + (−v_z/ω_x, v_y/ω_x) and in side view
/// (x, z) = C + (v_z/ω_y, −v_x/ω_y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InstantCentres {
    pub front_view: Option<(Real, Real)>,
    pub side_view: Option<(Real, Real)>,
}

impl InstantCentres {
    pub fn new(c: &Point3, v: &Vector3, omega: &Vector3) -> InstantCentres {
        let turns = |w: Real| w.abs() * SWING_ARM_LIMIT_MM > v.norm();
        InstantCentres {
            front_view: turns(omega.x).then(|| (c.y - v.z / omega.x, c.z + v.y / omega.x)),
            side_view: turns(omega.y).then(|| (c.x + v.z / omega.y, c.z - v.x / omega.y)),
        }
    }
}

/// One of Ackermann's partner wheels at a travel: λ as [`RackSlice::pose_at_travel`] finds it
/// there (so that a sweep's own row at that rack is the same pose to the bit), and its heading
/// −atan2(a_x, a_y), rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PartnerWheel {
    pub lambda: Real,
    pub heading: Real,
}

/// Ackermann's partner wheels of a pose at (travel, rack): at rack 0 and at −rack, `None` where
/// there is no pose. Each depends only on (travel, its rack), never on where a solve started, so
/// that a sweep can take them from a table (the `sweep` module) and get the numbers
/// [`Corner::metrics_at`] gives, to the bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Partners {
    pub straight: Option<PartnerWheel>,
    pub opposite: Option<PartnerWheel>,
}

/// The wheel's heading −atan2(a_x, a_y) (rad) for spin axis `a`.
fn heading(a: &Vector3) -> Real {
    -a.x.atan2(a.y)
}

impl RackSlice<'_> {
    /// This slice's wheel at `travel` as an Ackermann partner; `None` where there is no pose.
    pub(crate) fn partner_wheel(&self, travel: Real) -> Option<PartnerWheel> {
        let (lambda, a) = self.wheel_at_travel(travel)?;
        Some(PartnerWheel { lambda, heading: heading(&a) })
    }
}

impl Corner {
    /// Every quantity at wheel travel `travel` (mm) and `rack` (mm).
    pub fn metrics_at(&self, travel: Real, rack: Real) -> Result<Metrics, PoseError> {
        let pose = self.pose_at_travel(travel, rack)?;
        let partners = self.needs_partners(rack).then(|| self.partners_at(travel, rack));
        Ok(self.metrics_with(&pose, partners.as_ref()).at_travel(travel))
    }

    /// Whether a pose at `rack` has an Ackermann % that needs partner wheels (front with a
    /// vehicle, rack ≠ 0).
    pub(crate) fn needs_partners(&self, rack: Real) -> bool {
        self.axle == Axle::Front && self.vehicle.is_some() && rack.abs() >= 1e-9
    }

    /// Ackermann's partner wheels at (travel, rack), solved.
    pub(crate) fn partners_at(&self, travel: Real, rack: Real) -> Partners {
        let wheel = |r: Real| self.at_rack(r).ok()?.partner_wheel(travel);
        Partners { straight: wheel(0.0), opposite: wheel(-rack) }
    }

    /// Every quantity at a pose.
    pub fn metrics(&self, pose: &Pose) -> Metrics {
        self.metrics_with(pose, None)
    }

    /// [`Corner::metrics`] with Ackermann's partner wheels (rack 0 and −rack) at hand, as a sweep
    /// holds them; solved at the pose's travel where `None` (and the pose needs them).
    pub(crate) fn metrics_with(&self, pose: &Pose, partners: Option<&Partners>) -> Metrics {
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

        // Exact rates (src/kinematics/velocity.rs): along the travel with the rack held, and along
        // the rack with the travel held.
        // Ackermann at rack 0 needs the curvature along the rack too: the same factored equations.
        let limit_of_ackermann = self.axle == Axle::Front && self.vehicle.is_some() && !self.needs_partners(pose.rack);
        let along_rack = if limit_of_ackermann { self.rates_along_rack(pose) } else { None };
        let rates = match along_rack {
            Some((r, _)) => Some(r),
            None => self.rates(pose),
        };
        let a = pose.spin_axis.into_inner();
        let (camber_gain, bump_steer, v_contact, v_wheel) = match &rates {
            Some(r) => {
                let da = r.travel.direction(&a);
                (camber_rate_deg(&a, &da), toe_rate_deg(&a, &da), r.travel.point(g.contact), r.travel.point(pose.wheel_center))
            }
            None => (0.0, 0.0, Vector3::z(), Vector3::z()),
        };
        let roll_center = g.contact.y * v_contact.y / v_contact.z;
        let centres = rates.map(|r| InstantCentres::new(&g.contact, &v_contact, &r.travel.omega));

        let actuation = self.actuation().zip(pose.actuation).map(|(linkage, at)| {
            let rates = match &rates {
                Some(r) => PartRates::of(&r.travel, &at),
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
        // The drive torque is reacted by the chassis (inboard drive shafts): v at W, as anti-squat.
        let anti_lift = match (self.axle, vehicle.and_then(|v| v.drive_front_fraction.map(|d| (v, d)))) {
            (Axle::Front, Some((v, drive))) => Some(100.0 * (v_wheel.x / v_wheel.z) * v.wheelbase / v.cg_height * drive),
            _ => None,
        };

        // d steer / d rack at fixed travel, steer = toe(design) − toe.
        let steer_ratio = (self.axle == Axle::Front).then(|| rates.map_or(0.0, |r| -toe_rate_deg(&a, &r.rack.direction(&a))));

        let ackermann = match (self.axle, vehicle) {
            (Axle::Front, Some(v)) => {
                let solved;
                let partners = match partners {
                    Some(p) => Some(p),
                    None if self.needs_partners(pose.rack) => {
                        solved = self.partners_at(travel, pose.rack);
                        Some(&solved)
                    }
                    None => None,
                };
                self.ackermann_pct(pose, along_rack.as_ref(), 2.0 * g0.contact.y / v.wheelbase, partners)
            }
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
            front_view_ic: centres.and_then(|c| c.front_view),
            side_view_ic: centres.and_then(|c| c.side_view),
            toe_mm: self.packaging.map_or(2.0 * self.radius, |p| p.sizes.rim_inner_diameter) * toe.to_radians().sin(),
            anti_lift_pct: anti_lift.filter(|_| rates.is_some()),
            half_track_change_mm: g.contact.y - g0.contact.y,
            wheelbase_change_mm: g.contact.x - g0.contact.x,
            spin_axis: pose.spin_axis.into_inner(),
            upper_ball: pose.upper_ball,
            lower_ball: pose.lower_ball,
            tie_rod_outer: pose.tie_rod_outer,
            tie_rod_inner: pose.tie_rod_inner,
            actuation,
            clearance: self.packaging.map(|p| p.clearance(pose)),
        }
    }

    /// v = dP/d travel (rack held) of the knuckle point P that sits at the contact point in `pose`:
    /// the velocity `roll_center_z_mm` uses, exact (src/kinematics/velocity.rs); `None` where the
    /// travel does not drive the linkage.
    pub fn contact_velocity(&self, pose: &Pose) -> Option<Vector3> {
        Some(self.rates(pose)?.travel.point(ground(pose, self.radius).contact))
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

    /// Ackermann % at `pose`; `track_over_wheelbase` = 2·C_y(design) / wheelbase; `partners`, the
    /// partner wheels at the pose's travel, are needed at rack ≠ 0.
    ///
    /// Steer angles are the wheels' heading change from rack 0 *at the same travel*, so that bump
    /// steer (equal and opposite on the two sides) is not mistaken for steering. The right wheel is
    /// the mirror of the left at −rack, so its steer (positive turning left) is −δ_L(−rack). At
    /// rack 0 the ratio is 0/0 and we give its limit, 100 · δ_L″ / (δ_L′² · track/wheelbase)
    /// (radians, derivatives along the rack, travel held), both exact: δ_L′ from the velocity
    /// analysis, δ_L″ from the acceleration analysis ([`Corner::rates_along_rack`]).
    fn ackermann_pct(
        &self,
        pose: &Pose,
        along_rack: Option<&(PoseRates, RackCurvature)>,
        track_over_wheelbase: Real,
        partners: Option<&Partners>,
    ) -> Option<Real> {
        let limit = |a: &Vector3, (rates, curvature): &(PoseRates, RackCurvature)| {
            let da = rates.rack.direction(a);
            let d1 = -toe_rate_deg(a, &da).to_radians();
            let d2 = -toe_curvature_deg(a, &da, &curvature.direction(&rates.rack, a)).to_radians();
            Some(100.0 * d2 / (d1 * d1 * track_over_wheelbase))
        };
        let a = pose.spin_axis.into_inner();
        let Some(partners) = partners else { return limit(&a, along_rack?) };
        let straight = partners.straight?;
        let left = heading(&a) - straight.heading;
        let right = -(partners.opposite?.heading - straight.heading);
        let (inner, outer) = if left + right >= 0.0 { (left, right) } else { (-right, -left) };
        let ideal = outer.sin().atan2(outer.cos() - outer.sin() * track_over_wheelbase);
        let den = ideal - outer;
        if den.abs() < 1e-12 {
            let p0 = self.pose(straight.lambda, 0.0).ok()?;
            return limit(&p0.spin_axis.into_inner(), &self.rates_along_rack(&p0)?);
        }
        Some(100.0 * (inner - outer) / den)
    }
}
