#!/usr/bin/env python3
"""Writes glint's example scenes: small glTF 2.0 files (.gltf JSON + one .bin each).

Python 3 standard library only; the output is byte-for-byte deterministic. The scenes follow
the project's scene conventions (materials in `extras.phong`, `KHR_lights_punctual` with
`extras.attenuation` / `extras.warn_exponent` / `range`, `scene.extras.ambient` /
`infinite_viewer` / `specular`, node `extras.area_light`).

  python3 scenes/make_scenes.py                  regenerate every scene next to this script
  python3 scenes/make_scenes.py demo quad        only the named scenes
  python3 scenes/make_scenes.py --out DIR        write somewhere else
  python3 scenes/make_scenes.py --check          only validate the files already there

Every written file is read back and validated: buffer and bufferView lengths, accessor bounds
and alignment, attribute counts, index range, unit normals, triangle winding against the normals,
exact float32 POSITION min/max, references, the node tree, lights, cameras and the extras.
"""
import argparse, json, math, os, struct, sys
from array import array

ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
UBYTE, USHORT, UINT, FLOAT = 5121, 5123, 5125, 5126
CSIZE = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
CFMT = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
MAX_BYTES = 200 * 1024                     # .gltf + .bin, per scene


# ------------------------------------------------------------------ small vector helpers
def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def norm(v):
    n = math.sqrt(dot(v, v))
    return [x / n for x in v]


def r6(v):
    """Round for the JSON (parameters only; binary data is stored as float32)."""
    return [r6(x) for x in v] if isinstance(v, (list, tuple)) else round(float(v), 6)


def quat_axis_angle(axis, angle):
    """Unit quaternion [x, y, z, w] for a rotation of `angle` radians about `axis`."""
    a = norm(axis)
    s = math.sin(angle / 2)
    return [round(a[0] * s, 7), round(a[1] * s, 7), round(a[2] * s, 7), round(math.cos(angle / 2), 7)]


def look_rotation(eye, target, up=(0.0, 1.0, 0.0)):
    """Quaternion [x,y,z,w] turning the node's -Z axis towards target (glTF camera/light frame)."""
    z = norm(sub(eye, target))
    if abs(dot(z, up)) > 0.999:
        up = (0.0, 0.0, -1.0)
    x = norm(cross(up, z))
    y = cross(z, x)
    tr = x[0] + y[1] + z[2]
    if tr > 0:
        s = 2 * math.sqrt(tr + 1)
        q = [(y[2] - z[1]) / s, (z[0] - x[2]) / s, (x[1] - y[0]) / s, s / 4]
    elif x[0] > y[1] and x[0] > z[2]:
        s = 2 * math.sqrt(1 + x[0] - y[1] - z[2])
        q = [s / 4, (y[0] + x[1]) / s, (z[0] + x[2]) / s, (y[2] - z[1]) / s]
    elif y[1] > z[2]:
        s = 2 * math.sqrt(1 + y[1] - x[0] - z[2])
        q = [(y[0] + x[1]) / s, s / 4, (z[1] + y[2]) / s, (z[0] - x[2]) / s]
    else:
        s = 2 * math.sqrt(1 + z[2] - x[0] - y[1])
        q = [(z[0] + x[2]) / s, (z[1] + y[2]) / s, s / 4, (x[1] - y[0]) / s]
    return [round(c, 7) for c in q]


