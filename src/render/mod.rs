//! Headless rendering of a [`Scene`] with wgpu: no window and no surface, an offscreen texture
//! at twice the picture's size each way, read back and averaged down into an [`RgbaImage`] (2 × 2
//! supersampling, [`SUPERSAMPLE`]).
//!
//! One [`Renderer`] holds the device, the pipelines and the render targets; it draws as many
//! frames as asked (targets are kept while the size stays the same). Draw order: the grid, the
//! opaque parts, then the translucent parts back to front with depth writes off.
//!
//! The backend comes from `WGPU_BACKEND` when set (e.g. `vulkan`, `gl`); otherwise Vulkan, then
//! GL. Without a GPU, Mesa's lavapipe (Debian: `mesa-vulkan-drivers`) is a software Vulkan.
//! `WISHBONE_ADAPTER=cpu` (or [`Renderer::with_choice`]) takes only a software adapter, so that a
//! machine with a GPU draws the pixels the golden images hold.

mod keyplace;
pub mod labels;
mod overlay;
pub mod tessellate;

use crate::math::{Point3, Real, Vector3};
use crate::scene::{grid_for, Camera, GridPlane, Projection, Scene};
use image::RgbaImage;
use std::sync::Mutex;
use tessellate::{closed, tessellate_at, Vertex};
use wgpu::util::DeviceExt;

/// Every WGSL shader of the renderer, by file name (the tests validate each with naga).
pub const SHADERS: [(&str, &str); 2] =
    [("mesh.wgsl", include_str!("../../shaders/mesh.wgsl")), ("grid.wgsl", include_str!("../../shaders/grid.wgsl"))];

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The page: white.
const BACKGROUND: wgpu::Color = wgpu::Color { r: 1.0, g: 1.0, b: 1.0, a: 1.0 };

/// Each picture is drawn this many times its size each way and averaged down: four samples a
/// pixel, on an ordered grid, each shaded. Not MSAA: on lavapipe (software Vulkan, what CI and
/// most desks without a GPU draw with) a 4× MSAA frame cost 1.3–1.7× this one, and its shaders
/// took 55 ms more to compile in every process (measured on fsae-front: 9.4 against 7.0 ms for a
/// 320 × 240 animation frame, 88 against 34 ms for the first frame). A picture whose supersampled
/// targets the device cannot hold (a side over its largest texture, a readback over its largest
/// buffer, or an allocation that fails) is drawn at its own size ([`Renderer::render_mesh`]).
pub const SUPERSAMPLE: u32 = 2;

/// Why a picture could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no usable graphics adapter (tried {tried}). Rendering needs a GPU driver or a software one: on Debian or Ubuntu, \
         `apt-get install mesa-vulkan-drivers libvulkan1` (lavapipe, software Vulkan) and try again{hint}"
    )]
    NoAdapter { tried: String, hint: String },
    #[error("the graphics device could not be opened: {0}")]
    Device(String),
    #[error("WISHBONE_ADAPTER={0}: expected cpu (software adapters only) or any (the default)")]
    Choice(String),
    #[error("the image size {width}×{height} is not drawable: each side must be 1 … {max} pixels")]
    Size { width: u32, height: u32, max: u32 },
    #[error("reading the picture back from the device failed: {0}")]
    Readback(String),
    #[error("the graphics device cannot allocate a {width}×{height} picture ({mib} MiB of render targets): {message}; try a smaller size")]
    OutOfMemory { width: u32, height: u32, mib: u64, message: String },
    #[error("the graphics device failed while drawing: {0}")]
    Draw(String),
    /// The process's memory cannot hold the picture (checked before drawing, or its buffer).
    #[error(transparent)]
    Memory(#[from] crate::memory::MemoryError),
}

/// What the renderer runs on, for logs and benchmarks.
#[derive(Debug, Clone)]
pub struct AdapterInfo {
    pub name: String,
    pub backend: String,
    pub device_type: String,
}

