//! The report's Packaging section (docs/packaging.md), for a corner with a `packaging` section: for
//! each of the two clearances (wheel, link) its worst over the whole (travel, rack) domain (the
//! search of `wishbone clearance`), the corner drawn at that pose with its packaging solids and the
//! closest pair marked (`views/packaging-wheel.png`, `views/packaging-link.png`), and a heat map of
//! the clearance over (travel, rack) with the target's contour and the worst pose
//! (`charts/clearance-wheel.png`, `charts/clearance-link.png`). `summary.md` gets a line each.

use super::html::Img;
use super::{fixed, ReportError};
use crate::design::{Design, TargetScope};
use crate::kinematics::packaging::{worst_over, Domain, Worst, WorstPair};
use crate::kinematics::{Corner, PoseError};
use crate::math::Real;
use crate::plot::clearance::{self, ClearanceGrid, Which};
use serde::Serialize;

/// The two clearances in section order.
pub const WHICH: [Which; 2] = [Which::Wheel, Which::Link];

/// The worst of both clearances over the design's domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearances {
    pub domain: Domain,
    pub worst: WorstPair,
}

impl Clearances {
    /// The design's, when it has a `packaging` section.
    pub fn of(design: &Design, corner: &Corner) -> Result<Option<Clearances>, PoseError> {
        let Some(solids) = corner.packaging else { return Ok(None) };
        let domain = Domain::of(design);
        Ok(Some(Clearances { domain, worst: worst_over(corner, &solids, &domain)? }))
    }

    pub fn worst(&self, which: Which) -> &Worst {
        match which {
            Which::Wheel => &self.worst.wheel,
            Which::Link => &self.worst.link,
        }
    }
}

/// The file stem of a clearance's view (under `views/`) and chart (under `charts/`).
pub fn view_file(which: Which) -> String {
    format!("views/packaging-{}.png", stem(which))
}

pub fn chart_file(which: Which) -> String {
    format!("charts/clearance-{}.png", stem(which))
}

fn stem(which: Which) -> &'static str {
    match which {
        Which::Wheel => "wheel",
        Which::Link => "link",
    }
}

/// A clearance target's range (its first over any scope), mm.
pub fn target_range(design: &Design, which: Which) -> Option<(Real, Real)> {
    design.targets.iter().find(|t| t.quantity == which.column()).map(|t| (t.min, t.max))
}

/// Whether a clearance has an `over: surface` target (the one the heat map's domain is).
fn surface_target(design: &Design, which: Which) -> bool {
    design.targets.iter().any(|t| t.quantity == which.column() && t.scope == TargetScope::Surface)
}

/// The two charts, in [`WHICH`] order: heat maps over (travel, rack), or on one rack (a rear
/// corner) the curves against travel; `None` where the travel is one value too.
pub fn figures(design: &Design, corner: &Corner, c: &Clearances) -> Result<Vec<Option<crate::plot::Figure>>, ReportError> {
    let solids = corner.packaging.expect("a design with clearances has solids");
    let grid =
        ClearanceGrid::compute(corner, &solids, &c.domain).map_err(|error| ReportError::Pose { file: design.file.clone(), error })?;
    // A map over (travel, rack); on one rack (a rear corner), the curve against travel.
    Ok(WHICH
        .iter()
        .map(|&w| {
            let (worst, target) = (c.worst(w), target_range(design, w));
            clearance::heat_map(&grid, w, &design.name, worst, target)
                .map(crate::plot::Figure::Heat)
                .or_else(|| clearance::travel_chart(&grid, w, &design.name, worst, target).map(crate::plot::Figure::Lines))
        })
        .collect())
}

/// The two heat maps' PNGs ([`figures`]), as the page shows them.
pub fn charts(design: &Design, corner: &Corner, c: &Clearances) -> Result<Vec<Option<Vec<u8>>>, ReportError> {
    figures(design, corner, c)?
        .into_iter()
        .map(|fig| -> Result<Option<Vec<u8>>, ReportError> {
            let Some(fig) = fig else { return Ok(None) };
            let img = crate::plot::render_rgb_with(&fig, super::CHART_SIZE, super::chart_sizes())?;
            Ok(Some(super::encode_chart_png(&img, &fig)?))
        })
        .collect()
}

