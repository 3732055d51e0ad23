#!/usr/bin/env python3
"""Writes the "world convention" fixtures in this folder: small BVH and glTF files in the
shapes other tools write (mocap archives, Blender, FBX2glTF), made with nothing but the
Python standard library, independently of kine's own writers. Run it from anywhere:

    python3 tests/data/world/make_world_fixtures.py

Each glTF gets a sidecar NAME.truth.json with values computed here (rest world positions of
the joints from the inverse bind matrices), an independent truth for the tests.
"""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def fmt(v):
    s = "%.6f" % v
    return "0.000000" if s == "-0.000000" else s


# ---------- BVH ----------

class Joint:
    def __init__(self, name, offset, channels, children=(), end=None):
        self.name, self.offset, self.channels, self.children, self.end = name, offset, channels, list(children), end


def bvh_text(root, frames, frame_time, values_of, indent="\t", trailing=""):
    lines = ["HIERARCHY"]
    order = []

    def emit(j, depth, kind):
        pad = indent * depth
        lines.append(pad + kind + " " + j.name)
        lines.append(pad + "{")
        lines.append(pad + indent + "OFFSET " + " ".join(fmt(x) for x in j.offset))
        lines.append(pad + indent + "CHANNELS %d %s%s" % (len(j.channels), " ".join(j.channels), trailing))
        order.append(j)
        for c in j.children:
            emit(c, depth + 1, "JOINT")
        if j.end is not None:
            lines.append(pad + indent + "End Site")
            lines.append(pad + indent + "{")
            lines.append(pad + indent * 2 + "OFFSET " + " ".join(fmt(x) for x in j.end))
            lines.append(pad + indent + "}")
        lines.append(pad + "}")

    emit(root, 0, "ROOT")
    lines.append("MOTION")
    lines.append("Frames: %d" % frames)
    lines.append("Frame Time: %.7f" % frame_time)
    for f in range(frames):
        row = []
        for j in order:
            vals = values_of(j, f)
            assert len(vals) == len(j.channels), j.name
            row += [fmt(v) for v in vals]
        lines.append(" ".join(row))
    return "\n".join(lines) + "\n"


SIX = ["Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation"]
ZXY = ["Zrotation", "Xrotation", "Yrotation"]


def bandai_like():
    """Bandai Namco's research dataset: a still ROOT joint_Root, its child Hips carrying the
    walk, six channels (positions too) on every joint, centimetres, bones along Y and X."""
    def j(name, off, kids=(), end=None):
        return Joint(name, off, SIX, kids, end)
    leg = lambda s, x: j("UpperLeg_" + s, (x, -7.0, 0.0), [j("LowerLeg_" + s, (0.0, -42.0, 0.0), [j("Foot_" + s, (0.0, -40.0, 0.0), [j("Toes_" + s, (0.0, -6.0, 13.0), end=(0.0, 0.0, 5.0))])])])
    arm = lambda s, x: j("Shoulder_" + s, (x * 3.0, 14.0, 0.0), [j("UpperArm_" + s, (x * 14.0, 0.0, 0.0), [j("LowerArm_" + s, (x * 28.0, 0.0, 0.0), [j("Hand_" + s, (x * 25.0, 0.0, 0.0), end=(x * 18.0, 0.0, 0.0))])])])
    root = j("joint_Root", (0.0, 0.0, 0.0), [
        j("Hips", (0.0, 95.0, 0.0), [
            j("Spine", (0.0, 10.0, 0.0), [j("Chest", (0.0, 18.0, 0.0), [j("Neck", (0.0, 22.0, 0.0), [j("Head", (0.0, 10.0, 0.0), end=(0.0, 18.0, 0.0))]), arm("L", 1.0), arm("R", -1.0)])]),
            leg("L", 9.0), leg("R", -9.0)])])
    frames, ft = 31, 1.0 / 30.0

    def values(jt, f):
        t = f * ft
        pos = list(jt.offset)
        rz = ry = rx = 0.0
        if jt.name == "Hips":
            pos = [0.0, 95.0 + 2.0 * math.sin(4 * math.pi * t), 700.0 * t]  # 7 m in one second
        if jt.name.startswith("UpperLeg_"):
            rx = 30.0 * math.sin(2 * math.pi * t) * (1 if jt.name.endswith("L") else -1)
        if jt.name.startswith("LowerLeg_"):
            rx = 25.0 + 20.0 * math.sin(2 * math.pi * t)
        if jt.name.startswith("UpperArm_"):
            rz = -70.0 if jt.name.endswith("L") else 70.0
            rx = 20.0 * math.sin(2 * math.pi * t)
        if jt.name == "Spine":
            ry = 10.0 * math.sin(2 * math.pi * t)
        return pos + [rz, ry, rx]
    return bvh_text(root, frames, ft, values)


