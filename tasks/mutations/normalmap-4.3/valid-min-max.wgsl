// valid: the clamps as min and max, the terms summed in another order
fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    let m = object.material;
    let n = normalize(normal);
    let l = normalize(to_light);
    let r = reflect(-l, n);
    let s = pow(max(dot(r, normalize(to_eye)), 0.0), m.shininess);
    let zero = vec3<f32>(0.0);
    let one = vec3<f32>(1.0);
    var colour = m.emission;
    colour += min(max(s * light.specular * m.specular, zero), one);
    colour += min(max(max(dot(l, n), 0.0) * light.diffuse * m.diffuse, zero), one);
    colour += min(max(light.ambient * m.ambient, zero), one);
    return colour;
}