/// A scene's geometry on the device ([`Renderer::upload`]), drawn by [`Renderer::render_mesh`].
pub struct Mesh<'s> {
    /// The scene uploaded (its grid, legend and translucent parts' depths are per frame).
    scene: &'s Scene,
    /// The welded vertices (`None`: the scene has no parts).
    vertices: Option<wgpu::Buffer>,
    /// The welded indices of every part, in scene order.
    indices: Vec<u32>,
    /// Each part's range of `indices`.
    parts: Vec<(u32, u32)>,
}

/// The offscreen targets for one picture size, drawn `factor` times that size each way.
struct Target {
    picture: (u32, u32),
    factor: u32,
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

/// The device, its pipelines and the current targets.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: AdapterInfo,
    max_side: u32,
    max_buffer: u64,
    bind_layout: wgpu::BindGroupLayout,
    grid: wgpu::RenderPipeline,
    opaque: wgpu::RenderPipeline,
    /// Translucent, closed shapes: back faces culled, so each is blended once.
    glass: wgpu::RenderPipeline,
    /// Translucent, open shapes: both sides.
    glass_open: wgpu::RenderPipeline,
    target: Mutex<Option<Target>>,
    /// Errors the device raised outside an error scope (wgpu would otherwise panic on them).
    uncaptured: std::sync::Arc<Mutex<Vec<String>>>,
}

/// Which part of the frame a pipeline draws: the grid first (opaque colour, no depth writes, so
/// the parts always cover it and crossing lines never fight), the opaque parts (depth writes), then
/// the translucent ones (blended, depth-tested, no depth writes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    Grid,
    Opaque,
    Glass,
}

/// The uniform block every shader reads (`Globals` in the WGSL).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light_dir: [f32; 4],
    view_dir: [f32; 4],
    eye: [f32; 4],
    grid: [f32; 4],
}

fn backend_name(b: wgpu::Backends) -> String {
    let mut names = Vec::new();
    for (flag, name) in
        [(wgpu::Backends::VULKAN, "Vulkan"), (wgpu::Backends::GL, "GL"), (wgpu::Backends::METAL, "Metal"), (wgpu::Backends::DX12, "DX12")]
    {
        if b.contains(flag) {
            names.push(name);
        }
    }
    if names.is_empty() {
        "no backend".into()
    } else {
        names.join(", ")
    }
}

/// Which adapters the renderer may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AdapterChoice {
    /// wgpu's default choice among the backends tried: a GPU where there is one, else a software one.
    #[default]
    Any,
    /// Only a CPU (software) adapter, e.g. lavapipe or llvmpipe: the same pixels on a machine with a
    /// GPU as on one without (the tests pin this, as egui_kittest does).
    Cpu,
}

impl AdapterChoice {
    /// From `WISHBONE_ADAPTER`: unset, empty or `any` is [`AdapterChoice::Any`], `cpu` is
    /// [`AdapterChoice::Cpu`]; another value is `Err` with the value.
    pub fn from_env() -> Result<AdapterChoice, String> {
        match std::env::var("WISHBONE_ADAPTER").as_deref() {
            Err(_) | Ok("") | Ok("any") => Ok(AdapterChoice::Any),
            Ok("cpu") => Ok(AdapterChoice::Cpu),
            Ok(other) => Err(other.to_string()),
        }
    }
}

fn request_adapter(backends: wgpu::Backends, choice: AdapterChoice) -> Option<wgpu::Adapter> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    // No validation layers even in debug builds: the same pixels in debug and release.
    desc.flags = wgpu::InstanceFlags::empty().with_env();
    desc.backend_options = wgpu::BackendOptions::from_env_or_default();
    let instance = wgpu::Instance::new(desc);
    let options = wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::default(),
        // wgpu keeps only adapters of device type Cpu when this is set.
        force_fallback_adapter: choice == AdapterChoice::Cpu,
        compatible_surface: None,
        apply_limit_buckets: false,
    };
    pollster::block_on(instance.request_adapter(&options)).ok()
}

impl Renderer {
    /// Opens a device: the backends in `WGPU_BACKEND` if set, else Vulkan, then GL; only a CPU
    /// adapter when `WISHBONE_ADAPTER=cpu` (see [`AdapterChoice::from_env`]).
    pub fn new() -> Result<Renderer, RenderError> {
        let choice = AdapterChoice::from_env().map_err(RenderError::Choice)?;
        Renderer::with_choice(choice)
    }

