//! Contour lines of a value sampled on a rectangular grid, by marching squares.

/// A contour segment, in the grid's x/y coordinates.
pub type Segment = ((f64, f64), (f64, f64));

/// The segments of the contour `level` of `values` (row-major: `values[j * xs.len() + i]` is the
/// value at `(xs[i], ys[j])`). Each cell's crossings are found by linear interpolation along its
/// edges; a saddle cell is resolved by the value at its centre (the mean of its corners).
pub fn segments(xs: &[f64], ys: &[f64], values: &[f64], level: f64) -> Vec<Segment> {
    let nx = xs.len();
    let mut out = Vec::new();
    if nx < 2 || ys.len() < 2 || values.len() != nx * ys.len() {
        return out;
    }
    let v = |i: usize, j: usize| values[j * nx + i];
    for j in 0..ys.len() - 1 {
        for i in 0..nx - 1 {
            // Corners anticlockwise from bottom-left: (i,j), (i+1,j), (i+1,j+1), (i,j+1).
            let c = [v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)];
            if c.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let p = [(xs[i], ys[j]), (xs[i + 1], ys[j]), (xs[i + 1], ys[j + 1]), (xs[i], ys[j + 1])];
            let above: Vec<bool> = c.iter().map(|&x| x >= level).collect();
            // Edge k joins corner k and corner k+1.
            let cross = |k: usize| {
                let (a, b) = (k, (k + 1) % 4);
                let t = (level - c[a]) / (c[b] - c[a]);
                (p[a].0 + t * (p[b].0 - p[a].0), p[a].1 + t * (p[b].1 - p[a].1))
            };
            let crossed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
            match crossed.len() {
                2 => out.push((cross(crossed[0]), cross(crossed[1]))),
                4 => {
                    // Saddle: pair the crossings so the centre's side stays connected.
                    let centre_above = (c.iter().sum::<f64>() / 4.0) >= level;
                    if centre_above == above[0] {
                        // Corners 0 and 2 connect through the centre: cut off corners 1 and 3.
                        out.push((cross(0), cross(1)));
                        out.push((cross(2), cross(3)));
                    } else {
                        // Corners 1 and 3 connect: cut off corners 0 and 2.
                        out.push((cross(3), cross(0)));
                        out.push((cross(1), cross(2)));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_gives_a_straight_contour() {
        let xs: Vec<f64> = (0..5).map(|i| i as f64).collect();
        let ys = xs.clone();
        let values: Vec<f64> = ys.iter().flat_map(|_| xs.iter().copied()).collect();
        let segs = segments(&xs, &ys, &values, 1.5);
        assert_eq!(segs.len(), 4);
        for (a, b) in segs {
            assert!((a.0 - 1.5).abs() < 1e-12 && (b.0 - 1.5).abs() < 1e-12);
        }
    }

    #[test]
    fn a_level_outside_the_data_gives_nothing() {
        let xs = [0.0, 1.0];
        assert!(segments(&xs, &xs, &[0.0, 1.0, 1.0, 2.0], 5.0).is_empty());
    }
}
