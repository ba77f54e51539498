// Shaded primitives and the ground, plus planar shadows cast along the light.

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: direction the light travels (towards the ground); w: unused.
    light_dir: vec4<f32>,
    // x: height of the plane shadows fall on.
    shadow_plane: vec4<f32>,
    eye: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) translation: vec3<f32>,
    @location(3) scale: vec3<f32>,
    @location(4) rotation: vec4<f32>,
    @location(5) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

fn world_of(v: VertexIn) -> vec3<f32> {
    return v.translation + rotate(v.rotation, v.scale * v.position);
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = world_of(v);
    out.world = world;
    out.normal = normalize(rotate(v.rotation, v.normal / v.scale));
    out.color = v.color;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let l = -normalize(globals.light_dir.xyz);
    let n = normalize(in.normal);
    var base = in.color.rgb;
    if (in.color.a < 0.0) {
        // The ground: a 0.5 m checker with a finer 0.1 m grid, fading with distance.
        let c = floor(in.world.x * 2.0) + floor(in.world.y * 2.0);
        let checker = 0.5 + 0.5 * (c - 2.0 * floor(c * 0.5));
        let g = abs(fract(in.world.xy * 10.0) - vec2<f32>(0.5));
        let line = select(0.0, 0.05, min(g.x, g.y) > 0.47);
        base = mix(vec3<f32>(0.74, 0.76, 0.72), vec3<f32>(0.64, 0.67, 0.63), checker) - line;
    }
    let diffuse = max(dot(n, l), 0.0);
    let sky = 0.5 + 0.5 * n.z;
    let v = normalize(globals.eye.xyz - in.world);
    let h = normalize(l + v);
    let spec = pow(max(dot(n, h), 0.0), 40.0) * 0.25 * select(1.0, 0.0, in.color.a < 0.0);
    var rgb = base * (0.30 + 0.25 * sky + 0.65 * diffuse) + vec3<f32>(spec);
    let fog = clamp((length(globals.eye.xyz - in.world) - 6.0) / 30.0, 0.0, 1.0);
    rgb = mix(rgb, vec3<f32>(0.86, 0.89, 0.93), fog);
    return vec4<f32>(rgb, 1.0);
}

@vertex
fn vs_shadow(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = world_of(v);
    let l = normalize(globals.light_dir.xyz);
    let h = globals.shadow_plane.x;
    // Slide the point along the light onto the plane, a little above it.
    let projected = world - l * ((world.z - h) / min(l.z, -0.05));
    out.world = vec3<f32>(projected.xy, h + 0.004);
    out.normal = vec3<f32>(0.0, 0.0, 1.0);
    out.color = vec4<f32>(0.0, 0.0, 0.0, 0.28);
    out.clip = globals.view_proj * vec4<f32>(out.world, 1.0);
    return out;
}

@fragment
fn fs_shadow(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
