//! The car's quantities (docs/car.md) from its two corners' closed form: rates at design
//! from the exact travel rates (src/kinematics/velocity.rs), cornering states from the axle in roll
//! (src/kinematics/roll.rs). No finite differences.
//!
//! Roll stiffness at φ = 0 (rack 0). The axle rolls by equal and opposite travel, left −s and
//! right +s; at s = 0 both contact points are at one height, so φ = atan2(ΔC_z, ΔC_y) turns at
//! `dφ/ds = (dC_z,R/ds − dC_z,L/ds)/ΔC_y = 2·c′/t`, with t = 2·C_y the track and c′ = dC_z/d travel
//! of the contact point (the lowest point of the wheel, C_z = W_z − R·√(1 − a_z²), so
//! `c′ = W_z′ + R·a_z·a_z′/√(1 − a_z²)`). Each damper's compression turns at ∓MR per mm of s, so
//! `K_s = 2·k·MR²/(dφ/ds)²`; the bar's twist ψ = β_L − β_R turns at −2·β′ per mm of s, so
//! `K_b = rate·(2·β′/(dφ/ds))²`; the tyres `K_t = k_t·t²/2`. Lengths in mm and angles in radians
//! inside; N·m/deg out.

use super::file::{Car, CarAxle};
use crate::columns::Axle;
use crate::kinematics::{ground, RollError};
use crate::math::{deg, Real};
use std::f64::consts::PI;

/// Standard gravity, m/s² (docs/car.md).
pub const G: Real = 9.80665;

/// N·mm per radian to N·m per degree.
const NMM_PER_RAD_TO_NM_PER_DEG: Real = 1e-3 * PI / 180.0;

/// One axle's quantities at design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleValues {
    pub axle: Axle,
    /// The axle's x: its wheel centre's x at design, mm.
    pub x_mm: Real,
    pub track_mm: Real,
    /// W_z at design, mm.
    pub wheel_center_z_mm: Real,
    /// C_z at design, mm.
    pub contact_z_mm: Real,
    pub static_load_n: Real,
    pub unsprung_kg: Real,
    pub sprung_corner_mass_kg: Real,
    pub motion_ratio: Real,
    pub wheel_rate_n_per_mm: Real,
    pub ride_rate_n_per_mm: Real,
    pub ride_frequency_hz: Real,
    /// roll_center_z_mm at design + C_z − z_g.
    pub roll_center_height_mm: Real,
    /// dφ/ds at φ = 0, rad per mm of s.
    pub roll_rate_rad_per_mm: Real,
    pub roll_stiffness_springs_nm_per_deg: Real,
    pub roll_stiffness_bar_nm_per_deg: Real,
    pub roll_stiffness_tyres_nm_per_deg: Real,
    pub roll_stiffness_nm_per_deg: Real,
    pub lateral_load_transfer_n_per_g: Real,
}

impl AxleValues {
    /// K_s + K_b: the suspension's share, N·m/deg.
    pub fn suspension_stiffness_nm_per_deg(&self) -> Real {
        self.roll_stiffness_springs_nm_per_deg + self.roll_stiffness_bar_nm_per_deg
    }
}

/// One axle in a cornering state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleState {
    /// φ_s, the axle's suspension roll, degrees.
    pub roll_deg: Real,
    pub camber_ground_outer_deg: Real,
    pub camber_ground_inner_deg: Real,
    pub roll_steer_deg: Real,
    /// Above the ground line at φ_s; `None` where the two sides' lines are parallel.
    pub roll_center_height_mm: Option<Real>,
    pub load_outer_n: Real,
    pub load_inner_n: Real,
}

impl AxleState {
    /// Whether the inner wheel lifts (its load ≤ 0).
    pub fn wheel_lift(&self) -> bool {
        self.load_inner_n <= 0.0
    }
}

/// The car at one steady lateral acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorneringState {
    pub lateral_g: Real,
    /// φ, degrees.
    pub body_roll_deg: Real,
    pub front: AxleState,
    pub rear: AxleState,
}

/// Every docs/car.md quantity of a car.
#[derive(Debug, Clone, PartialEq)]
pub struct CarValues {
    pub wheelbase_mm: Real,
    pub front_mass_fraction: Real,
    pub sprung_mass_kg: Real,
    pub sprung_cg_x_mm: Real,
    pub sprung_cg_z_mm: Real,
    pub ground_z_mm: Real,
    pub roll_axis_height_mm: Real,
    pub roll_moment_arm_mm: Real,
    pub roll_gradient_deg_per_g: Real,
    pub lltd_front_pct: Real,
    pub front: AxleValues,
    pub rear: AxleValues,
    pub states: Vec<CorneringState>,
}

impl CarValues {
    /// The axle's values.
    pub fn axle(&self, axle: Axle) -> &AxleValues {
        match axle {
            Axle::Front => &self.front,
            Axle::Rear => &self.rear,
        }
    }
}

