// wrong: the Blinn half vector instead of the Phong reflection asked for
fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    let m = object.material;
    let n = normalize(normal);
    let l = normalize(to_light);
    let e = normalize(to_eye);
    let diffuse = max(dot(n, l), 0.0);
    let specular = pow(max(dot(normalize(l + e), n), 0.0), m.shininess);
    return saturate(light.ambient * m.ambient) + saturate(diffuse * light.diffuse * m.diffuse) + saturate(specular * light.specular * m.specular) + m.emission;
}