    /// Opens a device on `backends` only (e.g. to compare Vulkan's pixels with GL's), taking only
    /// the adapters `choice` allows.
    pub fn with_backends(backends: wgpu::Backends, choice: AdapterChoice) -> Result<Renderer, RenderError> {
        let only = if choice == AdapterChoice::Cpu { ", CPU adapters only" } else { "" };
        let adapter = request_adapter(backends, choice)
            .ok_or_else(|| RenderError::NoAdapter { tried: format!("{}{only}", backend_name(backends)), hint: String::new() })?;
        Renderer::with_adapter(adapter)
    }

    /// Opens a device on the backends of `WGPU_BACKEND` (else Vulkan, then GL), taking only the
    /// adapters `choice` allows.
    pub fn with_choice(choice: AdapterChoice) -> Result<Renderer, RenderError> {
        let only = if choice == AdapterChoice::Cpu { ", CPU adapters only" } else { "" };
        let (adapter, tried) = match wgpu::Backends::from_env() {
            Some(b) => {
                // wgpu skips a name it does not know: say which, or the message reads "no backend".
                let value = std::env::var("WGPU_BACKEND").unwrap_or_default();
                let known =
                    ["vulkan", "vk", "gl", "gles", "opengl", "metal", "mtl", "dx12", "d3d12", "webgpu", "primary", "secondary", "noop"];
                let unknown: Vec<&str> = value
                    .split(',')
                    .map(str::trim)
                    .filter(|n| !n.is_empty() && !known.contains(&n.to_ascii_lowercase().as_str()))
                    .collect();
                let named = if unknown.is_empty() {
                    String::new()
                } else {
                    format!(
                        " (WGPU_BACKEND={value:?}: {} is not a backend; use vulkan or gl)",
                        unknown.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                    )
                };
                (request_adapter(b, choice), format!("{} from WGPU_BACKEND{only}{named}", backend_name(b)))
            }
            None => (
                request_adapter(wgpu::Backends::VULKAN, choice).or_else(|| request_adapter(wgpu::Backends::GL, choice)),
                format!("Vulkan, GL{only}"),
            ),
        };
        let Some(adapter) = adapter else {
            let hint = if std::env::var_os("WGPU_BACKEND").is_some() { "; or unset WGPU_BACKEND".to_string() } else { String::new() };
            return Err(RenderError::NoAdapter { tried, hint });
        };
        Renderer::with_adapter(adapter)
    }

    fn with_adapter(adapter: wgpu::Adapter) -> Result<Renderer, RenderError> {
        let ai = adapter.get_info();
        let limits = adapter.limits();
        let (max_side, max_buffer) = (limits.max_texture_dimension_2d, limits.max_buffer_size);
        let desc = wgpu::DeviceDescriptor { label: Some("wishbone"), required_limits: limits, ..Default::default() };
        let (device, queue) = pollster::block_on(adapter.request_device(&desc)).map_err(|e| RenderError::Device(e.to_string()))?;
        // wgpu's default handler panics; every device error becomes a RenderError instead.
        let uncaptured = std::sync::Arc::new(Mutex::new(Vec::new()));
        let sink = uncaptured.clone();
        device.on_uncaptured_error(std::sync::Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let info =
            AdapterInfo { name: ai.name.clone(), backend: format!("{:?}", ai.backend), device_type: format!("{:?}", ai.device_type) };

        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("wishbone"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let module = |name: &str, src: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(name), source: wgpu::ShaderSource::Wgsl(src.into()) })
        };
        let mesh_module = module(SHADERS[0].0, SHADERS[0].1);
        let grid_module = module(SHADERS[1].0, SHADERS[1].1);

