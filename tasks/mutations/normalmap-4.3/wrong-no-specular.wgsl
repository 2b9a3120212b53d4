// wrong: the specular term left out
fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    let m = object.material;
    let n = normalize(normal);
    let l = normalize(to_light);
    let diffuse = max(dot(n, l), 0.0);
    return saturate(light.ambient * m.ambient) + saturate(diffuse * light.diffuse * m.diffuse) + m.emission;
}
