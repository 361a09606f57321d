//! The millimetre grid: on the ground under the parts, or a backdrop behind them.

use super::{Aabb, Camera, Scene, View};
use crate::math::{Point3, Real, Vector3};

/// A plane with a millimetre grid: every point of it is `origin + s·u + t·v`, s in `s_range`,
/// t in `t_range`, and the grid lines fall where the coordinates `p·u`, `(p − ground)·v` are
/// multiples of the spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPlane {
    pub origin: Point3,
    pub u: Vector3,
    pub v: Vector3,
    pub s_range: (Real, Real),
    pub t_range: (Real, Real),
    /// The grid coordinates (mm) of `origin`.
    pub origin_uv: (Real, Real),
    /// Minor and major spacing, mm.
    pub spacing: (Real, Real),
}

/// The grid behind or under the parts in this camera: the ground plane (top, iso) at the contact
/// height, or a backdrop behind the parts (front, side) with z counted from the ground.
pub fn grid_for(scene: &Scene, camera: &Camera) -> GridPlane {
    let b = scene.bounds();
    let b = if b.is_empty() { Aabb { min: Point3::origin(), max: Point3::new(1.0, 1.0, 1.0) } } else { b };
    let pad = b.diagonal() * 0.04;
    let gz = scene.ground_z;
    let snap = scene.grid.1;
    let down = |v: Real| (v / snap).floor() * snap;
    let upr = |v: Real| (v / snap).ceil() * snap;
    match camera.view {
        View::Front | View::Side => {
            let (w, h) = camera.ortho_extent().unwrap_or((b.diagonal(), b.diagonal()));
            let target = camera.eye + camera.forward * (camera.far - camera.near).max(0.0) * 0.5;
            let right = camera.right();
            // Behind the parts: beyond their far side along the view direction.
            let depth = b.corners().iter().map(|p| (p - camera.eye).dot(&camera.forward)).fold(Real::NEG_INFINITY, Real::max) + pad;
            let center = camera.eye
                + camera.forward * depth
                + right * (target - camera.eye).dot(&right)
                + camera.up * (target - camera.eye).dot(&camera.up);
            let (u, v) = (right, Vector3::z());
            let origin = center - u * (w * 1.01) - v * (h * 1.01);
            GridPlane {
                origin,
                u,
                v,
                s_range: (0.0, 2.02 * w),
                t_range: (0.0, 2.02 * h),
                origin_uv: (origin.coords.dot(&u), origin.z - scene.z_datum.0),
                spacing: scene.grid,
            }
        }
        View::Top | View::Iso => {
            let (x0, x1, y0, y1) = match (camera.view, camera.ortho_extent()) {
                (View::Top, Some((w, h))) => {
                    let c = camera.eye;
                    // Top: up is +x and right is −y.
                    (c.x - h * 1.01, c.x + h * 1.01, c.y - w * 1.01, c.y + w * 1.01)
                }
                _ => (down(b.min.x - pad), upr(b.max.x + pad), down(b.min.y - pad), upr(b.max.y + pad)),
            };
            let origin = Point3::new(x0, y0, gz);
            GridPlane {
                origin,
                u: Vector3::x(),
                v: Vector3::y(),
                s_range: (0.0, x1 - x0),
                t_range: (0.0, y1 - y0),
                origin_uv: (x0, y0),
                spacing: scene.grid,
            }
        }
    }
}