        let mesh_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let mesh_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &mesh_attrs,
        })];
        let pipeline = |label: &str,
                        module: &wgpu::ShaderModule,
                        buffers: &[Option<wgpu::VertexBufferLayout>],
                        cull: Option<wgpu::Face>,
                        stage: Stage| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState { module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(stage == Stage::Opaque),
                    depth_compare: Some(if stage == Stage::Grid {
                        wgpu::CompareFunction::Always
                    } else {
                        wgpu::CompareFunction::LessEqual
                    }),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: (stage == Stage::Glass).then_some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let grid = pipeline("grid", &grid_module, &mesh_buffers, None, Stage::Grid);
        let opaque = pipeline("opaque", &mesh_module, &mesh_buffers, None, Stage::Opaque);
        let glass = pipeline("glass", &mesh_module, &mesh_buffers, Some(wgpu::Face::Back), Stage::Glass);
        let glass_open = pipeline("glass-open", &mesh_module, &mesh_buffers, None, Stage::Glass);
        Ok(Renderer {
            device,
            queue,
            info,
            max_side,
            max_buffer,
            bind_layout,
            grid,
            opaque,
            glass,
            glass_open,
            target: Mutex::new(None),
            uncaptured,
        })
    }

    /// The adapter in use.
    pub fn info(&self) -> &AdapterInfo {
        &self.info
    }

    fn make_target(&self, picture: (u32, u32), factor: u32) -> Target {
        let (width, height) = (picture.0 * factor, picture.1 * factor);
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label: &str, format, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture("color", COLOR_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC);
        let color_view = color.create_view(&Default::default());
        let depth = texture("depth", DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT).create_view(&Default::default());
        let padded_row = padded_row(width);
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Target { picture, factor, color, color_view, depth, readback, padded_row }
    }

    /// Draws `scene` through `camera` into a `width` × `height` image (opaque, white background),
    /// with the scene's legend and a scale note drawn over it.
    pub fn render(&self, scene: &Scene, camera: &Camera, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
        self.render_mesh(&self.upload(scene, &[(camera, height)]), camera, width, height)
    }

    /// `scene`'s geometry on the device, for [`Renderer::render_mesh`] to draw through the
    /// `shots` given (each a camera and its picture's height in pixels; others may look coarse):
    /// every part tessellated once (in scene order) at the detail the shot that shows it largest
    /// needs ([`tessellate::tessellate_at`]), welded ([`tessellate::weld`]) and uploaded once; each
    /// part's range of indices is kept, so that a frame orders the translucent parts for its own
    /// camera.
    pub fn upload<'s>(&self, scene: &'s Scene, shots: &[(&Camera, u32)]) -> Mesh<'s> {
        let mut soup: Vec<Vertex> = Vec::new();
        let mut parts = Vec::with_capacity(scene.parts.len());
        for part in &scene.parts {
            let start = soup.len() as u32;
            tessellate_at(part, &mut soup, largest_scale(part, shots));
            parts.push((start, soup.len() as u32));
        }
        let (unique, indices) = tessellate::weld(&soup);
        let vertices = (!unique.is_empty()).then(|| {
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh"),
                contents: bytemuck::cast_slice(&unique),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        Mesh { scene, vertices, indices, parts }
    }

    /// Draws an uploaded scene ([`Renderer::upload`]) as [`Renderer::render`] draws the scene.
    pub fn render_mesh(&self, mesh: &Mesh<'_>, camera: &Camera, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
        let scene = mesh.scene;
        if width == 0 || height == 0 || width > self.max_side || height > self.max_side {
            return Err(RenderError::Size { width, height, max: self.max_side });
        }
        // Drawn supersampled where the device allows (a side of at most half its largest texture,
        // a readback within its largest buffer, and targets it can allocate), else at the
        // picture's size: pixels too small to see a stair step on.
        // The memory the process needs at least (a software device's targets are host memory):
        // colour, depth and readback, 4 bytes a drawn pixel each, and the picture's 4 bytes a pixel
        // (issue 27: an 8192² picture under a 4 GB address space aborted in the allocator after
        // the doubled targets took it all). A size whose own-size drawing cannot fit is refused
        // before the device allocates anything.
        let host = |f: u64| (width as u64 * f) * (height as u64 * f) * 12 + width as u64 * height as u64 * 4;
        let available = crate::memory::available();
        let fits = |f: u32| match (width.checked_mul(f), height.checked_mul(f)) {
            (Some(dw), Some(dh)) => {
                dw <= self.max_side
                    && dh <= self.max_side
                    && padded_row(dw) as u64 * dh as u64 <= self.max_buffer
                    // A quarter kept for the rest: the overlay, the encoding, the libraries' own.
                    && available.is_none_or(|a| host(f as u64) <= a / 4 * 3)
            }
            _ => false,
        };
        if available.is_some_and(|a| host(1) > a) {
            return Err(crate::memory::MemoryError { what: format!("the {width}×{height} picture"), bytes: host(1), available }.into());
        }
        let mut f = if fits(SUPERSAMPLE) { SUPERSAMPLE } else { 1 };
        let mut slot = self.target.lock().unwrap_or_else(|e| e.into_inner());
        while !matches!(&*slot, Some(t) if t.picture == (width, height)) {
            *slot = None; // free the old targets first
            let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
            let invalid = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
            let target = self.make_target((width, height), f);
            let invalid = pollster::block_on(invalid.pop());
            let oom = pollster::block_on(oom.pop());
            match oom.or(invalid) {
                // The targets at the picture's own size may still fit (a quarter of the bytes).
                Some(_) if f > 1 => f = 1,
                Some(e) => {
                    // Colour, depth and the readback buffer, four bytes a drawn pixel each.
                    let bytes = width as u64 * height as u64 * 4 * 3;
                    return Err(RenderError::OutOfMemory { width, height, mib: bytes >> 20, message: e.to_string() });
                }
                None => *slot = Some(target),
            }
        }
        let target = slot.as_ref().expect("a target was just made");
        let f = target.factor;
        let (dw, dh) = (width * f, height * f);
        let frame_scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);

        // Geometry: the grid; opaque parts; translucent parts sorted far to near.
        let grid = grid_for(scene, camera);
        let (grid_vertices, minor_shown) = grid_lines(&grid, camera, height);

        // The frame's indices: the opaque parts in scene order, then the translucent ones far
        // first (ties keep scene order, so the order is total and the same every time), in runs
        // of one pipeline (closed or open).
        let mut indices: Vec<u32> = Vec::with_capacity(mesh.indices.len());
        let range = |i: usize| &mesh.indices[mesh.parts[i].0 as usize..mesh.parts[i].1 as usize];
        for (i, _) in scene.parts.iter().enumerate().filter(|(_, p)| !p.translucent()) {
            indices.extend_from_slice(range(i));
        }
        let opaque_end = indices.len() as u32;
        let depth_of = |p: &crate::scene::Part| (p.centroid() - camera.eye).dot(&camera.forward);
        let mut glass: Vec<_> = scene.parts.iter().enumerate().filter(|(_, p)| p.translucent()).map(|(i, p)| (depth_of(p), i, p)).collect();
        glass.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut runs: Vec<(bool, u32, u32)> = Vec::new();
        for (_, i, part) in glass {
            let start = indices.len() as u32;
            indices.extend_from_slice(range(i));
            let end = indices.len() as u32;
            match runs.last_mut() {
                Some(r) if r.0 == closed(&part.shape) && r.2 == start => r.2 = end,
                _ => runs.push((closed(&part.shape), start, end)),
            }
        }

        let globals = globals(camera, scene.grid, if scene.legend.is_some() { 0.35 } else { 1.0 });
        let uniform = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("globals"),
            contents: bytemuck::bytes_of(&globals),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &self.bind_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
        });
        let grid_buffer = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("grid"),
            contents: bytemuck::cast_slice(&grid_vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let mesh_buffer = match (&mesh.vertices, indices.is_empty()) {
            (Some(vb), false) => {
                let ib = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("mesh indices"),
                    contents: bytemuck::cast_slice(&indices),
                    usage: wgpu::BufferUsages::INDEX,
                });
                Some((vb, ib))
            }
            _ => None,
        };

        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(BACKGROUND), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &bind, &[]);
            pass.set_pipeline(&self.grid);
            pass.set_vertex_buffer(0, grid_buffer.slice(..));
            pass.draw(0..grid_vertices.len() as u32, 0..1);
            if let Some((buf, ib)) = &mesh_buffer {
                pass.set_vertex_buffer(0, buf.slice(..));
                pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                if opaque_end > 0 {
                    pass.set_pipeline(&self.opaque);
                    pass.draw_indexed(0..opaque_end, 0, 0..1);
                }
                for (closed, start, end) in runs {
                    pass.set_pipeline(if closed { &self.glass } else { &self.glass_open });
                    pass.draw_indexed(start..end, 0, 0..1);
                }
            }
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &target.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &target.readback,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(target.padded_row), rows_per_image: Some(dh) },
            },
            wgpu::Extent3d { width: dw, height: dh, depth_or_array_layers: 1 },
        );
        self.queue.submit([encoder.finish()]);
        if let Some(e) = pollster::block_on(frame_scope.pop()) {
            *slot = None;
            return Err(RenderError::Draw(e.to_string()));
        }
        if let Some(e) = self.uncaptured.lock().ok().and_then(|mut v| v.drain(..).next()) {
            *slot = None;
            return Err(RenderError::Draw(e));
        }

        let slice = target.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv().map_err(|e| RenderError::Readback(e.to_string()))?.map_err(|e| RenderError::Readback(e.to_string()))?;
        let pixels = {
            let data = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
            downsample(&data, target.padded_row as usize, (width, height), f)?
        };
        target.readback.unmap();
        let mut img = RgbaImage::from_raw(width, height, pixels).ok_or_else(|| RenderError::Readback("short read".into()))?;
        overlay::annotate(&mut img, scene, camera, &grid, minor_shown);
        Ok(img)
    }
}

