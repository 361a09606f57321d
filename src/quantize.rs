//! Colour quantization of the 3D pictures (views, animations, the handout sheet): at most `n`
//! colours chosen for the picture, every pixel drawn in its nearest, so the picture can be written
//! as a palette PNG at a third of the RGB bytes.
//!
//! The method is pngquant's outline, written for these pictures: the picture's distinct colours
//! (weighted by their pixel counts) are split into boxes, always the box with the largest squared
//! error, along its channel of largest spread, at the cut that leaves the least error on the two
//! sides (a variance-minimising median cut); the boxes' means are then refined by a few Lloyd
//! (k-means) iterations. A rare colour far from the rest (a legend swatch, the red axis arrow)
//! makes its box's error large, so it gets an entry of its own; a popularity palette drew those
//! as their neighbours (greys and browns), and NeuQuant lost the rack's light blue.
//!
//! Deterministic: the colours are sorted before any choice, ties go to the lower index, and the
//! same pixels give the same palette and indices.

use rustc_hash::FxHashMap;

/// Lloyd iterations after the split (more changed the fsae views' error by under 1 %).
const LLOYD: usize = 3;

/// A quantized picture: its palette and one palette index per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Quantized {
    pub palette: Vec<[u8; 3]>,
    pub index: Vec<u8>,
}

#[derive(Clone, Copy)]
struct Entry {
    rgb: [u8; 3],
    n: u64,
}

/// Pixel count, channel sums and squared error about the mean of `e`.
fn stats(e: &[Entry]) -> (u64, [f64; 3], f64) {
    let (mut n, mut s, mut s2) = (0u64, [0f64; 3], 0f64);
    for x in e {
        n += x.n;
        for (sk, &c) in s.iter_mut().zip(&x.rgb) {
            let v = c as f64 * x.n as f64;
            *sk += v;
            s2 += v * c as f64;
        }
    }
    (n, s, s2 - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / n.max(1) as f64)
}

/// Sorts `e` along its channel of largest spread and returns the cut (1 .. len) that leaves the
/// least summed squared error in the two parts; `e` holds at least two colours.
fn split(e: &mut [Entry]) -> usize {
    let (n, s, _) = stats(e);
    let spread = |k: usize| {
        let mean = s[k] / n as f64;
        e.iter().map(|x| x.n as f64 * (x.rgb[k] as f64 - mean).powi(2)).sum::<f64>()
    };
    let v = [spread(0), spread(1), spread(2)];
    let k = (0..3).rev().max_by(|&a, &b| v[a].total_cmp(&v[b])).expect("three channels");
    e.sort_unstable_by_key(|x| (x.rgb[k], x.rgb));
    let sq = |x: &Entry| x.rgb.iter().map(|&c| (c as f64).powi(2)).sum::<f64>() * x.n as f64;
    let total2: f64 = e.iter().map(sq).sum();
    let (mut ln, mut ls, mut ls2) = (0u64, [0f64; 3], 0f64);
    let mut best = (f64::INFINITY, 1);
    for i in 0..e.len() - 1 {
        let x = e[i];
        ln += x.n;
        for (l, &c) in ls.iter_mut().zip(&x.rgb) {
            *l += c as f64 * x.n as f64;
        }
        ls2 += sq(&x);
        if e[i + 1].rgb[k] == x.rgb[k] {
            continue;
        }
        let rs = [s[0] - ls[0], s[1] - ls[1], s[2] - ls[2]];
        let left = ls2 - (ls[0] * ls[0] + ls[1] * ls[1] + ls[2] * ls[2]) / ln as f64;
        let right = (total2 - ls2) - (rs[0] * rs[0] + rs[1] * rs[1] + rs[2] * rs[2]) / (n - ln) as f64;
        if left + right < best.0 {
            best = (left + right, i + 1);
        }
    }
    best.1
}