# ------------------------------------------------------------------ glTF document builder
class Doc:
    """Accumulates one glTF document and its single binary buffer."""

    def __init__(self, name):
        self.name = name
        self.bin = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "glint scenes/make_scenes.py"},
                    "scene": 0, "scenes": [], "nodes": [], "meshes": [], "materials": [],
                    "cameras": [], "accessors": [], "bufferViews": [], "buffers": []}
        self.lights = []

    def add(self, key, obj):
        self.doc[key].append(obj)
        return len(self.doc[key]) - 1

    def accessor(self, values, ctype, atype, target, bounds=False, normalized=False):
        arr = array(CFMT[ctype], values)
        if sys.byteorder != "little":
            arr.byteswap()
        self.bin += b"\0" * (-len(self.bin) % 4)                 # every view 4-byte aligned
        view = self.add("bufferViews", {"buffer": 0, "byteOffset": len(self.bin),
                                        "byteLength": len(arr) * arr.itemsize, "target": target})
        self.bin += arr.tobytes()
        if sys.byteorder != "little":
            arr.byteswap()
        n = NCOMP[atype]
        acc = {"bufferView": view, "componentType": ctype, "count": len(arr) // n, "type": atype}
        if normalized:
            acc["normalized"] = True
        if bounds:                                                # exact float32 values, as stored
            acc["min"] = [min(arr[c::n]) for c in range(n)]
            acc["max"] = [max(arr[c::n]) for c in range(n)]
        return self.add("accessors", acc)

    def geometry(self, pos, nrm=None, idx=None, colors=None):
        """Attributes (+ indices) of one triangle primitive; reusable by several primitives."""
        attrs = {"POSITION": self.accessor(pos, FLOAT, "VEC3", ARRAY_BUFFER, bounds=True)}
        if nrm is not None:
            attrs["NORMAL"] = self.accessor(nrm, FLOAT, "VEC3", ARRAY_BUFFER)
        if colors is not None:                                    # RGBA ubyte, normalized
            attrs["COLOR_0"] = self.accessor(colors, UBYTE, "VEC4", ARRAY_BUFFER, normalized=True)
        prim = {"attributes": attrs, "mode": 4}
        if idx is not None:
            ctype = USHORT if len(pos) // 3 <= 65536 else UINT
            prim["indices"] = self.accessor(idx, ctype, "SCALAR", ELEMENT_ARRAY_BUFFER)
        return prim

    def mesh(self, name, prims):
        return self.add("meshes", {"name": name, "primitives": prims})

    def node(self, name, **kw):
        return self.add("nodes", dict(name=name, **kw))

    def light(self, name, light, pos, target=None):
        """A KHR_lights_punctual light placed by its own node; spot/directional aim at target."""
        light = dict(name=name, **light)
        li = len(self.lights)
        self.lights.append(light)
        nd = {"translation": r6(pos), "extensions": {"KHR_lights_punctual": {"light": li}}}
        if light["type"] != "point":
            nd["rotation"] = look_rotation(pos, target)
        return self.node(name, **nd)

    def camera(self, cam, eye, target):
        c = self.add("cameras", cam)
        return self.node("camera", camera=c, translation=r6(eye), rotation=look_rotation(eye, target))

    def finish(self, roots, extras):
        self.doc["scenes"] = [{"name": self.name, "nodes": roots, "extras": extras}]
        if self.lights:
            self.doc["extensionsUsed"] = ["KHR_lights_punctual"]
            self.doc["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        return self

    def write(self, outdir):
        binname = self.name + ".bin"
        self.bin += b"\0" * (-len(self.bin) % 4)
        self.doc["buffers"] = [{"uri": binname, "byteLength": len(self.bin)}]
        doc = {k: v for k, v in self.doc.items() if v != []}
        os.makedirs(outdir, exist_ok=True)
        with open(os.path.join(outdir, binname), "wb") as f:
            f.write(self.bin)
        path = os.path.join(outdir, self.name + ".gltf")
        with open(path, "w", newline="\n") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
        return path


def phong(doc, name, kd, ks, ns, ka=None, fresnel=False, double_sided=False, kt=0.0, ior=None,
          thickness=None, frost=None):
    """extras.phong material (what glint uses) plus a PBR look-alike for ordinary glTF viewers
    (a transmissive one, kt > 0, as BLEND with alpha 1 - kt)."""
    ph = {"ka": r6(ka if ka is not None else kd), "kd": r6(kd),
          "ks": r6(ks if isinstance(ks, (list, tuple)) else [ks] * 3), "ns": ns}
    if fresnel:
        ph["fresnel"] = True
    if kt:
        ph["kt"] = kt
    if ior is not None:
        ph["ior"] = ior
    if thickness is not None:
        ph["thickness"] = thickness
    if frost is not None:
        ph["frost"] = frost
    m = {"name": name, "extras": {"phong": ph},
         "pbrMetallicRoughness": {"baseColorFactor": r6(kd) + [r6(1.0 - kt)], "metallicFactor": 0.0,
                                  "roughnessFactor": r6((2.0 / (ns + 2.0)) ** 0.25)}}
    if kt:
        m["alphaMode"] = "BLEND"
    if double_sided:
        m["doubleSided"] = True
    return doc.add("materials", m)


# ------------------------------------------------------------------ geometry
def orient(pos, nrm, tris):
    """Flatten index triples, each wound counter-clockwise about its vertices' mean normal."""
    out = []
    for a, b, c in tris:
        pa, pb, pc = (pos[3 * i:3 * i + 3] for i in (a, b, c))
        g = cross(sub(pb, pa), sub(pc, pa))
        n = [nrm[3 * a + k] + nrm[3 * b + k] + nrm[3 * c + k] for k in range(3)]
        out += [a, b, c] if dot(g, n) >= 0 else [a, c, b]
    return out


def uv_sphere(radius, seg, rings):
    """UV sphere at the origin; shared pole vertices, no seam duplication (no UVs needed)."""
    pos, nrm = [0.0, radius, 0.0], [0.0, 1.0, 0.0]
    for r in range(1, rings):
        th = math.pi * r / rings
        for s in range(seg):
            ph = 2 * math.pi * s / seg
            n = [math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph)]
            nrm += n
            pos += [radius * c for c in n]
    pos += [0.0, -radius, 0.0]
    nrm += [0.0, -1.0, 0.0]
    last = len(pos) // 3 - 1
    ring = lambda r, s: 1 + (r - 1) * seg + s % seg
    tris = []
    for s in range(seg):
        tris += [(0, ring(1, s), ring(1, s + 1)), (last, ring(rings - 1, s + 1), ring(rings - 1, s))]
    for r in range(1, rings - 1):
        for s in range(seg):
            a, b, c, d = ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r + 1, s + 1)
            tris += [(a, c, d), (a, d, b)]
    return pos, nrm, orient(pos, nrm, tris)


def param_grid(f, nu, nv):
    """Surface f(u, v) -> (position, normal) for u, v in [0, 1], nu x nv quads, indexed."""
    pos, nrm, tris = [], [], []
    for j in range(nv + 1):
        for i in range(nu + 1):
            p, n = f(i / nu, j / nv)
            pos += p
            nrm += norm(n)
    for j in range(nv):
        for i in range(nu):
            a = j * (nu + 1) + i
            b, c, d = a + 1, a + nu + 1, a + nu + 2
            tris += [(a, b, d), (a, d, c)]
    return pos, nrm, orient(pos, nrm, tris)


def ground(size_x, size_z, nx, nz, y=0.0):
    """Plane y = const, facing +Y, centred on the origin."""
    return param_grid(lambda u, v: ([size_x * (u - 0.5), y, size_z * (v - 0.5)], [0.0, 1.0, 0.0]), nx, nz)


def half_cylinder(radius, length, nu, nv):
    """Open half tube: axis along Z, the arch over the XZ plane (y >= 0), normals outward."""
    def f(u, v):
        ph = math.pi * u
        n = [math.cos(ph), math.sin(ph), 0.0]
        return [radius * n[0], radius * n[1], length * (v - 0.5)], n
    return param_grid(f, nu, nv)


