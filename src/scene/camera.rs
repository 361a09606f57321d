//! The engineering views and the cameras that frame a scene in them (fixed: no state, no randomness).

use super::{Aabb, Scene};
use crate::math::{Point3, Real, Vector3};
use nalgebra::Matrix4;

/// The engineering views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum View {
    /// Orthographic, from ahead of the car looking rearward (+y, the left, is on the right).
    Front,
    /// Orthographic, from the left looking inboard (forward is on the left).
    Side,
    /// Orthographic, from above (forward is up, the left is on the left).
    Top,
    /// Perspective, from ahead, inboard and above (the linkage in front of its wheel).
    Iso,
}

impl View {
    pub const ALL: [View; 4] = [View::Front, View::Side, View::Top, View::Iso];

    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
            View::Iso => "iso",
        }
    }

    /// The direction the camera looks along, and the image's up.
    fn basis(self) -> (Vector3, Vector3) {
        match self {
            View::Front => (-Vector3::x(), Vector3::z()),
            View::Side => (-Vector3::y(), Vector3::z()),
            View::Top => (-Vector3::z(), Vector3::x()),
            View::Iso => (Vector3::new(-1.0, 0.85, -0.75).normalize(), Vector3::z()),
        }
    }
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Parallel rays; the view spans ±`half_height` mm vertically (and ±half_height·aspect across).
    Orthographic { half_height: Real },
    /// Vertical field of view, radians.
    Perspective { fov_y: Real },
}

/// A camera, fixed by the view and the scene's bounds (no state, the same every time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub view: View,
    pub eye: Point3,
    /// The unit direction the camera looks along.
    pub forward: Vector3,
    /// The image's up, unit, ⟂ forward.
    pub up: Vector3,
    pub projection: Projection,
    /// Width / height of the image.
    pub aspect: Real,
    pub near: Real,
    pub far: Real,
    /// After projection: NDC scale and offset that centre and fit the framed box.
    pub zoom: Real,
    pub shift: (Real, Real),
}

/// The fraction of the image left free around the framed parts, each side.
const MARGIN: Real = 0.06;

impl Camera {
    /// The camera of `view` that shows all of `bounds` in a `width` × `height` image with a margin.
    pub fn frame(view: View, bounds: &Aabb, width: u32, height: u32) -> Camera {
        Camera::frame_points(view, bounds, &bounds.corners(), width, height)
    }

    /// The camera of `view` for `scene`: framed on the corners of each part's own box (tighter
    /// than the scene's box in perspective, and as safe), and on the view's dimensions.
    pub fn for_scene(view: View, scene: &Scene, width: u32, height: u32) -> Camera {
        let mut points: Vec<Point3> = scene.parts.iter().flat_map(|p| p.bounds().corners()).collect();
        let mut bounds = scene.bounds();
        for p in scene.dimensions.iter().filter(|d| d.view == view).flat_map(|d| d.extent()) {
            bounds.add(&p);
            points.push(p);
        }
        Camera::frame_points(view, &bounds, &points, width, height)
    }

