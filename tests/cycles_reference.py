"""The look beside a path tracer: hairmesh's picture and Blender's Cycles on the same strands.

  python cycles_reference.py --hairmesh BIN [--preset LOOK] [--camera C] [--light YAW,PITCH]
      [--lighting sun-sky|studio] [--size N] [--strands N] [--samples S] [--supersample K]
      [--set KEY=VALUE ...] [--reuse-cycles] --work DIR

Run with a Python that has `bpy` (Blender 5.0.1 as a module), numpy and scikit-image. It

  1. asks hairmesh for the picture (`render --view standard --lod off --describe`), the same
     render with one strand (the head alone: where the two differ is hair), the strands
     (`export --out hair.usda`) and the head (`head --out head.obj`);
  2. rebuilds the scene in Blender from the numbers `--describe` wrote, never from pictures:
     the camera, a sun of the given irradiance and angular size (and the studio's rim, as a
     second sun), the environment, a Lambertian head of the skin's albedo, and Cycles'
     Principled Hair BSDF (Chiang et al. 2016) with the fibre's absorption (lighter toward
     the tip, as the renderer draws it), roughness, cuticle tilt and index; every light
     shadowed, as light is;
  3. renders with Cycles twice, with two seeds and half the samples each, at K x K the size
     (box filter), plus a cheap pass with the head held out for the hair's own alpha;
  4. compares on pixels both cover (Cycles' hair alpha >= 0.9 and hairmesh's hair) and prints
     one JSON object as its last line:

     luminance_ratio    mean linear luminance (Rec. 709), hairmesh / Cycles
     delta_e            CIEDE2000 between the mean colours
     chroma_ratio       CIELAB chroma of the mean colours, hairmesh / Cycles
     profile_corr       correlation of the mean luminance per image row (where highlights sit)
     detail_ratio       standard deviation of a 1-3 px band-pass of luminance inside the hair,
                        hairmesh / Cycles, Cycles' sample noise (from its two seeds) taken out
     rim_ratio          mean luminance of the hair's outermost 3 px, hairmesh / Cycles
     silhouette_iou     of the two pictures' hair, which checks the camera

With --reuse-cycles, Cycles' renders already in DIR are reused when the strands, the head,
the scene in numbers and the sampling they came from are byte for byte the same (a key in
DIR/cycles.key): what iterating on our own shading needs. It
writes DIR/side_by_side.png (hairmesh | Cycles | 4x the difference). Both sides use the
"Standard" view: linear radiance, clipped at 1, through the sRGB curve.

  python cycles_reference.py --hairmesh BIN --table --docs web/docs/shading.html
      [--size N --samples S ...] --work DIR

runs every built-in look under three lights (sun-sky three-quarter, studio, sun-sky from
behind seen from the front) and writes the table, with its pictures (web/images/cycles/),
between the `cycles-table` markers of the docs page.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} failed:\n{result.stderr}")
    return result


def hairmesh_inputs(args):
    """Our picture, the head alone, the strands, the head mesh and the scene in numbers."""
    work = args.work
    look = ["--preset", args.preset, "--set", f"strands.count={args.strands}"]
    for pair in args.set:
        look += ["--set", pair]
    view = ["--size", f"{args.size}x{args.size}", "--camera", args.camera, "--light", args.light,
            "--lighting", args.lighting, "--view", "standard", "--lod", "off"]
    run([args.hairmesh, "render", *look, *view, "--out", f"{work}/ours.png",
         "--describe", f"{work}/scene.json"])
    # One strand: the head alone, under the same camera (the look's framing
    # comes from its hair mesh, not from its strands).
    head_only = [a if a != f"strands.count={args.strands}" else "strands.count=1" for a in look]
    run([args.hairmesh, "render", *head_only, *view, "--out", f"{work}/ours_head.png"])
    run([args.hairmesh, "export", *look, "--out", f"{work}/hair.usda"])
    run([args.hairmesh, "head", "--out", f"{work}/head.obj"])
    with open(f"{work}/scene.json") as f:
        return json.load(f)


def read_obj_object(path, name):
    """Vertices and triangles of OBJ object `name` (hairmesh's own OBJ: v and f lines)."""
    vertices, faces, current = [], [], None
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "o":
                current = parts[1]
            elif parts[0] == "v":
                vertices.append(tuple(float(x) for x in parts[1:4]))
            elif parts[0] == "f" and current == name:
                faces.append(tuple(int(p.split("/")[0]) - 1 for p in parts[1:]))
    used = sorted({i for face in faces for i in face})
    index = {old: new for new, old in enumerate(used)}
    return [vertices[i] for i in used], [tuple(index[i] for i in face) for face in faces]


def chiang_roughness(longitudinal_width):
    """Blender's Roughness β whose longitudinal standard deviation
    0.726 β + 0.812 β² + 3.7 β²⁰ (Chiang 2016) is the renderer's Gaussian width."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if 0.726 * mid + 0.812 * mid ** 2 + 3.7 * mid ** 20 < longitudinal_width:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def build_blender_scene(scene, work, supersample):
    import bpy
    from mathutils import Matrix, Vector

    bpy.ops.wm.read_factory_settings(use_empty=True)
    if bpy.ops.wm.usd_import(filepath=f"{work}/hair.usda") != {"FINISHED"}:
        sys.exit("Blender did not import the strands")
    bpy.context.view_layer.update()
    curves = [o for o in bpy.data.objects if o.type == "CURVES"]
    if not curves:
        sys.exit("the strands imported as no Curves object")
    # Blender turns USD's +Y up to +Z up and cm to m in the object's
    # transform: the same transform places everything else of ours.
    to_blender = curves[0].matrix_world.copy()
    rotation = to_blender.to_3x3().normalized()

    def point(p):
        return to_blender @ Vector(p)

    def direction(d):
        return (rotation @ Vector(d)).normalized()

    hair = scene["hair"]
    material = bpy.data.materials.new("hair")
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    bsdf = nodes.new("ShaderNodeBsdfHairPrincipled")
    bsdf.model = "CHIANG"
    tint_white = all(abs(t - 1.0) < 1e-6 for t in hair["tint_srgb"])
    # The tips' lighter absorption: σa times k = 1 + (tip - 1)·w², with
    # Curves Info's Intercept (0 at the root, 1 at the tip, along the
    # curve's length) for the renderer's w (along the hair mesh's layers).
    tip = hair.get("tip_absorption", 1.0)
    intercept = nodes.new("ShaderNodeHairInfo").outputs["Intercept"]

    def math_node(operation, a, b):
        node = nodes.new("ShaderNodeMath")
        node.operation = operation
        for socket, value in zip(node.inputs, (a, b)):
            if isinstance(value, (int, float)):
                socket.default_value = value
            else:
                links.new(value, socket)
        return node.outputs[0]

    k = math_node("ADD", math_node("MULTIPLY", math_node("POWER", intercept, 2.0), tip - 1.0), 1.0)
    if hair["color_srgb"] is None and tint_white:
        # Melanin, so that Cycles' per-strand pigment variation applies.
        # Cycles' melanin quantity is -ln(1 - m): scaling it by k is the
        # input 1 - (1 - m)^k.
        bsdf.parametrization = "MELANIN"
        links.new(math_node("SUBTRACT", 1.0, math_node("POWER", 1.0 - hair["melanin"], k)), bsdf.inputs["Melanin"])
        bsdf.inputs["Melanin Redness"].default_value = hair["melanin_redness"]
        bsdf.inputs["Tint"].default_value = (1, 1, 1, 1)
        bsdf.inputs["Random Color"].default_value = hair.get("pigment_variation_scale", 0.45) * hair["variation"]
    else:
        bsdf.parametrization = "ABSORPTION"
        scale = nodes.new("ShaderNodeVectorMath")
        scale.operation = "SCALE"
        scale.inputs[0].default_value = hair["sigma_a_per_radius"]
        links.new(k, scale.inputs["Scale"])
        links.new(scale.outputs["Vector"], bsdf.inputs["Absorption Coefficient"])
    bsdf.inputs["Roughness"].default_value = chiang_roughness(hair["longitudinal_width"])
    # Cycles scales Roughness by 1 + (2ξ - 1)·this per strand, as the
    # renderer scales its longitudinal roughness (Cycles scales the Radial
    # Roughness too; the renderer's azimuthal roughness is one constant).
    bsdf.inputs["Random Roughness"].default_value = hair.get("roughness_variation", 0.0)
    bsdf.inputs["Radial Roughness"].default_value = hair["azimuthal_roughness"]
    bsdf.inputs["Coat"].default_value = 0.0
    bsdf.inputs["IOR"].default_value = hair["ior"]
    tilt = math.radians(hair["cuticle_tilt_degrees"])
    tilt_variation = hair.get("cuticle_tilt_variation", 0.0)
    if tilt_variation > 0.0:
        # Each strand's tilt times 1 + (2ξ - 1)·variation, as the renderer's;
        # ξ from the digits of Curves Info's Random below the ones Random
        # Roughness and Random Color take, so the three vary independently.
        random = nodes.new("ShaderNodeHairInfo").outputs["Random"]
        xi = math_node("FRACT", math_node("ADD", math_node("MULTIPLY", random, 3721.0), 0.25), 0.0)
        spread = math_node("MULTIPLY", math_node("SUBTRACT", math_node("MULTIPLY", xi, 2.0), 1.0), tilt_variation)
        links.new(math_node("MULTIPLY", math_node("ADD", spread, 1.0), tilt), bsdf.inputs["Offset"])
    else:
        bsdf.inputs["Offset"].default_value = tilt
    output = nodes.new("ShaderNodeOutputMaterial")
    links.new(bsdf.outputs[0], output.inputs["Surface"])
    for obj in curves:
        obj.data.materials.clear()
        obj.data.materials.append(material)

    vertices, faces = read_obj_object(f"{work}/head.obj", "head")
    mesh = bpy.data.meshes.new("head")
    mesh.from_pydata(vertices, [], faces)
    mesh.shade_smooth()
    head = bpy.data.objects.new("head", mesh)
    head.matrix_world = to_blender
    bpy.context.scene.collection.objects.link(head)
    skin = bpy.data.materials.new("skin")
    skin.use_nodes = True
    diffuse = skin.node_tree.nodes["Principled BSDF"]
    skin.node_tree.nodes.remove(diffuse)
    diffuse = skin.node_tree.nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*scene["skin_albedo"], 1.0)
    skin.node_tree.links.new(diffuse.outputs[0], skin.node_tree.nodes["Material Output"].inputs["Surface"])
    mesh.materials.append(skin)

    camera = scene["camera"]
    eye, target = point(camera["eye"]), point(camera["target"])
    camera_data = bpy.data.cameras.new("camera")
    camera_data.sensor_fit = "VERTICAL"
    camera_data.angle_y = math.radians(camera["fov_y_degrees"])
    camera_data.clip_start = 0.01
    camera_object = bpy.data.objects.new("camera", camera_data)
    camera_object.location = eye
    camera_object.rotation_euler = (target - eye).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(camera_object)
    bpy.context.scene.camera = camera_object

    def sun(name, light):
        data = bpy.data.lights.new(name, "SUN")
        data.energy = light["irradiance"]
        data.angle = math.radians(scene["sun_angular_diameter_degrees"])
        obj = bpy.data.objects.new(name, data)
        obj.rotation_euler = (-direction(light["toward_light"])).to_track_quat("-Z", "Y").to_euler()
        bpy.context.scene.collection.objects.link(obj)

    sun("sun", scene["sun"])
    if scene["rim"] is not None:
        sun("rim", scene["rim"])

    world = bpy.data.worlds.new("environment")
    world.use_nodes = True
    wn, wl = world.node_tree.nodes, world.node_tree.links
    background = wn["Background"]
    coordinates = wn.new("ShaderNodeTexCoord")
    separate = wn.new("ShaderNodeSeparateXYZ")
    gradient = wn.new("ShaderNodeMapRange")
    gradient.inputs["From Min"].default_value = -1.0
    gradient.inputs["From Max"].default_value = 1.0
    mix = wn.new("ShaderNodeMix")
    mix.data_type = "RGBA"
    mix.inputs[6].default_value = (*scene["sky"]["radiance_down"], 1.0)
    mix.inputs[7].default_value = (*scene["sky"]["radiance_up"], 1.0)
    wl.new(coordinates.outputs["Generated"], separate.inputs[0])
    wl.new(separate.outputs["Z"], gradient.inputs["Value"])
    wl.new(gradient.outputs["Result"], mix.inputs["Factor"])
    wl.new(mix.outputs[2], background.inputs["Color"])
    background.inputs["Strength"].default_value = 1.0
    bpy.context.scene.world = world

    render = bpy.context.scene.render
    render.engine = "CYCLES"
    render.resolution_x = camera["width"] * supersample
    render.resolution_y = camera["height"] * supersample
    render.resolution_percentage = 100
    render.film_transparent = True
    render.image_settings.file_format = "OPEN_EXR"
    render.image_settings.color_depth = "32"
    view = bpy.context.scene.view_settings
    view.view_transform = "Standard"
    view.look = "None"
    view.exposure = 0.0
    view.gamma = 1.0
    cycles = bpy.context.scene.cycles
    cycles.device = "CPU"
    cycles.use_denoising = False
    cycles.pixel_filter_type = "BOX"
    cycles.filter_width = 1.0
    # Light bounces many times inside hair: do not cut it short or clamp it.
    cycles.max_bounces = 64
    cycles.glossy_bounces = 64
    cycles.transmission_bounces = 64
    cycles.transparent_max_bounces = 64
    cycles.diffuse_bounces = 8
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0
    cycles.use_adaptive_sampling = False
    return head, curves


def cycles_render(path, samples, seed):
    import bpy
    bpy.context.scene.cycles.samples = samples
    bpy.context.scene.cycles.seed = seed
    bpy.context.scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    return read_exr(path)


def read_exr(path):
    import bpy
    image = bpy.data.images.load(path)
    width, height = image.size
    pixels = np.array(image.pixels[:], dtype=np.float64).reshape(height, width, 4)[::-1]
    bpy.data.images.remove(image)
    return pixels


def cycles_renders(scene, args):
    """Cycles' two seeds and the hair's own alpha, box-filtered to the picture's size."""
    head, _ = build_blender_scene(scene, args.work, args.supersample)
    k = args.supersample
    half = max(args.samples // 2, 1)
    cycles_a = box_down(cycles_render(f"{args.work}/cycles_a.exr", half, 1), k)
    cycles_b = box_down(cycles_render(f"{args.work}/cycles_b.exr", half, 2), k)
    # The hair's own alpha: the head held out (it hides hair behind it but
    # adds no alpha of its own).
    import bpy
    holdout = bpy.data.materials.new("holdout")
    holdout.use_nodes = True
    holdout.node_tree.nodes.clear()
    holdout_node = holdout.node_tree.nodes.new("ShaderNodeHoldout")
    out = holdout.node_tree.nodes.new("ShaderNodeOutputMaterial")
    holdout.node_tree.links.new(holdout_node.outputs[0], out.inputs["Surface"])
    head.data.materials[0] = holdout
    hair_alpha = box_down(cycles_render(f"{args.work}/cycles_alpha.exr", 16, 3), k)[..., 3]
    return cycles_a, cycles_b, hair_alpha


def cycles_key(args):
    """What Cycles' renders depend on: the strands, the head, the scene in
    numbers, the sampling and the code that builds and renders Blender's
    scene (not our picture)."""
    import hashlib
    import inspect
    digest = hashlib.sha256()
    for function in (build_blender_scene, cycles_renders, cycles_render, chiang_roughness):
        digest.update(inspect.getsource(function).encode())
    for name in ("hair.usda", "head.obj", "scene.json"):
        with open(f"{args.work}/{name}", "rb") as f:
            digest.update(f.read())
    digest.update(f"{args.samples} {args.supersample} {args.size}".encode())
    return digest.hexdigest()


def box_down(image, k):
    h, w = image.shape[0] // k, image.shape[1] // k
    return image[:h * k, :w * k].reshape(h, k, w, k, -1).mean(axis=(1, 3))


def read_png(path):
    from PIL import Image
    return np.asarray(Image.open(path).convert("RGBA"), dtype=np.float64) / 255.0


def luminance(rgb):
    return rgb[..., 0] * 0.2126 + rgb[..., 1] * 0.7152 + rgb[..., 2] * 0.0722


def band_pass(image):
    from scipy.ndimage import gaussian_filter
    return gaussian_filter(image, 1.0) - gaussian_filter(image, 3.0)


def compare(ours_png, head_png, cycles_a, cycles_b, hair_alpha):
    from scipy.ndimage import binary_erosion
    from skimage.color import deltaE_ciede2000, rgb2lab

    ours_srgb = read_png(ours_png)[..., :3]
    ours = srgb_to_linear(ours_srgb)
    head = srgb_to_linear(read_png(head_png)[..., :3])
    # Hair: where ours differs from the head alone, but not where the hair's
    # shadow darkens the skin without changing its colour (on the bust's
    # shoulders that was 378 pixels of 2 868 at 128 px, every one darker
    # than the head alone with its chromaticity within 0.009 at the 90th
    # percentile, against 0.24 at the median on hair).
    chromaticity = lambda c: c / np.maximum(c.sum(axis=-1, keepdims=True), 1e-6)
    shadow_on_skin = (luminance(ours) < luminance(head)) & (
        np.abs(chromaticity(ours) - chromaticity(head)).sum(axis=-1) < 0.01)
    ours_hair = (np.abs(luminance(ours) - luminance(head)) > 0.01) & ~shadow_on_skin
    # Cycles' film is transparent where it sees the environment: over the
    # backdrop of ours (the head-only picture), then clipped at 1 as the
    # Standard view and the PNG of ours are.
    over = lambda c: np.clip(c[..., :3] + (1.0 - c[..., 3:4]) * head, 0, 1)
    a, b = over(cycles_a), over(cycles_b)
    cycles = 0.5 * (a + b)
    both = ours_hair & (hair_alpha >= 0.9)
    if both.sum() < 50:
        sys.exit(f"only {both.sum()} pixels are hair in both pictures: check the camera")
    mean_ours, mean_cycles = ours[both].mean(axis=0), cycles[both].mean(axis=0)
    lab_ours = rgb2lab(linear_to_srgb(mean_ours)[None, None, :])[0, 0]
    lab_cycles = rgb2lab(linear_to_srgb(mean_cycles)[None, None, :])[0, 0]
    chroma = lambda lab: math.hypot(lab[1], lab[2])
    rows = [r for r in range(both.shape[0]) if both[r].sum() >= 3]
    profile_ours = [luminance(ours[r][both[r]]).mean() for r in rows]
    profile_cycles = [luminance(cycles[r][both[r]]).mean() for r in rows]
    inner = binary_erosion(both, iterations=3)
    detail_ours = band_pass(luminance(ours))[inner].std()
    detail_mean = band_pass(luminance(cycles))[inner].var()
    # The mean of two seeds carries a quarter of their difference's variance.
    noise = band_pass(luminance(a) - luminance(b))[inner].var() / 4.0
    detail_cycles = math.sqrt(max(detail_mean - noise, 1e-12))
    rim = both & ~binary_erosion(both, iterations=3)
    # Faint hair counts on both sides: ours differs from the head alone by
    # 0.01 where a strand covers a few percent of a pixel.
    hair_cycles = hair_alpha >= 0.05
    union = (ours_hair | hair_cycles).sum()
    return {
        "pixels": int(both.sum()),
        "luminance_ours": float(luminance(mean_ours)),
        "luminance_cycles": float(luminance(mean_cycles)),
        "luminance_ratio": float(luminance(mean_ours) / max(luminance(mean_cycles), 1e-9)),
        "mean_ours": mean_ours.tolist(),
        "mean_cycles": mean_cycles.tolist(),
        "delta_e": float(deltaE_ciede2000(lab_ours, lab_cycles)),
        "chroma_ratio": chroma(lab_ours) / max(chroma(lab_cycles), 1e-9),
        "profile_corr": float(np.corrcoef(profile_ours, profile_cycles)[0, 1]),
        "detail_ratio": float(detail_ours / detail_cycles),
        "cycles_noise_share": float(math.sqrt(noise) / detail_cycles),
        "rim_ratio": float(luminance(ours[rim]).mean() / max(luminance(cycles[rim]).mean(), 1e-9)),
        "silhouette_iou": float((ours_hair & hair_cycles).sum() / max(union, 1)),
    }, ours_srgb, linear_to_srgb(cycles)


def save_side_by_side(path, ours_srgb, cycles_srgb):
    from PIL import Image
    difference = np.clip(np.abs(ours_srgb - cycles_srgb) * 4.0, 0, 1)
    strip = np.concatenate([ours_srgb, cycles_srgb, difference], axis=1)
    temporary = path + ".tmp.png"
    Image.fromarray((strip * 255 + 0.5).astype(np.uint8)).save(temporary)
    os.replace(temporary, path)


# The table's cases: (label, lighting, camera, light).
TABLE_LIGHTS = [
    ("sun-sky, three-quarter", "sun-sky", "three-quarter", "-35,35"),
    ("studio, three-quarter", "studio", "three-quarter", "-35,35"),
    ("sun-sky from behind, front camera", "sun-sky", "front", "180,10"),
]


def one_case(args):
    """Renders and compares one case in a fresh Python (Blender's state is global)."""
    command = [sys.executable, os.path.abspath(__file__), "--hairmesh", args.hairmesh,
               "--preset", args.preset, "--camera", args.camera, f"--light={args.light}",
               "--lighting", args.lighting, "--size", str(args.size), "--strands", str(args.strands),
               "--samples", str(args.samples), "--supersample", str(args.supersample),
               "--work", args.work] + (["--reuse-cycles"] if args.reuse_cycles else [])
    result = run(command)
    return json.loads(result.stdout.strip().splitlines()[-1])


def table(args):
    import copy
    import shutil
    presets = [line.split()[0] for line in run([args.hairmesh, "presets"]).stdout.splitlines() if line.strip()]
    docs = os.path.abspath(args.docs)
    images = os.path.join(os.path.dirname(os.path.dirname(docs)), "images", "cycles")
    os.makedirs(images, exist_ok=True)
    rows = []
    for label, lighting, camera, light in TABLE_LIGHTS:
        for preset in presets:
            case = copy.copy(args)
            case.preset, case.lighting, case.camera, case.light = preset, lighting, camera, light
            case.work = os.path.join(args.work, f"{preset}-{lighting}-{camera}")
            report = one_case(case)
            picture = f"{preset}-{lighting}-{camera}.png"
            shutil.copyfile(os.path.join(case.work, "side_by_side.png"), os.path.join(images, picture))
            rows.append((label, preset, picture, report))
            print(label, preset, json.dumps(report), flush=True)
    fmt = lambda v, spec: "–" if v is None else format(v, spec)
    lines = [f"<p>Measured by <code>python tests/cycles_reference.py --table</code>: {args.size} px, "
             f"{args.strands} strands, Cycles at {args.samples} samples a pixel over two seeds, "
             f"{args.supersample}x{args.supersample} supersampled; ours with LOD off. Goals: luminance "
             "and chroma 0.85-1.15, ΔE under 4, profile correlation 0.95, detail 0.85-1.2.</p>",
             "<table>", "<thead><tr><th>lights</th><th>look</th><th>luminance</th><th>ΔE2000</th>"
             "<th>chroma</th><th>highlight profile</th><th>strand detail</th><th>edge</th>"
             "<th>ours | Cycles | 4x difference</th></tr></thead>", "<tbody>"]
    for label, preset, picture, r in rows:
        lines.append(f"<tr><td>{label}</td><td><code>{preset}</code></td>"
                     f"<td>{fmt(r['luminance_ratio'], '.2f')}</td><td>{fmt(r['delta_e'], '.1f')}</td>"
                     f"<td>{fmt(r['chroma_ratio'], '.2f')}</td><td>{fmt(r['profile_corr'], '.2f')}</td>"
                     f"<td>{fmt(r['detail_ratio'], '.2f')}</td><td>{fmt(r['rim_ratio'], '.2f')}</td>"
                     f"<td><img src=\"../images/cycles/{picture}\" alt=\"{preset}, {label}: ours, Cycles, "
                     f"difference\" width=\"{3 * args.size}\"></td></tr>")
    lines += ["</tbody>", "</table>"]
    with open(docs) as f:
        page = f.read()
    start, end = "<!-- cycles-table -->", "<!-- /cycles-table -->"
    if start not in page or end not in page:
        sys.exit(f"{docs} has no {start} ... {end} markers")
    before, rest = page.split(start, 1)
    _, after = rest.split(end, 1)
    temporary = docs + ".tmp"
    with open(temporary, "w") as f:
        f.write(before + start + "\n" + "\n".join(lines) + "\n" + end + after)
    os.replace(temporary, docs)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hairmesh", required=True)
    parser.add_argument("--preset", default="wavy")
    parser.add_argument("--camera", default="three-quarter")
    parser.add_argument("--light", default="-35,35")
    parser.add_argument("--lighting", default="sun-sky", choices=["sun-sky", "studio", "furnace"])
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--strands", type=int, default=20000)
    parser.add_argument("--samples", type=int, default=512, help="per pixel, over both seeds")
    parser.add_argument("--supersample", type=int, default=2)
    parser.add_argument("--set", action="append", default=[])
    parser.add_argument("--work", required=True)
    parser.add_argument("--table", action="store_true", help="every built-in look, three lights")
    parser.add_argument("--docs", help="with --table: the page whose cycles-table markers get it")
    parser.add_argument("--reuse-cycles", action="store_true",
                        help="reuse the work folder's Cycles renders when the strands, head, scene and "
                             "sampling they were made from are unchanged (when iterating on our shading)")
    args = parser.parse_args(argv)
    os.makedirs(args.work, exist_ok=True)
    if args.table:
        if not args.docs:
            sys.exit("--table needs --docs PAGE")
        table(args)
        return
    scene = hairmesh_inputs(args)
    k = args.supersample
    key = cycles_key(args)
    key_path = f"{args.work}/cycles.key"
    if args.reuse_cycles and os.path.exists(key_path) and open(key_path).read() == key:
        # The same strands, head, scene and sampling as the renders on disk:
        # only our side changed (a shader constant), Cycles' would not.
        cycles_a = box_down(read_exr(f"{args.work}/cycles_a.exr"), k)
        cycles_b = box_down(read_exr(f"{args.work}/cycles_b.exr"), k)
        hair_alpha = box_down(read_exr(f"{args.work}/cycles_alpha.exr"), k)[..., 3]
    else:
        cycles_a, cycles_b, hair_alpha = cycles_renders(scene, args)
        with open(key_path + ".tmp", "w") as f:
            f.write(key)
        os.replace(key_path + ".tmp", key_path)
    report, ours_srgb, cycles_srgb = compare(f"{args.work}/ours.png", f"{args.work}/ours_head.png",
                                             cycles_a, cycles_b, hair_alpha)
    save_side_by_side(f"{args.work}/side_by_side.png", ours_srgb, cycles_srgb)
    report.update({"preset": args.preset, "camera": args.camera, "light": args.light,
                   "lighting": args.lighting, "size": args.size, "strands": args.strands,
                   "samples": args.samples, "supersample": k})
    print()
    # A measure with no pixels to measure (no hair inside 3 px of its edge
    # in a tiny picture) is null, not NaN: the line stays JSON.
    print(json.dumps({k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                      for k, v in report.items()}))


if __name__ == "__main__":
    main()
