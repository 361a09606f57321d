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

/// A box's pixel count, channel sums and sums of squares: integers, so the same whatever order
/// its colours are in (as f64 they would round by order: the sums of squares pass 2^53 in no
/// picture, the squares of the sums do).
#[derive(Clone, Copy, Default)]
struct Moments {
    n: u64,
    s: [u64; 3],
    q: [u64; 3],
}

impl Moments {
    fn add(&mut self, rgb: [u8; 3], n: u64) {
        self.n += n;
        for (k, &c) in rgb.iter().enumerate() {
            let c = c as u64;
            self.s[k] += c * n;
            self.q[k] += c * c * n;
        }
    }

    fn of(e: &[Entry]) -> Moments {
        let mut m = Moments::default();
        for x in e {
            m.add(x.rgb, x.n);
        }
        m
    }

    fn plus(&self, o: &Moments) -> Moments {
        Moments { n: self.n + o.n, s: [0, 1, 2].map(|k| self.s[k] + o.s[k]), q: [0, 1, 2].map(|k| self.q[k] + o.q[k]) }
    }

    fn minus(&self, o: &Moments) -> Moments {
        Moments { n: self.n - o.n, s: [0, 1, 2].map(|k| self.s[k] - o.s[k]), q: [0, 1, 2].map(|k| self.q[k] - o.q[k]) }
    }

    /// Channel `k`'s summed squared deviation from its mean times the pixel count (n² × its
    /// variance), exactly: n·Σc² − (Σc)², in integers (under 2^96 for any picture), so that equal
    /// spreads compare equal and the channel of a tie is the lowest.
    fn spread(&self, k: usize) -> u128 {
        self.n as u128 * self.q[k] as u128 - (self.s[k] as u128).pow(2)
    }

    /// The channel of largest spread, the lowest of equals.
    fn widest(&self) -> usize {
        (0..3).rev().max_by_key(|&k| self.spread(k)).expect("three channels")
    }

    /// The summed squared RGB distance of the box's pixels to their mean.
    fn error(&self) -> f64 {
        let s = self.s.map(|v| v as f64);
        (self.q[0] + self.q[1] + self.q[2]) as f64 - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / self.n.max(1) as f64
    }

    fn mean(&self) -> [f32; 3] {
        self.s.map(|v| (v as f64 / self.n as f64) as f32)
    }
}

/// Splits the box `e` (at least two colours, moments `m`) along its channel of largest spread at
/// the cut that leaves the least summed squared error in the two parts: the channel's values are
/// binned (every cut between two values it takes is tried, from the bins' running sums), and `e`
/// is partitioned at the best, the values up to it first. Returns the cut (1 .. len) and the
/// first part's moments.
fn split(e: &mut [Entry], m: &Moments) -> (usize, Moments) {
    let k = m.widest();
    let mut bins = [Moments::default(); 256];
    for x in e.iter() {
        bins[x.rgb[k] as usize].add(x.rgb, x.n);
    }
    let last = bins.iter().rposition(|b| b.n > 0).expect("a colour");
    let mut left = Moments::default();
    let mut best = (f64::INFINITY, 0, Moments::default());
    for (v, b) in bins[..last].iter().enumerate() {
        if b.n == 0 {
            continue;
        }
        left = left.plus(b);
        let err = left.error() + m.minus(&left).error();
        if err < best.0 {
            best = (err, v, left);
        }
    }
    // The widest channel of two or more colours takes two values or more: a cut was tried.
    debug_assert!(best.0.is_finite(), "no cut in a box of {} colours", e.len());
    let cut = best.1 as u8;
    // Partition: the colours with the channel's value up to the cut first.
    let mut i = 0;
    for j in 0..e.len() {
        if e[j].rgb[k] <= cut {
            e.swap(i, j);
            i += 1;
        }
    }
    (i, best.2)
}