def bones_along_x():
    """A rig whose rest pose has every bone along its parent's X axis (a straight line, as
    some exporters write it): the first frame's rotations turn it into a standing body."""
    def j(name, length, kids=(), end=None):
        return Joint(name, (length, 0.0, 0.0), ZXY, kids, end)
    leg = lambda s: j(s + "Thigh", 9.0, [j(s + "Knee", 44.0, [j(s + "Ankle", 41.0, [j(s + "Toe", 14.0, end=(4.0, 0.0, 0.0))])])])
    arm = lambda s: j(s + "Collar", 16.0, [j(s + "Shoulder", 13.0, [j(s + "Elbow", 29.0, [j(s + "Wrist", 24.0, end=(17.0, 0.0, 0.0))])])])
    hips = Joint("Hips", (0.0, 0.0, 0.0), ["Xposition", "Yposition", "Zposition"] + ZXY, [
        j("Chest", 12.0, [j("Chest2", 20.0, [j("Neck", 16.0, [j("Head", 10.0, end=(18.0, 0.0, 0.0))]), arm("Left"), arm("Right")])]),
        leg("Left"), leg("Right")])
    frames, ft = 5, 1.0 / 24.0

    def values(jt, f):
        # Degrees (Zrotation, Xrotation, Yrotation): point each chain where a body has it.
        a = 5.0 * f
        turn = {"Hips": (90.0, 0.0, 0.0), "Chest": (0.0, 0.0, 0.0),
                "LeftThigh": (180.0, 0.0, 0.0), "RightThigh": (180.0, 0.0, 0.0),
                "LeftKnee": (-90.0, 0.0, 0.0), "RightKnee": (90.0, 0.0, 0.0),
                "LeftCollar": (-90.0, 0.0, 0.0), "RightCollar": (90.0, 0.0, 0.0),
                "LeftShoulder": (0.0, 0.0, 0.0), "RightShoulder": (0.0, 0.0, 0.0),
                "LeftToe": (0.0, 0.0, 90.0), "RightToe": (0.0, 0.0, -90.0)}.get(jt.name, (0.0, 0.0, 0.0))
        rot = [turn[0], turn[1] + (a if "Elbow" in jt.name else 0.0), turn[2]]
        if jt.name == "Hips":
            return [0.0, 95.0, 3.0 * f] + rot
        return rot
    return bvh_text(hips, frames, ft, values)


def standing(unit, names_cs=False):
    """A standing T-pose rig in the given unit (metres like pfnn's, or inches), Yrotation
    Xrotation Zrotation channels with a trailing space, End Sites of zero length."""
    s = {"m": 1.0, "in": 1.0 / 0.0254}[unit]
    YXZ = ["Yrotation", "Xrotation", "Zrotation"]

    def j(name, off, kids=(), end=(0.0, 0.0, 0.0)):
        return Joint(name, tuple(x * s for x in off), YXZ, kids, tuple(x * s for x in end) if end is not None else None)
    leg = lambda side, x: j(side + "Hip", (x, -0.02, 0.0), [j(side + "Knee", (0.0, -0.41, 0.0), [j(side + "Ankle", (0.0, -0.40, 0.0), [j(side + "Toe", (0.0, -0.07, 0.16))], end=None)], end=None)], end=None)
    arm = lambda side, x: j(side + "Collar", (x * 0.03, 0.22, 0.0), [j(side + "Shoulder", (x * 0.15, 0.0, 0.0), [j(side + "Elbow", (x * 0.27, 0.0, 0.0), [j(side + "Wrist", (x * 0.24, 0.0, 0.0))], end=None)], end=None)], end=None)
    root = Joint("Hips", (0.0, 0.0, 0.0), ["Xposition", "Yposition", "Zposition"] + YXZ, [
        j("Chest", (0.0, 0.12, 0.0), [j("Chest2", (0.0, 0.12, 0.0), [j("Neck", (0.0, 0.24, 0.0), [j("Head", (0.0, 0.1, 0.0), end=(0.0, 0.17, 0.0))], end=None), arm("Left", 1.0), arm("Right", -1.0)], end=None)], end=None),
        leg("Left", 0.09), leg("Right", -0.09)], None)
    frames, ft = 4, 1.0 / 60.0

    def values(jt, f):
        r = [3.0 * f, 0.0, 0.0] if "Elbow" in jt.name else [0.0, 0.0, 0.0]
        if jt.name == "Hips":
            return [0.0, 0.92 * s, 0.05 * f * s] + r
        return r
    return bvh_text(root, frames, ft, values, trailing=" ")