def flat_box(sx=1.0, sy=1.0, sz=1.0):
    """Non-indexed box centred on the origin, 36 vertices, outward counter-clockwise, no normals."""
    half = [sx / 2, sy / 2, sz / 2]
    pos = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = [0.0, 0.0, 0.0]
            n[axis] = sign
            u = [0.0, 0.0, 0.0]
            u[(axis + 1) % 3] = 1.0
            v = cross(n, u)                                       # u x v = n
            c = [n[k] * half[k] for k in range(3)]
            corner = lambda a, b: [c[k] + (a * u[k] + b * v[k]) * half[k] for k in range(3)]
            p0, p1, p2, p3 = corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)
            for tri in ((p0, p1, p2), (p0, p2, p3)):
                assert dot(cross(sub(tri[1], tri[0]), sub(tri[2], tri[0])), n) > 0
                for p in tri:
                    pos += p
    return pos


# ------------------------------------------------------------------ scenes
def scene_demo():
    """Default demo: six UV spheres and a glass ball on a tessellated floor under five coloured
    lights."""
    d = Doc("demo")
    roots = []
    floor = d.geometry(*ground(20.0, 20.0, 40, 40))
    floor["material"] = phong(d, "floor", kd=[0.36, 0.36, 0.38], ks=0.25, ns=24)
    roots.append(d.node("floor", mesh=d.mesh("floor", [floor]), translation=[0.0, 0.0, -3.0]))

    sphere = d.geometry(*uv_sphere(1.0, 48, 24))
    balls = [  # name, position (x, z), radius, phong material
        ("red_plastic", (-4.6, 0.6), 0.9, dict(kd=[0.72, 0.07, 0.05], ks=0.6, ns=60)),
        ("green_rubber", (-2.4, -1.4), 1.0, dict(kd=[0.10, 0.50, 0.12], ks=0.15, ns=8)),
        ("gold_metal", (-0.2, 0.9), 0.9, dict(kd=[0.40, 0.28, 0.06], ks=[0.85, 0.62, 0.25], ns=40)),
        ("blue_glossy", (2.0, -1.6), 1.1, dict(kd=[0.06, 0.13, 0.65], ks=0.7, ns=200)),
        ("teal_fresnel", (2.3, 1.5), 0.7, dict(kd=[0.05, 0.28, 0.30], ks=0.35, ns=150, fresnel=True)),
        ("violet_satin", (4.6, 0.0), 0.85, dict(kd=[0.42, 0.10, 0.50], ks=0.35, ns=20)),
        # glass in front of the gold sphere and the orange pool (both sides lit:
        # the far inside of the ball is a second layer)
        ("clear_glass", (-1.0, 2.9), 0.75, dict(kd=[0.85, 0.9, 0.95], ks=0.8, ns=200, kt=0.75,
                                                double_sided=True)),
    ]
    for name, (x, z), r, mat in balls:
        prim = dict(sphere, material=phong(d, name, **mat))
        roots.append(d.node(name, mesh=d.mesh(name, [prim]), translation=r6([x, r, z]), scale=r6([r] * 3)))
    # the glass costs a fresh machine's first run about 0.5 s (the
    # transparent raster program; docs/bench.md, "The first run")

    roots.append(d.light("sun", {"type": "directional", "color": [1.0, 0.93, 0.82], "intensity": 0.45},
                         [-7.0, 9.0, 5.0], [0.0, 0.0, 0.0]))
    roots.append(d.light("cyan_point_empirical", {"type": "point", "color": [0.45, 0.85, 1.0], "intensity": 2.5,
                                                  "extras": {"attenuation": [1.0, 0.2, 0.25]}},
                         [4.2, 1.6, 2.2]))
    roots.append(d.light("pink_point_range", {"type": "point", "color": [1.0, 0.4, 0.7], "intensity": 12.0,
                                              "range": 11.0},
                         [-4.2, 3.0, -3.4]))
    roots.append(d.light("orange_spot_smooth", {"type": "spot", "color": [1.0, 0.55, 0.15], "intensity": 45.0,
                                                "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.34}},
                         [-3.2, 5.2, 4.8], [-3.0, 0.0, 1.9]))
    roots.append(d.light("blue_spot_warn", {"type": "spot", "color": [0.3, 0.5, 1.0], "intensity": 60.0,
                                            "spot": {"outerConeAngle": 0.34},
                                            "extras": {"warn_exponent": 30}},
                         [2.8, 5.5, 6.4], [1.6, 0.0, 3.2]))
    cam = {"type": "perspective", "name": "main",
           "perspective": {"yfov": 0.7, "aspectRatio": round(16 / 9, 6), "znear": 0.1, "zfar": 100.0}}
    roots.append(d.camera(cam, [0.0, 5.8, 11.8], [0.0, 0.3, 0.6]))
    return d.finish(roots, {"ambient": [0.04, 0.04, 0.05]})


def scene_quad(name, n):
    """10 x 10 quad (n x n cells) with a point light 0.5 above its centre."""
    d = Doc(name)
    prim = d.geometry(*ground(10.0, 10.0, n, n))
    prim["material"] = phong(d, "quad", kd=[0.4, 0.4, 0.45], ks=0.6, ns=64)
    roots = [d.node("quad", mesh=d.mesh("quad", [prim]))]
    roots.append(d.light("close_point", {"type": "point", "color": [1.0, 1.0, 1.0], "intensity": 0.5},
                         [0.0, 0.5, 0.0]))
    cam = {"type": "perspective", "perspective": {"yfov": 0.785398, "aspectRatio": round(16 / 9, 6),
                                                  "znear": 0.1, "zfar": 100.0}}
    roots.append(d.camera(cam, [0.0, 8.0, 11.0], [0.0, 0.0, 0.5]))
    return d.finish(roots, {"ambient": [0.05, 0.05, 0.05]})


def scene_two_sided():
    """An open half tube (doubleSided) on a floor: one light inside the arch, one outside."""
    d = Doc("two_sided")
    floor = d.geometry(*ground(12.0, 12.0, 40, 40))
    floor["material"] = phong(d, "floor", kd=[0.35, 0.35, 0.35], ks=0.1, ns=16)
    arch = d.geometry(*half_cylinder(1.3, 4.0, 48, 16))
    arch["material"] = phong(d, "sheet_two_sided", kd=[0.75, 0.75, 0.72], ks=0.3, ns=40, double_sided=True)
    roots = [d.node("floor", mesh=d.mesh("floor", [floor])),
             d.node("arch", mesh=d.mesh("arch", [arch]), rotation=quat_axis_angle([0, 1, 0], -0.3))]
    # Outside: cool light from above (it cannot reach the inner side: flipped normals point down).
    roots.append(d.light("outside_sky", {"type": "directional", "color": [0.7, 0.8, 1.0], "intensity": 0.75},
                         [0.0, 8.0, 2.8], [0.0, 0.0, 0.0]))
    # Inside: warm point under the arch (it reaches only the inner side of the sheet).
    roots.append(d.light("inside_warm", {"type": "point", "color": [1.0, 0.62, 0.3], "intensity": 1.6,
                                         "extras": {"attenuation": [1.0, 0.0, 1.0]}},
                         [0.0, 0.55, 0.2]))
    cam = {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": round(16 / 9, 6),
                                                  "znear": 0.1, "zfar": 60.0}}
    roots.append(d.camera(cam, [2.6, 1.2, 6.2], [0.0, 0.7, 0.0]))
    return d.finish(roots, {"ambient": [0.03, 0.03, 0.03]})


