// valid: the reflection written out, clamps with saturate
fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    let m = object.material;
    let n = normalize(normal);
    let l = normalize(to_light);
    let e = normalize(to_eye);
    let n_dot_l = dot(n, l);
    let r = 2.0 * n_dot_l * n - l;
    let specular = pow(max(dot(r, e), 0.0), m.shininess);
    return saturate(light.ambient * m.ambient) + saturate(max(n_dot_l, 0.0) * light.diffuse * m.diffuse)
        + saturate(specular * light.specular * m.specular) + m.emission;
}