/// Nearest-entry search over a palette kept sorted by red: from the entry nearest in red outwards,
/// stopping on each side once the red difference alone exceeds the best distance so far.
struct Nearest {
    /// (red, green, blue, original index), sorted by red then index.
    sorted: Vec<([f32; 3], usize)>,
}

impl Nearest {
    fn new(palette: &[[f32; 3]]) -> Nearest {
        let mut sorted: Vec<([f32; 3], usize)> = palette.iter().copied().zip(0..).collect();
        sorted.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]).then(a.1.cmp(&b.1)));
        Nearest { sorted }
    }

    fn find(&self, c: [u8; 3]) -> usize {
        let c = c.map(|v| v as f32);
        let d2 = |p: &[f32; 3]| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
        let start = self.sorted.partition_point(|p| p.0[0] < c[0]);
        let mut best = (f32::INFINITY, usize::MAX);
        let consider = |p: &([f32; 3], usize), best: &mut (f32, usize)| {
            let d = d2(&p.0);
            if d < best.0 || (d == best.0 && p.1 < best.1) {
                *best = (d, p.1);
            }
        };
        for p in &self.sorted[start..] {
            if (p.0[0] - c[0]).powi(2) > best.0 {
                break;
            }
            consider(p, &mut best);
        }
        for p in self.sorted[..start].iter().rev() {
            if (p.0[0] - c[0]).powi(2) > best.0 {
                break;
            }
            consider(p, &mut best);
        }
        best.1
    }
}

/// How many pixels of `rgb` (packed RGB) have each colour, counted a run of one colour at a time
/// (these pictures are mostly runs). FxHash: with the standard SipHash, hashing was about 40 % of
/// the quantizer's time in a profile of the report.
pub fn colour_counts(rgb: &[u8]) -> FxHashMap<[u8; 3], u64> {
    let mut counts: FxHashMap<[u8; 3], u64> = FxHashMap::default();
    let mut run: Option<([u8; 3], u64)> = None;
    for p in rgb.chunks_exact(3) {
        let c = [p[0], p[1], p[2]];
        match &mut run {
            Some((r, k)) if *r == c => *k += 1,
            _ => {
                if let Some((r, k)) = run.replace((c, 1)) {
                    *counts.entry(r).or_insert(0) += k;
                }
            }
        }
    }
    if let Some((r, k)) = run {
        *counts.entry(r).or_insert(0) += k;
    }
    counts
}

