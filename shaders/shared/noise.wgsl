// Perlin's Improved Noise and its analytic gradient. Mirrors src/noise.rs
// operation for operation. The including shader binds Perlin's permutation
// table as `uniforms.permutation: array<vec4<u32>, 64>` (256 entries, four per
// element: a uniform array's elements are 16 bytes apart).

fn noise_perm(i: i32) -> i32 {
    let j = u32(i & 255);
    return i32(uniforms.permutation[j >> 2u][j & 3u]);
}

fn noise_gradient_vector(hash: i32) -> vec3<f32> {
    let h = hash & 15;
    var u = vec3<f32>(0.0, 1.0, 0.0);
    if (h < 8) {
        u = vec3<f32>(1.0, 0.0, 0.0);
    }
    var v = vec3<f32>(0.0, 0.0, 1.0);
    if (h < 4) {
        v = vec3<f32>(0.0, 1.0, 0.0);
    } else if (h == 12 || h == 14) {
        v = vec3<f32>(1.0, 0.0, 0.0);
    }
    let su = select(-1.0, 1.0, (h & 1) == 0);
    let sv = select(-1.0, 1.0, (h & 2) == 0);
    return u * su + v * sv;
}

fn noise_fade(t: f32) -> f32 {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn noise_fade_derivative(t: f32) -> f32 {
    return 30.0 * t * t * (t * (t - 2.0) + 1.0);
}

struct NoiseSample {
    value: f32,
    gradient: vec3<f32>,
}

fn noise_with_gradient(p: vec3<f32>) -> NoiseSample {
    let cell = floor(p);
    // The lattice repeats every 256 cells: reduce the cell first, as
    // src/noise.rs does, so no input overflows the sums below.
    let lattice = cell - 256.0 * floor(cell / 256.0);
    let xi = i32(lattice.x);
    let yi = i32(lattice.y);
    let zi = i32(lattice.z);
    let f = p - cell;
    let u = noise_fade(f.x);
    let v = noise_fade(f.y);
    let w = noise_fade(f.z);
    let du = noise_fade_derivative(f.x);
    let dv = noise_fade_derivative(f.y);
    let dw = noise_fade_derivative(f.z);

    let a = noise_perm(xi) + yi;
    let aa = noise_perm(a) + zi;
    let ab = noise_perm(a + 1) + zi;
    let b = noise_perm(xi + 1) + yi;
    let ba = noise_perm(b) + zi;
    let bb = noise_perm(b + 1) + zi;

    let g000 = noise_gradient_vector(noise_perm(aa));
    let g100 = noise_gradient_vector(noise_perm(ba));
    let g010 = noise_gradient_vector(noise_perm(ab));
    let g110 = noise_gradient_vector(noise_perm(bb));
    let g001 = noise_gradient_vector(noise_perm(aa + 1));
    let g101 = noise_gradient_vector(noise_perm(ba + 1));
    let g011 = noise_gradient_vector(noise_perm(ab + 1));
    let g111 = noise_gradient_vector(noise_perm(bb + 1));
    let k000 = dot(g000, f);
    let k100 = dot(g100, f - vec3<f32>(1.0, 0.0, 0.0));
    let k010 = dot(g010, f - vec3<f32>(0.0, 1.0, 0.0));
    let k110 = dot(g110, f - vec3<f32>(1.0, 1.0, 0.0));
    let k001 = dot(g001, f - vec3<f32>(0.0, 0.0, 1.0));
    let k101 = dot(g101, f - vec3<f32>(1.0, 0.0, 1.0));
    let k011 = dot(g011, f - vec3<f32>(0.0, 1.0, 1.0));
    let k111 = dot(g111, f - vec3<f32>(1.0, 1.0, 1.0));

    let c1 = k100 - k000;
    let c2 = k010 - k000;
    let c3 = k001 - k000;
    let c4 = k110 - k010 - k100 + k000;
    let c5 = k101 - k001 - k100 + k000;
    let c6 = k011 - k001 - k010 + k000;
    let c7 = k111 - k011 - k101 + k001 - k110 + k010 + k100 - k000;
    let value = k000 + c1 * u + c2 * v + c3 * w + c4 * u * v + c5 * u * w + c6 * v * w
        + c7 * u * v * w;

    let blend_grad = g000
        + (g100 - g000) * u
        + (g010 - g000) * v
        + (g001 - g000) * w
        + (g110 - g010 - g100 + g000) * (u * v)
        + (g101 - g001 - g100 + g000) * (u * w)
        + (g011 - g001 - g010 + g000) * (v * w)
        + (g111 - g011 - g101 + g001 - g110 + g010 + g100 - g000) * (u * v * w);
    let weight_grad = vec3<f32>(
        du * (c1 + c4 * v + c5 * w + c7 * v * w),
        dv * (c2 + c4 * u + c6 * w + c7 * u * w),
        dw * (c3 + c5 * u + c6 * v + c7 * u * v),
    );
    return NoiseSample(value, weight_grad + blend_grad);
}

fn noise(p: vec3<f32>) -> f32 {
    return noise_with_gradient(p).value;
}

fn noise_gradient(p: vec3<f32>) -> vec3<f32> {
    return noise_with_gradient(p).gradient;
}
