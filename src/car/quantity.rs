//! The car's quantities (docs/car.md) by a name the compiler checks: one list makes the id
//! enum, the names, units and definitions, so that a quantity without a value does not build.

/// Where a quantity lives: the whole car, each axle, or a cornering state (each lateral
/// acceleration; of the car or of each axle).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// One value for the car (`axle` = `car`).
    Car,
    /// One value per axle (`front`, `rear`).
    Axle,
    /// One value per lateral acceleration, for the car.
    StateCar,
    /// One value per (lateral acceleration, axle).
    StateAxle,
}

impl Scope {
    /// Whether the quantity is a cornering state (its rows carry `lateral_g`).
    pub fn is_state(self) -> bool {
        matches!(self, Scope::StateCar | Scope::StateAxle)
    }
}

macro_rules! car_catalogue {
    ($($id:ident: $name:literal, $unit:literal, $scope:ident, $definition:literal;)*) => {
        /// A quantity of `wishbone car`, in output order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Quantity {
            $(#[doc = concat!("`", $name, "`.")] $id,)*
        }

        impl Quantity {
            /// Every quantity, in output order.
            pub const ALL: [Quantity; [$($name),*].len()] = [$(Quantity::$id),*];

            /// The name in the `quantity` column and in the car file's `targets`.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Quantity::$id => $name,)*
                }
            }

            /// The unit in the `unit` column ("" for a ratio or a flag).
            pub const fn unit(self) -> &'static str {
                match self {
                    $(Quantity::$id => $unit,)*
                }
            }

            /// Car, axle or cornering state.
            pub const fn scope(self) -> Scope {
                match self {
                    $(Quantity::$id => Scope::$scope,)*
                }
            }

            /// A one-line definition (docs/car.md has the full ones).
            pub const fn definition(self) -> &'static str {
                match self {
                    $(Quantity::$id => $definition,)*
                }
            }
        }
    };
}

car_catalogue! {
    Wheelbase: "wheelbase_mm", "mm", Car, "W_x,front − W_x,rear at design";
    FrontMassFraction: "front_mass_fraction", "", Car, "(cg_x − x_rear)/wheelbase: the front axle's share of the total mass";
    SprungMass: "sprung_mass_kg", "kg", Car, "the total mass less the four unsprung masses";
    SprungCgX: "sprung_cg_x_mm", "mm", Car, "x of the sprung mass's centre (unsprung centres at the wheel centres)";
    SprungCgZ: "sprung_cg_z_mm", "mm", Car, "z of the sprung mass's centre";
    GroundZ: "ground_z_mm", "mm", Car, "z_g, the mean of the front and rear design contact points' z";
    Track: "track_mm", "mm", Axle, "2·C_y at design";
    StaticLoad: "static_load_n", "N", Axle, "one wheel's static load: the total mass's weight shared by cg_x between the axles, halved";
    SprungCornerMass: "sprung_corner_mass_kg", "kg", Axle, "the axle's static share of the sprung mass, halved";
    MotionRatio: "motion_ratio", "", Axle, "d damper_compression / d travel at design";
    WheelRate: "wheel_rate_n_per_mm", "N/mm", Axle, "spring_rate · motion_ratio² at design";
    RideRate: "ride_rate_n_per_mm", "N/mm", Axle, "the wheel rate in series with the tyre rate";
    RideFrequency: "ride_frequency_hz", "Hz", Axle, "√(1000 · ride_rate / sprung_corner_mass_kg) / 2π";
    RollCenterHeight: "roll_center_height_mm", "mm", Axle, "roll_center_z_mm at design + C_z − z_g";
    RollStiffnessSprings: "roll_stiffness_springs_nm_per_deg", "N·m/deg", Axle, "K_s = Σ both wheels k_spring·(d damper_compression/dφ)² at φ = 0";
    RollStiffnessBar: "roll_stiffness_bar_nm_per_deg", "N·m/deg", Axle, "K_b = rate·(dψ/dφ)², ψ the bar's twist (0 without a bar)";
    RollStiffnessTyres: "roll_stiffness_tyres_nm_per_deg", "N·m/deg", Axle, "K_t = k_tyre·track²/2";
    RollStiffness: "roll_stiffness_nm_per_deg", "N·m/deg", Axle, "K = (K_s + K_b)·K_t/(K_s + K_b + K_t)";
    LateralLoadTransfer: "lateral_load_transfer_n_per_g", "N/g", Axle, "ΔW = (m_s·g/t)·[h·K/(K_f + K_r − m_s·g·h) + (l_other/l)·z_rc] + 2·m_u·g·W_z/t";
    RollAxisHeight: "roll_axis_height_mm", "mm", Car, "the line through both roll centres, at the sprung centre's x, above z_g";
    RollMomentArm: "roll_moment_arm_mm", "mm", Car, "h = z_s − z_g − roll_axis_height";
    RollGradient: "roll_gradient_deg_per_g", "deg/g", Car, "m_s·g·h/(K_f + K_r − m_s·g·h), K in N·m/rad, h in m";
    LltdFront: "lltd_front_pct", "%", Car, "100·ΔW_f/(ΔW_f + ΔW_r)";
    BodyRoll: "body_roll_deg", "deg", StateCar, "φ = lateral_g · roll_gradient (+ with the body's left side up, a turn to the left)";
    AxleRoll: "roll_deg", "deg", StateAxle, "the axle's suspension roll φ_s = φ·K/(K_s + K_b) (the tyres take the rest)";
    CamberGroundOuter: "camber_ground_outer_deg", "deg", StateAxle, "the outer wheel's camber to the ground at φ_s (outer: the right wheel for lateral_g > 0), + top outboard";
    CamberGroundInner: "camber_ground_inner_deg", "deg", StateAxle, "the inner wheel's camber to the ground at φ_s, + top outboard";
    StateRollCenterHeight: "roll_center_height_mm", "mm", StateAxle, "the roll centre's height above the ground line at φ_s (docs/roll.md)";
    RollSteer: "roll_steer_deg", "deg", StateAxle, "(toe_R − toe_L)/2 at φ_s, + to the left";
    LoadOuter: "load_outer_n", "N", StateAxle, "static_load_n + |lateral_g|·ΔW";
    LoadInner: "load_inner_n", "N", StateAxle, "static_load_n − |lateral_g|·ΔW (≤ 0: the inner wheel lifts)";
    WheelLift: "wheel_lift", "", StateAxle, "1 where the inner wheel's load is ≤ 0 (it lifts; the state is still reported), else 0";
}

/// The static (not cornering-state) quantity called `name`: what a car target names.
pub fn by_name(name: &str) -> Option<Quantity> {
    Quantity::ALL.into_iter().find(|q| q.name() == name && !q.scope().is_state())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_one_line() {
        // `roll_center_height_mm` is both an axle's static value and a cornering state's.
        let mut names: Vec<(&str, bool)> = Quantity::ALL.iter().map(|q| (q.name(), q.scope().is_state())).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Quantity::ALL.len());
        for q in Quantity::ALL {
            if !q.scope().is_state() {
                assert_eq!(by_name(q.name()), Some(q));
            }
            assert!(!q.definition().contains('\n'));
        }
    }
}