/// Why a car has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CarError {
    /// The closed form has no rate at design (a dead centre).
    #[error("the {0} corner has no travel rate at design (a dead centre of its linkage)")]
    NoRate(&'static str),
    /// The roll stiffness cannot hold the sprung mass's overturning moment.
    #[error(
        "the roll stiffness (front {front:.3} + rear {rear:.3} N·m/deg) cannot hold the sprung mass's roll moment \
         (m_s·g·h = {moment:.3} N·m per rad, {moment_deg:.3} N·m/deg): the body has no steady roll"
    )]
    Unstable { front: Real, rear: Real, moment: Real, moment_deg: Real },
    /// A cornering state's roll is beyond an axle's reach.
    #[error("at {lateral_g} g the {axle} axle would roll {roll_deg:.4}°: {source}")]
    Roll { lateral_g: Real, axle: &'static str, roll_deg: Real, source: RollError },
}

/// The bar's part at design: its rate (N·m per degree of twist) and its lever's rate dβ/d travel
/// (rad/mm, exact: src/kinematics/arb.rs); `None` for a corner without a bar.
fn bar(axle: Axle, a: &CarAxle) -> Result<Option<(Real, Real)>, CarError> {
    let corner = &a.corner;
    let Some(bar) = corner.bar() else { return Ok(None) };
    let lever = corner.bar_lever(corner.design_pose()).ok_or(CarError::NoRate(axle.as_str()))?;
    Ok(Some((bar.rate_nm_per_rad() * PI / 180.0, lever.lever_rate)))
}

/// The static quantities of one axle that need only its corner (the mass shares come later).
fn axle_geometry(axle: Axle, a: &CarAxle) -> Result<AxleValues, CarError> {
    let name = axle.as_str();
    let corner = &a.corner;
    let pose = corner.design_pose();
    let metrics = corner.metrics(pose);
    let act = metrics.actuation.ok_or(CarError::NoRate(name))?;
    let spec = corner.actuation().map(|l| l.spec).ok_or(CarError::NoRate(name))?;
    // Both are there: the car file's check asked for them.
    let (spring, tyre) = (spec.spring_rate_n_per_mm.unwrap_or(0.0), spec.tyre_rate_n_per_mm.unwrap_or(0.0));
    let rates = corner.rates(pose).ok_or(CarError::NoRate(name))?.travel;
    let c = ground(pose, corner.radius).contact;
    let a_spin = pose.spin_axis.into_inner();
    let da = rates.direction(&a_spin);
    let w_rate = rates.point(pose.wheel_center).z;
    let contact_rate = w_rate + corner.radius * a_spin.z * da.z / (1.0 - a_spin.z * a_spin.z).sqrt();
    let track = 2.0 * c.y;
    let roll_rate = 2.0 * contact_rate / track;
    if !(roll_rate.is_finite() && roll_rate != 0.0) {
        return Err(CarError::NoRate(name));
    }
    let mr = act.motion_ratio;
    let springs = 2.0 * spring * mr * mr / (roll_rate * roll_rate) * NMM_PER_RAD_TO_NM_PER_DEG;
    let bar = match bar(axle, a)? {
        Some((rate, lever)) => {
            let twist = 2.0 * lever / roll_rate;
            rate * twist * twist
        }
        None => 0.0,
    };
    let tyres = tyre * track * track / 2.0 * NMM_PER_RAD_TO_NM_PER_DEG;
    let suspension = springs + bar;
    if !(suspension > 0.0 && suspension.is_finite()) {
        return Err(CarError::NoRate(name));
    }
    let wheel_rate = spring * mr * mr;
    Ok(AxleValues {
        axle,
        x_mm: pose.wheel_center.x,
        track_mm: track,
        wheel_center_z_mm: pose.wheel_center.z,
        contact_z_mm: c.z,
        static_load_n: 0.0,
        unsprung_kg: 0.0,
        sprung_corner_mass_kg: 0.0,
        motion_ratio: mr,
        wheel_rate_n_per_mm: wheel_rate,
        ride_rate_n_per_mm: wheel_rate * tyre / (wheel_rate + tyre),
        ride_frequency_hz: 0.0,
        roll_center_height_mm: metrics.roll_center_z_mm + c.z,
        roll_rate_rad_per_mm: roll_rate,
        roll_stiffness_springs_nm_per_deg: springs,
        roll_stiffness_bar_nm_per_deg: bar,
        roll_stiffness_tyres_nm_per_deg: tyres,
        roll_stiffness_nm_per_deg: suspension * tyres / (suspension + tyres),
        lateral_load_transfer_n_per_g: 0.0,
    })
}

