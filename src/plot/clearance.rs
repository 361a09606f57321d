//! Heat maps of the two packaging clearances (docs/packaging.md) over the (travel, rack) domain:
//! each clearance on a grid of poses, coloured by the heat maps' colour map ([`super::surface`]'s
//! drawing, palette and colour bar), contours at the scale's ticks, a clearance target's bounds as
//! green contours and the worst pose over the domain (`wishbone clearance`'s) marked ●. A corner
//! with one rack (a rear corner) has no map: its clearance is a curve against travel
//! ([`travel_chart`]), with the target as a band and the worst marked ●.

use super::contour;
use super::lines::{Band, LineChart, Series};
use super::scale::{self, Fit};
use super::surface::HeatMap;
use crate::kinematics::packaging::{Domain, Solids, Worst};
use crate::kinematics::{Corner, PoseError};
use crate::math::Real;
use crate::sweep::linspace;

/// Poses per axis: travel × rack (the `over: surface` grid's size).
pub const GRID: (usize, usize) = (61, 61);

/// Which clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    Wheel,
    Link,
}

impl Which {
    /// The column's name (docs/columns.md).
    pub fn column(self) -> &'static str {
        match self {
            Which::Wheel => "wheel_clearance_mm",
            Which::Link => "link_clearance_mm",
        }
    }

    /// For people.
    pub fn label(self) -> &'static str {
        match self {
            Which::Wheel => "Wheel clearance",
            Which::Link => "Link clearance",
        }
    }
}

/// Both clearances at every pose of a (travel, rack) grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceGrid {
    pub travels: Vec<Real>,
    pub racks: Vec<Real>,
    /// Row-major: `wheel[j * travels.len() + i]` at `(travels[i], racks[j])`, mm.
    pub wheel: Vec<Real>,
    pub link: Vec<Real>,
}

impl ClearanceGrid {
    /// The clearances on [`GRID`] over `domain` (a rear corner's one rack: one row).
    pub fn compute(corner: &Corner, solids: &Solids, domain: &Domain) -> Result<ClearanceGrid, PoseError> {
        let travels = linspace(domain.travel.0, domain.travel.1, GRID.0);
        let racks = if domain.rack.1 > domain.rack.0 { linspace(domain.rack.0, domain.rack.1, GRID.1) } else { vec![domain.rack.0] };
        let (mut wheel, mut link) = (Vec::new(), Vec::new());
        for &r in &racks {
            for &t in &travels {
                let c = solids.clearance(&corner.pose_at_travel(t, r)?);
                wheel.push(c.wheel_mm);
                link.push(c.link_mm);
            }
        }
        Ok(ClearanceGrid { travels, racks, wheel, link })
    }

    /// One clearance's values.
    pub fn values(&self, which: Which) -> &[Real] {
        match which {
            Which::Wheel => &self.wheel,
            Which::Link => &self.link,
        }
    }
}

/// The heat map of `which` over `grid` for the design `name`, the worst over the domain marked,
/// and `target` (its range, mm) drawn as contours where the map crosses its bounds. `None` on one
/// rack (a rear corner): there is no map to draw.
pub fn heat_map(grid: &ClearanceGrid, which: Which, name: &str, worst: &Worst, target: Option<(Real, Real)>) -> Option<HeatMap> {
    if grid.racks.len() < 2 || grid.travels.len() < 2 {
        return None;
    }
    let values = grid.values(which).to_vec();
    let (lo, hi) = scale::extent(values.iter().copied());
    let scale = scale::fit(lo, hi, Fit { min_span: 1.0, pad: 0.0, intervals: 8 });
    let (xs, ys) = (grid.travels.clone(), grid.racks.clone());
    let levels: Vec<Real> = scale.ticks.iter().copied().filter(|&t| t > lo && t < hi).collect();
    let contours = levels.iter().map(|&l| (l, contour::segments(&xs, &ys, &values, l))).collect();
    let mm = |v: Real| crate::format::fixed(v, "mm");
    // Each bound the map crosses is a contour; the lower bound (the one a clearance is about) is
    // named even where the map does not reach it, with what that means.
    let targets = target
        .into_iter()
        .flat_map(|(a, b)| [(a, "≥", true), (b, "≤", false)])
        .filter_map(|(l, op, lower)| {
            let name = format!("target: {} {op} {} mm", which.column(), mm(l));
            if l > lo && l < hi {
                Some((name, contour::segments(&xs, &ys, &values, l)))
            } else if lower || l < lo {
                let met = if lower { l <= lo } else { l >= hi };
                Some((format!("{name}, {} over the whole map", if met { "met" } else { "failed" }), Vec::new()))
            } else {
                None
            }
        })
        .collect();
    Some(HeatMap {
        title: format!("{} over (travel, rack)", which.label()),
        subtitle: format!(
            "{name} · contour every {} mm · ● worst {} mm at travel {}, rack {} mm ({})",
            scale::label(scale.step, scale.decimals),
            mm(worst.value_mm),
            mm(worst.travel),
            mm(worst.rack),
            worst.parts
        ),
        x_desc: "Wheel travel, bump + [mm]".into(),
        y_desc: "Rack travel, +y [mm]".into(),
        value_desc: format!("{} [mm]", which.label()),
        xs,
        ys,
        values,
        scale,
        contours,
        design_point: (worst.travel, worst.rack),
        baseline: None,
        travel: None,
        targets,
    })
}

/// The curve of `which` against travel on one rack (a rear corner, where [`heat_map`] has no map),
/// every pose of `grid`'s one row, the worst over the travel (`worst`) marked ● and `target` as a
/// band. `None` on a grid of several racks (that one has its map) or of one travel.
pub fn travel_chart(grid: &ClearanceGrid, which: Which, name: &str, worst: &Worst, target: Option<(Real, Real)>) -> Option<LineChart> {
    if grid.racks.len() != 1 || grid.travels.len() < 2 {
        return None;
    }
    let mm = |v: Real| crate::format::fixed(v, "mm");
    let points = grid.travels.iter().copied().zip(grid.values(which).iter().copied()).collect();
    let bands = target
        .into_iter()
        .map(|(a, b)| Band { label: format!("target: {} in {} … {} mm", which.column(), mm(a), mm(b)), y: (a, b), x: None, fits: true })
        .collect();
    Some(LineChart {
        title: format!("{} vs wheel travel", which.label()),
        subtitle: format!(
            "{name} · rack {} mm · ● worst {} mm at travel {} mm ({})",
            mm(grid.racks[0]),
            mm(worst.value_mm),
            mm(worst.travel),
            worst.parts
        ),
        x_desc: "Wheel travel, bump + [mm]".into(),
        y_desc: format!("{} [mm]", which.label()),
        x_fit: Fit::exact(10.0),
        y_fit: Fit::new(1.0),
        series: vec![Series {
            label: which.label().into(),
            points,
            color: super::style::DESIGN,
            dashed: false,
            design_point: Some((worst.travel, worst.value_mm)),
        }],
        bands,
        zero_lines: true,
    })
}
