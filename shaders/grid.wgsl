// The millimetre grid on a plane (the ground, or a backdrop behind front and side views):
// minor and major lines of constant pixel width, antialiased by the screen-space derivative, with
// minor lines faded out where they would crowd closer than a few pixels.

struct Globals {
    view_proj: mat4x4<f32>,
    light_dir: vec4<f32>,
    view_dir: vec4<f32>,
    eye: vec4<f32>,
    // Minor spacing, major spacing, line width in pixels; w: lighting strength (mesh.wgsl).
    grid: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    // Grid coordinates, mm: the origin lines (u = 0, v = 0) are the axes.
    @location(1) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(in.position, 1.0);
    out.uv = in.uv;
    return out;
}

// Coverage (0–1) of lines every `spacing` mm, `width` pixels wide.
fn lines(uv: vec2<f32>, spacing: f32, width: f32) -> f32 {
    let g = uv / spacing;
    let w = max(fwidth(g), vec2<f32>(1e-6));
    let d = abs(fract(g - 0.5) - 0.5) / w;
    let c = clamp(0.5 * width + 0.5 - d, vec2<f32>(0.0), vec2<f32>(1.0));
    return max(c.x, c.y);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let minor = globals.grid.x;
    let major = globals.grid.y;
    let width = globals.grid.z;
    // Pixels per minor cell: fade minor lines out below 4 px.
    let px = minor / max(max(fwidth(in.uv.x), fwidth(in.uv.y)), 1e-6);
    let fade = smoothstep(3.0, 6.0, px);
    let c_minor = lines(in.uv, minor, width) * fade;
    let c_major = lines(in.uv, major, width * 1.5);
    // The axes of the grid: the ground line (v = 0 on a backdrop) and the centreline.
    let a = abs(in.uv) / max(fwidth(in.uv), vec2<f32>(1e-6));
    let c_axis = clamp(0.5 * width * 2.5 + 0.5 - min(a.x, a.y), 0.0, 1.0);
    var rgb = vec3<f32>(0.985, 0.985, 0.98);
    rgb = mix(rgb, vec3<f32>(0.88, 0.89, 0.90), c_minor);
    rgb = mix(rgb, vec3<f32>(0.70, 0.72, 0.75), c_major);
    rgb = mix(rgb, vec3<f32>(0.35, 0.36, 0.38), c_axis);
    return vec4<f32>(rgb, 1.0);
}
