// Normal-mapping lab: the floor and the sphere are flat-shaded geometry whose bumps come from
// a normal map. Each fragment builds its tangent frame from screen-space derivatives, turns the
// map's texel into a normal in eye space and lights the surface with it. Types (Camera,
// Light, Object, VertexInput) are declared in crates/render/src/passes/types.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> light: Light;
// The normal map: tangent-space normals stored as colours n * 0.5 + 0.5, with x along +u
// (right in the image), y along +v (down the image) and z out of the surface.
@group(0) @binding(2) var normal_map: texture_2d<f32>;
// Linear filtering; mipmapping and anisotropy as the lab's M and I keys set them.
@group(0) @binding(3) var normal_sampler: sampler;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) eye_position: vec3<f32>,
    @location(1) eye_normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    let eye_position = object.model_view * vec4<f32>(in.position, 1.0);
    var out: VertexOutput;
    out.clip_position = camera.projection * eye_position;
    out.eye_position = eye_position.xyz;
    out.eye_normal = (object.normal_matrix * vec4<f32>(in.normal, 0.0)).xyz;
    out.uv = in.uv;
    return out;
}

// TASK 4.1: the tangent frame (TBN) at a fragment, in eye space.
// Across one pixel the surface point moves by dp_dx (to the right) and dp_dy (down) while its
// texture coordinates move by duv_dx and duv_dy. Find T = dp/du and B = dp/dv from
//     dp_dx = T * duv_dx.x + B * duv_dx.y
//     dp_dy = T * duv_dy.x + B * duv_dy.y
// then make the frame orthonormal: N is the normalised normal, T is made perpendicular to N
// (Gram-Schmidt) and normalised, and B is the unit vector perpendicular to both on the side
// of the B you solved for. Return the matrix with columns T, B, N.
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    // Placeholder: the geometric normal with an arbitrary tangent, so the bumps do not show.
    let n = normalize(normal);
    let t = normalize(cross(vec3<f32>(0.0, 0.0, 1.0), n) + vec3<f32>(1e-4, 0.0, 0.0));
    return mat3x3<f32>(t, cross(n, t), n);
}

// TASK 4.2: the normal from the normal map, in eye space.
// `texel` is the map's colour at the fragment (each channel in [0, 1]). Decode it to the
// tangent-space normal (each component in [-1, 1]) and take it to eye space with the tangent
// frame `tbn` of Task 4.1 (columns T, B, N). Its length does not matter: Task 4.3 normalises.
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    // Placeholder: the frame's N, ignoring the map.
    return tbn[2];
}

// TASK 4.3: Phong lighting with the perturbed normal.
// `normal`, `to_light` and `to_eye` are eye-space vectors, not necessarily of unit length.
// Return ambient + diffuse + specular + emission of the light and the object's material, each
// of the first three clamped to [0, 1] per channel: diffuse with max(N.L, 0), specular with
// max(R.E, 0) raised to the material's shininess, R the light direction reflected about N.
fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    // Placeholder: the material's diffuse colour, unlit.
    return object.material.diffuse;
}

// The fragment's perturbed normal (no task here; the direction view calls it too). The
// derivatives are taken here, at the top of the fragment stage, where every pixel of a 2x2
// quad runs them together.
fn fragment_normal(in: VertexOutput) -> vec3<f32> {
    let tbn = tangent_frame(dpdx(in.eye_position), dpdy(in.eye_position), dpdx(in.uv), dpdy(in.uv), in.eye_normal);
    let texel = textureSample(normal_map, normal_sampler, in.uv).rgb;
    return surface_normal(tbn, texel);
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let n = fragment_normal(in);
    let light_eye = (camera.view * vec4<f32>(light.position, 1.0)).xyz;
    return vec4<f32>(lit_colour(n, light_eye - in.eye_position, -in.eye_position), 1.0);
}