# ---------- glTF ----------

def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def qaxis(axis, deg):
    h = math.radians(deg) / 2
    n = math.sqrt(sum(c * c for c in axis))
    return tuple(c / n * math.sin(h) for c in axis) + (math.cos(h),)


def mat_trs(t=(0, 0, 0), q=(0, 0, 0, 1), s=(1, 1, 1)):
    x, y, z, w = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[i][0] * s[0], r[i][1] * s[1], r[i][2] * s[2], t[i]] for i in range(3)] + [[0, 0, 0, 1]]


def mmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def minv_rigid_scaled(m):
    # General 4x4 inverse (Gauss-Jordan).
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


class Gltf:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "kine tests/data/world/make_world_fixtures.py"},
                    "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "skins": [], "accessors": [],
                    "bufferViews": [], "buffers": [], "animations": []}
        self.bin = bytearray()

    def node(self, **kw):
        self.doc["nodes"].append(kw)
        return len(self.doc["nodes"]) - 1

    def child(self, parent, idx):
        self.doc["nodes"][parent].setdefault("children", []).append(idx)

    def accessor(self, fmt_char, comp_type, typ, rows, minmax=False):
        while len(self.bin) % 4:
            self.bin.append(0)
        off = len(self.bin)
        flat = [v for r in rows for v in r]
        self.bin += struct.pack("<%d%s" % (len(flat), fmt_char), *flat)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": off, "byteLength": len(self.bin) - off})
        acc = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": comp_type, "count": len(rows), "type": typ}
        if minmax:
            f32 = lambda v: struct.unpack("<f", struct.pack("<f", v))[0]
            acc["min"] = [min(f32(r[k]) for r in rows) for k in range(len(rows[0]))]
            acc["max"] = [max(f32(r[k]) for r in rows) for k in range(len(rows[0]))]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def floats(self, typ, rows, minmax=False):
        return self.accessor("f", 5126, typ, rows, minmax)

    def skinned_triangle(self, joint_count):
        pos = self.floats("VEC3", [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0)], minmax=True)
        jts = self.accessor("H", 5123, "VEC4", [(0, 0, 0, 0), (joint_count - 1, 0, 0, 0), (0, 0, 0, 0)])
        wts = self.floats("VEC4", [(1, 0, 0, 0)] * 3)
        self.doc["meshes"].append({"primitives": [{"attributes": {"POSITION": pos, "JOINTS_0": jts, "WEIGHTS_0": wts}}]})
        return len(self.doc["meshes"]) - 1

    def plain_triangle(self):
        pos = self.floats("VEC3", [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0)], minmax=True)
        self.doc["meshes"].append({"primitives": [{"attributes": {"POSITION": pos}}]})
        return len(self.doc["meshes"]) - 1

    def write(self, name, truth):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["buffers"] = [{"byteLength": len(self.bin),
                                "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        for k in ("animations", "skins", "meshes"):
            if not self.doc[k]:
                del self.doc[k]
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(self.doc, f, indent=1)
            f.write("\n")
        with open(os.path.join(HERE, name.replace(".gltf", ".truth.json")), "w") as f:
            json.dump(truth, f, indent=1)
            f.write("\n")


def build_skeleton(g, parent_node, bones, world_of_parent, names_seen=None):
    """bones: list of (name, parent index or -1, translation, rotation). Adds joint nodes under
    parent_node; returns node indices and armature-space rest matrices."""
    nodes, rest = [], []
    for name, parent, t, q in bones:
        n = g.node(name=name, translation=list(t), rotation=list(q))
        local = mat_trs(t, q)
        rest.append(local if parent < 0 else mmul(rest[parent], local))
        g.child(parent_node if parent < 0 else nodes[parent], n)
        nodes.append(n)
    return nodes, rest


def blender_like():
    """Blender's exporter on an FBX-born character: an Armature node rotated -90 degrees about X
    with a 0.01 scale (the rig inside in centimetres, Z up), the skinned mesh beside the bones
    under it, a second skin (a cape, listed first) without the body roles, a helmet mesh node
    named Head under the Head bone, the animation on bones and on the Armature node itself, one
    rotation track with CUBICSPLINE interpolation."""
    g = Gltf()
    arm_q = qaxis((1, 0, 0), -90.0)
    armature = g.node(name="Armature", rotation=list(arm_q), scale=[0.01, 0.01, 0.01])
    g.doc["scenes"][0]["nodes"].append(armature)
    I = (0, 0, 0, 1)
    # Z-up centimetres inside the armature.
    bones = [("Hips", -1, (0, 0, 98), I), ("Spine", 0, (0, 0, 12), I), ("Spine1", 1, (0, 0, 14), I), ("Spine2", 2, (0, 0, 14), I),
             ("Neck", 3, (0, 0, 16), I), ("Head", 4, (0, 0, 10), I), ("HeadTop_End", 5, (0, 0, 20), I),
             ("LeftShoulder", 3, (5, 0, 12), I), ("LeftArm", 7, (12, 0, 0), I), ("LeftForeArm", 8, (27, 0, 0), I), ("LeftHand", 9, (25, 0, 0), I),
             ("RightShoulder", 3, (-5, 0, 12), I), ("RightArm", 11, (-12, 0, 0), I), ("RightForeArm", 12, (-27, 0, 0), I), ("RightHand", 13, (-25, 0, 0), I),
             ("LeftUpLeg", 0, (9, 0, -6), I), ("LeftLeg", 15, (0, 0, -44), I), ("LeftFoot", 16, (0, 0, -42), I), ("LeftToeBase", 17, (0, -12, -6), I),
             ("RightUpLeg", 0, (-9, 0, -6), I), ("RightLeg", 19, (0, 0, -44), I), ("RightFoot", 20, (0, 0, -42), I), ("RightToeBase", 21, (0, -12, -6), I)]
    nodes, rest = build_skeleton(g, armature, bones, None)
    # Helmet: a mesh node named like the bone it hangs under.
    helmet = g.node(name="Head", mesh=g.plain_triangle(), translation=[0, 0, 8])
    g.child(nodes[5], helmet)
    # Cape: two bones of its own under Spine2, its skin listed first.
    cape_bones = [g.node(name="Cape1", translation=[0, 8, 0]), g.node(name="Cape2", translation=[0, 0, -30])]
    g.child(nodes[3], cape_bones[0])
    g.child(cape_bones[0], cape_bones[1])
    cape_rest = [mmul(rest[3], mat_trs((0, 8, 0))), None]
    cape_rest[1] = mmul(cape_rest[0], mat_trs((0, 0, -30)))
    cape_ibm = g.floats("MAT4", [colmajor(minv_rigid_scaled(m)) for m in cape_rest])
    body_ibm = g.floats("MAT4", [colmajor(minv_rigid_scaled(m)) for m in rest])
    g.doc["skins"] = [{"name": "Cape", "joints": cape_bones, "inverseBindMatrices": cape_ibm},
                      {"name": "Body", "joints": nodes, "inverseBindMatrices": body_ibm, "skeleton": nodes[0]}]
    body = g.node(name="Body", mesh=g.skinned_triangle(len(nodes)), skin=1)
    cape = g.node(name="CapeMesh", mesh=g.skinned_triangle(2), skin=0)
    g.child(armature, body)
    g.child(armature, cape)
    # Animation: 9 keys at 24 fps.
    times = [k / 24.0 for k in range(9)]
    tin = g.floats("SCALAR", [(t,) for t in times], minmax=True)
    samplers, channels = [], []

    def chan(node, path, rows, interpolation="LINEAR", input_=tin):
        typ = "VEC4" if path == "rotation" else "VEC3"
        samplers.append({"input": input_, "output": g.floats(typ, rows), "interpolation": interpolation})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})
    chan(armature, "translation", [(0.0, 0.0, -0.5 * t) for t in times])  # the whole rig walks (armature space -> world -Z... )
    chan(nodes[0], "translation", [(0, 10.0 * t, 98 + 3 * math.sin(8 * t)) for t in times])
    chan(nodes[8], "rotation", [qaxis((0, 1, 0), 60.0 * math.sin(6 * t)) for t in times])
    chan(nodes[15], "rotation", [qaxis((1, 0, 0), 35.0 * math.sin(6 * t)) for t in times])
    chan(nodes[16], "rotation", [qaxis((1, 0, 0), -40.0 * abs(math.sin(6 * t))) for t in times], "STEP")
    # CUBICSPLINE: in-tangent, value, out-tangent per key.
    cubic = []
    for t in times:
        v = qaxis((0, 0, 1), 20.0 * math.sin(6 * t))
        cubic += [(0.0, 0.0, 0.0, 0.0), v, (0.0, 0.0, 0.0, 0.0)]
    chan(nodes[2], "rotation", cubic, "CUBICSPLINE")
    g.doc["animations"] = [{"name": "Walk", "samplers": samplers, "channels": channels}]
    # Truth: rest world positions (armature world * armature-space rest), metres.
    arm_world = mat_trs((0, 0, 0), arm_q, (0.01, 0.01, 0.01))
    truth = {"skin": 1, "joints": [b[0] for b in bones],
             "rest_world": [[mmul(arm_world, m)[i][3] for i in range(3)] for m in rest],
             "head_above_feet_m": None}
    g.write("blender_like.gltf", truth)