def scene_area_light():
    """A floor and a sphere under one rectangular area light (2 x 1, 4 x 2 samples)."""
    d = Doc("area_light")
    floor = d.geometry(*ground(10.0, 10.0, 40, 40))
    floor["material"] = phong(d, "floor", kd=[0.55, 0.55, 0.55], ks=0.3, ns=60)
    ball = d.geometry(*uv_sphere(1.0, 48, 24))
    ball["material"] = phong(d, "ball", kd=[0.3, 0.4, 0.65], ks=0.6, ns=250)
    roots = [d.node("floor", mesh=d.mesh("floor", [floor])),
             d.node("ball", mesh=d.mesh("ball", [ball]), translation=[1.6, 0.9, 0.0], scale=[0.9, 0.9, 0.9])]
    # The emitter is the node's local XY rectangle facing -Z; rotate -90 deg about X to face down
    # (local X stays world X, local Y becomes world -Z: the 2 x 1 panel is long along X).
    roots.append(d.node("area_light", translation=[-0.3, 2.6, 0.0],
                        rotation=quat_axis_angle([1, 0, 0], -math.pi / 2),
                        extras={"area_light": {"size": [2.0, 1.0], "samples": [4, 2],
                                               "color": [1.0, 0.9, 0.75], "intensity": 7.0}}))
    cam = {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": round(16 / 9, 6),
                                                  "znear": 0.1, "zfar": 60.0}}
    roots.append(d.camera(cam, [0.8, 3.8, 6.8], [0.5, 0.6, 0.0]))
    return d.finish(roots, {"ambient": [0.05, 0.05, 0.06]})


def scene_primitives():
    """Loader coverage: flat non-indexed boxes, instancing, TRS under a matrix parent, ubyte
    COLOR_0, PBR-only and missing materials, orthographic camera, infinite viewer, Phong
    specular, no lights (so the renderer's headlight is used)."""
    d = Doc("primitives")
    pbr = d.add("materials", {"name": "pbr_only_clay", "pbrMetallicRoughness": {
        "baseColorFactor": [0.8, 0.36, 0.16, 1.0], "metallicFactor": 0.1, "roughnessFactor": 0.45}})
    white = phong(d, "vertex_coloured", kd=[1.0, 1.0, 1.0], ka=[0.3, 0.3, 0.3], ks=0.3, ns=30)

    box = d.geometry(flat_box())                                          # no NORMAL: computed, flat
    box_mesh = d.mesh("box_pbr", [dict(box, material=pbr)])
    palette = [(230, 50, 40), (40, 190, 70), (50, 90, 230), (240, 200, 40), (200, 60, 200), (40, 200, 210)]
    colors = []
    for face in range(6):                                                 # 6 faces x 6 vertices
        colors += [*palette[face], 255] * 6
    cbox = d.geometry(flat_box(), colors=colors)
    cbox_mesh = d.mesh("box_colour0", [dict(cbox, material=white)])
    slab = d.geometry(flat_box(7.0, 0.2, 4.5))
    slab_mesh = d.mesh("slab_no_material", [slab])                       # primitive without material

    # Parent: column-major matrix = T(0, 0, -0.4) * R_y(20 deg) * S(1.2).
    a, s = math.radians(20.0), 1.2
    c, sn = math.cos(a) * s, math.sin(a) * s
    matrix = r6([c, 0.0, -sn, 0.0, 0.0, s, 0.0, 0.0, sn, 0.0, c, 0.0, 0.0, 0.0, -0.4, 1.0])
    kids = [
        d.node("box_a_translated", mesh=box_mesh, translation=[-1.9, 0.5, 0.0]),
        d.node("box_b_rotated", mesh=box_mesh, translation=[0.0, 1.05, 0.0],
               rotation=quat_axis_angle([1, 1, 0], math.radians(35.0))),
        d.node("box_c_scaled", mesh=box_mesh, translation=[1.9, 0.35, 0.1],
               rotation=quat_axis_angle([0, 1, 0], math.radians(45.0)), scale=[1.4, 0.7, 0.6]),
    ]
    roots = [d.node("slab", mesh=slab_mesh, translation=[0.0, -0.1, 0.0]),
             d.node("instances", matrix=matrix, children=kids),
             d.node("colour_box", mesh=cbox_mesh, translation=[-0.6, 0.4, 1.5],
                    rotation=quat_axis_angle([0, 1, 0], math.radians(-30.0)), scale=[0.8, 0.8, 0.8])]
    cam = {"type": "orthographic", "name": "ortho",
           "orthographic": {"xmag": 4.8, "ymag": 2.7, "znear": 0.1, "zfar": 40.0}}
    roots.append(d.camera(cam, [5.0, 5.5, 8.0], [0.0, 0.4, 0.0]))
    return d.finish(roots, {"ambient": [0.1, 0.1, 0.1], "infinite_viewer": True, "specular": "phong"})


