#!/usr/bin/env python3
"""Writes the textured character in this folder, made with nothing but the Python standard
library (independently of kine's writers), in the shape Blender's exporter gives a Mixamo rig:

    python3 tests/data/character/make_character.py

textured_character.glb: an Armature node rotated -90 degrees about X with a 0.01 scale (the
bones inside in centimetres, Z up, each bone's Y axis along the bone as Blender orients them),
mixamorig: names, two skins (the body, and the hair with two bones of its own), three meshes
(the skinned body and hair at the scene root, a rigid hat under the head bone), two materials
(one with a 4x4 PNG texture stored in a buffer view, one with an extension), a camera, a
KHR_lights_punctual light, extras on the asset, a node and a material, and two animations of
its own ("Idle", "Wave"). textured_character.gltf is the same character as JSON with its
buffer in textured_character.bin and the PNG as a data URI.
"""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


# ---------- small math (row-major 4x4, quaternions x y z w) ----------

def qaxis(axis, deg):
    h = math.radians(deg) / 2
    n = math.sqrt(sum(c * c for c in axis))
    return tuple(c / n * math.sin(h) for c in axis) + (math.cos(h),)


def qmat(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def mat_q(r):
    # Shepperd's method.
    tr = r[0][0] + r[1][1] + r[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = ((r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, 0.25 * s)
    elif r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2
        q = (0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s, (r[2][1] - r[1][2]) / s)
    elif r[1][1] > r[2][2]:
        s = math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2
        q = ((r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s, (r[0][2] - r[2][0]) / s)
    else:
        s = math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2
        q = ((r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s, (r[1][0] - r[0][1]) / s)
    n = math.sqrt(sum(c * c for c in q))
    q = tuple(c / n for c in q)
    return q if q[3] >= 0 else tuple(-c for c in q)


def mat_trs(t=(0, 0, 0), q=(0, 0, 0, 1), s=(1, 1, 1)):
    r = qmat(q)
    return [[r[i][0] * s[0], r[i][1] * s[1], r[i][2] * s[2], t[i]] for i in range(3)] + [[0, 0, 0, 1]]


def mmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def mvec(m, p):
    return tuple(sum(m[i][k] * p[k] for k in range(3)) + m[i][3] for i in range(3))


def minv(m):
    n = 4
    a = [row[:] + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        d = a[c][c]
        a[c] = [v / d for v in a[c]]
        for r in range(n):
            if r != c:
                f = a[r][c]
                a[r] = [vr - f * vc for vr, vc in zip(a[r], a[c])]
    return [row[n:] for row in a]


def colmajor(m):
    return [m[i][j] for j in range(4) for i in range(4)]


def from_to(a, b):
    """The rotation matrix taking unit direction a to unit direction b (shortest arc)."""
    na, nb = math.sqrt(sum(c * c for c in a)), math.sqrt(sum(c * c for c in b))
    a, b = [c / na for c in a], [c / nb for c in b]
    d = sum(x * y for x, y in zip(a, b))
    if d < -0.999999:
        axis = (1, 0, 0) if abs(a[0]) < 0.9 else (0, 1, 0)
        ax = (a[1] * axis[2] - a[2] * axis[1], a[2] * axis[0] - a[0] * axis[2], a[0] * axis[1] - a[1] * axis[0])
        return qmat(qaxis(ax, 180.0))
    c = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    q = (c[0], c[1], c[2], 1.0 + d)
    n = math.sqrt(sum(x * x for x in q))
    return qmat(tuple(x / n for x in q))


# ---------- PNG (zlib + struct) ----------

def png(width, height, rgba_of):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + b"".join(bytes(rgba_of(x, y)) for x in range(width)) for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


# ---------- the document ----------

class Doc:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "kine tests/data/character/make_character.py",
                              "extras": {"author": "kine test fixture", "units": "cm inside the armature"}},
                    "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
                    "extensions": {"KHR_lights_punctual": {"lights": [{"name": "Key", "type": "point", "color": [1.0, 0.9, 0.8], "intensity": 40.0}]}},
                    "scene": 0, "scenes": [{"name": "Scene", "nodes": []}], "nodes": [], "meshes": [], "skins": [],
                    "materials": [], "textures": [], "samplers": [], "images": [], "cameras": [], "accessors": [],
                    "bufferViews": [], "buffers": [], "animations": []}
        self.bin = bytearray()

    def node(self, **kw):
        self.doc["nodes"].append(kw)
        return len(self.doc["nodes"]) - 1

    def child(self, parent, idx):
        self.doc["nodes"][parent].setdefault("children", []).append(idx)

    def view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        off = len(self.bin)
        self.bin += data
        v = {"buffer": 0, "byteOffset": off, "byteLength": len(data)}
        if target:
            v["target"] = target
        self.doc["bufferViews"].append(v)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, fmt_char, comp_type, typ, rows, minmax=False, target=None, normalized=False):
        flat = [v for r in rows for v in r]
        view = self.view(struct.pack("<%d%s" % (len(flat), fmt_char), *flat), target)
        acc = {"bufferView": view, "componentType": comp_type, "count": len(rows), "type": typ}
        if normalized:
            acc["normalized"] = True
        if minmax:
            f32 = (lambda v: struct.unpack("<f", struct.pack("<f", v))[0]) if fmt_char == "f" else (lambda v: v)
            acc["min"] = [min(f32(r[k]) for r in rows) for k in range(len(rows[0]))]
            acc["max"] = [max(f32(r[k]) for r in rows) for k in range(len(rows[0]))]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def floats(self, typ, rows, minmax=False, target=None):
        return self.accessor("f", 5126, typ, rows, minmax, target)


def box(center_from, center_to, half, joint, positions, normals, uvs, joints, weights, indices, u0):
    """A box around the segment between two points (world, metres), bound to one joint."""
    base = len(positions)
    lo = [min(a, b) - half for a, b in zip(center_from, center_to)]
    hi = [max(a, b) + half for a, b in zip(center_from, center_to)]
    mid = [(a + b) / 2 for a, b in zip(lo, hi)]
    for k in range(8):
        p = (hi[0] if k & 1 else lo[0], hi[1] if k & 2 else lo[1], hi[2] if k & 4 else lo[2])
        d = [p[i] - mid[i] for i in range(3)]
        n = math.sqrt(sum(c * c for c in d)) or 1.0
        positions.append(p)
        normals.append(tuple(c / n for c in d))
        uvs.append((u0 + 0.25 * (k & 1), 0.5 * ((k >> 1) & 1) + 0.25 * (k >> 2)))
        joints.append((joint, 0, 0, 0))
        weights.append((1.0, 0.0, 0.0, 0.0))
    for a, b, c, d in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        indices += [base + a, base + b, base + c, base + a, base + c, base + d]


BONES = [  # name, parent, armature-space position (cm, Z up)
    ("Hips", -1, (0, 0, 98)), ("Spine", 0, (0, 0, 110)), ("Spine1", 1, (0, 0, 124)), ("Spine2", 2, (0, 0, 138)),
    ("Neck", 3, (0, 0, 154)), ("Head", 4, (0, 0, 164)), ("HeadTop_End", 5, (0, 0, 184)),
    ("LeftShoulder", 3, (5, 0, 150)), ("LeftArm", 7, (17, 0, 150)), ("LeftForeArm", 8, (44, 0, 150)), ("LeftHand", 9, (69, 0, 150)),
    ("LeftHandIndex1", 10, (78, 0, 150)),
    ("RightShoulder", 3, (-5, 0, 150)), ("RightArm", 12, (-17, 0, 150)), ("RightForeArm", 13, (-44, 0, 150)), ("RightHand", 14, (-69, 0, 150)),
    ("RightHandIndex1", 15, (-78, 0, 150)),
    ("LeftUpLeg", 0, (9, 0, 92)), ("LeftLeg", 17, (9, 0, 48)), ("LeftFoot", 18, (9, 0, 6)), ("LeftToeBase", 19, (9, -12, 0)),
    ("RightUpLeg", 0, (-9, 0, 92)), ("RightLeg", 21, (-9, 0, 48)), ("RightFoot", 22, (-9, 0, 6)), ("RightToeBase", 23, (-9, -12, 0)),
]
HAIR = [("HairRoot", 5, (0, 6, 180)), ("HairTip", 0, (0, 14, 160))]  # parent: Head (body index), then HairRoot (hair index)


def build(binary):
    d = Doc()
    arm_q = qaxis((1, 0, 0), -90.0)
    arm_world = mat_trs((0.0, 0.0, 0.15), arm_q, (0.01, 0.01, 0.01))  # stands 15 cm forward of the origin
    armature = d.node(name="Armature", translation=[0.0, 0.0, 0.15], rotation=list(arm_q), scale=[0.01, 0.01, 0.01],
                      extras={"blender": "armature object"})
    d.doc["scenes"][0]["nodes"].append(armature)

    # Bone orientations as Blender gives them: local Y along the bone (towards the first child).
    children = {i: [k for k, b in enumerate(BONES) if b[1] == i] for i in range(len(BONES))}
    orient, rest, nodes = [], [], []
    for i, (name, parent, p) in enumerate(BONES):
        kids = children[i]
        if kids:
            q = BONES[kids[0]][2]
            direction = tuple(q[k] - p[k] for k in range(3))
        else:
            direction = tuple(p[k] - BONES[parent][2][k] for k in range(3))
        r = from_to((0, 1, 0), direction)
        m = [r[0] + [p[0]], r[1] + [p[1]], r[2] + [p[2]], [0, 0, 0, 1]]
        orient.append(m)
        local = m if parent < 0 else mmul(minv(orient[parent]), m)
        t = [local[k][3] for k in range(3)]
        qq = mat_q([row[:3] for row in local[:3]])
        n = d.node(name="mixamorig:" + name, translation=t, rotation=list(qq))
        rest.append(mmul(arm_world, m))
        d.child(armature if parent < 0 else nodes[parent], n)
        nodes.append(n)
    hair_nodes, hair_rest = [], []
    for i, (name, parent, p) in enumerate(HAIR):
        parent_m = orient[parent] if i == 0 else hair_orient
        m = [[1, 0, 0, p[0]], [0, 1, 0, p[1]], [0, 0, 1, p[2]], [0, 0, 0, 1]]
        local = mmul(minv(parent_m), m)
        n = d.node(name=name, translation=[local[k][3] for k in range(3)], rotation=list(mat_q([row[:3] for row in local[:3]])))
        d.child(nodes[parent] if i == 0 else hair_nodes[0], n)
        hair_nodes.append(n)
        hair_rest.append(mmul(arm_world, m))
        hair_orient = m

    # Texture: a 4x4 checker (RGBA), a PNG made here.
    image_png = png(4, 4, lambda x, y: (200, 60, 40, 255) if (x + y) % 2 else (240, 220, 180, 255))
    if binary:
        d.doc["images"].append({"name": "skin", "mimeType": "image/png", "bufferView": d.view(image_png)})
    else:
        d.doc["images"].append({"name": "skin", "uri": "data:image/png;base64," + base64.b64encode(image_png).decode()})
    d.doc["samplers"].append({"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071})
    d.doc["textures"].append({"sampler": 0, "source": 0})
    d.doc["materials"].append({"name": "Skin", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0,
                                                                         "roughnessFactor": 0.8},
                               "extras": {"look": "checker"}})
    d.doc["materials"].append({"name": "Hair", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.1, 0.05, 1.0], "metallicFactor": 0.0},
                               "emissiveFactor": [0.1, 0.05, 0.0], "doubleSided": True,
                               "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}})

    world = [[rest[i][k][3] for k in range(3)] for i in range(len(BONES))]
    hair_world = [[hair_rest[i][k][3] for k in range(3)] for i in range(len(HAIR))]

    def skinned_mesh(name, segments, material, u0):
        P, N, UV, J, W, I = [], [], [], [], [], []
        for a, b, half, joint in segments:
            box(a, b, half, joint, P, N, UV, J, W, I, u0)
        prim = {"attributes": {"POSITION": d.floats("VEC3", P, minmax=True, target=34962), "NORMAL": d.floats("VEC3", N, target=34962),
                               "TEXCOORD_0": d.floats("VEC2", UV, target=34962),
                               "JOINTS_0": d.accessor("B", 5121, "VEC4", J, target=34962),
                               "WEIGHTS_0": d.floats("VEC4", W, target=34962)},
                "indices": d.accessor("H", 5123, "SCALAR", [(i,) for i in I], target=34963), "material": material}
        d.doc["meshes"].append({"name": name, "primitives": [prim]})
        return len(d.doc["meshes"]) - 1

    segs = [(world[i], world[c], 0.04, i) for i in range(len(BONES)) for c in children[i][:1]]
    body_mesh = skinned_mesh("Body", segs, 0, 0.0)
    hair_mesh = skinned_mesh("Hair", [(hair_world[0], hair_world[1], 0.02, 0), (hair_world[1], hair_world[1], 0.015, 1)], 1, 0.5)
    body_ibm = d.floats("MAT4", [colmajor(minv(m)) for m in rest])
    hair_ibm = d.floats("MAT4", [colmajor(minv(m)) for m in hair_rest])
    d.doc["skins"] = [{"name": "Body", "joints": nodes, "inverseBindMatrices": body_ibm, "skeleton": nodes[0]},
                      {"name": "HairSkin", "joints": hair_nodes, "inverseBindMatrices": hair_ibm}]
    body = d.node(name="Body", mesh=body_mesh, skin=0)
    hair = d.node(name="Hair", mesh=hair_mesh, skin=1)
    d.doc["scenes"][0]["nodes"] += [body, hair]
    # A rigid hat under the head bone (its own small mesh, no skin), in the bone's frame (cm).
    hat_p = d.floats("VEC3", [(-9, 22, -9), (9, 22, -9), (0, 22, 10), (0, 32, 0)], minmax=True, target=34962)
    hat_i = d.accessor("H", 5123, "SCALAR", [(0,), (2,), (1,), (0,), (1,), (3,), (1,), (2,), (3,), (2,), (0,), (3,)], target=34963)
    d.doc["meshes"].append({"name": "Hat", "primitives": [{"attributes": {"POSITION": hat_p}, "indices": hat_i, "material": 1}]})
    hat = d.node(name="Hat", mesh=len(d.doc["meshes"]) - 1)
    d.child(nodes[5], hat)
    # A camera looking at the character from the front, and the light beside it.
    d.doc["cameras"].append({"name": "Front", "type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.1, "zfar": 100.0, "aspectRatio": 1.5}})
    cam = d.node(name="Camera", camera=0, translation=[0.0, 1.2, 4.0])
    light = d.node(name="Light", translation=[2.0, 3.0, 2.0], extensions={"KHR_lights_punctual": {"light": 0}})
    d.doc["scenes"][0]["nodes"] += [cam, light]

    # Its own animations: Idle (breathing, hips bob) and Wave (the right arm), 11 keys over 1 s.
    times = [k / 10.0 for k in range(11)]
    tin = d.floats("SCALAR", [(t,) for t in times], minmax=True)

    def animation(name, tracks):
        samplers, channels = [], []
        for node, path, rows in tracks:
            typ = "VEC4" if path == "rotation" else "VEC3"
            samplers.append({"input": tin, "output": d.floats(typ, rows), "interpolation": "LINEAR"})
            channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})
        d.doc["animations"].append({"name": name, "samplers": samplers, "channels": channels})

    def rot(i, axis, deg_of_t):
        q0 = d.doc["nodes"][nodes[i]]["rotation"]
        out = []
        for t in times:
            dq = qaxis(axis, deg_of_t(t))
            x1, y1, z1, w1 = q0
            x2, y2, z2, w2 = dq
            out.append((w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2))
        return out
    hips_t = d.doc["nodes"][nodes[0]]["translation"]
    animation("Idle", [(nodes[0], "translation", [(hips_t[0], hips_t[1], hips_t[2] - 1.5 * math.sin(2 * math.pi * t)) for t in times]),
                       (nodes[2], "rotation", rot(2, (1, 0, 0), lambda t: 4 * math.sin(2 * math.pi * t))),
                       (nodes[8], "rotation", rot(8, (0, 0, 1), lambda t: 10 * math.sin(2 * math.pi * t))),
                       (hair_nodes[0], "rotation", [tuple(d.doc["nodes"][hair_nodes[0]]["rotation"])] * len(times))])
    animation("Wave", [(nodes[13], "rotation", rot(13, (0, 0, 1), lambda t: 70 * t)),
                       (nodes[14], "rotation", rot(14, (0, 0, 1), lambda t: 30 * math.sin(4 * math.pi * t))),
                       (armature, "translation", [(0.0, 0.0, 0.15 + 0.2 * t) for t in times])])

    while len(d.bin) % 4:
        d.bin.append(0)
    truth = {"hand": "mixamorig:RightHand", "rest_world": {"mixamorig:" + b[0]: world[i] for i, b in enumerate(BONES)},
             "image_png_base64": base64.b64encode(image_png).decode()}
    if binary:
        d.doc["buffers"] = [{"byteLength": len(d.bin)}]
        js = json.dumps(d.doc, separators=(",", ":")).encode()
        while len(js) % 4:
            js += b" "
        out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(d.bin))
        out += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(d.bin), 0x004E4942) + bytes(d.bin)
        with open(os.path.join(HERE, "textured_character.glb"), "wb") as f:
            f.write(out)
    else:
        d.doc["buffers"] = [{"byteLength": len(d.bin), "uri": "textured_character.bin"}]
        with open(os.path.join(HERE, "textured_character.gltf"), "w") as f:
            json.dump(d.doc, f, indent=1)
            f.write("\n")
        with open(os.path.join(HERE, "textured_character.bin"), "wb") as f:
            f.write(bytes(d.bin))
        with open(os.path.join(HERE, "textured_character.truth.json"), "w") as f:
            json.dump(truth, f, indent=1)
            f.write("\n")


def main():
    build(True)
    build(False)


if __name__ == "__main__":
    main()