def robot_no_hand():
    """FBX2glTF's conventions: a RootNode with a 100x scale above a rig authored in hundredths,
    a 3 m robot, no joint called hand (LowerArm.L parents Palm1.L and Palm2.L, each with a
    finger), mesh nodes that share their bone's name, nodes posed away from the bind pose
    (the inverse bind matrices are the rest), no animation."""
    g = Gltf()
    root = g.node(name="RootNode", scale=[100.0, 100.0, 100.0])
    g.doc["scenes"][0]["nodes"].append(root)
    I = (0, 0, 0, 1)
    c = 0.01  # hundredths: the 100x scale makes metres
    bones = [("Hips", -1, (0, 1.70 * c, 0), I), ("Spine", 0, (0, 0.35 * c, 0), I), ("Chest", 1, (0, 0.45 * c, 0), I),
             ("Neck", 2, (0, 0.40 * c, 0), I), ("Head", 3, (0, 0.20 * c, 0), I),
             ("UpperArm.L", 2, (0.45 * c, 0.30 * c, 0), I), ("LowerArm.L", 5, (0.55 * c, 0, 0), I),
             ("Palm1.L", 6, (0.45 * c, 0, 0.03 * c), I), ("Finger1.L", 7, (0.15 * c, 0, 0), I), ("Finger1Tip.L", 8, (0.10 * c, 0, 0), I),
             ("Palm2.L", 6, (0.45 * c, 0, -0.03 * c), I),
             ("UpperArm.R", 2, (-0.45 * c, 0.30 * c, 0), I), ("LowerArm.R", 11, (-0.55 * c, 0, 0), I),
             ("Palm1.R", 12, (-0.45 * c, 0, 0.03 * c), I), ("Finger1.R", 13, (-0.15 * c, 0, 0), I), ("Finger1Tip.R", 14, (-0.10 * c, 0, 0), I),
             ("Palm2.R", 12, (-0.45 * c, 0, -0.03 * c), I),
             ("UpperLeg.L", 0, (0.22 * c, -0.05 * c, 0), I), ("LowerLeg.L", 17, (0, -0.80 * c, 0), I), ("Foot.L", 18, (0, -0.75 * c, 0), I),
             ("UpperLeg.R", 0, (-0.22 * c, -0.05 * c, 0), I), ("LowerLeg.R", 20, (0, -0.80 * c, 0), I), ("Foot.R", 21, (0, -0.75 * c, 0), I)]
    nodes, rest = build_skeleton(g, root, bones, None)
    ibm = g.floats("MAT4", [colmajor(minv_rigid_scaled(m)) for m in rest])
    # Pose the nodes away from the bind: arms down (the bind pose is the T).
    for idx, deg in ((5, -75.0), (11, 75.0)):
        g.doc["nodes"][nodes[idx]]["rotation"] = list(qaxis((0, 0, 1), deg))
    # Mesh nodes named like their bones, under them.
    for idx in (5, 11, 17, 20):
        m = g.node(name=bones[idx][0], mesh=g.plain_triangle())
        g.child(nodes[idx], m)
    g.doc["skins"] = [{"name": "robot", "joints": nodes, "inverseBindMatrices": ibm}]
    skinned = g.node(name="robot_mesh", mesh=g.skinned_triangle(len(nodes)), skin=0)
    g.child(root, skinned)
    root_world = mat_trs((0, 0, 0), (0, 0, 0, 1), (100.0, 100.0, 100.0))
    truth = {"skin": 0, "joints": [b[0] for b in bones],
             "rest_world": [[mmul(root_world, m)[i][3] for i in range(3)] for m in rest], "head_above_feet_m": 3.0}
    g.write("robot_no_hand.gltf", truth)


def main():
    for name, text in (("bandai_like.bvh", bandai_like()), ("bones_along_x.bvh", bones_along_x()),
                       ("metres_rig.bvh", standing("m")), ("inches_rig.bvh", standing("in"))):
        with open(os.path.join(HERE, name), "w", newline="\n") as f:
            f.write(text)
    blender_like()
    robot_no_hand()


if __name__ == "__main__":
    main()