/// A dimension or label the overlay wrote over a picture: its text, the box it took (x, y, width,
/// height, px) and the lines drawn for it (pixel coordinates, the picture's top left at 0, 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    pub text: String,
    pub rect: (i64, i64, i64, i64),
    pub lines: Vec<((f64, f64), (f64, f64))>,
}

/// Where the overlay puts `scene`'s dimensions and labels in a `width` × `height` picture through
/// `camera`, as [`Renderer::render`] draws them (no device needed: the overlay is drawn on the CPU).
pub fn annotations(scene: &Scene, camera: &Camera, width: u32, height: u32) -> Vec<Annotation> {
    let grid = grid_for(scene, camera);
    let (_, minor_shown) = grid_lines(&grid, camera, height);
    let mut img = RgbaImage::from_pixel(width, height, image::Rgba([255, 255, 255, 255]));
    overlay::annotate(&mut img, scene, camera, &grid, minor_shown)
}

/// Where the overlay puts `scene`'s part key in a `width` × `height` picture through `camera` (its
/// box: x, y, width, height, px; `None`: no key), as [`Renderer::render`] places it: clear of the
/// drawing. An animation asks once, of a scene holding its extreme poses, and fixes the corner in
/// each frame's [`Scene::key_at`] so the key stays put.
pub fn key_box(scene: &Scene, camera: &Camera, width: u32, height: u32) -> Option<(i64, i64, i64, i64)> {
    let grid = grid_for(scene, camera);
    let (_, minor_shown) = grid_lines(&grid, camera, height);
    overlay::key_box(scene, camera, (width, height), minor_shown)
}

