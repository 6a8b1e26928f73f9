#!/usr/bin/env python3
"""Re-probe the command line with fresh variants of bad and edge inputs.

    python3 tests/reprobe.py [path/to/hairmesh]     (default: target/debug/hairmesh)

Each case names what it varies and what must happen: `refuse` (a non-zero
exit, one short line on standard error, no panic, no output left behind)
or `accept` (exit 0). Every outcome is classified as one of

    clean      what was expected
    panic      "panicked" on standard error, or exit 101
    abort      killed by a signal (stack overflow, out of memory)
    hang       no answer in HANG_S seconds
    partial    a refused command left an output file
    silent     bad input accepted (exit 0)
    messy      a refusal of more than one line, over MAX_LINE characters,
               or showing Rust's debug formatting
    refused    valid input refused

and the script prints one line a case, then the counts, and exits non-zero
unless every case is clean. The variants are new: none is an input of
tests/cli.rs, tests/fuzz.rs or tests/data/fuzz (those keep the causes the
hardening issue listed from coming back); these check that the fixes hold
for the cause, not the instance. It needs no GPU: every case stops before
drawing (a refused option, a groom read, a preset resolved, a mesh
converted, a fit).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

HANG_S = 60
MAX_LINE = 400
DEBUG_FORMATS = ("Number(", "Numbers {", "Some(", "Token(", "Value::", "arity:", "Magic(", "Identifier(", "Punctuation(")


def run(binary, args, cwd):
    try:
        done = subprocess.run([binary, "--quiet", *args], cwd=cwd, capture_output=True, timeout=HANG_S)
    except subprocess.TimeoutExpired:
        return None, ""
    return done.returncode, done.stderr.decode("utf-8", "replace")


def classify(case, code, stderr, cwd):
    expect, outputs = case["expect"], case.get("outputs", [])
    if code is None:
        return "hang", ""
    if "panicked" in stderr or code == 101:
        return "panic", stderr.strip().splitlines()[0] if stderr.strip() else ""
    if code < 0:
        return "abort", f"signal {-code}"
    lines = [line for line in stderr.strip().splitlines() if line.strip()]
    # A command may report what it read before it refuses (fit describes
    # the groom): the refusal is its one "error:" line, the last.
    errors = [line for line in lines if line.startswith("error:")]
    if errors and errors == lines[-len(errors):]:
        lines = errors
    first = lines[0] if lines else ""
    if expect == "accept":
        return ("clean", "") if code == 0 else ("refused", first)
    if code == 0:
        return "silent", "exit 0"
    left = [o for o in outputs if os.path.exists(os.path.join(cwd, o))]
    if left:
        return "partial", f"left {', '.join(left)}"
    if len(lines) != 1 or len(first) > MAX_LINE or any(d in first for d in DEBUG_FORMATS):
        return "messy", f"{len(lines)} lines, {len(first)} characters: {first[:160]}"
    return "clean", first


def usda(body, metadata='upAxis = "Y"\n    metersPerUnit = 0.01'):
    return f"#usda 1.0\n(\n    {metadata}\n)\n\n{body}\n"


def curves(prim_body, name="c"):
    return usda(f'def BasisCurves "{name}"\n{{\n{prim_body}\n}}')


LINEAR = '''    uniform token type = "linear"
    int[] curveVertexCounts = [3, 3]
    point3f[] points = [(0, 0, 0), (0, -1, 0), (0, -2, 0), (1, 0, 0), (1, -1, 0), (1, -2, 0)]'''


def built_in_mesh(name):
    """A built-in hair mesh as JSON (converted by the binary)."""
    directory = tempfile.mkdtemp(prefix="reprobe-mesh-")
    path = os.path.join(directory, "m.json")
    subprocess.run([BINARY, "--quiet", "mesh", name, "--out", path], check=True, capture_output=True)
    with open(path) as f:
        mesh = json.load(f)
    shutil.rmtree(directory)
    return mesh


def cases():
    """(name, files, args, expect, outputs) for every fresh variant."""
    out = []

    def add(name, args, expect, files=None, outputs=()):
        out.append({"name": name, "args": args, "expect": expect, "files": files or {}, "outputs": list(outputs)})

    # USD: varying widths on short pinned and periodic cubics, faceVarying
    # widths on several cubic curves, bspline bases.
    for wrap, counts, widths in [
        ("pinned", "[2]", "[0.1, 0.1]"),
        ("pinned", "[2, 2, 3]", "[0.1, 0.1, 0.1, 0.1, 0.1, 0.1]"),
        ("periodic", "[3]", "[0.1, 0.1, 0.1]"),
        ("pinned", "[1]", "[0.1]"),
    ]:
        n = sum(json.loads(counts))
        points = ", ".join(f"(0, {-i}, 0)" for i in range(n))
        for interpolation in ["varying", "faceVarying", "vertex"]:
            body = f'''    uniform token type = "cubic"
    uniform token basis = "bspline"
    uniform token wrap = "{wrap}"
    int[] curveVertexCounts = {counts}
    point3f[] points = [{points}]
    float[] widths = {widths} (interpolation = "{interpolation}")'''
            name = f"cubic {wrap} {counts} {interpolation} widths"
            add(name, ["groom", "g.usda"], "either", {"g.usda": curves(body)})
    # Nesting beyond the limits, in constructs the regression files do not
    # use: tuples in a dictionary, nested over prims, nested variants.
    add("400 000 nested tuples in metadata", ["groom", "g.usda"], "refuse",
        {"g.usda": usda('def Xform "a" (\n    customData = {\n        double3 x = ' + "(" * 400000 + ")" * 400000 + "\n    }\n)\n{\n}")})
    add("12 000 nested over prims", ["groom", "g.usda"], "refuse",
        {"g.usda": usda("".join('over "o%d"\n{\n' % i for i in range(12000)) + "}\n" * 12000)})
    add("300 000 nested list brackets in an attribute", ["groom", "g.usda"], "refuse",
        {"g.usda": curves("    int[] curveVertexCounts = " + "[" * 300000 + "]" * 300000)})
    # Quadratic scans: 60 000 sibling prims, 8 000 nested defs.
    add("60 000 sibling prims", ["groom", "g.usda"], "either",
        {"g.usda": usda('def Xform "root"\n{\n' + "".join('    def Xform "p%d"\n    {\n    }\n' % i for i in range(60000)) + "}")})
    add("8 000 nested defs", ["groom", "g.usda"], "either",
        {"g.usda": usda("".join('def Xform "d%d"\n{\n' % i for i in range(8000)) + "}\n" * 8000)})
    # Values shown as the user wrote them.
    for metadata in ['upAxis = 3', 'upAxis = "W"', 'metersPerUnit = "one"', 'metersPerUnit = [1, 2]', 'upAxis = (1, 2)']:
        layer = usda(f'def BasisCurves "c"\n{{\n{LINEAR}\n}}', metadata)
        add(f"layer metadata {metadata}", ["groom", "g.usda"], "refuse", {"g.usda": layer})
    add("curveVertexCounts of tuples", ["groom", "g.usda"], "refuse",
        {"g.usda": curves('    uniform token type = "linear"\n    int[] curveVertexCounts = [(1, 2)]\n    point3f[] points = [(0, 0, 0)]')})
    add("points of scalars", ["groom", "g.usda"], "refuse",
        {"g.usda": curves('    uniform token type = "linear"\n    int[] curveVertexCounts = [2]\n    point3f[] points = [1, 2]')})
    add("a reference to a sibling layer on a prim", ["groom", "g.usda"], "accept",
        {"g.usda": usda('def Xform "hair" (\n    references = @./other.usda@</curves>\n)\n{\n}'),
         "other.usda": usda('def Xform "curves"\n{\n' + curves(LINEAR).split(")\n\n", 1)[1] + "}")})
    add("a reference to a missing layer", ["groom", "g.usda"], "refuse",
        {"g.usda": usda('def Xform "hair" (\n    references = @./missing.usda@</x>\n)\n{\n}')})
    # Presets: an object or array where a value belongs, any key.
    for text in ['{"shading":{"melanin":{}}}', '{"dynamics":{"stiffness":{}}}', '{"kink":{"amplitude":[]}}',
                 '{"strands":{"segments":{"a":1}}}', '{"curl":{"rotations":null}}', '{"lod":{}}',
                 '{"shading":{"melanin":0.3},"shading.melanin":0.4}', '{"curl.rotations":3,"curl":{"rotations":2}}',
                 '{"fuzz.amplitude":0.1}', '{"":{}}', '{" ":1}', '{"strands":{"count":1e40}}',
                 '{"strands":{"count":-5}}', '{"dynamics":{"substeps":0}}', '{"shading":{"melanin":"dark"}}']:
        add(f"preset {text}", ["preset", "--preset", "p.json"], "refuse", {"p.json": text})
    for setting in ["shading.melanin={}", "dynamics.wind_strength=[]", "strands.count=-1", "=1", "curl.rotations",
                    "hair_mesh=no-such-mesh", 'hair_mesh=""']:
        add(f"--set {setting}", ["preset", "--set", setting], "refuse")
    # A section of no keys changes nothing, and says so by succeeding.
    add("--set curl={}", ["preset", "--set", "curl={}"], "accept")
    # Encodings.
    text = '{"curl":{"rotations":3}}'
    # A UTF-8 byte order mark is not content (editors write one).
    add("preset in UTF-8 with a BOM", ["preset", "--preset", "p.json"], "accept", {"p.json": b"\xef\xbb\xbf" + text.encode()})
    for label, data in [("UTF-16 LE", text.encode("utf-16-le")),
                        ("UTF-16 BE with BOM", b"\xfe\xff" + text.encode("utf-16-be")), ("UTF-32", text.encode("utf-32")),
                        ("Latin-1 key", '{"cürl":1}'.encode("latin-1"))]:
        add(f"preset in {label}", ["preset", "--preset", "p.json"], "refuse", {"p.json": data})
    add("a 20 MB preset of unknown keys", ["preset", "--preset", "p.json"], "refuse",
        {"p.json": "{" + ",".join(f'"k{i}":{i}' for i in range(1_500_000)) + "}"})
    add("a 5 MB string value", ["preset", "--preset", "p.json"], "refuse", {"p.json": '{"hair_mesh":"' + "x" * 5_000_000 + '"}'})
    # Negative and absurd numbers for options, by name.
    for args in [["render", "--size", "-3x5"], ["render", "--size", "0x0"], ["render", "--characters", "-2"],
                 ["render", "--lod-pixels", "-1"], ["render", "--time", "-1"], ["render", "--ribbon-pixels", "-0.5"],
                 ["aa", "--size", "-8"], ["simulate", "--seconds", "-1"], ["simulate", "--fps", "0"],
                 ["simulate", "--fps", "-60"], ["simulate", "--every", "-1"], ["fit", "g.hair", "--layers", "-2"],
                 ["fit", "g.hair", "--faces", "-9"], ["groom", "g.hair", "--scale", "-1"], ["render", "--scale", "nan"],
                 ["render", "--camera", "1,2,3,4,5"], ["render", "--light", "nan,0"]]:
        outputs = ["o.png", "o.json"]
        add(" ".join(args), [*args, *(["--out", "o.png"] if args[0] in ("render",) else []),
                             *(["--out", "o.json"] if args[0] == "fit" else [])], "refuse", outputs=outputs)
    # Hair meshes: w steps whose ratios overshoot, and columns that fold.
    base = built_in_mesh("long")
    for steps in [[0.0, 0.0005, 0.001, 0.0015, 1.0], [0.0, 0.9, 0.9005, 0.901, 1.0], [0.0, 0.3, 0.2, 0.6, 1.0],
                  [0.0, 0.25, 0.5, 0.75, float("nan")]]:
        mesh = json.loads(json.dumps(base))
        for layer, w in zip(mesh["layers"], steps):
            layer["w"] = [w] * len(layer["positions"])
        text = json.dumps(mesh).replace("NaN", "null")
        add(f"hair mesh w steps {steps}", ["mesh", "m.json", "--out", "o.json"], "refuse", {"m.json": text}, ["o.json"])
    mesh = json.loads(json.dumps(base))
    mesh["layers"][2]["positions"], mesh["layers"][3]["positions"] = mesh["layers"][3]["positions"], mesh["layers"][2]["positions"]
    add("hair mesh with two layers swapped", ["mesh", "m.json", "--out", "o.json"], "either", {"m.json": json.dumps(mesh)})
    mesh = json.loads(json.dumps(base))
    mesh["faces"][0] = [0, 0, 0, 0]
    add("hair mesh with a face of one corner four times", ["mesh", "m.json", "--out", "o.json"], "refuse",
        {"m.json": json.dumps(mesh)}, ["o.json"])
    # Fit: degenerate grooms refused with the reason, small ones fitted.
    def hair_file(strands):
        import struct
        points = [p for s in strands for p in s]
        header = struct.pack("<4sII", b"HAIR", len(strands), len(points))
        header += struct.pack("<I", 0x3)  # segments and points arrays
        header += struct.pack("<Iff", 0, 1.0, 1.0)  # default segments, thickness, transparency
        header += struct.pack("<fff", 1, 1, 1) + b"\0" * 88
        body = b"".join(struct.pack("<H", len(s) - 1) for s in strands)
        body += b"".join(struct.pack("<fff", *p) for p in points)
        return header + body
    add("fit on strands of one repeated point", ["fit", "g.hair", "--out", "o.json", "--mesh-out", "m.json"], "refuse",
        {"g.hair": hair_file([[(i, 0, 0)] * 4 for i in range(50)])}, ["o.json", "m.json"])
    add("fit on a single point", ["fit", "g.hair", "--out", "o.json", "--mesh-out", "m.json"], "refuse",
        {"g.hair": hair_file([[(0, 0, 0), (0, 0, 0)]])}, ["o.json", "m.json"])
    ring = [[(8 * __import__("math").cos(a / 40 * 6.283), 10, 8 * __import__("math").sin(a / 40 * 6.283)),
             (8.5 * __import__("math").cos(a / 40 * 6.283), 0, 8.5 * __import__("math").sin(a / 40 * 6.283)),
             (9 * __import__("math").cos(a / 40 * 6.283), -10, 9 * __import__("math").sin(a / 40 * 6.283))] for a in range(40)]
    add("fit on a ring of 40 strands", ["fit", "g.hair", "--out", "o.json"], "accept", {"g.hair": hair_file(ring)})
    add("fit on 5 x 5 strands of a flat patch", ["fit", "g.hair", "--out", "o.json"], "accept",
        {"g.hair": hair_file([[(x, 0, z), (x, -5, z), (x, -10, z)] for x in range(5) for z in range(5)])})
    add("fit writing into a missing directory", ["fit", "g.hair", "--out", "nowhere/o.json", "--mesh-out", "m.json"], "refuse",
        {"g.hair": hair_file(ring)}, ["m.json"])
    return out


BINARY = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "target/debug/hairmesh")


def main():
    binary = BINARY
    counts = {}
    for case in cases():
        cwd = tempfile.mkdtemp(prefix="reprobe-")
        for name, data in case["files"].items():
            with open(os.path.join(cwd, name), "wb") as f:
                f.write(data if isinstance(data, bytes) else data.encode())
        code, stderr = run(binary, case["args"], cwd)
        if case["expect"] == "either":
            # Valid or not: it must answer, cleanly, either way.
            kind, detail = classify({**case, "expect": "accept" if code == 0 else "refuse"}, code, stderr, cwd)
        else:
            kind, detail = classify(case, code, stderr, cwd)
        counts[kind] = counts.get(kind, 0) + 1
        print(f"{kind:8} {case['name'][:70]:70} {detail[:150]}")
        shutil.rmtree(cwd, ignore_errors=True)
    print("\n" + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())))
    sys.exit(0 if set(counts) <= {"clean"} else 1)


if __name__ == "__main__":
    main()