/// Nearest-entry search over a palette kept sorted by red: from the entry nearest in red outwards,
/// stopping on each side once the red difference alone exceeds the best distance so far, which
/// starts as a guess's (the colour's box, or its entry in the iteration before: nearly always the
/// answer, so few entries are looked at). The answer is the guess's or a nearer one's, ties to
/// the lower index: the same as a search of every entry.
struct Nearest {
    /// (red, green, blue, original index), sorted by red then index.
    sorted: Vec<([f32; 3], usize)>,
    by_index: Vec<[f32; 3]>,
    /// For each red value, how many entries have less red: where its search starts.
    start: [u16; 256],
}

impl Nearest {
    fn new(palette: &[[f32; 3]]) -> Nearest {
        let mut sorted: Vec<([f32; 3], usize)> = palette.iter().copied().zip(0..).collect();
        sorted.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]).then(a.1.cmp(&b.1)));
        let start = std::array::from_fn(|r| sorted.partition_point(|p| p.0[0] < r as f32) as u16);
        Nearest { sorted, by_index: palette.to_vec(), start }
    }

    fn find(&self, c: [u8; 3], guess: usize) -> usize {
        let c = c.map(|v| v as f32);
        let d2 = |p: &[f32; 3]| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
        let start = self.start[c[0] as usize] as usize;
        let mut best = (d2(&self.by_index[guess]), guess);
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

/// A colour as one integer, 0xRRGGBB: hashed in one step, and ordered as `[r, g, b]` is.
fn key(c: [u8; 3]) -> u32 {
    (c[0] as u32) << 16 | (c[1] as u32) << 8 | c[2] as u32
}

/// Each colour of `rgb` (packed RGB) with how many pixels have it, in colour order; counted a
/// run of one colour at a time (these pictures are mostly runs). FxHash on the colour as one
/// integer: with the standard SipHash, hashing was about 40 % of the quantizer's time in a profile
/// of the report.
pub fn colour_counts(rgb: &[u8]) -> Vec<([u8; 3], u64)> {
    let mut counts: FxHashMap<u32, u64> = FxHashMap::default();
    let mut run: Option<(u32, u64)> = None;
    for p in rgb.chunks_exact(3) {
        let c = key([p[0], p[1], p[2]]);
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
    let mut v: Vec<(u32, u64)> = counts.into_iter().collect();
    v.sort_unstable_by_key(|e| e.0);
    v.into_iter().map(|(c, n)| ([(c >> 16) as u8, (c >> 8) as u8, c as u8], n)).collect()
}

/// `rgb` (packed RGB pixels) in at most `n` colours (1 ..= 256). A picture with at most `n`
/// distinct colours keeps them exactly.
pub fn quantize(rgb: &[u8], n: usize) -> Quantized {
    let n = n.clamp(1, 256);
    let mut entries: Vec<Entry> = colour_counts(rgb).into_iter().map(|(rgb, n)| Entry { rgb, n }).collect();
    // Each colour's entry in the palette as last found (the search's guess): with few colours,
    // its own; else its box's, set by the median cut.
    let mut guess: Vec<u16> = vec![0; entries.len()];
    let palette: Vec<[u8; 3]> = if entries.len() <= n {
        guess.iter_mut().zip(0..).for_each(|(g, i)| *g = i);
        entries.iter().map(|e| e.rgb).collect()
    } else {
        median_cut(&mut entries, &mut guess, n)
    };
    let near = Nearest::new(&palette.iter().map(|p| p.map(|v| v as f32)).collect::<Vec<_>>());
    let map: FxHashMap<u32, u8> = entries.iter().zip(&guess).map(|(e, &g)| (key(e.rgb), near.find(e.rgb, g as usize) as u8)).collect();
    Quantized { palette, index: indices(rgb, &map) }
}

/// `rgb` in at most `n` colours (1 ..= 256) of which the first are `keep` (a colour map's
/// entries: at most `n`, the repeats dropped), whatever their pixel counts: a colour within
/// `reach²` (squared RGB distance) of a kept entry is drawn by the kept entries, and the other
/// entries are chosen for the other colours alone by the median cut of [`quantize`] (the text,
/// the lines and their antialiasing). Every pixel is drawn in its nearest entry, ties to the
/// lower index (so to a kept one). A picture of at most `n` colours keeps them exactly.
///
/// A heat map's colour ramp covers most of its pixels, and its ends can be rare (a corner of the
/// plot, a few rows of the colour bar): a quantizer that minimises the error over all pixels spends
/// no entry there, and the keep-the-commonest palette drew the top of viridis grey (issue 25).
pub fn quantize_keeping(rgb: &[u8], n: usize, keep: &[[u8; 3]], reach2: u32) -> Quantized {
    let n = n.clamp(1, 256);
    let counts = colour_counts(rgb);
    if counts.len() <= n {
        return quantize(rgb, n);
    }
    let mut kept: Vec<[u8; 3]> = Vec::with_capacity(n);
    for &c in keep {
        if kept.len() < n && !kept.contains(&c) {
            kept.push(c);
        }
    }
    if kept.is_empty() {
        return quantize(rgb, n);
    }
    let d2 = |a: [u8; 3], b: [u8; 3]| (0..3).map(|k| (a[k] as i32 - b[k] as i32).pow(2) as u32).sum::<u32>();
    let near_kept = Nearest::new(&kept.iter().map(|p| p.map(|v| v as f32)).collect::<Vec<_>>());
    let mut rest: Vec<Entry> =
        counts.iter().filter(|(c, _)| d2(kept[near_kept.find(*c, 0)], *c) > reach2).map(|&(rgb, n)| Entry { rgb, n }).collect();
    let room = n - kept.len();
    let mut palette = kept;
    if rest.len() <= room {
        palette.extend(rest.iter().map(|e| e.rgb));
    } else if room > 0 {
        let mut guess = vec![0; rest.len()];
        palette.extend(median_cut(&mut rest, &mut guess, room));
    }
    let near = Nearest::new(&palette.iter().map(|p| p.map(|v| v as f32)).collect::<Vec<_>>());
    let map: FxHashMap<u32, u8> = counts.iter().map(|&(c, _)| (key(c), near.find(c, 0) as u8)).collect();
    Quantized { palette, index: indices(rgb, &map) }
}

/// At most `n` colours for `entries` (more than `n`): the variance-minimising median cut and
/// [`LLOYD`] refinements; `guess` is left as each colour's entry in the last iteration.
fn median_cut(entries: &mut [Entry], guess: &mut [u16], n: usize) -> Vec<[u8; 3]> {
    // (lo, hi, moments, squared error) boxes of `entries`.
    let all = Moments::of(entries);
    let mut cells = vec![(0, entries.len(), all, all.error())];
    while cells.len() < n {
        let Some(i) =
            (0..cells.len()).filter(|&i| cells[i].1 - cells[i].0 > 1).max_by(|&a, &b| cells[a].3.total_cmp(&cells[b].3).then(b.cmp(&a)))
        else {
            break;
        };
        let (lo, hi, m, _) = cells[i];
        let (cut, left) = split(&mut entries[lo..hi], &m);
        let right = m.minus(&left);
        cells[i] = (lo, lo + cut, left, left.error());
        cells.push((lo + cut, hi, right, right.error()));
    }
    let mut means: Vec<[f32; 3]> = cells.iter().map(|c| c.2.mean()).collect();
    for (i, &(lo, hi, _, _)) in cells.iter().enumerate() {
        guess[lo..hi].fill(i as u16);
    }
    for _ in 0..LLOYD {
        let near = Nearest::new(&means);
        let mut acc = vec![([0f64; 3], 0u64); means.len()];
        for (e, g) in entries.iter().zip(guess.iter_mut()) {
            *g = near.find(e.rgb, *g as usize) as u16;
            let a = &mut acc[*g as usize];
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
}

/// Each pixel's palette index through `map` (every colour of `rgb` in it), a run at a time.
fn indices(rgb: &[u8], map: &FxHashMap<u32, u8>) -> Vec<u8> {
    let mut index = Vec::with_capacity(rgb.len() / 3);
    let mut last: Option<(u32, u8)> = None;
    for p in rgb.chunks_exact(3) {
        let c = key([p[0], p[1], p[2]]);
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
    index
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

    /// A small deterministic generator (xorshift) for the tests' colours.
    fn colours(seed: u64, n: usize) -> Vec<[u8; 3]> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                [(x >> 8) as u8, (x >> 24) as u8, (x >> 40) as u8]
            })
            .collect()
    }

    /// Whatever the guess, the search gives the nearest entry, ties to the lower index, as a look
    /// at every entry does (a palette with repeated entries and colours on them included). Fails
    /// when the scan stops on a bound the guess does not give.
    #[test]
    fn the_nearest_entry_does_not_depend_on_the_guess() {
        let mut palette: Vec<[f32; 3]> = colours(7, 40).iter().map(|c| c.map(|v| v as f32)).collect();
        palette.extend_from_within(0..5);
        let near = Nearest::new(&palette);
        let d2 = |p: &[f32; 3], c: [u8; 3]| (0..3).map(|k| (p[k] - c[k] as f32).powi(2)).sum::<f32>();
        let queries: Vec<[u8; 3]> = colours(11, 300).into_iter().chain(palette.iter().map(|p| p.map(|v| v as u8))).collect();
        for c in queries {
            let want = (0..palette.len()).min_by(|&a, &b| d2(&palette[a], c).total_cmp(&d2(&palette[b], c)).then(a.cmp(&b))).unwrap();
            for g in 0..palette.len() {
                assert_eq!(near.find(c, g), want, "colour {c:?}, guess {g}");
            }
        }
    }

    /// The binned split makes the cut that sorting the box along the channel and trying every
    /// place between two values finds (the least summed squared error of the two parts, the first
    /// of equals), and its moments are the first part's.
    #[test]
    fn the_split_is_the_best_cut_of_the_sorted_box() {
        for seed in 1..20 {
            let mut e: Vec<Entry> =
                colours(seed, 50 + seed as usize * 7).into_iter().zip(1..).map(|(rgb, i)| Entry { rgb, n: i % 5 + 1 }).collect();
            let m = Moments::of(&e);
            let k = m.widest();
            let mut sorted = e.clone();
            sorted.sort_by_key(|x| x.rgb[k]);
            let want = (1..sorted.len())
                .filter(|&i| sorted[i - 1].rgb[k] != sorted[i].rgb[k])
                .map(|i| (Moments::of(&sorted[..i]).error() + Moments::of(&sorted[i..]).error(), i))
                .fold((f64::INFINITY, 0), |best, c| if c.0 < best.0 { c } else { best });
            let (cut, left) = split(&mut e, &m);
            assert_eq!(cut, want.1, "seed {seed}");
            let mut l: Vec<[u8; 3]> = e[..cut].iter().map(|x| x.rgb).collect();
            let mut w: Vec<[u8; 3]> = sorted[..cut].iter().map(|x| x.rgb).collect();
            l.sort();
            w.sort();
            assert_eq!(l, w, "seed {seed}: the first part's colours");
            let lm = Moments::of(&e[..cut]);
            assert_eq!((left.n, left.s, left.q), (lm.n, lm.s, lm.q));
        }
        // Two cuts leave the same error here: the first is made.
        let mut e: Vec<Entry> = [[200, 0, 0], [0, 0, 0], [100, 0, 0]].into_iter().map(|rgb| Entry { rgb, n: 1 }).collect();
        let m = Moments::of(&e);
        assert_eq!(split(&mut e, &m).0, 1);
        assert_eq!(e[0].rgb, [0, 0, 0]);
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
