// valid: the product written with dot products of the matrix rows
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    let t = transpose(inv_view);
    return vec3<f32>(dot(t[0].xyz, eye_position), dot(t[1].xyz, eye_position), dot(t[2].xyz, eye_position));
}