/// The type size of the overlay's key, labels and dimensions in a picture `height` px tall, px of
/// ab_glyph's scale (ascent to descent: 1.164 em of DejaVu Sans).
pub fn overlay_type_px(height: u32) -> f32 {
    overlay::TYPE_PX * overlay::scale_for(height) as f32
}

/// Bytes a readback row of a `width` px drawing takes (wgpu aligns rows of a copy).
fn padded_row(width: u32) -> u32 {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (width * 4).div_ceil(align) * align
}

/// The `width` × `height` RGBA picture of a drawing `f` times its size each way (rows of
/// `stride` bytes): each pixel the rounded mean of its `f` × `f` drawn pixels.
fn downsample(data: &[u8], stride: usize, (width, height): (u32, u32), f: u32) -> Result<Vec<u8>, crate::memory::MemoryError> {
    let (w, f) = (width as usize, f as usize);
    // The picture's own pixels, beside the device's targets: reserved, so that a size past the
    // machine is an error (issue 27: it aborted here on an 8192² picture).
    let mut out = crate::memory::vec_with_capacity(w * height as usize * 4, || format!("the {width}×{height} picture"))?;
    if f == 1 {
        for row in data.chunks(stride).take(height as usize) {
            out.extend_from_slice(&row[..w * 4]);
        }
        return Ok(out);
    }
    let n = (f * f) as u32;
    let mut acc = vec![0u32; w * 4];
    for y in 0..height as usize {
        acc.fill(0);
        for row in data[y * f * stride..].chunks(stride).take(f) {
            for (a, px) in acc.chunks_exact_mut(4).zip(row[..w * f * 4].chunks_exact(4 * f)) {
                for sample in px.chunks_exact(4) {
                    for k in 0..4 {
                        a[k] += sample[k] as u32;
                    }
                }
            }
        }
        out.extend(acc.iter().map(|&a| ((a + n / 2) / n) as u8));
    }
    Ok(out)
}

