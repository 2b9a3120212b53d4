// valid: gl-matrix's formulation: z = normalize(eye - center), x = normalize(cross(up, z)), y = cross(z, x)
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let z = normalize(eye - center);
    let x = normalize(cross(up, z));
    let y = cross(z, x);
    return mat4x4<f32>(
        vec4<f32>(x.x, y.x, z.x, 0.0),
        vec4<f32>(x.y, y.y, z.y, 0.0),
        vec4<f32>(x.z, y.z, z.z, 0.0),
        vec4<f32>(-dot(x, eye), -dot(y, eye), -dot(z, eye), 1.0),
    );
}
