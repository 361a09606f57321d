//! The car's pictures: the car at design from the front and from the side ([`Scene::car`],
//! fixed orthographic cameras framed on the scene), each at the page's size and at the sheet's;
//! and the car's charts as PNGs.

use super::{CarAnalysis, CarCharts, ReportError};
use crate::car::CarValues;
use crate::math::Point3;
use crate::picture::to_rgb;
use crate::plot::{self, Figure};
use crate::render::Renderer;
use crate::report::{chart_sizes, encode_chart_png, encode_png, encode_render_png, CHART_SIZE};
use crate::scene::{Camera, CarMarks, Scene, View};
use image::RgbImage;

/// File stems under `views/`.
pub const FRONT: &str = "car-front";
pub const SIDE: &str = "car-side";

/// The page's pictures, px: the front view at the corner views' size, the side view twice as wide.
pub const PAGE_FRONT_SIZE: (u32, u32) = crate::report::views::VIEW_SIZE;
pub const PAGE_SIDE_SIZE: (u32, u32) = (1060, 360);
/// The sheet's (and the PDF's, at about 150 dpi there too).
pub const SHEET_FRONT_SIZE: (u32, u32) = (470, 440);
pub const SHEET_SIDE_SIZE: (u32, u32) = (1168, 300);

/// What the pictures mark: the car's solution's roll centres (at each axle's x, on the centre
/// line, `roll_center_height_mm` above z_g) and its sprung mass's centre.
pub fn marks(v: &CarValues) -> CarMarks {
    let rc = |a: &crate::car::AxleValues| Point3::new(a.x_mm, 0.0, v.ground_z_mm + a.roll_center_height_mm);
    CarMarks {
        roll_centre_front: rc(&v.front),
        roll_centre_rear: rc(&v.rear),
        sprung_cg: Point3::new(v.sprung_cg_x_mm, 0.0, v.sprung_cg_z_mm),
        ground_z: v.ground_z_mm,
    }
}

/// The car's scene (what every view of it draws).
pub fn scene(a: &CarAnalysis) -> Result<Scene, ReportError> {
    let c = &a.car;
    Scene::car((&c.front.design, &c.front.corner), (&c.rear.design, &c.rear.corner), &marks(&a.values))
        .map_err(|error| ReportError::Roll { file: c.file.clone(), error })
}

/// The camera of `view` at `size` for the car's scene.
pub fn camera(scene: &Scene, view: View, (w, h): (u32, u32)) -> Camera {
    Camera::for_scene(view, scene, w, h)
}

/// The car's views, drawn.
#[derive(Debug, Clone)]
pub struct CarViews {
    pub front_png: Vec<u8>,
    pub side_png: Vec<u8>,
    pub sheet_front: RgbImage,
    pub sheet_side: RgbImage,
    /// The sheet's pictures as PNGs (the PDF's).
    pub sheet_front_png: Vec<u8>,
    pub sheet_side_png: Vec<u8>,
}

/// Opens a device and draws the car's four pictures from one upload of its scene.
pub fn render(a: &CarAnalysis) -> Result<CarViews, ReportError> {
    let renderer = Renderer::new().map_err(|e| ReportError::NoAdapter(e.to_string()))?;
    let scene = scene(a)?;
    let shots =
        [(View::Front, PAGE_FRONT_SIZE), (View::Side, PAGE_SIDE_SIZE), (View::Front, SHEET_FRONT_SIZE), (View::Side, SHEET_SIDE_SIZE)];
    let cams: Vec<(Camera, (u32, u32))> = shots.iter().map(|&(v, s)| (camera(&scene, v, s), s)).collect();
    let heights: Vec<(&Camera, u32)> = cams.iter().map(|(c, (_, h))| (c, *h)).collect();
    let mesh = renderer.upload(&scene, &heights);
    let mut out = Vec::new();
    for (cam, (w, h)) in &cams {
        let img = renderer.render_mesh(&mesh, cam, *w, *h).map_err(|e| match e {
            crate::render::RenderError::NoAdapter { .. } | crate::render::RenderError::Device(_) => ReportError::NoAdapter(e.to_string()),
            e => ReportError::Render(format!("rendering the car's views failed: {e}")),
        })?;
        out.push(to_rgb(&img));
    }
    let pngs = out.iter().map(encode_render_png).collect::<Result<Vec<_>, _>>()?;
    let mut pngs = pngs.into_iter();
    let mut imgs = out.into_iter().skip(2);
    let (front_png, side_png, sheet_front_png, sheet_side_png) =
        (pngs.next().expect("four"), pngs.next().expect("four"), pngs.next().expect("four"), pngs.next().expect("four"));
    Ok(CarViews {
        front_png,
        side_png,
        sheet_front: imgs.next().expect("four"),
        sheet_side: imgs.next().expect("four"),
        sheet_front_png,
        sheet_side_png,
    })
}

/// The car's charts as the page shows them (PNG at [`CHART_SIZE`]) and as the sheet does (RGB
/// at [`crate::report::sheet::CHART_SIZE`]); the bar chart also at twice the PDF's size, PNG.
#[derive(Debug, Clone)]
pub struct ChartImages {
    pub camber: Vec<u8>,
    pub loads: Vec<u8>,
    pub split: Vec<u8>,
    pub sheet: [RgbImage; 3],
    pub split_print: Vec<u8>,
}

/// The PDF's bar chart, px (about 200 dpi in its box of a half page's width).
pub const SPLIT_PRINT_SIZE: (u32, u32) = (1040, 740);

pub fn charts(c: &CarCharts) -> Result<ChartImages, ReportError> {
    let (camber, loads) = (Figure::Lines(c.camber.clone()), Figure::Lines(c.loads.clone()));
    let line = |f: &Figure| -> Result<Vec<u8>, ReportError> { encode_chart_png(&plot::render_rgb_with(f, CHART_SIZE, chart_sizes())?, f) };
    let split_page = plot::car::render_split(&c.split, CHART_SIZE, chart_sizes())?;
    let sheet_size = crate::report::sheet::CHART_SIZE;
    let sheet = [
        plot::render_rgb(&camber, sheet_size)?,
        plot::render_rgb(&loads, sheet_size)?,
        plot::car::render_split(&c.split, sheet_size, plot::style::Sizes::for_chart(sheet_size.0, sheet_size.1))?,
    ];
    let print = plot::car::render_split(&c.split, SPLIT_PRINT_SIZE, plot::style::Sizes::for_chart(SPLIT_PRINT_SIZE.0, SPLIT_PRINT_SIZE.1))?;
    Ok(ChartImages { camber: line(&camber)?, loads: line(&loads)?, split: bars_png(&split_page)?, sheet, split_print: bars_png(&print)? })
}

/// A bar chart's PNG: in the line charts' colours where it fits, else whole.
fn bars_png(img: &RgbImage) -> Result<Vec<u8>, ReportError> {
    match crate::picture::palette::encode_reduced(img, crate::picture::palette::LINE_CHART_COLOURS) {
        Some(png) => Ok(png),
        None => encode_png(img),
    }
}
