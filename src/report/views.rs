//! The report's 3D views: the only file that touches the renderer (`crate::render`) and the
//! scene (`crate::scene`).
//!
//! One [`Renderer`] (one device, its pipelines compiled once) draws every frame. Each view is a
//! plain [`ViewImage`]: a file stem, a title and caption for the page, and the picture.

use crate::design::{Axle, Design};
use crate::kinematics::statics::CaseLoads;
use crate::kinematics::{Corner, PoseError};
use crate::render::{Mesh, RenderError, Renderer};
use crate::scene::{self, Camera, Scene, SceneOptions, SurfaceMetric, View};
use image::RgbaImage;

/// Pixel size of every view: the size the page shows it at (520 CSS px), so the page carries no
/// pixels it throws away (issue 13: a quarter of the bytes of the 2× picture). The file is the same
/// picture, a click away (the page links each picture to it); `wishbone render` makes any size.
pub const VIEW_SIZE: (u32, u32) = (520, 416);

/// One rendered view of the corner.
#[derive(Debug, Clone)]
pub struct ViewImage {
    /// File stem under `views/` and the key in the page, e.g. `iso`.
    pub name: &'static str,
    pub title: &'static str,
    pub caption: String,
    pub image: RgbaImage,
}

/// Why the views could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// No graphics adapter (or device) is usable: the environment's fault, exit 3.
    #[error("{0}")]
    NoAdapter(String),
    /// A pose of the design could not be reached: the design's fault, exit 2.
    #[error("{file}: {error}")]
    Pose { file: String, error: PoseError },
    /// The device failed while drawing.
    #[error("rendering the `{view}` view failed: {message}")]
    Render { view: &'static str, message: String },
}

/// The renderer, opened once for all views.
pub struct ViewRenderer {
    renderer: Renderer,
}

impl ViewRenderer {
    /// Opens the graphics device; [`ViewError::NoAdapter`] when none is usable.
    pub fn open() -> Result<ViewRenderer, ViewError> {
        Renderer::new().map(|renderer| ViewRenderer { renderer }).map_err(|e| ViewError::NoAdapter(e.to_string()))
    }

    /// The renderer itself (the report's animations draw on the same device).
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// "llvmpipe (Vulkan, Cpu)": what drew the views, for logs.
    pub fn adapter(&self) -> String {
        let i = self.renderer.info();
        format!("{} ({}, {})", i.name, i.backend, i.device_type)
    }

