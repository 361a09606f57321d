//! The palette: Okabe–Ito hues (distinct under the common colour-vision deficiencies), and the
//! key the pictures print of it ([`KEY`]).

use super::{PartKind, Rgba};
pub const UPPER_ARM: Rgba = [0.0, 0.447, 0.698, 1.0];
pub const LOWER_ARM: Rgba = [0.835, 0.369, 0.0, 1.0];
pub const TIE_ROD: Rgba = [0.0, 0.62, 0.451, 1.0];
pub const KNUCKLE: Rgba = [0.902, 0.624, 0.0, 1.0];
pub const RACK: Rgba = [0.337, 0.706, 0.914, 1.0];
pub const RACK_HOUSING: Rgba = [0.55, 0.57, 0.60, 1.0];
pub const CHASSIS: Rgba = [0.22, 0.22, 0.24, 1.0];
pub const PIVOT_AXIS: Rgba = [0.45, 0.45, 0.48, 1.0];
pub const BALL_JOINT: Rgba = [0.16, 0.16, 0.18, 1.0];
pub const KINGPIN: Rgba = [0.70, 0.05, 0.15, 1.0];
pub const TYRE: Rgba = [0.16, 0.16, 0.17, 0.24];
pub const RIM: Rgba = [0.62, 0.64, 0.67, 0.22];
pub const RIM_FLANGE: Rgba = [0.50, 0.52, 0.55, 1.0];
pub const CONTACT: Rgba = [0.05, 0.05, 0.05, 1.0];
pub const ROLL_CENTER: Rgba = [0.80, 0.475, 0.655, 1.0];
pub const AXIS_X: Rgba = [0.85, 0.15, 0.15, 1.0];
pub const AXIS_Y: Rgba = [0.15, 0.60, 0.20, 1.0];
pub const AXIS_Z: Rgba = [0.15, 0.30, 0.85, 1.0];
/// Steel, light: apart from the damper's brown and the contact point's black in lightness (issue
/// 25: the grey rod, the dark grey damper and the black contact point read as one colour in the key).
pub const ROD: Rgba = [0.60, 0.62, 0.66, 1.0];
pub const ROCKER: Rgba = [0.55, 0.27, 0.68, 1.0];
/// Brown: a hue of its own beside the grey rod and the black contact point.
pub const DAMPER_BODY: Rgba = [0.50, 0.30, 0.12, 1.0];
pub const DAMPER_SHAFT: Rgba = [0.78, 0.80, 0.83, 1.0];
pub const SPRING: Rgba = [0.93, 0.76, 0.10, 1.0];
/// Olive: a hue none of the other parts has.
pub const ANTI_ROLL_BAR: Rgba = [0.42, 0.45, 0.08, 1.0];
/// Khaki, lighter than the bar, as the rod is beside the rocker.
pub const DROP_LINK: Rgba = [0.80, 0.76, 0.50, 1.0];

/// The key of the parts' colours the pictures print, in its order: the part kind, its name and
/// the colour of its swatch (markers are told apart by colour: both are [`PartKind::Marker`]).
pub const KEY: [(PartKind, &str, Rgba); 13] = [
    (PartKind::UpperArm, "upper arm", UPPER_ARM),
    (PartKind::LowerArm, "lower arm", LOWER_ARM),
    (PartKind::TieRod, "tie rod", TIE_ROD),
    (PartKind::Knuckle, "knuckle", KNUCKLE),
    (PartKind::Rack, "rack", RACK),
    (PartKind::KingpinAxis, "kingpin axis", KINGPIN),
    (PartKind::Rod, "push/pull rod", ROD),
    (PartKind::Rocker, "rocker", ROCKER),
    (PartKind::Damper, "damper", DAMPER_BODY),
    (PartKind::AntiRollBar, "anti-roll bar", ANTI_ROLL_BAR),
    (PartKind::DropLink, "drop link", DROP_LINK),
    (PartKind::Marker, "roll centre", ROLL_CENTER),
    (PartKind::Marker, "contact point", CONTACT),
];
