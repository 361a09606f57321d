//! Axis ranges and ticks: honest spans (a flat curve stays flat) and round tick values.

/// An axis: its range, its tick values and how many decimals their labels need.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub min: f64,
    pub max: f64,
    pub step: f64,
    pub ticks: Vec<f64>,
    pub decimals: usize,
}

/// How the range is chosen around the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// The smallest span shown, in the axis's unit, centred on the data: a quantity that barely
    /// changes is drawn as the near-flat line it is, not blown up into noise.
    pub min_span: f64,
    /// Extra room either side, as a fraction of the span (0 for an axis that is the sweep itself).
    pub pad: f64,
    /// About how many intervals between ticks.
    pub intervals: usize,
}

impl Fit {
    pub const fn new(min_span: f64) -> Fit {
        Fit { min_span, pad: 0.06, intervals: 6 }
    }
    /// An axis that shows a sweep variable exactly (no padding).
    pub const fn exact(min_span: f64) -> Fit {
        Fit { min_span, pad: 0.0, intervals: 6 }
    }
}

/// The step among 1, 2, 2.5, 5 × 10ᵏ that divides `span` into the number of intervals closest to
/// `intervals` (at most 10).
pub fn nice_step(span: f64, intervals: usize) -> f64 {
    let raw = span / intervals.max(1) as f64;
    let k = raw.log10().floor() as i32;
    let mut best = (f64::INFINITY, 1.0);
    for e in (k - 1)..=(k + 1) {
        for m in [1.0, 2.0, 2.5, 5.0] {
            let step = m * 10f64.powi(e);
            let n = span / step;
            if n > 10.5 {
                continue;
            }
            // Prefer 1-2-5 over 2.5 when they fit about as well (2.5 needs one more decimal).
            let score = (n - intervals as f64).abs() + if m == 2.5 { 0.6 } else { 0.0 };
            if score < best.0 {
                best = (score, step);
            }
        }
    }
    best.1
}

/// Decimals that show every multiple of `step` exactly.
pub fn decimals_for(step: f64) -> usize {
    let mut d = 0;
    while d < 9 && ((step * 10f64.powi(d as i32)).round() - step * 10f64.powi(d as i32)).abs() > 1e-6 {
        d += 1;
    }
    d
}

/// The axis for data spanning `lo ..= hi` (non-finite values are ignored by the caller; with no
/// data, `lo > hi` and a unit range around 0 is shown).
pub fn fit(lo: f64, hi: f64, fit: Fit) -> Axis {
    // A span past f64's range (ends near ±1.8e308) has no ticks to count: shown as no data.
    let (mut lo, mut hi) =
        if lo.is_finite() && hi.is_finite() && lo <= hi && ((hi - lo) * 4.0).is_finite() { (lo, hi) } else { (-0.5, 0.5) };
    let span = hi - lo;
    if span < fit.min_span {
        let c = 0.5 * (lo + hi);
        lo = c - 0.5 * fit.min_span;
        hi = c + 0.5 * fit.min_span;
    } else {
        lo -= fit.pad * span;
        hi += fit.pad * span;
    }
    if hi - lo <= 0.0 {
        hi = lo + 1.0;
    }
    let step = nice_step(hi - lo, fit.intervals);
    // Snap the ends outward to ticks, forgiving rounding noise of a millionth of a step.
    let a = (lo / step + 1e-6).floor();
    let b = (hi / step - 1e-6).ceil();
    let n = (b - a).round().max(1.0) as usize;
    let ticks: Vec<f64> = (0..=n).map(|i| clean((a + i as f64) * step, step)).collect();
    Axis { min: ticks[0], max: ticks[n], step, ticks, decimals: decimals_for(step) }
}

/// Rounds away the floating-point dust of `i × step` (and turns −0 into 0).
fn clean(v: f64, step: f64) -> f64 {
    let q = 10f64.powi(decimals_for(step) as i32);
    let r = (v * q).round() / q;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// A tick label: fixed decimals, a true minus sign avoided (ASCII hyphen reads fine in DejaVu).
pub fn label(v: f64, decimals: usize) -> String {
    crate::format::decimals(v, decimals)
}

/// The smallest and largest finite value of an iterator.
pub fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values.into_iter().filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
}

/// A plotters coordinate over an [`Axis`]: its range, with exactly its ticks as the key points
/// (plotters' own choice of ticks is bypassed so the grid, the labels and the range agree).
#[derive(Clone)]
pub struct Ticked {
    inner: plotters::coord::types::RangedCoordf64,
    ticks: Vec<f64>,
}

impl From<&Axis> for Ticked {
    fn from(a: &Axis) -> Ticked {
        Ticked { inner: (a.min..a.max).into(), ticks: a.ticks.clone() }
    }
}

impl plotters::coord::ranged1d::Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_past_f64_are_shown_as_no_data() {
        // ±1e308's span overflows to ∞: no step divides it (a report aborted counting its ticks).
        for (lo, hi) in [(-1e308, 1e308), (-f64::MAX, f64::MAX), (f64::MIN, 0.0), (0.0, 9e307)] {
            let a = fit(lo, hi, Fit::new(0.1));
            assert!(a.ticks.len() <= 12 && a.min.is_finite() && a.max.is_finite(), "{lo} … {hi}: {a:?}");
        }
        let a = fit(-1e300, 1e300, Fit::new(0.1));
        assert!(a.min <= -1e300 && a.max >= 1e300, "a span f64 holds is still fitted: {a:?}");
    }

    #[test]
    fn travel_axis_is_exact_and_round() {
        let a = fit(-30.0, 30.0, Fit::exact(10.0));
        assert_eq!((a.min, a.max), (-30.0, 30.0));
        assert_eq!(a.ticks, vec![-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0]);
        assert_eq!(a.decimals, 0);
    }

    #[test]
    fn flat_data_gets_the_minimum_span() {
        let a = fit(-1.5001, -1.4999, Fit::new(1.0));
        assert!(a.max - a.min >= 1.0 && a.max - a.min <= 1.6, "{a:?}");
        assert!(a.min <= -1.5001 && a.max >= -1.4999);
        assert!(a.ticks.len() >= 4 && a.ticks.len() <= 11);
    }

    #[test]
    fn ticks_have_no_float_dust() {
        let a = fit(0.01, 0.07, Fit::new(0.02));
        for t in &a.ticks {
            assert_eq!(label(*t, a.decimals).parse::<f64>().unwrap(), *t);
        }
        assert_eq!(label(-0.0, 2), "0.00");
        assert_eq!(label(-0.0001, 2), "0.00");
    }

    #[test]
    fn no_data_still_gives_an_axis() {
        let a = fit(f64::INFINITY, f64::NEG_INFINITY, Fit::new(1.0));
        assert!(a.min < a.max);
    }
}