def scene_spot_warn():
    """A 64 x 64 floor under three Warn spots (exponents 1, 8, 64), black ambient."""
    d = Doc("spot_warn")
    floor = d.geometry(*ground(12.0, 12.0, 64, 64))
    floor["material"] = phong(d, "floor", kd=[0.6, 0.6, 0.6], ks=0.25, ns=32)
    roots = [d.node("floor", mesh=d.mesh("floor", [floor]))]
    for name, x, p, outer, col in (("warn_p1_red", -3.6, 1, 0.45, [1.0, 0.25, 0.2]),
                                   ("warn_p8_green", 0.0, 8, 0.55, [0.3, 1.0, 0.3]),
                                   ("warn_p64_blue", 3.6, 64, 0.7, [0.3, 0.45, 1.0])):
        roots.append(d.light(name, {"type": "spot", "color": col, "intensity": 14.0,
                                    "spot": {"outerConeAngle": outer}, "extras": {"warn_exponent": p}},
                             [x, 3.0, 0.0], [x, 0.0, 0.0]))
    cam = {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": round(16 / 9, 6),
                                                  "znear": 0.1, "zfar": 60.0}}
    roots.append(d.camera(cam, [0.0, 7.5, 8.0], [0.0, 0.0, 0.3]))
    return d.finish(roots, {"ambient": [0.0, 0.0, 0.0]})


def scene_glass():
    """Transparency: coloured boxes and a sphere behind a tinted glass pane, a glass sphere in
    front of them (two layers wherever it is seen, both sides of a closed surface), a second
    pane crossing the first, so that no order of the triangles is right for a sorting renderer,
    a refracting block (ior 1.5, thickness 1.4: --refraction shift displaces what lies behind) and
    a frosted pane (frost 0.35: what lies behind it is blurred)."""
    d = Doc("glass")
    floor = d.geometry(*ground(14.0, 14.0, 28, 28))
    floor["material"] = phong(d, "floor", kd=[0.42, 0.42, 0.40], ks=0.15, ns=20)
    roots = [d.node("floor", mesh=d.mesh("floor", [floor]))]
    box = d.geometry(flat_box())
    for i, (name, kd, x) in enumerate([("red_box", [0.75, 0.08, 0.06], -2.4),
                                       ("green_box", [0.1, 0.6, 0.15], 0.0),
                                       ("blue_box", [0.08, 0.15, 0.7], 2.4)]):
        prim = dict(box, material=phong(d, name, kd=kd, ks=0.3, ns=40))
        roots.append(d.node(name, mesh=d.mesh(name, [prim]), translation=[x, 0.6, -1.6],
                            rotation=quat_axis_angle([0, 1, 0], 0.35 * (i - 1)), scale=[1.2, 1.2, 1.2]))
    sphere = d.geometry(*uv_sphere(1.0, 40, 20))
    ball = dict(sphere, material=phong(d, "ivory_ball", kd=[0.8, 0.75, 0.6], ks=0.5, ns=80))
    roots.append(d.node("ivory_ball", mesh=d.mesh("ivory_ball", [ball]), translation=[1.2, 0.5, -3.4],
                        scale=[0.5, 0.5, 0.5]))
    pane = d.geometry(flat_box(6.0, 2.6, 0.04))
    tint = phong(d, "blue_tinted_glass", kd=[0.25, 0.35, 0.45], ks=0.6, ns=120, kt=0.7, double_sided=True)
    roots.append(d.node("pane", mesh=d.mesh("pane", [dict(pane, material=tint)]),
                        translation=[0.0, 1.3, 0.3], rotation=quat_axis_angle([0, 1, 0], 0.25)))
    amber = phong(d, "amber_glass", kd=[0.6, 0.35, 0.05], ks=0.5, ns=90, kt=0.55, double_sided=True)
    roots.append(d.node("cross_pane", mesh=d.mesh("cross_pane", [dict(pane, material=amber)]),
                        translation=[1.0, 1.3, 0.6], rotation=quat_axis_angle([0, 1, 0], -0.6),
                        scale=[0.5, 1.0, 1.0]))
    glass_ball = dict(sphere, material=phong(d, "clear_glass_ball", kd=[0.9, 0.9, 0.95], ks=0.8, ns=200,
                                             kt=0.8, double_sided=True))
    roots.append(d.node("glass_ball", mesh=d.mesh("glass_ball", [glass_ball]),
                        translation=[-1.5, 0.8, 1.6], scale=[0.8, 0.8, 0.8]))
    # a refracting block: with --refraction shift what lies behind it is seen displaced
    block = d.geometry(flat_box(1.4, 1.4, 1.4))
    clear = phong(d, "refracting_block", kd=[0.85, 0.9, 0.9], ks=0.7, ns=150, kt=0.85, ior=1.5,
                  thickness=1.4, double_sided=True)
    roots.append(d.node("refracting_block", mesh=d.mesh("refracting_block", [dict(block, material=clear)]),
                        translation=[3.3, 0.7, 1.8], rotation=quat_axis_angle([0, 1, 0], 0.5)))
    # a frosted pane: what lies behind it is blurred (the pyramid of the opaque image)
    frosted = phong(d, "frosted_glass", kd=[0.8, 0.82, 0.85], ks=0.3, ns=40, kt=0.75, frost=0.45,
                    double_sided=True)
    roots.append(d.node("frosted_pane", mesh=d.mesh("frosted_pane", [dict(d.geometry(flat_box(1.8, 1.9, 0.04)),
                                                                          material=frosted)]),
                        translation=[-2.3, 1.0, 2.9], rotation=quat_axis_angle([0, 1, 0], 0.2)))
    roots.append(d.light("sun", {"type": "directional", "color": [1.0, 0.95, 0.88], "intensity": 0.8},
                         [-4.0, 8.0, 6.0], [0.0, 0.0, 0.0]))
    roots.append(d.light("fill", {"type": "point", "color": [0.6, 0.75, 1.0], "intensity": 9.0},
                         [3.5, 3.0, 4.0]))
    cam = {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": round(16 / 9, 6),
                                                  "znear": 0.1, "zfar": 60.0}}
    roots.append(d.camera(cam, [0.6, 2.6, 7.8], [0.0, 0.9, 0.0]))
    return d.finish(roots, {"ambient": [0.05, 0.05, 0.06]})