/// The most pixels a millimetre of `part` spans in any of `shots` (in perspective, at the corner
/// of its box nearest the eye); ∞ (full detail) with no shot.
fn largest_scale(part: &crate::scene::Part, shots: &[(&Camera, u32)]) -> Real {
    let b = part.bounds();
    let corners = (0..8).map(|i| {
        let pick = |bit: usize, lo: Real, hi: Real| if i & bit == 0 { lo } else { hi };
        Point3::new(pick(1, b.min.x, b.max.x), pick(2, b.min.y, b.max.y), pick(4, b.min.z, b.max.z))
    });
    let nearest = |camera: &Camera| {
        corners.clone().min_by(|p, q| (p - camera.eye).dot(&camera.forward).total_cmp(&(q - camera.eye).dot(&camera.forward)))
    };
    shots.iter().fold(if shots.is_empty() { Real::INFINITY } else { 0.0 }, |most, (camera, height)| {
        let at = nearest(camera).unwrap_or(b.min);
        most.max(1.0 / camera.mm_per_px(&at, *height))
    })
}

/// The uniforms of a frame: matrices, the key light (over the viewer's left shoulder), the view
/// direction, the grid spacing and how strongly light shades colour (less on a colour-coded
/// surface, whose colours must match its legend).
fn globals(camera: &Camera, grid: (Real, Real), lighting: f32) -> Globals {
    let m = camera.view_projection();
    let mut view_proj = [[0f32; 4]; 4];
    for (c, col) in view_proj.iter_mut().enumerate() {
        for (r, v) in col.iter_mut().enumerate() {
            *v = m[(r, c)] as f32;
        }
    }
    let (f, up, right) = (camera.forward, camera.up, camera.right());
    let light: Vector3 = (-f * 1.0 + up * 0.9 - right * 0.55).normalize();
    let v4 = |v: Vector3, w: f32| [v.x as f32, v.y as f32, v.z as f32, w];
    let perspective = matches!(camera.projection, Projection::Perspective { .. });
    Globals {
        view_proj,
        light_dir: v4(light, 0.0),
        view_dir: v4(-f, 0.0),
        eye: [camera.eye.x as f32, camera.eye.y as f32, camera.eye.z as f32, if perspective { 1.0 } else { 0.0 }],
        grid: [grid.0 as f32, grid.1 as f32, 1.0, lighting],
    }
}

