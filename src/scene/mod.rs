//! A picture of the corner as plain geometry: pose → tubes, spheres, plates, the wheel, markers and
//! the camera that frames them. Pure: no wgpu, no files, no environment; `render` draws it.
//!
//! Vehicle axes (docs/conventions.md): x forward, y left, z up, mm. Colours are display RGB in 0–1 with an alpha
//! (`< 1` draws the part translucent, after every opaque part).
//!
//! The parts: `shapes` (what a part is and its box), `palette`, the builders (`corner`: a pose,
//! its ghosts and the axle in roll; `surface`: the kinematic surface; `actuation`), `colormap`,
//! `camera` (the views and their framing) and `grid` (the millimetre grid behind the parts).

use crate::design::Design;
use crate::math::{Point3, Real, Vector3};

mod actuation;
pub(crate) use actuation::{COIL_RADIUS, COIL_SEGMENTS, COIL_TURNS};
mod camera;
mod car;
mod colormap;
mod corner;
mod dimensions;
mod grid;
mod loads;
pub mod packaging;
pub mod palette;
mod shapes;
mod surface;

pub use camera::{Camera, Projection, View};
pub use car::{CarMarks, SPRUNG_CG};
pub use colormap::{colormap, colormap_rgb8, diverging};
pub use dimensions::dimensions;
pub use grid::{grid_for, GridPlane};
pub use shapes::{Aabb, Part, PartKind, Shape};
pub use surface::{default_surface, surface_lambda_span, SurfaceMetric};

/// RGBA, display values in 0–1.
pub type Rgba = [f32; 4];

/// A colour scale drawn beside the picture: what the surface's (or the members') colours mean.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    /// e.g. `camber, deg`.
    pub title: String,
    pub min: Real,
    pub max: Real,
    /// Which map: [`colormap`] or, for signed values about zero, [`diverging`].
    pub scale: ColorScale,
}

/// The colour map of a [`Legend`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorScale {
    /// Viridis, for a quantity over a surface.
    Sequential,
    /// Cool to warm about zero, for a signed force.
    Diverging,
}

impl ColorScale {
    /// The colour at `t` in 0–1 of the legend's range.
    pub fn color(self, t: f32) -> Rgba {
        match self {
            ColorScale::Sequential => colormap(t),
            ColorScale::Diverging => diverging(t),
        }
    }
}

/// What to draw besides the corner itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneOptions {
    /// Add the right corner, mirrored in y = 0 (posed at −rack, as the rack moves both ends alike).
    pub mirror: bool,
    /// Contact point, roll centre and kingpin ground point.
    pub markers: bool,
    /// The x-y-z triad.
    pub axes: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions { mirror: false, markers: true, axes: true }
    }
}

/// Everything to draw, in vehicle coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub parts: Vec<Part>,
    /// The ground: the horizontal plane through the contact point at the drawn pose, z in mm.
    pub ground_z: Real,
    /// A colour scale, for the surface mode.
    pub legend: Option<Legend>,
    /// Grid spacing, mm: minor and major lines.
    pub grid: (Real, Real),
    /// The height a backdrop grid counts z from, and what it is (for the note under the picture).
    pub z_datum: (Real, &'static str),
    /// Axes drawn on the parts themselves (the surface's λ and rack), ticked by the overlay.
    pub edge_axes: Vec<EdgeAxis>,
    /// What a view's caption promises, measured in it (camber, KPI, scrub radius from ahead;
    /// caster, trail from the side): drawn over the picture by the overlay, in that view only.
    pub dimensions: Vec<Dimension>,
    /// Names beside points of the picture (the ghosts' poses), each joined to its point.
    pub labels: Vec<Label>,
    /// Where the part key goes (its top left corner, px), when the caller fixed it: an animation
    /// places it once for all its frames, so it stays put; `None`: the overlay places it clear of
    /// the drawing (the renderer's `key_box`).
    pub key_at: Option<(i64, i64)>,
}

/// A dimension of one view, in vehicle coordinates: its lines lie in the view's plane, and its
/// label is the value the tables show (the same closed form, the same digits).
#[derive(Debug, Clone, PartialEq)]
pub struct Dimension {
    /// The only view it is drawn in.
    pub view: View,
    pub shape: DimensionShape,
    /// e.g. `KPI 8.213°`.
    pub label: String,
    /// Where the label goes: beside this point, on the side `label_dir` points to.
    pub label_at: Point3,
    pub label_dir: Vector3,
}

