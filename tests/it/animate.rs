//! `wishbone animate`: the APNG decoded (frame count, delays, loop, every frame full size), its
//! first and middle frames against goldens, the captions' values, and bad requests.

use crate::golden;
use crate::render::TOLERANCE;
use crate::support::{on_ci, root, skip, stderr};
use image::RgbaImage;
use std::process::{Command, Output};

fn animate(args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.arg("animate").args(args).current_dir(root()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
    crate::support::pin_adapter(&mut c);
    c.output().unwrap()
}

/// A decoded APNG: (frames, plays: 0 = for ever, each frame's delay in seconds, the frames).
pub fn decode_apng(bytes: &[u8]) -> (u32, u32, Vec<f64>, Vec<RgbaImage>) {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
    dec.set_transformations(png::Transformations::EXPAND);
    let mut r = dec.read_info().expect("a PNG");
    let actl = r.info().animation_control.expect("an animated PNG (acTL)");
    let (w, h) = (r.info().width, r.info().height);
    let (mut delays, mut frames) = (Vec::new(), Vec::new());
    // Composited as a player does: each frame's rectangle over the canvas (dispose none); the
    // first replaces it (blend source), the rest are drawn over it (blend over), their
    // transparent pixels (unchanged since the frame before) leaving the canvas as it was.
    let mut canvas = image::RgbImage::new(w, h);
    for k in 0..actl.num_frames {
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let out = r.next_frame(&mut buf).expect("a frame");
        let fc = r.info().frame_control.expect("an fcTL per frame");
        let blend = if k == 0 {
            assert_eq!((fc.width, fc.height, fc.x_offset, fc.y_offset), (w, h, 0, 0), "the first frame is the whole picture");
            png::BlendOp::Source
        } else {
            png::BlendOp::Over
        };
        assert_eq!((fc.dispose_op, fc.blend_op), (png::DisposeOp::None, blend));
        let den = if fc.delay_den == 0 { 100 } else { fc.delay_den };
        delays.push(fc.delay_num as f64 / den as f64);
        assert_eq!(out.color_type, png::ColorType::Rgba, "indexed with a transparent entry, expanded to RGBA");
        assert_eq!((out.width, out.height), (fc.width, fc.height));
        for (i, px) in buf[..out.buffer_size()].chunks_exact(4).enumerate() {
            let (x, y) = (fc.x_offset + i as u32 % fc.width, fc.y_offset + i as u32 / fc.width);
            match px[3] {
                255 => canvas.put_pixel(x, y, image::Rgb([px[0], px[1], px[2]])),
                0 => assert_eq!(blend, png::BlendOp::Over, "a transparent pixel in the first frame at ({x}, {y})"),
                a => panic!("partly transparent ({a}) at ({x}, {y})"),
            }
        }
        frames.push(image::DynamicImage::ImageRgb8(canvas.clone()).to_rgba8());
    }
    (actl.num_frames, actl.num_plays, delays, frames)
}

/// The rows of a frame above its caption (src/animate.rs draws that band 3/32 of the height tall,
/// at the bottom).
fn above_caption(img: &RgbaImage) -> u32 {
    img.height() - img.height() / 8
}

/// The pixels that differ between two frames above their captions.
fn moved(a: &RgbaImage, b: &RgbaImage) -> usize {
    let rows = above_caption(a);
    a.enumerate_pixels().filter(|(x, y, p)| *y < rows && *p != b.get_pixel(*x, *y)).count()
}

/// The darkness-weighted mean row of a frame above its caption: where the picture's ink is,
/// vertically (smaller is higher).
fn ink_row(img: &RgbaImage) -> f64 {
    let (mut sum, mut sy) = (0.0, 0.0);
    for (_, y, p) in img.enumerate_pixels().filter(|(_, y, _)| *y < above_caption(img)) {
        let dark = 765.0 - (p[0] as f64 + p[1] as f64 + p[2] as f64);
        (sum, sy) = (sum + dark, sy + dark * y as f64);
    }
    sy / sum
}

/// Frames of the same motion value are the same picture, caption and all; frames of different
/// values differ above their captions by a linkage's worth of pixels (a caption changing over a
/// still picture passed the old check that consecutive frames differ).
fn moves_with(motion: &str, values: &[f64], frames: &[RgbaImage]) {
    assert_eq!(values.len(), frames.len());
    let mut least = usize::MAX;
    for i in 0..frames.len() {
        for j in i + 1..frames.len() {
            if values[i] == values[j] {
                assert!(frames[i] == frames[j], "{motion}: frames {i} and {j} are both at {} but differ", values[i]);
            } else {
                least = least.min(moved(&frames[i], &frames[j]));
            }
        }
    }
    // A linkage's worth: a hundredth of the frame (measured: 2.7k px of 43k at 240 × 180 in the
    // steer, 3.1k in the roll, 16k of 120k at 400 × 300 in the bump).
    let want = (frames[0].width() * frames[0].height()) as usize / 100;
    eprintln!("{motion}: frames of different values differ in {least} px or more above their captions");
    assert!(least >= want, "{motion}: two frames of different values differ by only {least} px above their captions (want {want})");
}

/// The picture changes with the motion's value steadily: of the frames over the design pose's
/// ghost, one nearer in value to a frame differs from it in fewer pixels than one farther (frames
/// in the wrong order, or of another motion's values, fail).
fn farther_is_more_different(motion: &str, values: &[f64], frames: &[RgbaImage]) {
    let ghosted: Vec<usize> = (0..values.len()).filter(|&i| values[i] != 0.0).collect();
    let mut checked = 0;
    for &i in &ghosted {
        for &j in &ghosted {
            for &k in &ghosted {
                let (near, far) = ((values[j] - values[i]).abs(), (values[k] - values[i]).abs());
                if near > 0.0 && far > near {
                    let (a, b) = (moved(&frames[i], &frames[j]), moved(&frames[i], &frames[k]));
                    assert!(a < b, "{motion}: from {} to {} {a} px change, to {} only {b}", values[i], values[j], values[k]);
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 8, "{motion}: {checked} comparisons");
}

fn rendered(o: &Output) -> bool {
    if o.status.code() == Some(3) {
        assert!(!on_ci(), "no graphics adapter under CI: {}", stderr(o));
        skip("no graphics adapter (Debian: apt-get install mesa-vulkan-drivers libvulkan1)");
        return false;
    }
    true
}

#[test]
fn bump_apng_decodes_loops_and_matches_its_goldens() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("bump.png");
    let o = animate(&["designs/fsae-front.yaml", "--motion", "bump", "--frames", "12", "--size", "400x300", "-o", out.to_str().unwrap()]);
    if !rendered(&o) {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    let (n, plays, delays, frames) = decode_apng(&bytes);
    assert_eq!((n, plays), (12, 0), "12 frames, looping for ever");
    assert_eq!(frames.len(), 12);
    assert!(delays.iter().all(|d| (d - 0.2).abs() < 1e-9), "2.4 s a loop: {delays:?}");
    assert!(frames.iter().all(|f| f.dimensions() == (400, 300)));
    // The linkage moves, up in bump and down in droop, and only with the travel: see `moves_with`.
    let (d, _) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let values = wishbone::animate::values(&d, wishbone::animate::Motion::Bump, 12).unwrap();
    moves_with("bump", &values, &frames);
    // Over the design pose's ghost (every frame but those at travel 0), the higher the travel, the
    // higher the ink: a bump drawn as droop fails.
    let mut by_travel: Vec<(f64, f64)> = values.iter().zip(&frames).filter(|(v, _)| **v != 0.0).map(|(v, f)| (*v, ink_row(f))).collect();
    by_travel.sort_by(|a, b| a.0.total_cmp(&b.0));
    by_travel.dedup_by(|a, b| a.0 == b.0);
    for w in by_travel.windows(2) {
        assert!(w[1].1 < w[0].1, "travel {} draws the linkage no higher than travel {}: {by_travel:?}", w[1].0, w[0].0);
    }
    golden::check("animate_bump_first", &frames[0], TOLERANCE);
    // Frame 3 of 12 is full bump (0 → bump → droop → 0).
    golden::check("animate_bump_full_bump", &frames[3], TOLERANCE);
    // Frame 9 is full droop.
    golden::check("animate_bump_full_droop", &frames[9], TOLERANCE);

    // Same inputs, same bytes.
    let again = t.path().join("again.png");
    animate(&["designs/fsae-front.yaml", "--motion", "bump", "--frames", "12", "--size", "400x300", "-o", again.to_str().unwrap()]);
    assert_eq!(std::fs::read(&again).unwrap(), bytes);
}

#[test]
fn steer_and_roll_apngs_and_bad_requests() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("steer.png");
    let o = animate(&["designs/fsae-front.yaml", "--motion", "steer", "--frames", "8", "--size", "240x180", "-o", out.to_str().unwrap()]);
    if !rendered(&o) {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (n, _, delays, frames) = decode_apng(&std::fs::read(&out).unwrap());
    assert_eq!(n, 8);
    assert!(delays.iter().all(|d| (d - 0.3).abs() < 1e-9), "{delays:?}");
    let (d, _) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    use wishbone::animate::{values, Motion};
    moves_with("steer", &values(&d, Motion::Steer, 8).unwrap(), &frames);
    farther_is_more_different("steer", &values(&d, Motion::Steer, 8).unwrap(), &frames);
    let roll = t.path().join("roll.png");
    let o = animate(&["designs/fsae-front.yaml", "--motion", "roll", "--frames", "8", "--size", "240x180", "-o", roll.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (n, _, _, frames) = decode_apng(&std::fs::read(&roll).unwrap());
    assert_eq!(n, 8);
    moves_with("roll", &values(&d, Motion::Roll, 8).unwrap(), &frames);
    // Not `farther_is_more_different`: the grid behind the axle is placed from each frame's own
    // parts, and shifts between the ±3° frames and the rest (13.7k px of 43k at 240 × 180).

    // A rear corner cannot steer; bad frame counts and sizes are usage errors; nothing is written.
    let bad = t.path().join("bad.png");
    let o = animate(&["designs/fsae-rear.yaml", "--motion", "steer", "-o", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("designs/fsae-rear.yaml") && stderr(&o).contains("front corner"), "{}", stderr(&o));
    for args in [["--frames", "1"], ["--frames", "9999"], ["--size", "0x10"]] {
        let mut a = vec!["designs/fsae-front.yaml", "--motion", "bump", "-o", bad.to_str().unwrap()];
        a.extend(args);
        assert_eq!(animate(&a).status.code(), Some(2), "{args:?}");
    }
    assert!(!bad.exists());
}

#[test]
fn captions_and_values_go_there_and_back() {
    let (d, _) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let v = wishbone::animate::values(&d, wishbone::animate::Motion::Bump, 12).unwrap();
    assert_eq!(v.len(), 12);
    assert_eq!(v[0], 0.0);
    assert_eq!(v[3], d.travel.bump);
    assert_eq!(v[9], -d.travel.droop);
    assert_eq!(wishbone::animate::caption(wishbone::animate::Motion::Bump, -0.0), "bump: travel +0.0 mm");
    assert_eq!(wishbone::animate::caption(wishbone::animate::Motion::Steer, -12.5), "steer: rack -12.5 mm");
}

#[test]
fn the_report_page_plays_the_bump_and_steer_animations() {
    use base64::Engine;
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("r");
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.args(["report", "designs/fsae-front.yaml", "--quiet", "-o", dir.to_str().unwrap()]).current_dir(root()).env_remove("CI");
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    crate::support::pin_adapter(&mut c);
    let o = c.output().unwrap();
    if !rendered(&o) {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let prefix = "src=\"data:image/apng;base64,";
    let embedded: Vec<Vec<u8>> = html
        .match_indices(prefix)
        .map(|(i, _)| {
            let rest = &html[i + prefix.len()..];
            base64::engine::general_purpose::STANDARD.decode(&rest[..rest.find('"').unwrap()]).unwrap()
        })
        .collect();
    assert_eq!(embedded.len(), 2, "bump and steer in the page");
    for (bytes, name) in embedded.iter().zip(["bump", "steer"]) {
        assert_eq!(bytes, &std::fs::read(dir.join(format!("animations/{name}.png"))).unwrap(), "{name}: the page's is the file's");
        let (n, plays, delays, frames) = decode_apng(bytes);
        assert_eq!((n as usize, plays), (wishbone::report::ANIMATION_FRAMES, 0));
        let delay = 2.4 / wishbone::report::ANIMATION_FRAMES as f64;
        assert!(delays.iter().all(|d| (d - delay).abs() < 1e-9), "{name}: {delays:?}");
        assert_eq!(frames[0].dimensions(), wishbone::report::ANIMATION_SIZE);
        // 24 frames of 520 × 416 (issue 25): bump 359 kB, steer 196 kB here (250 kB held 12 of
        // 320 × 240, 100 and 58 kB).
        assert!(bytes.len() < 400_000, "{name}: {} bytes", bytes.len());
    }
    // Beside the still views, in the views section.
    let views = html.find("<section id=\"views\">").unwrap();
    let end = views + html[views..].find("</section>").unwrap();
    assert!(html[views..end].contains("Bump, animated") && html[views..end].contains("Steer, animated"));
    // A rear corner has no steer.
    let rear = t.path().join("rear");
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.args(["report", "designs/fsae-rear.yaml", "--quiet", "-o", rear.to_str().unwrap()]).current_dir(root()).env_remove("CI");
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    crate::support::pin_adapter(&mut c);
    assert!(matches!(c.output().unwrap().status.code(), Some(0 | 1)));
    assert!(rear.join("animations/bump.png").is_file() && !rear.join("animations/steer.png").exists());
}

/// Issue 25: the page's animations are smooth and read as the views do: at least 24 frames a loop
/// (there and back: 12 a way), at the views' size, each frame's key at the views' 11 px type
/// (measured in the frame, as the views' is); and the committed report's APNGs are those frames.
#[test]
fn the_pages_animations_are_smooth_at_the_views_size() {
    use wishbone::animate::{frames, Motion, Request};
    use wishbone::report::{ANIMATION_FRAMES, ANIMATION_SIZE};
    const { assert!(ANIMATION_FRAMES >= 24, "fewer than 24 frames a loop") };
    assert_eq!(ANIMATION_SIZE, wishbone::report::views::VIEW_SIZE);
    let (d, c) = wishbone::load(&crate::render::design("fsae-front.yaml")).unwrap();
    let req =
        Request { motion: Motion::Bump, frames: ANIMATION_FRAMES, view: wishbone::scene::View::Iso, size: ANIMATION_SIZE, cycle_s: 2.4 };
    let drawn = frames(crate::render::renderer(), &d, &c, &req).unwrap();
    assert_eq!(drawn.len(), ANIMATION_FRAMES);
    // The key reads at 11 px and stays put from frame to frame (placed once, clear of every pose);
    // fsae-front's key has 13 entries (its anti-roll bar and drop link among them).
    let at: Vec<_> = [0, ANIMATION_FRAMES / 4]
        .iter()
        .map(|&k| crate::render::assert_key_reads_at_11_px(&drawn[k], 13, &format!("bump frame {k}")))
        .collect();
    assert_eq!(at[0], at[1], "the key moved between frames");
    for (stem, motions) in [("fsae-front", &["bump", "steer"][..]), ("fsae-rear", &["bump"][..])] {
        for m in motions {
            let bytes = std::fs::read(root().join("reports").join(stem).join("animations").join(format!("{m}.png"))).unwrap();
            let (n, _, delays, frames) = decode_apng(&bytes);
            assert_eq!(n as usize, ANIMATION_FRAMES, "reports/{stem}/animations/{m}.png");
            assert_eq!(frames[0].dimensions(), ANIMATION_SIZE, "reports/{stem}/animations/{m}.png");
            assert!(delays.iter().all(|&s| (s - 0.1).abs() < 1e-9), "reports/{stem}/animations/{m}.png: {delays:?}");
        }
    }
}
