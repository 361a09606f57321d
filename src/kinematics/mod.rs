//! The seed's closed-form kinematics: arm angles, kingpin, knuckle frame; and the docs/columns.md metrics.

pub mod actuation;
pub mod arb;
pub mod columns;
mod corner;
pub mod frames;
mod metrics;
pub mod packaging;
mod reach;
pub mod roll;
mod roots;
pub mod sensitivity;
pub mod statics;
pub mod velocity;

pub(crate) use corner::SteeringConstants;
pub use corner::{ArmPose, ClosedForm, Corner, KnuckleMotion, Pose, PoseError, WheelPose, LAMBDA_SEARCH};
pub use metrics::{camber_deg, caster_deg, ground, kpi_deg, toe_deg, Ground, Metrics};
pub(crate) use metrics::{PartnerWheel, Partners};
pub use reach::{check_design_ranges, RackSlice};
pub use roll::{RollError, RollPoint, RollSlice};