/// What a [`Dimension`] draws.
#[derive(Debug, Clone, PartialEq)]
pub enum DimensionShape {
    /// The angle at `vertex` from the reference ray `from` (dashed: the vertical) to the measured
    /// ray `to` (units), both `length` mm long, with an arc between them `radius` mm from the vertex.
    Angle { vertex: Point3, from: Vector3, to: Vector3, length: Real, radius: Real },
    /// The distance from `a` to `b`: a line `offset` away from them, with extension lines from each.
    Distance { a: Point3, b: Point3, offset: Vector3 },
}

impl Dimension {
    /// The points it reaches, with room for its label past a distance's line: what a camera of
    /// its view frames besides the parts.
    pub fn extent(&self) -> Vec<Point3> {
        match &self.shape {
            DimensionShape::Angle { vertex, from, to, length, .. } => vec![*vertex, vertex + from * *length, vertex + to * *length],
            DimensionShape::Distance { a, b, offset } => vec![*a, *b, a + offset * 2.4, b + offset * 2.4],
        }
    }
}

/// A name written beside a point of the picture, with a leader line to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    pub text: String,
    pub at: Point3,
    /// The side of the point it is written on, preferably (a direction in vehicle axes).
    pub toward: Vector3,
}

/// A parameter's axis along an edge of a part (λ or rack along the surface's edges): the overlay
/// projects it with the camera and writes round tick values and the title beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeAxis {
    /// e.g. `λ, deg`.
    pub title: String,
    /// The parameter at each point of an edge, increasing.
    pub values: Vec<Real>,
    /// The edges it may be drawn along, each its points at `values` and the direction away from the
    /// part there (where ticks and labels go); the overlay takes the one whose labels fit best.
    pub edges: Vec<(Vec<Point3>, Vector3)>,
}

/// Sizes of the drawn parts, mm, scaled with the wheel (an FSAE 13" wheel is 1).
#[derive(Debug, Clone, Copy)]
struct Sizes {
    arm: Real,
    tie_rod: Real,
    ball: Real,
    pickup: Real,
    knuckle: Real,
    line: Real,
    marker: Real,
}

impl Sizes {
    fn of(design: &Design) -> Sizes {
        let s = (design.wheel.radius / 228.0).clamp(0.5, 3.0);
        Sizes { arm: 7.0 * s, tie_rod: 5.5 * s, ball: 12.0 * s, pickup: 9.0 * s, knuckle: 9.0 * s, line: 1.6 * s, marker: 8.0 * s }
    }
}

fn with_alpha(c: Rgba, a: f32) -> Rgba {
    [c[0], c[1], c[2], c[3] * a]
}

impl Scene {
    /// An empty scene with its ground at `ground_z`.
    pub fn new(ground_z: Real) -> Scene {
        Scene {
            parts: Vec::new(),
            ground_z,
            legend: None,
            grid: (10.0, 100.0),
            z_datum: (ground_z, "the ground"),
            edge_axes: Vec::new(),
            dimensions: Vec::new(),
            labels: Vec::new(),
            key_at: None,
        }
    }

    pub fn push(&mut self, kind: PartKind, color: Rgba, shape: Shape) {
        self.parts.push(Part { kind, shape, color });
    }

    fn tube(&mut self, kind: PartKind, color: Rgba, a: Point3, b: Point3, radius: Real) {
        if (b - a).norm() > 1e-9 {
            self.push(kind, color, Shape::Tube { a, b, radius });
        }
    }

    /// A dashed thin line.
    fn dashed(&mut self, kind: PartKind, color: Rgba, a: Point3, b: Point3, radius: Real, dash: Real) {
        let len = (b - a).norm();
        let n = ((len / (2.0 * dash)).round() as usize).max(1);
        let step = (b - a) / (2 * n - 1) as Real;
        for i in 0..n {
            let s = a + step * (2 * i) as Real;
            self.tube(kind, color, s, s + step, radius);
        }
    }

    /// A box containing every part.
    pub fn bounds(&self) -> Aabb {
        self.parts.iter().fold(Aabb::empty(), |b, p| b.union(&p.bounds()))
    }
}
