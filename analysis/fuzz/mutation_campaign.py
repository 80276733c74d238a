#!/usr/bin/env python3
"""Mutation campaign against `reuleaux analyze --json`: every case must end in exit 0, 1 or 2 with one
valid JSON line per file on standard output; a signal, another exit code, a hang or output that is not
JSON is a failure. Seeds: the small files under the given folders (meshes/, tests/data), plus scene
files (glTF, GLB, COLLADA) written here, so that the assimp formats are mutated too.

Mutations: truncation, flipped bytes, inserted garbage, header numbers replaced by extreme values
(0, -1, 2^32-1, 1e308, nan, ...), a number anywhere replaced by nan/inf/1e308, duplicated spans, the
binary STL count, and a non-UTF-8 byte in the file name. Usage:

  mutation_campaign.py BIN OUT_DIR N [--seed S] [--timeout SECONDS] SEED_DIR...

Prints one line per failure and a closing summary `cases=N signals=… aborts=… hangs=… bad_json=…`.
Exits 1 when anything failed. Failing inputs are kept in OUT_DIR; the rest are removed."""
import base64, json, os, random, re, struct, subprocess, sys

args = sys.argv[1:]
def opt(name, default):
    if name in args:
        i = args.index(name); v = args[i + 1]; del args[i:i + 2]; return v
    return default
seed = int(opt("--seed", "1")); timeout = float(opt("--timeout", "60"))
binary, out, n, *seed_dirs = args; n = int(n)
rs = random.Random(seed)
os.makedirs(out, exist_ok=True)
exts = (".stl", ".obj", ".ply", ".off", ".gltf", ".glb", ".dae", ".3mf", ".pcd", ".xyz", ".pwn", ".txt", ".step", ".stp", ".igs", ".iges")

# Scene seeds: a unit box in glTF (embedded buffer), GLB and COLLADA.
V = [(0,0,0),(1,0,0),(1,1,0),(0,1,0),(0,0,1),(1,0,1),(1,1,1),(0,1,1)]
F = [(0,2,1),(0,3,2),(4,5,6),(4,6,7),(0,1,5),(0,5,4),(1,2,6),(1,6,5),(2,3,7),(2,7,6),(3,0,4),(3,4,7)]
buf = b"".join(struct.pack("<3f", *v) for v in V) + b"".join(struct.pack("<3H", *f) for f in F)
def gltf(uri):
    g = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
         "nodes": [{"mesh": 0, "translation": [0.5, 0, 0]}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
         "buffers": [{"byteLength": len(buf)} | ({"uri": uri} if uri else {})],
         "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
         "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [0,0,0], "max": [1,1,1]},
                       {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]}
    return json.dumps(g).encode()
scene_dir = os.path.join(out, "_seeds"); os.makedirs(scene_dir, exist_ok=True)
open(os.path.join(scene_dir, "box.gltf"), "wb").write(gltf("data:application/octet-stream;base64," + base64.b64encode(buf).decode()))
j = gltf(None); j += b" " * (-len(j) % 4)
glb = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(j) + 8 + len(buf)) + struct.pack("<II", len(j), 0x4E4F534A) + j + struct.pack("<II", len(buf), 0x004E4942) + buf
open(os.path.join(scene_dir, "box.glb"), "wb").write(glb)
pos = " ".join(f"{c}" for v in V for c in v); idx = " ".join(str(i) for f in F for i in f)
dae = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<library_geometries><geometry id="box"><mesh>
<source id="p"><float_array id="pa" count="24">{pos}</float_array>
<technique_common><accessor source="#pa" count="8" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>{idx}</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="n"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#box"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>"""
open(os.path.join(scene_dir, "box.dae"), "w").write(dae)

seeds = []
for d in seed_dirs + [scene_dir]:
    for root, _, files in os.walk(d):
        for f in sorted(files):
            p = os.path.join(root, f)
            if f.lower().endswith(exts) and os.path.getsize(p) < 400_000: seeds.append(p)
seeds.sort()
NUM = re.compile(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?")
EXTREME = [b"0", b"-1", b"4294967295", b"2147483648", b"99999999999", b"1e308", b"-1e308", b"nan", b"inf", b"-7", b"3", b"65535"]

def mutate(data):
    d = bytearray(data); k = rs.randrange(8)
    if k == 0 and len(d) > 2: d = d[: rs.randrange(1, len(d))]
    elif k == 1:
        for _ in range(rs.randrange(1, 30)): d[rs.randrange(len(d))] = rs.randrange(256)
    elif k == 2:
        i = rs.randrange(len(d)); d[i:i] = bytes(rs.randrange(256) for _ in range(rs.randrange(1, 200)))
    elif k in (3, 4):  # a number in the header (k=3) or anywhere (k=4) → an extreme value
        span = d[:600] if k == 3 else d
        nums = list(NUM.finditer(bytes(span)))
        if nums:
            m = rs.choice(nums); d[m.start():m.end()] = rs.choice(EXTREME)
    elif k == 5 and len(d) > 100 and not data.startswith(b"solid"):
        d[80:84] = rs.choice([b"\xff\xff\xff\x7f", b"\x00\x00\x00\x00", b"\x10\x00\x00\x00", b"\xff\xff\xff\xff"])
    elif k == 6 and len(d) > 100:  # binary fields → float NaN / huge
        for _ in range(rs.randrange(1, 8)):
            i = rs.randrange(84, len(d) - 4) if len(d) > 88 else 0
            d[i:i + 4] = rs.choice([b"\x00\x00\xc0\x7f", b"\x00\x00\x80\x7f", b"\xff\xff\x7f\x7f", b"\xff\xff\xff\xff"])
    else:
        i, j = sorted(rs.randrange(len(d)) for _ in range(2)); d[i:i] = d[i:j][:5000]
    return bytes(d)

counts = {"signals": 0, "aborts": 0, "hangs": 0, "bad_exit": 0, "bad_json": 0}
for i in range(n):
    s = seeds[i % len(seeds)] if i < len(seeds) else rs.choice(seeds)
    ext = os.path.splitext(s)[1]
    name = f"case{i:04d}" + ("\xe9" if i % 10 == 9 else "")  # every tenth name is not UTF-8 on disk
    path = os.path.join(out.encode(), name.encode("latin1") + ext.encode())
    open(path, "wb").write(mutate(open(s, "rb").read()))
    why = None
    try:
        p = subprocess.run([binary.encode(), b"analyze", path, b"--json"], capture_output=True, timeout=timeout)
        if p.returncode == -6: counts["aborts"] += 1; why = "abort"
        elif p.returncode < 0: counts["signals"] += 1; why = f"signal {-p.returncode}"
        elif p.returncode > 2: counts["bad_exit"] += 1; why = f"exit {p.returncode}"
        else:
            try:
                lines = p.stdout.decode("utf-8").splitlines()
                assert len(lines) == 1; o = json.loads(lines[0]); assert o["ok"] in (True, False)
                assert o["ok"] or ("\n" not in o["error"] and o["error"])
            except Exception as e:
                counts["bad_json"] += 1; why = f"bad JSON ({type(e).__name__})"
    except subprocess.TimeoutExpired:
        counts["hangs"] += 1; why = "hang"
    if why:
        print(f"FAIL {os.fsdecode(os.path.basename(path))} from {s}: {why}: {p.stderr[-160:].decode('latin1').strip() if why != 'hang' else ''}")
    else:
        os.remove(path)
print(f"cases={n} seeds={len(seeds)} " + " ".join(f"{k}={v}" for k, v in counts.items()))
sys.exit(1 if any(counts.values()) else 0)
