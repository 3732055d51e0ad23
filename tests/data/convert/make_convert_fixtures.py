#!/usr/bin/env python3
"""Writes the fixtures of kine convert's tests, with nothing but the Python standard library
(independently of kine's writers), in the shapes other tools write. Run it from anywhere:

    python3 tests/data/convert/make_convert_fixtures.py

walk_120.bvh   a mocap-archive style biped (CMU names: Hips, LeftUpLeg, LeftArm, ...), in
               centimetres, 120 fps, 1 s: the hips walk along +Z and sway, every limb swings
               (sines), per-joint rotation orders as archives mix them (ZXY, and XYZ on the
               arms). The rest pose is left/right symmetric (for --mirror).
walk_30.gltf   a Blender-style glTF of another symmetric biped (mixamorig: names) under an
               armature node with a 0.01 scale (joints in centimetres), a skin with inverse
               bind matrices and no mesh, one LINEAR animation at 30 fps, data in a data URI.
not_a_rig.bvh  a BVH with a syntax error on line 4 (for the bad-input tests).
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


# ---------- a biped as (name, parent, offset) in centimetres ----------

def biped(names):
    """names: dict role -> name. Returns [(name, parent index, offset)], parents first."""
    j = []

    def add(role, parent, offset):
        j.append((names[role], parent, offset))
        return len(j) - 1

    hips = add("hips", -1, (0.0, 95.0, 0.0))
    for side, sx in (("L", 1.0), ("R", -1.0)):
        up = add(side + "thigh", hips, (9.0 * sx, -4.0, 0.0))
        knee = add(side + "calf", up, (0.0, -43.0, 0.0))
        foot = add(side + "foot", knee, (0.0, -42.0, 0.0))
        add(side + "toe", foot, (0.0, -5.0, 12.0))
    spine = add("spine", hips, (0.0, 10.0, 0.0))
    chest = add("chest", spine, (0.0, 15.0, 0.0))
    neck = add("neck", chest, (0.0, 20.0, 0.0))
    add("head", neck, (0.0, 10.0, 0.0))
    for side, sx in (("L", 1.0), ("R", -1.0)):
        clav = add(side + "clavicle", chest, (3.0 * sx, 17.0, 0.0))
        arm = add(side + "upperarm", clav, (15.0 * sx, 0.0, 0.0))
        fore = add(side + "forearm", arm, (29.0 * sx, 0.0, 0.0))
        add(side + "hand", fore, (24.0 * sx, 0.0, 0.0))
    return j


def angles(name_role, f, fps):
    """Degrees (x, y, z) of a joint's rotation at frame f: sines, mirrored left/right."""
    t = f / fps
    w = 2.0 * math.pi * 1.0  # one stride a second
    side = 1.0 if name_role.startswith("L") else -1.0 if name_role.startswith("R") else 0.0
    s = math.sin(w * t)
    if name_role.endswith("thigh"):
        return (25.0 * s * side, 3.0 * side, 4.0 * side)
    if name_role.endswith("calf"):
        return (20.0 + 20.0 * math.sin(w * t + side), 0.0, 0.0)
    if name_role.endswith("foot"):
        return (-10.0 * s * side, 0.0, 0.0)
    if name_role.endswith("upperarm"):
        return (-20.0 * s * side, 10.0 * side, -60.0 * side)
    if name_role.endswith("forearm"):
        return (0.0, -30.0 * side - 10.0 * s, 0.0)
    if name_role.endswith("clavicle"):
        return (0.0, 0.0, 5.0 * side)
    if name_role == "spine":
        return (5.0, 8.0 * s, 0.0)
    if name_role == "head":
        return (-5.0, 10.0 * math.sin(0.5 * w * t), 0.0)
    if name_role == "hips":
        return (3.0, 10.0 * s, 4.0 * math.sin(w * t + 0.3))
    return (0.0, 0.0, 0.0)


ROLES = ["hips", "Lthigh", "Lcalf", "Lfoot", "Ltoe", "Rthigh", "Rcalf", "Rfoot", "Rtoe", "spine", "chest", "neck", "head",
         "Lclavicle", "Lupperarm", "Lforearm", "Lhand", "Rclavicle", "Rupperarm", "Rforearm", "Rhand"]


def hips_position(f, fps):
    t = f / fps
    return (2.0 * math.sin(2.0 * math.pi * t), 95.0 + 1.5 * math.cos(4.0 * math.pi * t), 120.0 * t)


# ---------- BVH ----------

