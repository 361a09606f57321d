//! The seed's kinematic surface as a picture: W over the (λ, rack) grid, coloured by a metric.

use super::{colormap, palette, Aabb, EdgeAxis, Legend, PartKind, Rgba, Scene, Shape, Sizes};
use crate::design::{Axle, Design};
use crate::kinematics::{Corner, PoseError};
use crate::math::{Point3, Real, Vector3};
use crate::sweep::Surface;

/// Which quantity colours the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceMetric {
    Camber,
    Toe,
    Travel,
}

impl SurfaceMetric {
    pub fn name(self) -> &'static str {
        match self {
            SurfaceMetric::Camber => "camber",
            SurfaceMetric::Toe => "toe",
            SurfaceMetric::Travel => "travel",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            SurfaceMetric::Travel => "mm",
            _ => "deg",
        }
    }

    fn value(self, p: &crate::sweep::SurfacePoint) -> Real {
        match self {
            SurfaceMetric::Camber => p.camber_deg,
            SurfaceMetric::Toe => p.toe_deg,
            SurfaceMetric::Travel => p.travel_mm,
        }
    }
}

impl Scene {
    /// The seed's kinematic surface: W over the λ × rack grid as a shaded mesh coloured by
    /// `metric` (a polyline where there is one rack value), with its legend and the design W.
    pub fn surface(design: &Design, corner: &Corner, surface: &Surface, metric: SurfaceMetric) -> Scene {
        let sz = Sizes::of(design);
        let (nl, nr) = (surface.lambdas_deg.len(), surface.racks.len());
        let values: Vec<Real> = surface.points().map(|p| metric.value(&p)).collect();
        let (lo, hi) = values.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let (lo, hi) = if hi - lo < 1e-9 { (lo - 0.5, hi + 0.5) } else { (lo, hi) };
        let color = |v: Real| colormap(((v - lo) / (hi - lo)) as f32);
        let design_w = corner.design_pose().wheel_center;
        let mut lowest = Real::INFINITY;
        surface.points().for_each(|p| lowest = lowest.min(p.wheel_center.z));
        // The grid sits a little below the surface so that it reads as a floor under it.
        let mut scene = Scene::new(lowest - 10.0);
        scene.grid = (1.0, 10.0);
        scene.z_datum = (design_w.z, "the design wheel centre");
        let span = {
            let mut b = Aabb::empty();
            surface.points().for_each(|p| b.add(&p.wheel_center));
            b.diagonal().max(1.0)
        };
        let line_r = span * 0.0025;
        if nl >= 2 && nr >= 2 {
            let positions: Vec<Point3> = surface.points().map(|p| p.wheel_center).collect();
            let colors: Vec<Rgba> = values.iter().map(|&v| color(v)).collect();
            let mut triangles = Vec::with_capacity(2 * (nl - 1) * (nr - 1));
            let idx = |il: usize, ir: usize| (ir * nl + il) as u32;
            for ir in 0..nr - 1 {
                for il in 0..nl - 1 {
                    triangles.push([idx(il, ir), idx(il + 1, ir), idx(il + 1, ir + 1)]);
                    triangles.push([idx(il, ir), idx(il + 1, ir + 1), idx(il, ir + 1)]);
                }
            }
            scene.push(PartKind::Surface, [1.0; 4], Shape::Mesh { positions, colors, triangles });
            // Iso-lines of the grid: about eight each way, plus the edges.
            let every = |n: usize| ((n - 1) / 8).max(1);
            let dark = [0.15, 0.15, 0.15, 1.0];
            for ir in (0..nr).step_by(every(nr)).chain([nr - 1]) {
                for il in 0..nl - 1 {
                    scene.tube(PartKind::Surface, dark, surface.at(il, ir).wheel_center, surface.at(il + 1, ir).wheel_center, line_r);
                }
            }
            for il in (0..nl).step_by(every(nl)).chain([nl - 1]) {
                for ir in 0..nr - 1 {
                    scene.tube(PartKind::Surface, dark, surface.at(il, ir).wheel_center, surface.at(il, ir + 1).wheel_center, line_r);
                }
            }
        } else {
            let line: Vec<_> = (0..nr).flat_map(|ir| (0..nl).map(move |il| (il, ir))).collect();
            for w in line.windows(2) {
                let (p, q) = (surface.at(w[0].0, w[0].1), surface.at(w[1].0, w[1].1));
                let c = color((metric.value(&p) + metric.value(&q)) / 2.0);
                scene.tube(PartKind::Surface, c, p.wheel_center, q.wheel_center, span * 0.012);
                scene.push(PartKind::Surface, c, Shape::Sphere { center: q.wheel_center, radius: span * 0.012 });
            }
        }
        scene.push(PartKind::Marker, palette::CONTACT, Shape::Sphere { center: design_w, radius: span * 0.015 });
        scene.add_axes(span * 0.01);
        scene.legend =
            Some(Legend { title: format!("{}, {}", metric.name(), metric.unit()), min: lo, max: hi, scale: super::ColorScale::Sequential });
        scene.edge_axes = edge_axes(surface);
        let _ = sz;
        scene
    }
}

