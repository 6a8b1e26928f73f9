// Evaluating the hair mesh: the column curves through the layers, face
// blending and the styling frame. Mirrors src/strands.rs (`column_span`,
// `catmull_rom_span`, `face_corner_weights`, `evaluate_point`,
// `styling_frame`, `blend_uv`). The including shader binds
// `params: GenerateParams`, `mesh_vertices: array<MeshVertex>` and
// `mesh_base`, the first vertex of the current character's hair mesh.

fn mesh_vertex(layer: u32, vertex: u32) -> MeshVertex {
    return mesh_vertices[mesh_base + layer * params.vertices_per_layer + vertex];
}

struct CurveSpan {
    span: u32,
    p0: vec3<f32>,
    p1: vec3<f32>,
    p2: vec3<f32>,
    p3: vec3<f32>,
    knots: vec4<f32>,
}

// The span of column `vertex` holding w, with mirrored phantom ends.
fn column_span(vertex: u32, w: f32) -> CurveSpan {
    let last = params.layer_count - 1u;
    var span = 0u;
    for (var layer = 1u; layer < last; layer++) {
        if (w >= mesh_vertex(layer, vertex).point.w) {
            span = layer;
        }
    }
    let q1 = mesh_vertex(span, vertex).point;
    let q2 = mesh_vertex(span + 1u, vertex).point;
    var q0 = vec4<f32>(q1.xyz * 2.0 - q2.xyz, q1.w * 2.0 - q2.w);
    if (span > 0u) {
        q0 = mesh_vertex(span - 1u, vertex).point;
    }
    var q3 = vec4<f32>(q2.xyz * 2.0 - q1.xyz, q2.w * 2.0 - q1.w);
    if (span + 2u <= last) {
        q3 = mesh_vertex(span + 2u, vertex).point;
    }
    return CurveSpan(span, q0.xyz, q1.xyz, q2.xyz, q3.xyz, vec4<f32>(q0.w, q1.w, q2.w, q3.w));
}

struct CurvePoint {
    position: vec3<f32>,
    derivative: vec3<f32>,
}

// Non-uniform Catmull-Rom with the column's w as knots, in Hermite form.
fn catmull_rom_span(s: CurveSpan, w: f32) -> CurvePoint {
    let t0 = s.knots.x;
    let t1 = s.knots.y;
    let t2 = s.knots.z;
    let t3 = s.knots.w;
    let len = t2 - t1;
    let m1 = (s.p2 - s.p1) * ((t1 - t0) / ((t2 - t1) * (t2 - t0)))
        + (s.p1 - s.p0) * ((t2 - t1) / ((t1 - t0) * (t2 - t0)));
    let m2 = (s.p3 - s.p2) * ((t2 - t1) / ((t3 - t2) * (t3 - t1)))
        + (s.p2 - s.p1) * ((t3 - t2) / ((t2 - t1) * (t3 - t1)));
    let u = clamp((w - t1) / len, 0.0, 1.0);
    let u2 = u * u;
    let u3 = u * u * u;
    let position = s.p1 * (2.0 * u3 - 3.0 * u2 + 1.0)
        + m1 * ((u3 - 2.0 * u2 + u) * len)
        + s.p2 * (3.0 * u2 - 2.0 * u3)
        + m2 * ((u3 - u2) * len);
    let derivative = (s.p1 * (6.0 * u2 - 6.0 * u) + s.p2 * (6.0 * u - 6.0 * u2)) / len
        + m1 * (3.0 * u2 - 4.0 * u + 1.0)
        + m2 * (3.0 * u2 - 2.0 * u);
    return CurvePoint(position, derivative);
}

fn face_corner_weights(face: vec4<u32>, face_local: vec2<f32>) -> vec4<f32> {
    if (face.w == NO_CORNER) {
        let r = sqrt(face_local.x);
        return vec4<f32>(1.0 - r, r * (1.0 - face_local.y), r * face_local.y, 0.0);
    }
    let x = face_local.x;
    let y = face_local.y;
    return vec4<f32>((1.0 - x) * (1.0 - y), x * (1.0 - y), x * y, (1.0 - x) * y);
}

struct MeshPoint {
    position: vec3<f32>,
    along: vec3<f32>,
    frame_u: vec3<f32>,
    frame_v: vec3<f32>,
}

fn evaluate_point(face: vec4<u32>, weights: vec4<f32>, w: f32) -> MeshPoint {
    var out = MeshPoint(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var corner = 0u; corner < 4u; corner++) {
        let vertex = face[corner];
        if (vertex == NO_CORNER) {
            continue;
        }
        let curve = column_span(vertex, w);
        let point = catmull_rom_span(curve, w);
        let t = clamp((w - curve.knots.y) / (curve.knots.z - curve.knots.y), 0.0, 1.0);
        let a = mesh_vertex(curve.span, vertex);
        let b = mesh_vertex(curve.span + 1u, vertex);
        let weight = weights[corner];
        out.position += point.position * weight;
        out.along += point.derivative * weight;
        out.frame_u += mix(a.frame_u.xyz, b.frame_u.xyz, t) * weight;
        out.frame_v += mix(a.frame_v.xyz, b.frame_v.xyz, t) * weight;
    }
    return out;
}

struct StylingFrame {
    u_hat: vec3<f32>,
    v_hat: vec3<f32>,
    w_hat: vec3<f32>,
}

// w-hat along the unstyled hair, u-hat the mesh's u-hat made orthogonal to it.
fn styling_frame(point: MeshPoint) -> StylingFrame {
    let mesh_normal = cross(point.frame_u, point.frame_v);
    let w_hat = normalize_or(point.along, normalize_or(mesh_normal, vec3<f32>(0.0, 1.0, 0.0)));
    var u_hat = normalize_or(point.frame_u - w_hat * dot(point.frame_u, w_hat), vec3<f32>(0.0));
    if (all(u_hat == vec3<f32>(0.0))) {
        u_hat = normalize_or(cross(point.frame_v, w_hat), any_orthonormal_vector(w_hat));
    }
    return StylingFrame(u_hat, cross(w_hat, u_hat), w_hat);
}

fn blend_uv(face: vec4<u32>, weights: vec4<f32>) -> vec2<f32> {
    var uv = vec2<f32>(0.0);
    for (var corner = 0u; corner < 4u; corner++) {
        if (face[corner] != NO_CORNER) {
            let root = mesh_vertex(0u, face[corner]);
            uv += vec2<f32>(root.frame_u.w, root.frame_v.w) * weights[corner];
        }
    }
    return uv;
}
