// wrong: z negated, the normal points into the surface
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    let n = texel * 2.0 - 1.0;
    return normalize(tbn * vec3<f32>(n.xy, -n.z));
}