    /// The camera of `view` that shows every one of `points` (all inside `bounds`).
    pub fn frame_points(view: View, bounds: &Aabb, points: &[Point3], width: u32, height: u32) -> Camera {
        let aspect = width.max(1) as Real / height.max(1) as Real;
        let (forward, up) = view.basis();
        let up = (up - forward * forward.dot(&up)).normalize();
        let right = forward.cross(&up);
        let b = if bounds.is_empty() { Aabb { min: Point3::origin(), max: Point3::new(1.0, 1.0, 1.0) } } else { *bounds };
        let center = b.center();
        let radius = (b.diagonal() / 2.0).max(1.0);
        let corners = if points.is_empty() { b.corners().to_vec() } else { points.to_vec() };
        let fit = 1.0 - 2.0 * MARGIN;
        match view {
            View::Iso => {
                let fov_y: Real = 30f64.to_radians();
                let ty = (fov_y / 2.0).tan();
                let tx = ty * aspect;
                // Far enough back that every corner lies inside the frustum.
                let dist = corners
                    .iter()
                    .map(|p| {
                        let v = p - center;
                        let depth_toward = -v.dot(&forward);
                        (v.dot(&right).abs() / tx).max(v.dot(&up).abs() / ty) + depth_toward
                    })
                    .fold(radius, Real::max)
                    * 1.02;
                let eye = center - forward * dist;
                let mut cam = Camera {
                    view,
                    eye,
                    forward,
                    up,
                    projection: Projection::Perspective { fov_y },
                    aspect,
                    near: (dist - radius * 1.05).max(dist * 0.05),
                    far: dist + radius * 3.0,
                    zoom: 1.0,
                    shift: (0.0, 0.0),
                };
                cam.fit_ndc(&corners, fit);
                cam
            }
            _ => {
                let (mut x0, mut x1, mut y0, mut y1) = (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
                for p in &corners {
                    let v = p - center;
                    x0 = x0.min(v.dot(&right));
                    x1 = x1.max(v.dot(&right));
                    y0 = y0.min(v.dot(&up));
                    y1 = y1.max(v.dot(&up));
                }
                let half_height = (((x1 - x0) / 2.0) / aspect).max((y1 - y0) / 2.0).max(1.0) / fit;
                let target = center + right * ((x0 + x1) / 2.0) + up * ((y0 + y1) / 2.0);
                // Back off well beyond the parts: the backdrop grid sits behind them.
                let eye = target - forward * (radius * 2.0);
                Camera {
                    view,
                    eye,
                    forward,
                    up,
                    projection: Projection::Orthographic { half_height },
                    aspect,
                    near: radius * 0.5,
                    far: radius * 4.5,
                    zoom: 1.0,
                    shift: (0.0, 0.0),
                }
            }
        }
    }

    /// The image's right, unit.
    pub fn right(&self) -> Vector3 {
        self.forward.cross(&self.up)
    }

    /// World → camera (right-handed, looking down −z).
    pub fn view_matrix(&self) -> Matrix4<Real> {
        let target = self.eye + self.forward;
        Matrix4::look_at_rh(&self.eye, &target, &self.up)
    }

    /// Camera → clip space, depth 0 (near) to 1 (far), with the framing zoom and shift.
    pub fn projection_matrix(&self) -> Matrix4<Real> {
        let (n, f) = (self.near, self.far);
        let base = match self.projection {
            Projection::Orthographic { half_height } => {
                let (h, w) = (half_height, half_height * self.aspect);
                Matrix4::new(1.0 / w, 0.0, 0.0, 0.0, 0.0, 1.0 / h, 0.0, 0.0, 0.0, 0.0, -1.0 / (f - n), -n / (f - n), 0.0, 0.0, 0.0, 1.0)
            }
            Projection::Perspective { fov_y } => {
                let t = 1.0 / (fov_y / 2.0).tan();
                Matrix4::new(t / self.aspect, 0.0, 0.0, 0.0, 0.0, t, 0.0, 0.0, 0.0, 0.0, f / (n - f), n * f / (n - f), 0.0, 0.0, -1.0, 0.0)
            }
        };
        // x' = zoom·x + shift·w: a crop of the image plane, still linear in clip space.
        let crop =
            Matrix4::new(self.zoom, 0.0, 0.0, self.shift.0, 0.0, self.zoom, 0.0, self.shift.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        crop * base
    }

    pub fn view_projection(&self) -> Matrix4<Real> {
        self.projection_matrix() * self.view_matrix()
    }

    /// A point's normalised device coordinates: x, y in −1…1 when in the image, depth 0…1.
    pub fn project(&self, p: &Point3) -> Point3 {
        let c = self.view_projection() * p.to_homogeneous();
        Point3::new(c.x / c.w, c.y / c.w, c.z / c.w)
    }

    /// Zooms and shifts so that `points` span `fit` of the image, centred.
    fn fit_ndc(&mut self, points: &[Point3], fit: Real) {
        let (mut x0, mut x1, mut y0, mut y1) = (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
        for p in points {
            let q = self.project(p);
            x0 = x0.min(q.x);
            x1 = x1.max(q.x);
            y0 = y0.min(q.y);
            y1 = y1.max(q.y);
        }
        let zoom = (2.0 * fit / (x1 - x0)).min(2.0 * fit / (y1 - y0));
        self.zoom = zoom;
        self.shift = (-zoom * (x0 + x1) / 2.0, -zoom * (y0 + y1) / 2.0);
    }

    /// Millimetres a pixel spans at `at` in a picture `height` pixels tall (in perspective, at
    /// `at`'s depth): the scale the grid's line widths and the renderer's level of detail use.
    pub fn mm_per_px(&self, at: &Point3, height: u32) -> Real {
        match self.projection {
            Projection::Orthographic { half_height } => 2.0 * half_height / height.max(1) as Real,
            Projection::Perspective { fov_y } => {
                let depth = (at - self.eye).dot(&self.forward).max(1e-6);
                2.0 * depth * (fov_y / 2.0).tan() / (self.zoom * height.max(1) as Real)
            }
        }
    }

    /// The half extents of the orthographic view, mm (right, up); `None` in perspective.
    pub fn ortho_extent(&self) -> Option<(Real, Real)> {
        match self.projection {
            Projection::Orthographic { half_height } => Some((half_height * self.aspect, half_height)),
            Projection::Perspective { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use super::MARGIN;
    use crate::math::Point3;

    #[test]
    fn every_camera_frames_every_part() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let pose = corner.pose_at_travel(0.0, 0.0).unwrap();
        let scene = Scene::ghosted(&design, &corner, &pose, SceneOptions::default()).unwrap();
        for view in View::ALL {
            for (w, h) in [(640, 480), (480, 640), (1600, 1200)] {
                let cam = Camera::for_scene(view, &scene, w, h);
                for c in scene.parts.iter().flat_map(|p| p.bounds().corners()) {
                    let q = cam.project(&c);
                    assert!(q.x.abs() <= 1.0 - MARGIN * 0.9 && q.y.abs() <= 1.0 - MARGIN * 0.9, "{view:?} {w}x{h}: {c} at {q}");
                    assert!((0.0..=1.0).contains(&q.z), "{view:?}: {c} depth {}", q.z);
                }
                // The grid lies within the depth range too.
                let g = grid_for(&scene, &cam);
                for (s, t) in [(g.s_range.0, g.t_range.0), (g.s_range.1, g.t_range.1)] {
                    let p = g.origin + g.u * s + g.v * t;
                    let q = cam.project(&p);
                    assert!(view == View::Iso || (0.0..=1.0).contains(&q.z), "{view:?} grid depth {}", q.z);
                }
            }
        }
    }

    #[test]
    fn views_face_the_expected_way() {
        let b = Aabb { min: Point3::new(-100.0, 0.0, 0.0), max: Point3::new(100.0, 600.0, 400.0) };
        let left = Point3::new(0.0, 600.0, 200.0);
        let fore = Point3::new(100.0, 300.0, 200.0);
        // Front: the left (+y) is on the image's right. Side: forward on the image's left. Top: forward up.
        assert!(Camera::frame(View::Front, &b, 640, 480).project(&left).x > 0.5);
        assert!(Camera::frame(View::Side, &b, 640, 480).project(&fore).x < -0.1);
        assert!(Camera::frame(View::Top, &b, 640, 480).project(&fore).y > 0.1);
        assert!(Camera::frame(View::Top, &b, 640, 480).project(&left).x < -0.1);
    }
}
