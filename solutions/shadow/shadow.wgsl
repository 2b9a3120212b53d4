// Shadow-mapping lab: the main pass. Draws the scene from the camera with Phong lighting
// and looks every fragment up in the light's depth map to decide whether it is in shadow.
// Types (Camera, Light, Object, ...) are declared in crates/render/src/passes/types.wgsl;
// light_view_matrix and eye_to_light_matrix come from light.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> light: Light;
@group(0) @binding(2) var<uniform> shadow: ShadowParams;
// The light's depth map (Depth32Float): 0 at the light's near plane, 1 at its far plane.
// Read as floats, the stored depth in .r:
//   textureSampleLevel(shadow_map, shadow_sampler, uv, 0.0).r   (uv in [0, 1])
//   textureLoad(shadow_map, texel, 0).r                          (texel in [0, size - 1])
@group(0) @binding(3) var shadow_map: texture_2d<f32>;
// Nearest filtering, clamped to the edge.
@group(0) @binding(4) var shadow_sampler: sampler;
// Hardware compare: textureSampleCompareLevel(shadow_map_depth, shadow_compare, uv, depth)
// returns 1.0 where depth <= stored depth (lit) and 0.0 where it is farther (shadowed).
@group(0) @binding(5) var shadow_compare: sampler_comparison;
// The same map as a depth texture: the type the comparison sampler needs.
@group(0) @binding(6) var shadow_map_depth: texture_depth_2d;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) eye_position: vec3<f32>,
    @location(1) eye_normal: vec3<f32>,
    // The vertex in the light's clip space (Task 2.2), interpolated per fragment.
    @location(2) light_clip: vec4<f32>,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    let eye_position = object.model_view * vec4<f32>(in.position, 1.0);
    let light_view_projection = light.projection * light_view_matrix(light.position, light.look_at, light.up);
    let eye_to_light = eye_to_light_matrix(light_view_projection, camera.inv_view);

    var out: VertexOutput;
    out.clip_position = camera.projection * eye_position;
    out.eye_position = eye_position.xyz;
    out.eye_normal = (object.normal_matrix * vec4<f32>(in.normal, 0.0)).xyz;
    out.light_clip = light_clip_position(eye_position, eye_to_light);
    return out;
}

// TASK 2.2: the vertex's position in the light's clip space.
// `eye_position` is the vertex in the camera's eye space; `eye_to_light` is Task 2.1's matrix.
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_to_light * eye_position;
}

// TASK 2.3: from light clip space to shadow-map texture space.
// Divide by w (perspective division) to get normalized device coordinates, then map them to
// the depth map: WebGPU's NDC x and y run from -1 to 1 with y up, texture uv from 0 to 1 with
// v down, and NDC z is already the [0, 1] depth the map stores.
// Returns (u, v, depth).
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(ndc.xy * vec2<f32>(0.5, -0.5) + vec2<f32>(0.5), ndc.z);
}

// TASK 2.4: the shadow coefficient: 1.0 when the fragment is lit, 0.0 when it is in shadow.
// Look up the depth stored in the shadow map at coords.xy and compare it with the fragment's
// depth coords.z, minus shadow.bias to avoid self-shadowing ("shadow acne").
// Fragments outside the light's frustum are lit.
// Use textureSampleLevel / textureSampleCompareLevel / textureLoad: they may be called from
// non-uniform control flow, unlike textureSample.
fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    let stored = textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0.0).r;
    if coords.z - shadow.bias > stored {
        return 0.0;
    }
    return 1.0;
}

// EXTRA TASK: smooth shadows by percentage-closer filtering.
// Average the 0/1 results of the depth compare over the 3 x 3 neighbourhood of coords.xy,
// one texel apart (the texel size follows from textureDimensions(shadow_map)).
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let offset = vec2<f32>(f32(dx), f32(dy)) * texel;
            sum += shadow_coefficient(vec3<f32>(coords.xy + offset, coords.z));
        }
    }
    return sum / 9.0;
}

// TASK 2.5: apply the shadow coefficient to the diffuse and specular terms only.
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return ambient + shadow_coeff * (diffuse + specular) + emission;
}

// Phong terms in eye space, as the lab framework computes them (no task here).
struct Phong {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

fn phong(eye_position: vec3<f32>, eye_normal: vec3<f32>) -> Phong {
    let m = object.material;
    let light_eye = (camera.view * vec4<f32>(light.position, 1.0)).xyz;
    let l = normalize(light_eye - eye_position);
    let n = normalize(eye_normal);
    let e = normalize(-eye_position);
    let diffuse = max(dot(n, l), 0.0);
    let r = reflect(-l, n);
    let specular = pow(max(dot(r, e), 0.0), m.shininess);
    return Phong(
        clamp(light.ambient * m.ambient, vec3<f32>(0.0), vec3<f32>(1.0)),
        clamp(diffuse * light.diffuse * m.diffuse, vec3<f32>(0.0), vec3<f32>(1.0)),
        clamp(specular * light.specular * m.specular, vec3<f32>(0.0), vec3<f32>(1.0)),
    );
}

// The shadow coefficient of a fragment, as the lab's switches choose it (no task here; the
// shadow-term view calls it too).
fn fragment_shadow(light_clip: vec4<f32>) -> f32 {
    if object.receives_shadow == 0u {
        return 1.0;
    }
    let coords = shadow_map_coords(light_clip);
    if shadow.pcf_enabled != 0u {
        return shadow_coefficient_pcf(coords);
    }
    return shadow_coefficient(coords);
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let terms = phong(in.eye_position, in.eye_normal);
    let shadow_coeff = fragment_shadow(in.light_clip);
    let colour = shade(terms.ambient, terms.diffuse, terms.specular, object.material.emission, shadow_coeff);
    return vec4<f32>(colour, 1.0);
}
