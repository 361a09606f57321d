//! # wishbone
//!
//! Closed-form kinematics of one corner of an SLA (short-long arm) double-wishbone suspension, after
//! the spatial four-bar method of the seed (docs/method.md): τ(λ) and ρ(λ, rack) from
//! `A cos + B sin + C = 0` by the half-angle substitution.
//!
//! The pipeline: a [`design::Design`] (validated YAML) → a [`kinematics::Corner`] (the seed's frames
//! and lengths) → [`kinematics::Pose`]s by (λ, rack) or by (travel, rack) → [`kinematics::Metrics`]
//! (every docs/columns.md quantity) → [`sweep::Sweep`]s and the [`sweep::Surface`].
//!
//! The column catalogue, [`columns`], is a leaf that the design (target validation) and the
//! kinematics (each column's value at a pose, [`Metrics::get`]) both use: code names a column by
//! its typed id [`columns::Col`], users by its SPEC name ([`columns::by_name`]). Numbers for
//! people go through [`format`]; `wishbone check` is [`check::check`].
//!
//! Conventions (docs/conventions.md): ISO 8855 body axes, x forward, y left, z up; mm and degrees at the edges
//! (radians inside); a design is one LEFT corner; travel is W_z − W_z(design), positive in bump.

pub mod animate;
pub mod car;
pub mod check;
pub mod columns;
pub mod design;
pub mod diff;
pub mod export;
pub mod format;
pub mod kinematics;
pub mod math;
pub mod memory;
pub mod output;
pub mod picture;
pub mod plot;
pub mod render;
pub mod report;
pub mod scene;
pub mod sweep;
pub mod tune;

/// The wishbone version written into every report and exported file.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

pub use design::{Design, DesignError};
pub use kinematics::{Corner, Metrics, Pose, PoseError};
pub use sweep::{Surface, Sweep};

/// Reads a design file and sets up its corner: everything a command needs before it poses. The
/// design's own travel and rack ranges must be reachable (every command that sweeps them, `check`
/// included, then agrees about the file).
pub fn load(path: &std::path::Path) -> Result<(Design, Corner), DesignError> {
    let design = Design::load(path)?;
    let corner = Corner::new(&design)?;
    check_design(&design, &corner)?;
    Ok((design, corner))
}

/// What every command needs of a design beyond assembling: its travel and rack ranges reachable
/// and every load case answered. A design that passes is one every command accepts (`tune` holds
/// its candidates to it).
pub fn check_design(design: &Design, corner: &Corner) -> Result<(), DesignError> {
    kinematics::check_design_ranges(design, corner)?;
    check_load_cases(design, corner)
}

/// Every load case (docs/loads.md) must have an answer: its pose reachable and not a dead centre. The
/// error names the case's key.
pub fn check_load_cases(design: &Design, corner: &Corner) -> Result<(), DesignError> {
    kinematics::statics::solve_all(design, corner)
        .map(|_| ())
        .map_err(|(i, e)| design.error_at(&format!("loads.{}", design.loads[i].name), e.to_string()))
}

/// A bundled design (`designs/NAME`), loaded: the unit tests' sample designs.
#[cfg(test)]
pub(crate) fn bundled(name: &str) -> (Design, Corner) {
    load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs").join(name)).unwrap()
}
