// wrong: the ray points from the eye to the vertex, not back
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    let rotation = mat3x3<f32>(inv_view[0].xyz, inv_view[1].xyz, inv_view[2].xyz);
    return -(rotation * eye_position);
}