/// The surface's own axes: λ along the edges at the first and last rack, rack along the edges at
/// the first and last λ, each pointing away from the opposite edge. A single row (one rack) is a
/// line: λ along it, ticked on either side of it (across it and the wheel's axle direction, y).
fn edge_axes(surface: &Surface) -> Vec<EdgeAxis> {
    let (nl, nr) = (surface.lambdas_deg.len(), surface.racks.len());
    if nl == 0 || nr == 0 || nl * nr < 2 {
        return Vec::new();
    }
    let w = |il: usize, ir: usize| surface.at(il, ir).wheel_center;
    let mean = |pts: &[Point3]| Point3::from(pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as Real);
    let away = |from: &[Point3], to: &[Point3]| (mean(to) - mean(from)).try_normalize(1e-12).unwrap_or_else(Vector3::x);
    let lambda_edge = |ir: usize| (0..nl).map(|il| w(il, ir)).collect::<Vec<_>>();
    let rack_edge = |il: usize| (0..nr).map(|ir| w(il, ir)).collect::<Vec<_>>();
    if nr == 1 || nl == 1 {
        // One line: the parameter that varies along it, ticked on either side.
        let (title, values, line) = if nr == 1 {
            ("λ, deg", surface.lambdas_deg.clone(), lambda_edge(0))
        } else {
            ("rack, mm", surface.racks.clone(), rack_edge(0))
        };
        let across = (line[line.len() - 1] - line[0]).cross(&Vector3::y()).try_normalize(1e-12).unwrap_or_else(Vector3::x);
        return vec![EdgeAxis { title: title.into(), values, edges: vec![(line.clone(), across), (line, -across)] }];
    }
    let (first, last) = (lambda_edge(0), lambda_edge(nr - 1));
    let lambda = EdgeAxis {
        title: "λ, deg".into(),
        values: surface.lambdas_deg.clone(),
        edges: vec![(first.clone(), away(&last, &first)), (last.clone(), away(&first, &last))],
    };
    let (first, last) = (rack_edge(0), rack_edge(nl - 1));
    let rack = EdgeAxis {
        title: "rack, mm".into(),
        values: surface.racks.clone(),
        edges: vec![(first.clone(), away(&last, &first)), (last.clone(), away(&first, &last))],
    };
    vec![lambda, rack]
}

/// The λ range (rad) of the surface over `racks`: the 2D surface charts' (src/plot/surface.rs),
/// full droop to full bump with a tenth of that (at least 0.1°) either side, kept a hair inside
/// what the linkage reaches at every rack (where the closed form is still well conditioned).
pub fn surface_lambda_span(design: &Design, corner: &Corner, racks: &[Real]) -> Result<(Real, Real), PoseError> {
    let (a, b) = crate::sweep::travel_lambda_span(design, corner)?;
    let margin = 0.1 * (b - a).max(crate::math::rad(1.0));
    let (mut lo, mut hi) = (a - margin, b + margin);
    for &r in racks {
        match corner.lambda_range(r) {
            Some((rlo, rhi)) => {
                lo = lo.max(rlo + 1e-6);
                hi = hi.min(rhi - 1e-6);
            }
            None => {
                let lambda0 = corner.design_pose().lambda;
                return Err(corner.pose(lambda0, r).err().unwrap_or(PoseError::NotFinite { what: "rack" }));
            }
        }
    }
    Ok((lo, hi))
}

/// The surface a render shows by default: the 2D surface charts' λ range
/// ([`surface_lambda_span`], 41 values) by the design's rack range (21 values; rack 0 alone for a
/// rear corner).
pub fn default_surface(design: &Design, corner: &Corner) -> Result<Surface, PoseError> {
    use crate::sweep::linspace;
    let racks = match (design.axle, design.rack) {
        (Axle::Front, Some(r)) => linspace(r.min, r.max, 21),
        _ => vec![0.0],
    };
    // The span is clamped over the charts' 61 racks (src/plot/surface.rs `GRID`), of which these
    // 21 are every third, so that the two pictures cover the same λ.
    let (r0, r1) = design.rack_range();
    let chart_racks = if r1 > r0 { linspace(r0, r1, 61) } else { vec![0.0] };
    let (lo, hi) = surface_lambda_span(design, corner, &chart_racks)?;
    Surface::compute(corner, &linspace(crate::math::deg(lo), crate::math::deg(hi), 41), &racks)
}
