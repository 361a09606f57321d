//! The colour scale of the surface pictures and heat maps.

use super::Rgba;

/// A perceptually even colour scale (viridis, by its published control points), `t` in 0–1.
pub fn colormap(t: f32) -> Rgba {
    const STOPS: [[f32; 3]; 9] = [
        [0.267, 0.005, 0.329],
        [0.279, 0.175, 0.483],
        [0.230, 0.322, 0.546],
        [0.173, 0.449, 0.558],
        [0.128, 0.567, 0.551],
        [0.153, 0.681, 0.504],
        [0.361, 0.785, 0.388],
        [0.667, 0.862, 0.196],
        [0.993, 0.906, 0.144],
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, 1.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colormap_runs_dark_to_light() {
        let lum = |c: Rgba| 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2];
        assert!(lum(colormap(0.0)) < lum(colormap(0.5)) && lum(colormap(0.5)) < lum(colormap(1.0)));
        assert_eq!(colormap(f32::NAN), colormap(0.0));
    }
}