/// The grid's lines as thin quads in its plane: minor (where they would be at least 6 px apart),
/// major, then the axes (the ground line and the centreline), each drawn over the last. Widths are
/// in pixels at the grid's centre. Also says whether the minor lines are drawn.
fn grid_lines(g: &GridPlane, camera: &Camera, height: u32) -> (Vec<Vertex>, bool) {
    let center = g.origin + g.u * ((g.s_range.0 + g.s_range.1) / 2.0) + g.v * ((g.t_range.0 + g.t_range.1) / 2.0);
    let mm_per_px = camera.mm_per_px(&center, height);
    let n = g.u.cross(&g.v).normalize();
    let mut out = Vec::new();
    let quad = |out: &mut Vec<Vertex>, a: Point3, b: Point3, across: Vector3, width_px: Real, color: [f32; 4]| {
        let h = across * (width_px * mm_per_px / 2.0);
        let v = |p: Point3| Vertex { position: [p.x as f32, p.y as f32, p.z as f32], normal: [n.x as f32, n.y as f32, n.z as f32], color };
        let (p0, p1, p2, p3) = (a - h, b - h, b + h, a + h);
        out.extend([v(p0), v(p1), v(p2), v(p0), v(p2), v(p3)]);
    };
    // Lines where the grid coordinate (origin_uv + s along u, origin_uv + t along v) is a multiple of `step`.
    let family = |out: &mut Vec<Vertex>, step: Real, width_px: Real, color: [f32; 4], only_zero: bool| {
        for (along_u, (r0, r1), o) in [(true, g.s_range, g.origin_uv.0), (false, g.t_range, g.origin_uv.1)] {
            let first = ((o + r0) / step).ceil() as i64;
            let last = ((o + r1) / step).floor() as i64;
            for k in first..=last {
                if only_zero && k != 0 {
                    continue;
                }
                let c = k as Real * step - o;
                let (a, b, across) = if along_u {
                    (g.origin + g.u * c + g.v * g.t_range.0, g.origin + g.u * c + g.v * g.t_range.1, g.u)
                } else {
                    (g.origin + g.v * c + g.u * g.s_range.0, g.origin + g.v * c + g.u * g.s_range.1, g.v)
                };
                quad(out, a, b, across, width_px, color);
            }
        }
    };
    let (minor, major) = g.spacing;
    let minor_shown = minor / mm_per_px >= 6.0;
    if minor_shown {
        family(&mut out, minor, 1.0, [0.88, 0.89, 0.90, 1.0], false);
    }
    family(&mut out, major, 1.4, [0.70, 0.72, 0.75, 1.0], false);
    family(&mut out, major, 2.4, [0.35, 0.36, 0.38, 1.0], true);
    (out, minor_shown)
}

#[cfg(test)]
mod tests {
    use super::downsample;

    /// Each output pixel is the rounded mean of its own 2 × 2 block (not a neighbour's), every
    /// channel apart, and the rows' padding is never read; at 1× the rows are copied unpadded.
    /// Fails on an off-by-one block, a truncating mean or a stride taken as the row's width.
    #[test]
    fn a_drawing_is_averaged_down_block_by_block() {
        let (w, h, f) = (3u32, 2u32, 2u32);
        let stride = 64; // a padded row: 6 drawn pixels (24 bytes), then filler
        let mut data = vec![99u8; stride * (h * f) as usize];
        for y in 0..(h * f) as usize {
            for x in 0..(w * f) as usize {
                let v = (10 * x + 100 * y) as u8;
                data[y * stride + x * 4..][..4].copy_from_slice(&[v, v / 2, 255 - v, 255]);
            }
        }
        let out = downsample(&data, stride, (w, h), f).unwrap();
        assert_eq!(out.len(), (w * h * 4) as usize);
        let mean = |x: usize, y: usize, k: usize| {
            let s: u32 =
                [(0, 0), (1, 0), (0, 1), (1, 1)].iter().map(|(dx, dy)| data[(2 * y + dy) * stride + (2 * x + dx) * 4 + k] as u32).sum();
            ((s + 2) / 4) as u8
        };
        for y in 0..h as usize {
            for x in 0..w as usize {
                for k in 0..4 {
                    assert_eq!(out[(y * w as usize + x) * 4 + k], mean(x, y, k), "pixel ({x}, {y}) channel {k}");
                }
            }
        }
        // Pixel (0, 0) red: (0 + 10 + 100 + 110) / 4 = 55; green: (0 + 5 + 50 + 55) / 4 = 27.5 → 28.
        assert_eq!(&out[..2], &[55, 28]);
        let one = downsample(&data, stride, (w * f, h * f), 1).unwrap();
        let rows: Vec<u8> = data.chunks(stride).flat_map(|r| r[..(w * f * 4) as usize].to_vec()).collect();
        assert_eq!(one, rows, "at 1× the rows, unpadded");
    }
}