def scene_shadows():
    """Shadows: a box, a sphere and a pillar on a 2-triangle floor (so a Gouraud shadow edge cannot
    come from the vertices) under a sun, a spot and a point light that cast (extras.shadows), and a
    fill light that does not."""
    d = Doc("shadows")
    floor = d.geometry(*ground(12.0, 12.0, 1, 1))
    floor["material"] = phong(d, "floor", kd=[0.55, 0.55, 0.52], ks=0.1, ns=16)
    roots = [d.node("floor", mesh=d.mesh("floor", [floor]))]
    box = d.geometry(flat_box())
    roots.append(d.node("box", mesh=d.mesh("box", [dict(box, material=phong(d, "brick", kd=[0.7, 0.25, 0.15],
                                                                            ks=0.2, ns=20))]),
                        translation=[-2.0, 0.6, 0.0], rotation=quat_axis_angle([0, 1, 0], 0.5),
                        scale=[1.2, 1.2, 1.2]))
    sphere = d.geometry(*uv_sphere(1.0, 40, 20))
    roots.append(d.node("ball", mesh=d.mesh("ball", [dict(sphere, material=phong(d, "teal", kd=[0.1, 0.45, 0.5],
                                                                                 ks=0.5, ns=80))]),
                        translation=[1.2, 0.8, 0.6], scale=[0.8, 0.8, 0.8]))
    pillar = d.geometry(flat_box(0.35, 2.6, 0.35))
    roots.append(d.node("pillar", mesh=d.mesh("pillar", [dict(pillar, material=phong(d, "stone", kd=[0.6, 0.6, 0.65],
                                                                                     ks=0.1, ns=10))]),
                        translation=[0.2, 1.3, -2.2]))
    roots.append(d.light("sun", {"type": "directional", "color": [1.0, 0.95, 0.85], "intensity": 0.7,
                                 "extras": {"shadows": True}},
                         [-5.0, 8.0, 4.0], [0.0, 0.0, 0.0]))
    roots.append(d.light("spot", {"type": "spot", "color": [0.4, 0.6, 1.0], "intensity": 40.0,
                                  "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.5},
                                  "extras": {"shadows": True}},
                         [3.5, 5.0, 3.0], [0.5, 0.0, 0.0]))
    roots.append(d.light("lamp", {"type": "point", "color": [1.0, 0.6, 0.3], "intensity": 6.0,
                                  "extras": {"shadows": True}},
                         [-0.5, 2.2, 2.2]))
    roots.append(d.light("fill", {"type": "directional", "color": [0.5, 0.55, 0.6], "intensity": 0.12},
                         [4.0, 6.0, 8.0], [0.0, 0.0, 0.0]))
    cam = {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": round(16 / 9, 6),
                                                  "znear": 0.1, "zfar": 60.0}}
    roots.append(d.camera(cam, [0.5, 6.0, 9.5], [0.0, 0.3, 0.0]))
    return d.finish(roots, {"ambient": [0.04, 0.04, 0.05]})


SCENES = {
    "demo": scene_demo,
    "glass": scene_glass,
    "quad": lambda: scene_quad("quad", 1),
    "quad_tess": lambda: scene_quad("quad_tess", 64),
    "two_sided": scene_two_sided,
    "area_light": scene_area_light,
    "primitives": scene_primitives,
    "spot_warn": scene_spot_warn,
    "shadows": scene_shadows,
}


# ------------------------------------------------------------------ validation
class Invalid(Exception):
    pass


