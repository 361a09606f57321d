// Lit shading of the linkage: a key light fixed to the camera, a hemisphere ambient (sky above,
// warm ground below), a small specular highlight, and darkening towards silhouettes so that
// every tube and sphere reads with an outline on a white page.

struct Globals {
    view_proj: mat4x4<f32>,
    // Towards the key light, world, unit.
    light_dir: vec4<f32>,
    // Towards the camera, world, unit (orthographic views).
    view_dir: vec4<f32>,
    // The eye, world; w = 1 in perspective (the view direction is per fragment), 0 otherwise.
    eye: vec4<f32>,
    // Grid: minor spacing, major spacing, line width in pixels; w: lighting strength 0–1.
    grid: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.color = in.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    // Open meshes (the rim, the surface) are seen from both sides.
    if (!front) {
        n = -n;
    }
    var v = globals.view_dir.xyz;
    if (globals.eye.w > 0.5) {
        v = normalize(globals.eye.xyz - in.world);
    }
    let l = globals.light_dir.xyz;
    let diffuse = max(dot(n, l), 0.0);
    let sky = vec3<f32>(0.96, 0.97, 1.0);
    let ground_tint = vec3<f32>(0.58, 0.56, 0.53);
    let ambient = mix(ground_tint, sky, 0.5 + 0.5 * n.z);
    let h = normalize(l + v);
    let specular = pow(max(dot(n, h), 0.0), 48.0) * 0.30;
    let facing = abs(dot(n, v));
    let edge = smoothstep(0.0, 0.5, facing);
    let base = in.color.rgb;
    let strength = globals.grid.w;
    let lit = base * (0.45 * ambient + 0.62 * diffuse) * mix(0.40, 1.0, edge) + vec3<f32>(specular);
    let soft = base * (0.80 + 0.25 * diffuse) * mix(0.75, 1.0, edge);
    let rgb = mix(soft, lit, strength);
    // Translucent parts thicken towards their silhouettes, as glass does, so their outline shows.
    let alpha = clamp(in.color.a * mix(2.4, 1.0, edge), 0.0, 1.0);
    return vec4<f32>(clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0)), alpha);
}