/// `rgb` (packed RGB pixels) in at most `n` colours (1 ..= 256). A picture with at most `n`
/// distinct colours keeps them exactly.
pub fn quantize(rgb: &[u8], n: usize) -> Quantized {
    let n = n.clamp(1, 256);
    let counts = colour_counts(rgb);
    let mut entries: Vec<Entry> = counts.into_iter().map(|(rgb, n)| Entry { rgb, n }).collect();
    entries.sort_unstable_by_key(|e| e.rgb);

    let palette: Vec<[u8; 3]> = if entries.len() <= n {
        entries.iter().map(|e| e.rgb).collect()
    } else {
        // (lo, hi, squared error) boxes of `entries`.
        let mut cells = vec![(0, entries.len(), stats(&entries).2)];
        while cells.len() < n {
            let Some(i) = (0..cells.len())
                .filter(|&i| cells[i].1 - cells[i].0 > 1)
                .max_by(|&a, &b| cells[a].2.total_cmp(&cells[b].2).then(b.cmp(&a)))
            else {
                break;
            };
            let (lo, hi, _) = cells[i];
            let m = lo + split(&mut entries[lo..hi]);
            cells[i] = (lo, m, stats(&entries[lo..m]).2);
            cells.push((m, hi, stats(&entries[m..hi]).2));
        }
        let mut means: Vec<[f32; 3]> = cells
            .iter()
            .map(|&(lo, hi, _)| {
                let (k, s, _) = stats(&entries[lo..hi]);
                s.map(|v| (v / k as f64) as f32)
            })
            .collect();
        for _ in 0..LLOYD {
            let near = Nearest::new(&means);
            let mut acc = vec![([0f64; 3], 0u64); means.len()];
            for e in &entries {
                let a = &mut acc[near.find(e.rgb)];
                for k in 0..3 {
                    a.0[k] += e.rgb[k] as f64 * e.n as f64;
                }
                a.1 += e.n;
            }
            for (m, (s, k)) in means.iter_mut().zip(acc) {
                if k > 0 {
                    *m = s.map(|v| (v / k as f64) as f32);
                }
            }
        }
        means.iter().map(|m| m.map(|v| v.round().clamp(0.0, 255.0) as u8)).collect()
    };

    let near = Nearest::new(&palette.iter().map(|p| p.map(|v| v as f32)).collect::<Vec<_>>());
    let map: FxHashMap<[u8; 3], u8> = entries.iter().map(|e| (e.rgb, near.find(e.rgb) as u8)).collect();
    let mut index = Vec::with_capacity(rgb.len() / 3);
    let mut last: Option<([u8; 3], u8)> = None;
    for p in rgb.chunks_exact(3) {
        let c = [p[0], p[1], p[2]];
        let i = match last {
            Some((r, i)) if r == c => i,
            _ => {
                let i = map[&c];
                last = Some((c, i));
                i
            }
        };
        index.push(i);
    }
    Quantized { palette, index }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(rgb: &[u8], q: &Quantized) -> (f64, i32) {
        let (mut sum, mut max) = (0f64, 0i32);
        for (p, &i) in rgb.chunks_exact(3).zip(&q.index) {
            let c = q.palette[i as usize];
            let d: i32 = (0..3).map(|k| (p[k] as i32 - c[k] as i32).pow(2)).sum();
            sum += d as f64;
            max = max.max(d);
        }
        ((sum / q.index.len() as f64).sqrt(), max)
    }

    #[test]
    fn few_colours_are_kept_exactly() {
        let rgb: Vec<u8> = (0..300).flat_map(|i| [(i % 5 * 50) as u8, 7, (i % 3) as u8]).collect();
        let q = quantize(&rgb, 256);
        assert_eq!(q.palette.len(), 15);
        assert_eq!(error(&rgb, &q), (0.0, 0));
    }

    /// A smooth ramp of 4096 colours (a 64 × 64 grid in red and green, steps of 4) with a rare
    /// far colour: the ramp as close as 256 colours can draw it (4 × 4 colours an entry: an rms
    /// error of √40 = 6.32 levels; a popularity palette, keeping the first 256, is over 50 off),
    /// the rare colour exactly (it is its own box), every pixel on its nearest entry.
    #[test]
    fn a_ramp_is_close_and_a_rare_far_colour_keeps_its_entry() {
        let mut rgb: Vec<u8> = (0..64 * 64).flat_map(|i| [(i % 64 * 4) as u8, (i / 64 * 4) as u8, 40]).collect();
        for _ in 0..20 {
            rgb.extend_from_slice(&[200, 30, 250]);
        }
        let q = quantize(&rgb, 256);
        assert_eq!(q.palette.len(), 256);
        let (rms, max) = error(&rgb, &q);
        assert!(rms < 6.5 && max <= 200, "rms {rms}, max² {max}");
        assert!(q.palette.contains(&[200, 30, 250]));
        let d = |a: [u8; 3], b: &[u8]| (0..3).map(|k| (a[k] as i32 - b[k] as i32).pow(2)).sum::<i32>();
        for (p, &i) in rgb.chunks_exact(3).zip(&q.index).step_by(7) {
            let mine = d(q.palette[i as usize], p);
            assert!(q.palette.iter().all(|&c| mine <= d(c, p)), "{p:?}");
        }
        assert_eq!(quantize(&rgb, 256), q, "the same pixels, the same palette and indices");
    }
}