def validate(path):
    """Re-reads a .gltf + .bin and checks it; returns a summary dict or raises Invalid."""
    errs = []

    def req(cond, msg):
        if not cond:
            errs.append(msg)
        return cond

    base = os.path.dirname(os.path.abspath(path))
    with open(path) as f:
        doc = json.load(f)
    req(doc.get("asset", {}).get("version") == "2.0", "asset.version must be 2.0")
    isnum = lambda x: isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
    isvec = lambda v, n: isinstance(v, list) and len(v) == n and all(isnum(x) for x in v)

    bufs = []
    for i, b in enumerate(doc.get("buffers", [])):
        uri = b.get("uri", "")
        req(uri and "/" not in uri and not uri.startswith("data:"), "buffer %d: expected a sibling .bin" % i)
        data = open(os.path.join(base, uri), "rb").read()
        req(b["byteLength"] == len(data), "buffer %d: byteLength %d != file size %d" % (i, b["byteLength"], len(data)))
        bufs.append(data)
    views = doc.get("bufferViews", [])
    for i, v in enumerate(views):
        off = v.get("byteOffset", 0)
        req(v["buffer"] < len(bufs), "bufferView %d: bad buffer" % i)
        req(v["byteLength"] >= 1 and off + v["byteLength"] <= doc["buffers"][v["buffer"]]["byteLength"],
            "bufferView %d outside its buffer" % i)
        req(off % 4 == 0, "bufferView %d: offset not 4-aligned" % i)
        req(v.get("target") in (None, ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER), "bufferView %d: bad target" % i)

    accs = doc.get("accessors", [])
    values = {}

    def read(ai):
        if ai in values:
            return values[ai]
        if not req(isinstance(ai, int) and 0 <= ai < len(accs), "bad accessor reference %r" % (ai,)):
            return None
        a = accs[ai]
        if not req(a.get("componentType") in CSIZE and a.get("type") in NCOMP and a.get("count", 0) >= 1,
                   "accessor %d: bad componentType/type/count" % ai):
            return None
        v = views[a["bufferView"]]
        cs, n = CSIZE[a["componentType"]], NCOMP[a["type"]]
        stride = v.get("byteStride", cs * n)
        off = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        req(off % cs == 0 and stride % cs == 0, "accessor %d: misaligned" % ai)
        ok = req(a.get("byteOffset", 0) + stride * (a["count"] - 1) + cs * n <= v["byteLength"],
                 "accessor %d overruns its bufferView" % ai)
        req(not a.get("normalized") or a["componentType"] != FLOAT, "accessor %d: normalized float" % ai)
        if not ok:
            return None
        fmt = "<%d%s" % (n, CFMT[a["componentType"]])
        vals = []
        for k in range(a["count"]):
            vals += struct.unpack_from(fmt, bufs[v["buffer"]], off + k * stride)
        if a["componentType"] == FLOAT:
            req(all(math.isfinite(x) for x in vals), "accessor %d: non-finite value" % ai)
        values[ai] = (a, n, vals)
        return values[ai]

    meshes = doc.get("meshes", [])
    materials = doc.get("materials", [])
    tris = 0
    mesh_tris = []
    for mi, m in enumerate(meshes):
        mt = 0
        for pi, p in enumerate(m["primitives"]):
            where = "mesh %d prim %d" % (mi, pi)
            req(p.get("mode", 4) == 4, where + ": not triangles")
            req("material" not in p or 0 <= p["material"] < len(materials), where + ": bad material")
            attrs = p["attributes"]
            r = read(attrs.get("POSITION"))
            if not r:
                continue
            a, n, pos = r
            req(a["componentType"] == FLOAT and a["type"] == "VEC3", where + ": POSITION must be float VEC3")
            f32 = lambda x: struct.unpack("<f", struct.pack("<f", x))[0]
            req(isvec(a.get("min"), 3) and isvec(a.get("max"), 3)
                and all(a["min"][c] == f32(a["min"][c]) == min(pos[c::3]) and
                        a["max"][c] == f32(a["max"][c]) == max(pos[c::3]) for c in range(3)),
                where + ": POSITION min/max missing or not the exact float32 bounds")
            count = a["count"]
            for an, ai in attrs.items():
                rr = read(ai)
                req(rr is not None and rr[0]["count"] == count, where + ": %s count differs" % an)
            nrm = None
            if "NORMAL" in attrs and read(attrs["NORMAL"]):
                na, _, nrm = read(attrs["NORMAL"])
                req(na["componentType"] == FLOAT and na["type"] == "VEC3", where + ": NORMAL must be float VEC3")
                req(all(abs(math.sqrt(dot(nrm[k:k + 3], nrm[k:k + 3])) - 1) < 1e-5 for k in range(0, len(nrm), 3)),
                    where + ": NORMAL not unit length")
            if "COLOR_0" in attrs and read(attrs["COLOR_0"]):
                ca = read(attrs["COLOR_0"])[0]
                req(ca["type"] in ("VEC3", "VEC4") and (ca["componentType"] == FLOAT or
                    (ca["componentType"] in (UBYTE, USHORT) and ca.get("normalized"))),
                    where + ": COLOR_0 must be float or normalized ubyte/ushort VEC3/VEC4")
                if ca["type"] == "VEC3" and ca["componentType"] != FLOAT:
                    req(False, where + ": VEC3 integer COLOR_0 breaks 4-byte element alignment")
            if "indices" in p:
                r = read(p["indices"])
                if not r:
                    continue
                ia, _, idx = r
                req(ia["type"] == "SCALAR" and ia["componentType"] in (UBYTE, USHORT, UINT), where + ": bad index accessor")
                req(views[ia["bufferView"]].get("target", ELEMENT_ARRAY_BUFFER) == ELEMENT_ARRAY_BUFFER,
                    where + ": index view target")
                if not req(ia["count"] % 3 == 0 and max(idx) < count, where + ": index out of range or count % 3"):
                    continue
            else:
                idx = list(range(count))
                if not req(count % 3 == 0, where + ": vertex count % 3"):
                    continue
            ntri = len(idx) // 3
            mt += ntri
            degenerate = wrong = 0
            for t in range(ntri):                 # winding: counter-clockwise about the normals
                i0, i1, i2 = idx[3 * t:3 * t + 3]
                g = cross(sub(pos[3 * i1:3 * i1 + 3], pos[3 * i0:3 * i0 + 3]),
                          sub(pos[3 * i2:3 * i2 + 3], pos[3 * i0:3 * i0 + 3]))
                if dot(g, g) < 1e-20:
                    degenerate += 1
                elif nrm is not None:
                    s = [nrm[3 * i0 + k] + nrm[3 * i1 + k] + nrm[3 * i2 + k] for k in range(3)]
                    wrong += dot(g, s) <= 0
            req(degenerate == 0, where + ": %d degenerate triangles" % degenerate)
            req(wrong == 0, where + ": %d triangles wound against their normals" % wrong)
        mesh_tris.append(mt)

    for i, mat in enumerate(materials):
        ph = mat.get("extras", {}).get("phong")
        if ph is not None:
            for k, v in ph.items():
                ok = (isvec(v, 3) and all(x >= 0 for x in v) if k in ("ka", "kd", "ks") else
                      isnum(v) and v > 0 if k == "ns" else
                      isnum(v) and 0 <= v <= 1 if k in ("kt", "frost") else
                      isnum(v) and v > 0 if k == "ior" else
                      isnum(v) and v >= 0 if k == "thickness" else
                      isinstance(v, bool) if k == "fresnel" else False)
                req(ok, "material %d: bad extras.phong.%s" % (i, k))

    lights = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    if lights:
        req("KHR_lights_punctual" in doc.get("extensionsUsed", []), "KHR_lights_punctual not in extensionsUsed")
    for i, l in enumerate(lights):
        req(l.get("type") in ("point", "spot", "directional"), "light %d: bad type" % i)
        req(isvec(l.get("color", [1, 1, 1]), 3) and isnum(l.get("intensity", 1)) and l.get("intensity", 1) >= 0,
            "light %d: bad color/intensity" % i)
        if "range" in l:
            req(l["type"] != "directional" and isnum(l["range"]) and l["range"] > 0, "light %d: bad range" % i)
        if l.get("type") == "spot":
            sp = l.get("spot", {})
            inner, outer = sp.get("innerConeAngle", 0.0), sp.get("outerConeAngle", math.pi / 4)
            req(0 <= inner < outer <= math.pi / 2, "light %d: bad cone angles" % i)
        ex = l.get("extras", {})
        if "attenuation" in ex:
            at = ex["attenuation"]
            req(isvec(at, 3) and all(x >= 0 for x in at) and sum(at) > 0, "light %d: bad attenuation" % i)
        if "warn_exponent" in ex:
            req(l.get("type") == "spot" and isnum(ex["warn_exponent"]) and ex["warn_exponent"] >= 0,
                "light %d: bad warn_exponent" % i)

    cams = doc.get("cameras", [])
    for i, c in enumerate(cams):
        if c.get("type") == "perspective":
            p = c["perspective"]
            req(0 < p["yfov"] < math.pi and p["znear"] > 0 and p.get("zfar", math.inf) > p["znear"],
                "camera %d: bad perspective" % i)
        else:
            o = c.get("orthographic", {})
            req(c.get("type") == "orthographic" and o.get("xmag", 0) != 0 and o.get("ymag", 0) != 0
                and 0 <= o.get("znear", -1) < o.get("zfar", -1), "camera %d: bad orthographic" % i)

    nodes = doc.get("nodes", [])
    parents = {}
    area = 0
    for i, nd in enumerate(nodes):
        for c in nd.get("children", []):
            req(0 <= c < len(nodes) and c not in parents and c != i, "node %d: bad child %d" % (i, c))
            parents[c] = i
        req("mesh" not in nd or 0 <= nd["mesh"] < len(meshes), "node %d: bad mesh" % i)
        req("camera" not in nd or 0 <= nd["camera"] < len(cams), "node %d: bad camera" % i)
        li = nd.get("extensions", {}).get("KHR_lights_punctual", {}).get("light")
        req(li is None or 0 <= li < len(lights), "node %d: bad light" % i)
        req("matrix" not in nd or not ({"translation", "rotation", "scale"} & nd.keys()), "node %d: matrix + TRS" % i)
        if "matrix" in nd:
            mtx = nd["matrix"]
            req(isvec(mtx, 16) and mtx[3] == mtx[7] == mtx[11] == 0 and mtx[15] == 1, "node %d: bad matrix" % i)
        if "translation" in nd:
            req(isvec(nd["translation"], 3), "node %d: bad translation" % i)
        if "rotation" in nd:
            req(isvec(nd["rotation"], 4) and abs(math.sqrt(dot(nd["rotation"], nd["rotation"])) - 1) < 1e-6,
                "node %d: rotation not a unit quaternion" % i)
        if "scale" in nd:
            req(isvec(nd["scale"], 3) and all(x != 0 for x in nd["scale"]), "node %d: bad scale" % i)
        al = nd.get("extras", {}).get("area_light")
        if al is not None:
            area += 1
            req(isvec(al.get("size"), 2) and all(x > 0 for x in al["size"])
                and isinstance(al.get("samples"), list) and len(al["samples"]) == 2
                and all(isinstance(x, int) and x >= 1 for x in al["samples"])
                and isvec(al.get("color", [1, 1, 1]), 3) and isnum(al.get("intensity", 1)),
                "node %d: bad extras.area_light" % i)

    scene = doc["scenes"][doc.get("scene", 0)]
    ex = scene.get("extras", {})
    req("ambient" not in ex or isvec(ex["ambient"], 3), "scene: bad extras.ambient")
    req("infinite_viewer" not in ex or isinstance(ex["infinite_viewer"], bool), "scene: bad infinite_viewer")
    req("specular" not in ex or ex["specular"] in ("phong", "blinn"), "scene: bad extras.specular")
    stack, seen, instances = list(scene["nodes"]), set(), 0
    req(not any(r in parents for r in scene["nodes"]), "scene: a root node has a parent")
    while stack:
        i = stack.pop()
        if not req(i not in seen, "node %d reached twice" % i):
            continue
        seen.add(i)
        if "mesh" in nodes[i]:
            tris += mesh_tris[nodes[i]["mesh"]]
            instances += 1
        stack += nodes[i].get("children", [])
    req(len(seen) == len(nodes), "%d nodes unreachable from the scene" % (len(nodes) - len(seen)))

    size = os.path.getsize(path) + sum(len(b) for b in bufs)
    req(size <= MAX_BYTES, "%d bytes, over the %d budget" % (size, MAX_BYTES))
    if errs:
        raise Invalid("%s: INVALID\n  %s" % (path, "\n  ".join(errs)))
    return {"file": os.path.basename(path), "bytes": size, "triangles": tris, "mesh_instances": instances,
            "lights": len(lights), "area_lights": area, "cameras": len(cams)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*", metavar="NAME", help="scenes to write (default: all): " + ", ".join(SCENES))
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)), help="output folder (default: this script's)")
    ap.add_argument("--check", action="store_true", help="only validate the existing files")
    args = ap.parse_args()
    names = args.names or list(SCENES)
    unknown = [n for n in names if n not in SCENES]
    if unknown:
        ap.error("unknown scene(s): %s (choose from %s)" % (", ".join(unknown), ", ".join(SCENES)))
    failed = False
    for name in names:
        path = os.path.join(args.out, name + ".gltf")
        if not args.check:
            path = SCENES[name]().write(args.out)
        try:
            print(json.dumps(validate(path)))
        except Invalid as e:
            print(e, file=sys.stderr)
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