CMU = {"hips": "Hips", "Lthigh": "LeftUpLeg", "Lcalf": "LeftLeg", "Lfoot": "LeftFoot", "Ltoe": "LeftToeBase",
       "Rthigh": "RightUpLeg", "Rcalf": "RightLeg", "Rfoot": "RightFoot", "Rtoe": "RightToeBase", "spine": "Spine",
       "chest": "Spine1", "neck": "Neck", "head": "Head", "Lclavicle": "LeftShoulder", "Lupperarm": "LeftArm",
       "Lforearm": "LeftForeArm", "Lhand": "LeftHand", "Rclavicle": "RightShoulder", "Rupperarm": "RightArm",
       "Rforearm": "RightForeArm", "Rhand": "RightHand"}


def write_bvh(path, fps=120.0, frames=121):
    joints = biped(CMU)
    role_of = {CMU[r]: r for r in ROLES}
    children = {i: [k for k, j in enumerate(joints) if j[1] == i] for i in range(len(joints))}
    order_of = {}
    lines = ["HIERARCHY"]
    emitted = []

    def channels(i):
        name = joints[i][0]
        arm = "Arm" in name or "Hand" in name
        order = "XYZ" if arm else "ZXY"
        order_of[i] = order
        rot = " ".join(c + "rotation" for c in order)
        return ("CHANNELS 6 Xposition Yposition Zposition " + rot) if joints[i][1] < 0 else ("CHANNELS 3 " + rot)

    def emit(i, depth):
        pad = "\t" * depth
        name, parent, offset = joints[i]
        lines.append(pad + ("ROOT " if parent < 0 else "JOINT ") + name)
        lines.append(pad + "{")
        lines.append(pad + "\tOFFSET " + " ".join(fmt(x) for x in ((0.0, 0.0, 0.0) if parent < 0 else offset)))
        lines.append(pad + "\t" + channels(i))
        emitted.append(i)
        for c in children[i]:
            emit(c, depth + 1)
        if not children[i]:
            tip = (0.0, 0.0, 8.0) if "Toe" in name else (0.0, 12.0, 0.0) if name == "Head" else \
                (8.0 if "Left" in name else -8.0, 0.0, 0.0)
            lines.append(pad + "\tEnd Site")
            lines.append(pad + "\t{")
            lines.append(pad + "\t\tOFFSET " + " ".join(fmt(x) for x in tip))
            lines.append(pad + "\t}")
        lines.append(pad + "}")

    emit(0, 0)
    lines.append("MOTION")
    lines.append("Frames: %d" % frames)
    lines.append("Frame Time: %.7f" % (1.0 / fps))
    for f in range(frames):
        row = []
        for i in emitted:
            role = role_of[joints[i][0]]
            a = angles(role, f, fps)
            by_axis = {"X": a[0], "Y": a[1], "Z": a[2]}
            if joints[i][1] < 0:
                row += list(hips_position(f, fps))
            row += [by_axis[c] for c in order_of[i]]
        lines.append(" ".join(fmt(v) for v in row))
    with open(path, "w", newline="\n") as out:
        out.write("\n".join(lines) + "\n")


# ---------- glTF ----------

def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def axis_quat(axis, degrees):
    h = math.radians(degrees) / 2.0
    s = math.sin(h)
    return tuple(s * c for c in axis) + (math.cos(h),)


def euler_zxy(a):
    """R = Rz * Rx * Ry as a quaternion (x, y, z, w) from degrees (x, y, z)."""
    return qmul(qmul(axis_quat((0, 0, 1), a[2]), axis_quat((1, 0, 0), a[0])), axis_quat((0, 1, 0), a[1]))


