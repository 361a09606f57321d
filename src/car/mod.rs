//! The whole car (docs/car.md): two corners (front and rear, each with its mirror), the
//! mass and the anti-roll bars' coupling give the car's static loads, ride, roll stiffness, roll
//! gradient, load transfer and its steady cornering states.
//!
//! The pipeline: a [`Car`] (the validated car file with both corners loaded, [`file`]) →
//! [`solve`] (every quantity, [`CarValues`]) → [`rows`] (the table of `wishbone car`) and
//! [`check_targets`] (the car's targets).

pub mod file;
pub mod quantity;
pub mod solve;
pub mod table;

pub use file::{check_lateral, Car, CarAxle, CarTarget, Mass, DEFAULT_LATERAL_G};
pub use quantity::{Quantity, Scope};
pub use solve::{solve, AxleState, AxleValues, CarError, CarValues, CorneringState, G};
pub use table::{rows, CarRow, CAR_COLUMNS};

use crate::math::Real;

/// One car target checked on one row (each axle of an axle quantity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarTargetResult {
    pub target: CarTarget,
    /// `front`, `rear` or `car`.
    pub axle: &'static str,
    /// `None` where the value is undefined (it then fails).
    pub value: Option<Real>,
}

impl CarTargetResult {
    /// Whether the value lies in the target's range.
    pub fn met(&self) -> bool {
        self.value.is_some_and(|v| self.target.min <= v && v <= self.target.max)
    }

    /// One line for people: `roll_gradient_deg_per_g (car) 0.598 in [0.3, 0.6]: met`.
    pub fn line(&self) -> String {
        use crate::format::{display, shortest};
        let t = &self.target;
        format!(
            "{} ({}) {} {} in [{}, {}]: {}",
            t.quantity.name(),
            self.axle,
            self.value.map_or("undefined".into(), display),
            t.quantity.unit(),
            shortest(t.min),
            shortest(t.max),
            if self.met() { "met" } else { "FAILED" }
        )
    }
}

/// Every target of the car on every row that has its quantity, in the file's order (an axle
/// quantity front then rear).
pub fn check_targets(car: &Car, table: &[CarRow]) -> Vec<CarTargetResult> {
    car.targets
        .iter()
        .flat_map(|t| {
            table.iter().filter(move |r| r.quantity == t.quantity && r.lateral_g.is_none()).map(move |r| CarTargetResult {
                target: *t,
                axle: r.axle,
                value: r.value,
            })
        })
        .collect()
}