/// A clearance's row of the section's table.
#[derive(Debug, Serialize)]
pub struct Row {
    pub label: &'static str,
    pub column: &'static str,
    pub value: String,
    pub parts: String,
    pub pose: String,
    /// The target's range, or `—`.
    pub target: String,
}

/// The section as the page shows it.
#[derive(Debug, Serialize)]
pub struct Page {
    pub file: String,
    pub rows: Vec<Row>,
    pub figures: Vec<Img>,
    /// Why there are no views (no 3D in this report), or nothing.
    pub views_skipped: bool,
    /// Why there are no charts (a domain of one pose), or nothing.
    pub no_maps: bool,
}

/// Where a worst is, for people.
pub fn pose_text(w: &Worst) -> String {
    format!("travel {} mm, rack {} mm", fixed(w.travel, "mm"), fixed(w.rack, "mm"))
}

/// A PNG as the page embeds it: its `src` and its size, px.
pub type Embed = fn(&[u8]) -> (minijinja::Value, (u32, u32));

/// The section's page: its table, each clearance's view (`views`, PNG, when drawn) and chart.
pub fn page(design: &Design, c: &Clearances, views: &[Vec<u8>], charts: &[Option<Vec<u8>>], img: Embed) -> Page {
    let rows = WHICH
        .iter()
        .map(|&w| {
            let worst = c.worst(w);
            Row {
                label: w.label(),
                column: w.column(),
                value: format!("{} mm", fixed(worst.value_mm, "mm")),
                parts: worst.parts.clone(),
                pose: pose_text(worst),
                target: target_range(design, w)
                    .map_or_else(|| "—".into(), |(a, b)| crate::format::bounds(a, b, "mm", Some(worst.value_mm))),
            }
        })
        .collect();
    let mut figures = Vec::new();
    for (i, &w) in WHICH.iter().enumerate() {
        let worst = c.worst(w);
        if let Some(png) = views.get(i) {
            let (src, (width, height)) = img(png);
            let what = match w {
                Which::Wheel => "the part nearest the wheel solid and the solid's edges",
                Which::Link => "the two capsules nearest each other",
            };
            figures.push(Img {
                title: format!("{}, worst pose", w.label()),
                caption: format!(
                    "{} mm ({}) at {}: the corner with its packaging solids (the wheel solid translucent, the links as capsules, the joints as spheres), {what} highlighted in magenta and their closest points joined by a black line",
                    fixed(worst.value_mm, "mm"),
                    worst.parts,
                    pose_text(worst)
                ),
                file: view_file(w),
                src,
                width,
                height,
            });
        }
        if let Some(Some(png)) = charts.get(i) {
            let (src, (width, height)) = img(png);
            let target = if target_range(design, w).is_some() {
                if surface_target(design, w) {
                    "; the target's bounds green where the map crosses them, named in the legend"
                } else {
                    "; the target's bounds green where the map crosses them, named in the legend (its scope is not the whole domain)"
                }
            } else {
                ""
            };
            let (title, caption) = if c.domain.rack.1 > c.domain.rack.0 {
                (
                    format!("{} over (travel, rack)", w.label()),
                    format!(
                        "{} on a {} × {} grid of poses, contours at the colour bar's ticks, ● the worst over the domain{target}",
                        w.label(),
                        clearance::GRID.0,
                        clearance::GRID.1
                    ),
                )
            } else {
                let band = if target_range(design, w).is_some() { "; the target's range shaded green" } else { "" };
                (
                    format!("{} vs wheel travel", w.label()),
                    format!(
                        "{} at {} poses over the travel (one rack: the domain is the travel alone), ● the worst{band}",
                        w.label(),
                        clearance::GRID.0
                    ),
                )
            };
            figures.push(Img { title, caption, file: chart_file(w), src, width, height });
        }
    }
    Page { file: design.file.clone(), rows, figures, views_skipped: views.is_empty(), no_maps: charts.iter().all(|c| c.is_none()) }
}