def mat_trs(t, q, s):
    x, y, z, w = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m = [[r[i][k] * s[k] for k in range(3)] + [t[i]] for i in range(3)]
    return m + [[0.0, 0.0, 0.0, 1.0]]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def mat_inverse_affine(m):
    # The upper 3x3 is rotation * uniform scale here: inverse = transpose / scale^2.
    s2 = sum(m[i][0] ** 2 for i in range(3))
    r = [[m[j][i] / s2 for j in range(3)] for i in range(3)]
    t = [-sum(r[i][k] * m[k][3] for k in range(3)) for i in range(3)]
    return [r[i] + [t[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]


MIXAMO = {"hips": "mixamorig:Hips", "Lthigh": "mixamorig:LeftUpLeg", "Lcalf": "mixamorig:LeftLeg",
          "Lfoot": "mixamorig:LeftFoot", "Ltoe": "mixamorig:LeftToeBase", "Rthigh": "mixamorig:RightUpLeg",
          "Rcalf": "mixamorig:RightLeg", "Rfoot": "mixamorig:RightFoot", "Rtoe": "mixamorig:RightToeBase",
          "spine": "mixamorig:Spine", "chest": "mixamorig:Spine1", "neck": "mixamorig:Neck", "head": "mixamorig:Head",
          "Lclavicle": "mixamorig:LeftShoulder", "Lupperarm": "mixamorig:LeftArm", "Lforearm": "mixamorig:LeftForeArm",
          "Lhand": "mixamorig:LeftHand", "Rclavicle": "mixamorig:RightShoulder", "Rupperarm": "mixamorig:RightArm",
          "Rforearm": "mixamorig:RightForeArm", "Rhand": "mixamorig:RightHand"}


def write_gltf(path, fps=30.0, frames=31):
    joints = biped(MIXAMO)
    role_of = {MIXAMO[r]: r for r in ROLES}
    n = len(joints)
    armature = n  # node index of the armature, above the hips
    nodes = []
    for i, (name, parent, offset) in enumerate(joints):
        node = {"name": name, "translation": list(offset), "rotation": [0.0, 0.0, 0.0, 1.0]}
        kids = [k for k, j in enumerate(joints) if j[1] == i]
        if kids:
            node["children"] = kids
        nodes.append(node)
    nodes.append({"name": "Armature", "children": [0], "scale": [0.01, 0.01, 0.01]})
    # Rest world matrices (the armature's scale included) and their inverses.
    world = [None] * n
    arm_m = mat_trs((0, 0, 0), (0, 0, 0, 1), (0.01, 0.01, 0.01))
    for i, (name, parent, offset) in enumerate(joints):
        local = mat_trs(offset, (0, 0, 0, 1), (1, 1, 1))
        world[i] = mat_mul(arm_m if parent < 0 else world[parent], local)
    ibm = b"".join(struct.pack("<16f", *[mat_inverse_affine(world[i])[r][c] for c in range(4) for r in range(4)])
                   for i in range(n))
    times = [f / fps for f in range(frames)]
    blob = bytearray()
    views, accessors = [], []

    def add(data, count, type_, minmax=None):
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob.extend(data)
        acc = {"bufferView": len(views) - 1, "componentType": 5126, "count": count, "type": type_}
        if minmax:
            acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    ibm_acc = add(ibm, n, "MAT4")
    tbytes = struct.pack("<%df" % frames, *times)
    tf = struct.unpack("<%df" % frames, tbytes)
    time_acc = add(tbytes, frames, "SCALAR", ([min(tf)], [max(tf)]))
    samplers, channels = [], []
    for i, (name, parent, offset) in enumerate(joints):
        role = role_of[name]
        qs = []
        prev = None
        for f in range(frames):
            q = euler_zxy(angles(role, f, fps))
            if prev and sum(a * b for a, b in zip(q, prev)) < 0:
                q = tuple(-c for c in q)
            prev = q
            qs += q
        samplers.append({"input": time_acc, "output": add(struct.pack("<%df" % len(qs), *qs), frames, "VEC4"),
                         "interpolation": "LINEAR"})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": i, "path": "rotation"}})
    ts = []
    for f in range(frames):
        ts += hips_position(f, fps)
    samplers.append({"input": time_acc, "output": add(struct.pack("<%df" % len(ts), *ts), frames, "VEC3"),
                     "interpolation": "LINEAR"})
    channels.append({"sampler": len(samplers) - 1, "target": {"node": 0, "path": "translation"}})
    nodes[0]["translation"] = list(hips_position(0, fps))
    doc = {
        "asset": {"version": "2.0", "generator": "make_convert_fixtures.py"},
        "scene": 0,
        "scenes": [{"nodes": [armature]}],
        "nodes": nodes,
        "skins": [{"name": "Armature", "joints": list(range(n)), "inverseBindMatrices": ibm_acc, "skeleton": armature}],
        "animations": [{"name": "walk", "samplers": samplers, "channels": channels}],
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
        "bufferViews": views,
        "accessors": accessors,
    }
    with open(path, "w", newline="\n") as out:
        json.dump(doc, out, indent=1)
        out.write("\n")


def main():
    write_bvh(os.path.join(HERE, "walk_120.bvh"))
    write_gltf(os.path.join(HERE, "walk_30.gltf"))
    with open(os.path.join(HERE, "not_a_rig.bvh"), "w", newline="\n") as out:
        out.write("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 zero\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n}\n")


if __name__ == "__main__":
    main()