/// Every docs/car.md quantity of `car` at the lateral accelerations `lateral_g` (g).
pub fn solve(car: &Car, lateral_g: &[Real]) -> Result<CarValues, CarError> {
    let mut front = axle_geometry(Axle::Front, &car.front)?;
    let mut rear = axle_geometry(Axle::Rear, &car.rear)?;
    let m = &car.mass;
    front.unsprung_kg = m.unsprung_front_kg;
    rear.unsprung_kg = m.unsprung_rear_kg;
    let l = front.x_mm - rear.x_mm;
    let front_fraction = (m.cg.x - rear.x_mm) / l;
    let weight = m.total_kg * G;
    front.static_load_n = weight * front_fraction / 2.0;
    rear.static_load_n = weight * (1.0 - front_fraction) / 2.0;

    let (uf, ur) = (2.0 * m.unsprung_front_kg, 2.0 * m.unsprung_rear_kg);
    let m_s = m.total_kg - uf - ur;
    let x_s = (m.total_kg * m.cg.x - uf * front.x_mm - ur * rear.x_mm) / m_s;
    let z_s = (m.total_kg * m.cg.z - uf * front.wheel_center_z_mm - ur * rear.wheel_center_z_mm) / m_s;
    let sprung_front = (x_s - rear.x_mm) / l;
    front.sprung_corner_mass_kg = m_s * sprung_front / 2.0;
    rear.sprung_corner_mass_kg = m_s * (1.0 - sprung_front) / 2.0;
    for a in [&mut front, &mut rear] {
        a.ride_frequency_hz = (1000.0 * a.ride_rate_n_per_mm / a.sprung_corner_mass_kg).sqrt() / (2.0 * PI);
    }

    let z_g = 0.5 * (front.contact_z_mm + rear.contact_z_mm);
    front.roll_center_height_mm -= z_g;
    rear.roll_center_height_mm -= z_g;
    let roll_axis = rear.roll_center_height_mm + sprung_front * (front.roll_center_height_mm - rear.roll_center_height_mm);
    let h = z_s - z_g - roll_axis;

    // N·m per radian: the stiffnesses and the sprung mass's roll moment per radian (h in m).
    let per_rad = |k_deg: Real| k_deg * 180.0 / PI;
    let (kf, kr) = (per_rad(front.roll_stiffness_nm_per_deg), per_rad(rear.roll_stiffness_nm_per_deg));
    let moment = m_s * G * h * 1e-3;
    let margin = kf + kr - moment;
    if margin.is_nan() || margin <= 0.0 {
        return Err(CarError::Unstable {
            front: front.roll_stiffness_nm_per_deg,
            rear: rear.roll_stiffness_nm_per_deg,
            moment,
            moment_deg: moment * PI / 180.0,
        });
    }
    let roll_gradient = deg(moment / margin);

    for a in [&mut front, &mut rear] {
        let k = per_rad(a.roll_stiffness_nm_per_deg);
        let other_share = if a.axle == Axle::Front { sprung_front } else { 1.0 - sprung_front };
        a.lateral_load_transfer_n_per_g = m_s * G / a.track_mm * (h * k / margin + other_share * a.roll_center_height_mm)
            + 2.0 * a.unsprung_kg * G * a.wheel_center_z_mm / a.track_mm;
    }
    let lltd = 100.0 * front.lateral_load_transfer_n_per_g / (front.lateral_load_transfer_n_per_g + rear.lateral_load_transfer_n_per_g);

    let states = lateral_g.iter().map(|&g| state(car, &front, &rear, roll_gradient, g)).collect::<Result<Vec<_>, _>>()?;

    Ok(CarValues {
        wheelbase_mm: l,
        front_mass_fraction: front_fraction,
        sprung_mass_kg: m_s,
        sprung_cg_x_mm: x_s,
        sprung_cg_z_mm: z_s,
        ground_z_mm: z_g,
        roll_axis_height_mm: roll_axis,
        roll_moment_arm_mm: h,
        roll_gradient_deg_per_g: roll_gradient,
        lltd_front_pct: lltd,
        front,
        rear,
        states,
    })
}

/// The car at lateral acceleration `g`: the body rolls g·roll_gradient, each axle's suspension its
/// share of it.
fn state(car: &Car, front: &AxleValues, rear: &AxleValues, roll_gradient: Real, g: Real) -> Result<CorneringState, CarError> {
    let body_roll = g * roll_gradient;
    let axle_state = |v: &AxleValues| -> Result<AxleState, CarError> {
        let roll = body_roll * v.roll_stiffness_nm_per_deg / v.suspension_stiffness_nm_per_deg();
        let corner = &car.axle(v.axle).corner;
        let p = corner.roll_point(roll, 0.0).map_err(|source| CarError::Roll {
            lateral_g: g,
            axle: v.axle.as_str(),
            roll_deg: roll,
            source,
        })?;
        // Turning left (g > 0) the right wheel is the outer one.
        let (outer, inner) = if g >= 0.0 {
            (p.camber_ground_right_deg, p.camber_ground_left_deg)
        } else {
            (p.camber_ground_left_deg, p.camber_ground_right_deg)
        };
        let transfer = g.abs() * v.lateral_load_transfer_n_per_g;
        Ok(AxleState {
            roll_deg: roll,
            camber_ground_outer_deg: outer,
            camber_ground_inner_deg: inner,
            roll_steer_deg: p.roll_steer_deg,
            roll_center_height_mm: p.roll_center_height_mm,
            load_outer_n: v.static_load_n + transfer,
            load_inner_n: v.static_load_n - transfer,
        })
    };
    Ok(CorneringState { lateral_g: g, body_roll_deg: body_roll, front: axle_state(front)?, rear: axle_state(rear)? })
}
