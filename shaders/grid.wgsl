// The millimetre grid (the ground, or a backdrop behind front and side views), drawn as thin
// quads of flat colour: only the lines cost fragments, and supersampling smooths their edges. Drawn
// first, without depth writes, so the parts always cover it and crossing lines never fight.

struct Globals {
    view_proj: mat4x4<f32>,
    light_dir: vec4<f32>,
    view_dir: vec4<f32>,
    eye: vec4<f32>,
    // Minor spacing, major spacing, unused, lighting strength (mesh.wgsl).
    grid: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    // Unused here: the grid shares the mesh vertex layout.
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(in.position, 1.0);
    out.color = in.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
