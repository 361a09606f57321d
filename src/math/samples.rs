//! Sample points of a range: evenly spaced ([`linspace`], the `MIN:MAX:N` of docs/commands.md) and a motion
//! that goes there and back ([`there_and_back`], the animations' and the glTF's loops).

use super::Real;

/// `n` evenly spaced values from `min` to `max`, both included (the `MIN:MAX:N` of docs/commands.md).
pub fn linspace(min: Real, max: Real, n: usize) -> Vec<Real> {
    match n {
        0 => Vec::new(),
        1 => vec![min],
        _ => (0..n).map(|i| if i == n - 1 { max } else { min + (max - min) * (i as Real) / ((n - 1) as Real) }).collect(),
    }
}

/// The samples of a motion that goes from 0 to `hi`, down to `lo` and back to 0 (a loop that starts
/// and ends at design), `n` samples over the whole cycle (the last equals the first): the travel of
/// the bump motion, the rack of the steer motion, the roll angle of the roll motion.
pub fn there_and_back(lo: Real, hi: Real, n: usize) -> Vec<Real> {
    let n = n.max(2);
    let span = hi.max(0.0) + (hi - lo).abs() + (-lo).max(0.0);
    (0..n)
        .map(|k| {
            // Distance along the path 0 → hi → lo → 0.
            let s = span * k as Real / (n - 1) as Real;
            let (up, across) = (hi.max(0.0), (hi - lo).abs());
            if span == 0.0 {
                0.0
            } else if s <= up {
                s
            } else if s <= up + across {
                hi - (s - up)
            } else {
                (lo + (s - up - across)).min(0.0)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_and_back_starts_and_ends_at_zero_and_reaches_both_ends() {
        let v = there_and_back(-30.0, 30.0, 13);
        assert_eq!(v.len(), 13);
        assert_eq!(v[0], 0.0);
        assert!(v[12].abs() < 1e-12);
        assert_eq!(v[3], 30.0);
        assert_eq!(v[9], -30.0);
        assert!(v.windows(2).all(|w| (w[1] - w[0]).abs() <= 10.0 + 1e-12));
    }
}
