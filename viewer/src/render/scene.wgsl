// Shaded capsules/spheres (bodies and ghost) and the ground grid.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz: unit direction towards the light.
    light_dir: vec4<f32>,
    // x, z: grid centre; y: floor height; w: half size of the grid square.
    grid: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

fn to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

struct BodyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_body(
    @location(0) local: vec4<f32>,  // xyz unit direction, w end (0 = a, 1 = b)
    @location(1) a_r: vec4<f32>,    // xyz end a, w radius
    @location(2) b_: vec4<f32>,     // xyz end b
    @location(3) color: vec4<f32>,
) -> BodyOut {
    let a = a_r.xyz;
    let b = b_.xyz;
    let axis = b - a;
    let len = length(axis);
    var y = vec3<f32>(0.0, 1.0, 0.0);
    if (len > 1e-6) {
        y = axis / len;
    }
    var helper = vec3<f32>(1.0, 0.0, 0.0);
    if (abs(y.x) > 0.9) {
        helper = vec3<f32>(0.0, 0.0, 1.0);
    }
    let x = normalize(cross(helper, y));
    let z = cross(x, y);
    let n = x * local.x + y * local.y + z * local.z;
    let world = mix(a, b, local.w) + a_r.w * n;
    var out: BodyOut;
    out.clip = g.view_proj * vec4<f32>(world, 1.0);
    out.normal = n;
    out.color = color;
    return out;
}

fn lambert(normal: vec3<f32>, base: vec3<f32>) -> vec3<f32> {
    let n = normalize(normal);
    let diffuse = max(dot(n, g.light_dir.xyz), 0.0);
    return base * (0.3 + 0.7 * diffuse);
}

@fragment
fn fs_body(in: BodyOut) -> @location(0) vec4<f32> {
    return vec4<f32>(lambert(in.normal, in.color.rgb), in.color.a);
}

@fragment
fn fs_body_encode(in: BodyOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_srgb(lambert(in.normal, in.color.rgb)), in.color.a);
}

// Ghost parts hidden behind bodies are drawn again, fainter, so the capture
// stays visible where the simulation tracks it closely.
const HIDDEN_GHOST_ALPHA: f32 = 0.4;

@fragment
fn fs_ghost_hidden(in: BodyOut) -> @location(0) vec4<f32> {
    return vec4<f32>(lambert(in.normal, in.color.rgb), in.color.a * HIDDEN_GHOST_ALPHA);
}

@fragment
fn fs_ghost_hidden_encode(in: BodyOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_srgb(lambert(in.normal, in.color.rgb)), in.color.a * HIDDEN_GHOST_ALPHA);
}

struct GridOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_grid(@builtin(vertex_index) i: u32) -> GridOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(-1.0, 1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(1.0, -1.0),
    );
    let c = corners[i];
    let world = vec3<f32>(g.grid.x + c.x * g.grid.w, g.grid.y, g.grid.z + c.y * g.grid.w);
    var out: GridOut;
    out.clip = g.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    return out;
}

fn grid_lines(coord: vec2<f32>, spacing: f32) -> f32 {
    let c = coord / spacing;
    let d = abs(fract(c - 0.5) - 0.5) / max(fwidth(c), vec2<f32>(1e-6));
    return 1.0 - min(min(d.x, d.y), 1.0);
}

fn grid_color(world: vec3<f32>) -> vec4<f32> {
    let minor = grid_lines(world.xz, 0.25);
    let major = grid_lines(world.xz, 1.0);
    let fade = 1.0 - smoothstep(0.6, 1.0, length(world.xz - g.grid.xz) / g.grid.w);
    let floor = vec3<f32>(0.045, 0.05, 0.06);
    let line = mix(vec3<f32>(0.08, 0.085, 0.1), vec3<f32>(0.25, 0.27, 0.3), major);
    let c = mix(floor, line, max(minor * 0.6, major));
    return vec4<f32>(c, 0.92 * fade);
}

@fragment
fn fs_grid(in: GridOut) -> @location(0) vec4<f32> {
    return grid_color(in.world);
}

@fragment
fn fs_grid_encode(in: GridOut) -> @location(0) vec4<f32> {
    let c = grid_color(in.world);
    return vec4<f32>(to_srgb(c.rgb), c.a);
}
