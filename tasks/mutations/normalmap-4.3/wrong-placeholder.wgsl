// wrong: the handout's placeholder
fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    return object.material.diffuse;
}