    /// The views of `design` in page order: front, side, top, iso (design position), ghosted
    /// extremes (iso) and, front only, the kinematic surface coloured by camber (iso); and the
    /// iso view at design again at `sheet_size` (the sheet's: smaller, with the overlay text at
    /// its own 1× scale rather than a downscaled one). The five pictures of the design position
    /// are drawn from one upload of its scene. `done` is called after each view (for progress).
    pub fn render_all(
        &self,
        design: &Design,
        corner: &Corner,
        sheet_size: (u32, u32),
        mut done: impl FnMut(&'static str),
    ) -> Result<(Vec<ViewImage>, RgbaImage), ViewError> {
        let pose_err = |source: PoseError| ViewError::Pose { file: design.file.clone(), error: source };
        let pose = *corner.design_pose();
        let options = SceneOptions { mirror: false, markers: true, axes: true };
        let at_design = Scene::from_pose(design, corner, &pose, options);
        let views = [
            (View::Front, "front", "Front view", "From ahead, orthographic: camber, KPI, scrub radius and the roll centre."),
            (View::Side, "side", "Side view", "From the left, orthographic: caster, trail and the side-view arm geometry."),
            (View::Top, "top", "Top view", "From above, orthographic: the arms' pivot axes, the tie rod and the rack."),
            (View::Iso, "iso", "Iso view", "From ahead, outboard and above, in perspective."),
        ];
        let camera = |scene: &Scene, view: View, (w, h): (u32, u32)| (Camera::for_scene(view, scene, w, h), (w, h));
        let shots: Vec<_> = views.iter().map(|v| camera(&at_design, v.0, VIEW_SIZE)).collect();
        let sheet_shot = camera(&at_design, View::Iso, sheet_size);
        let heights: Vec<(&Camera, u32)> = shots.iter().chain([&sheet_shot]).map(|(c, (_, h))| (c, *h)).collect();
        let mesh = self.renderer.upload(&at_design, &heights);
        let mut out = Vec::new();
        for ((_, name, title, caption), shot) in views.into_iter().zip(&shots) {
            let image = self.frame(&mesh, shot, name)?;
            out.push(ViewImage { name, title, caption: caption.to_string(), image });
            done(name);
        }
        let sheet_iso = self.frame(&mesh, &sheet_shot, "iso")?;

        let ghosted = Scene::ghosted(design, corner, &pose, options).map_err(pose_err)?;
        let lock = match (design.axle, design.rack) {
            (Axle::Front, Some(r)) => format!(" and both full locks (rack {} and {} mm)", super::display(r.min), super::display(r.max)),
            _ => String::new(),
        };
        let caption = format!(
            "The design position, with full bump (+{} mm), full droop (−{} mm){lock} drawn translucent over it.",
            super::display(design.travel.bump),
            super::display(design.travel.droop),
        );
        let image = self.one(&ghosted, View::Iso, "ghosted")?;
        out.push(ViewImage { name: "ghosted", title: "Ghosted extremes", caption, image });
        done("ghosted");

        if design.axle == Axle::Front {
            let surface = scene::default_surface(design, corner).map_err(pose_err)?;
            let s = Scene::surface(design, corner, &surface, SurfaceMetric::Camber);
            let image = self.one(&s, View::Iso, "surface")?;
            let caption = "The seed's kinematic surface: the wheel centre over the (λ, rack) grid of the surface charts (full \
                           droop to full bump and a tenth more either side, by the rack's range), coloured by camber."
                .to_string();
            out.push(ViewImage { name: "surface", title: "Kinematic surface", caption, image });
            done("surface");
        }
        Ok((out, sheet_iso))
    }

    /// The iso view at design alone at `size` (the PDF handout's 300 dpi picture, tall enough for
    /// the overlay's type to print legibly: `pdf::PRINT_ISO_SIZE`).
    pub fn render_iso(&self, design: &Design, corner: &Corner, size: (u32, u32)) -> Result<RgbaImage, ViewError> {
        let scene = Scene::from_pose(design, corner, corner.design_pose(), SceneOptions { mirror: false, markers: true, axes: true });
        let camera = Camera::for_scene(View::Iso, &scene, size.0, size.1);
        self.frame(&self.renderer.upload(&scene, &[(&camera, size.1)]), &(camera, size), "iso")
    }

    /// One iso view per load case (docs/loads.md) at the case's pose, every member coloured by its axial
    /// force on one scale for all cases (± the largest member force of any case), so the pictures
    /// compare; in case order.
    pub fn render_loads(&self, design: &Design, corner: &Corner, loads: &[CaseLoads]) -> Result<Vec<RgbaImage>, ViewError> {
        let scale = loads.iter().map(CaseLoads::max_member_force).fold(0.0, f64::max);
        loads.iter().map(|l| self.one(&Scene::loaded(design, corner, l, scale), View::Iso, "loads")).collect()
    }

    /// The Packaging section's views (docs/packaging.md): for each clearance of `c`, in
    /// [`super::packaging::WHICH`] order, the corner at its worst pose with its packaging solids
    /// and that clearance's closest pair marked, iso.
    pub fn render_packaging(
        &self,
        design: &Design,
        corner: &Corner,
        c: &super::packaging::Clearances,
    ) -> Result<Vec<RgbaImage>, ViewError> {
        use crate::scene::packaging::Mark;
        let pose_err = |source: PoseError| ViewError::Pose { file: design.file.clone(), error: source };
        let options = SceneOptions { mirror: false, markers: false, axes: true };
        super::packaging::WHICH
            .iter()
            .map(|&w| {
                let worst = c.worst(w);
                let pose = corner.pose_at_travel(worst.travel, worst.rack).map_err(pose_err)?;
                let mark = match w {
                    crate::plot::clearance::Which::Wheel => Mark::Wheel,
                    crate::plot::clearance::Which::Link => Mark::Link,
                };
                self.one(&Scene::packaged(design, corner, &pose, options, &[mark]), View::Iso, "packaging")
            })
            .collect()
    }

    /// `scene` alone from `view` at [`VIEW_SIZE`].
    fn one(&self, scene: &Scene, view: View, name: &'static str) -> Result<RgbaImage, ViewError> {
        let (w, h) = VIEW_SIZE;
        let camera = Camera::for_scene(view, scene, w, h);
        self.frame(&self.renderer.upload(scene, &[(&camera, h)]), &(camera, VIEW_SIZE), name)
    }

    /// An uploaded scene through one of the cameras it was uploaded for.
    fn frame(&self, mesh: &Mesh<'_>, (camera, (w, h)): &(Camera, (u32, u32)), name: &'static str) -> Result<RgbaImage, ViewError> {
        self.renderer.render_mesh(mesh, camera, *w, *h).map_err(|e| match e {
            RenderError::NoAdapter { .. } | RenderError::Device(_) => ViewError::NoAdapter(e.to_string()),
            e => ViewError::Render { view: name, message: e.to_string() },
        })
    }
}

/// How many views [`ViewRenderer::render_all`] draws for `design` (for the progress bar).
pub fn count(design: &Design) -> usize {
    if design.axle == Axle::Front {
        6
    } else {
        5
    }
}
