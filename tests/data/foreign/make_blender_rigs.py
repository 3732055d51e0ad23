# Humanoid rigs written by Blender's own exporters (glTF 2.0: io_scene_gltf2; BVH: io_anim_bvh),
# for the tests of foreign conventions (issue 21). Run:
#
#   blender -b --factory-startup --python tests/data/foreign/make_blender_rigs.py -- OUTDIR
#
# Each rig is built from scratch with bpy: an armature (T-pose, facing -Y in Blender, the
# character's left on +X), a mesh of boxes rigidly weighted to the bones (vertex groups and
# an Armature modifier, the mesh object parented to the armature object) and a short keyed
# action. Beside each file a NAME.truth.json holds what Blender itself computes from the
# evaluated objects, in glTF's frame (Y up, metres; Blender's (x, y, z) is glTF's (x, z, -y)).
# Nothing here depends on kine. Deterministic: no random numbers, no timestamps (the glTF
# exporter writes its own version into asset.generator).
import bpy
import json
import math
import os
import struct
import sys

from mathutils import Matrix, Quaternion, Vector

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) != 1:
    sys.stderr.write("usage: blender -b --factory-startup --python make_blender_rigs.py -- OUTDIR\n")
    sys.exit(2)
OUT = os.path.abspath(argv[0])
os.makedirs(OUT, exist_ok=True)

BLENDER_VERSION = bpy.app.version_string
GLTF_EXPORTER = None
for mod in __import__("addon_utils").modules():
    if mod.__name__ == "io_scene_gltf2":
        GLTF_EXPORTER = "io_scene_gltf2 " + ".".join(str(v) for v in mod.bl_info["version"])
BVH_EXPORTER = None
for mod in __import__("addon_utils").modules():
    if mod.__name__ == "io_anim_bvh":
        BVH_EXPORTER = "io_anim_bvh " + ".".join(str(v) for v in mod.bl_info["version"])
FBX_EXPORTER = None
for mod in __import__("addon_utils").modules():
    if mod.__name__ == "io_scene_fbx":
        FBX_EXPORTER = "io_scene_fbx " + ".".join(str(v) for v in mod.bl_info["version"])


def r6(x):
    return round(float(x), 6)


def yup(v):
    """Blender world (Z up, -Y forward) to glTF (Y up, +Z forward), metres."""
    return [r6(v.x), r6(v.z), r6(-v.y)]


# ----------------------------------------------------------------------------------------------
# The body: joint positions of a 1.75 m character in Blender's world frame (metres, Z up,
# facing -Y, left is +X), scaled by height / 1.75 for each rig.
BASE_HEIGHT = 1.75


def body_points(height):
    k = height / BASE_HEIGHT
    p = {
        "hips": (0, 0, 1.00), "spine": (0, 0, 1.08), "spine1": (0, 0, 1.20), "spine2": (0, 0, 1.32),
        "neck": (0, 0, 1.50), "neck_mid": (0, 0, 1.55), "head": (0, 0, 1.60), "top": (0, 0, 1.75),
        "top_end": (0, 0, 1.85),
        "root": (0, 0, 0), "root_end": (0, -0.15, 0),
    }
    for s, sx in (("l", 1.0), ("r", -1.0)):
        p[s + "_clav"] = (0.03 * sx, 0, 1.45)
        p[s + "_arm"] = (0.17 * sx, 0, 1.45)
        p[s + "_arm_mid"] = (0.31 * sx, 0, 1.45)
        p[s + "_fore"] = (0.45 * sx, 0, 1.45)
        p[s + "_fore_mid"] = (0.58 * sx, 0, 1.45)
        p[s + "_hand"] = (0.71 * sx, 0, 1.45)
        p[s + "_hand_end"] = (0.89 * sx, 0, 1.45)
        p[s + "_index1"] = (0.80 * sx, -0.03, 1.45)
        p[s + "_index2"] = (0.84 * sx, -0.03, 1.45)
        p[s + "_index3"] = (0.87 * sx, -0.03, 1.45)
        p[s + "_index_end"] = (0.89 * sx, -0.03, 1.45)
        p[s + "_thumb1"] = (0.73 * sx, -0.03, 1.44)
        p[s + "_thumb2"] = (0.76 * sx, -0.06, 1.44)
        p[s + "_thumb3"] = (0.78 * sx, -0.08, 1.44)
        p[s + "_thumb_end"] = (0.80 * sx, -0.10, 1.44)
        p[s + "_thigh"] = (0.09 * sx, 0, 0.95)
        p[s + "_thigh_mid"] = (0.09 * sx, 0, 0.735)
        p[s + "_knee"] = (0.09 * sx, 0, 0.52)
        p[s + "_knee_mid"] = (0.09 * sx, 0, 0.305)
        p[s + "_ankle"] = (0.09 * sx, 0, 0.09)
        p[s + "_toe"] = (0.09 * sx, -0.13, 0.02)
        p[s + "_toe_end"] = (0.09 * sx, -0.20, 0.02)
        p[s + "_pelvis_end"] = (0.11 * sx, -0.06, 1.13)
        p[s + "_breast"] = (0.09 * sx, -0.03, 1.38)
        p[s + "_breast_end"] = (0.09 * sx, -0.13, 1.33)
    return {n: Vector(v) * k for n, v in p.items()}


# Boxes of the skinned mesh, in the 1.75 m body's metres: (body part, x range, y range, z range).
# x ranges are for the left side and mirrored for the right. The part names are the roles of
# the bones that carry them; a rig maps each part to one of its bones.
BOXES = [
    ("hips", (-0.15, 0.15), (-0.10, 0.10), (0.90, 1.08)),
    ("spine", (-0.14, 0.14), (-0.09, 0.09), (1.08, 1.20)),
    ("spine1", (-0.15, 0.15), (-0.10, 0.10), (1.20, 1.32)),
    ("spine2", (-0.17, 0.17), (-0.11, 0.11), (1.32, 1.50)),
    ("neck", (-0.05, 0.05), (-0.05, 0.05), (1.50, 1.60)),
    ("head", (-0.09, 0.09), (-0.11, 0.10), (1.60, 1.75)),
]
for _s in ("l", "r"):
    BOXES += [
        (_s + "_clav", (0.03, 0.17), (-0.05, 0.05), (1.41, 1.49)),
        (_s + "_upperarm", (0.17, 0.31), (-0.05, 0.05), (1.40, 1.50)),
        (_s + "_upperarm2", (0.31, 0.45), (-0.05, 0.05), (1.40, 1.50)),
        (_s + "_forearm", (0.45, 0.58), (-0.04, 0.04), (1.41, 1.49)),
        (_s + "_forearm2", (0.58, 0.71), (-0.04, 0.04), (1.41, 1.49)),
        (_s + "_hand", (0.71, 0.89), (-0.05, 0.05), (1.43, 1.47)),
        (_s + "_thigh", (0.01, 0.17), (-0.08, 0.08), (0.735, 0.95)),
        (_s + "_thigh2", (0.01, 0.17), (-0.08, 0.08), (0.52, 0.735)),
        (_s + "_shin", (0.03, 0.15), (-0.06, 0.06), (0.305, 0.52)),
        (_s + "_shin2", (0.03, 0.15), (-0.06, 0.06), (0.09, 0.305)),
        (_s + "_foot", (0.04, 0.14), (-0.13, 0.05), (0.0, 0.10)),
        (_s + "_toe", (0.04, 0.14), (-0.20, -0.13), (0.0, 0.04)),
    ]
# Small boxes at the joints, for a second skinned mesh (Mixamo's Alpha_Joints / Beta_Joints).
JOINT_BOXES = []
for _s in ("l", "r"):
    JOINT_BOXES += [
        (_s + "_forearm", (0.43, 0.47), (-0.06, 0.06), (1.39, 1.51)),
        (_s + "_shin", (0.02, 0.16), (-0.07, 0.07), (0.50, 0.54)),
        (_s + "_upperarm", (0.15, 0.19), (-0.06, 0.06), (1.39, 1.51)),
    ]


def turned(v, turn_z_deg):
    """v turned about Blender's Z (up) by turn_z_deg: 180 makes the character face +Y (glTF -Z)."""
    return Matrix.Rotation(math.radians(turn_z_deg), 3, "Z") @ v if turn_z_deg else v


def box_geometry(boxes, height, part_to_bone, turn_z_deg=0.0):
    k = height / BASE_HEIGHT
    verts, faces, groups = [], [], {}
    for part, xr, yr, zr in boxes:
        bone = part_to_bone.get(part)
        if bone is None:
            raise RuntimeError("no bone for body part " + part)
        sx = -1.0 if part.startswith("r_") else 1.0
        x0, x1 = sorted((xr[0] * sx, xr[1] * sx))
        base = len(verts)
        for z in zr:
            for y in yr:
                for x in (x0, x1):
                    verts.append(turned(Vector((x, y, z)) * k, turn_z_deg))
        # 0..3 bottom (z0), 4..7 top; index = zi*4 + yi*2 + xi
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
        for q in quads:
            faces.append(tuple(base + i for i in q))
        groups.setdefault(bone, []).extend(range(base, base + 8))
    return verts, faces, groups


# ----------------------------------------------------------------------------------------------
# Rigs: (bone name, head point, tail point, parent, connected, role). Roles drive the keyed
# motions and name the joints of the truth files.
def mixamo_bones(prefix="mixamorig:"):
    b = []

    def add(name, h, t, parent, conn, role=None):
        b.append((prefix + name, h, t, (prefix + parent) if parent else None, conn, role))

    add("Hips", "hips", "spine", None, False, "hips")
    add("Spine", "spine", "spine1", "Hips", True, "spine")
    add("Spine1", "spine1", "spine2", "Spine", True, "spine1")
    add("Spine2", "spine2", "neck", "Spine1", True, "spine2")
    add("Neck", "neck", "head", "Spine2", True, "neck")
    add("Head", "head", "top", "Neck", True, "head")
    add("HeadTop_End", "top", "top_end", "Head", True, "head_top")
    for side, s in (("Left", "l"), ("Right", "r")):
        add(side + "Shoulder", s + "_clav", s + "_arm", "Spine2", False, s + "_clav")
        add(side + "Arm", s + "_arm", s + "_fore", side + "Shoulder", True, s + "_upperarm")
        add(side + "ForeArm", s + "_fore", s + "_hand", side + "Arm", True, s + "_forearm")
        add(side + "Hand", s + "_hand", s + "_index1", side + "ForeArm", True, s + "_hand")
        add(side + "HandThumb1", s + "_thumb1", s + "_thumb2", side + "Hand", False)
        add(side + "HandThumb2", s + "_thumb2", s + "_thumb3", side + "HandThumb1", True)
        add(side + "HandThumb3", s + "_thumb3", s + "_thumb_end", side + "HandThumb2", True)
        add(side + "HandIndex1", s + "_index1", s + "_index2", side + "Hand", False)
        add(side + "HandIndex2", s + "_index2", s + "_index3", side + "HandIndex1", True)
        add(side + "HandIndex3", s + "_index3", s + "_index_end", side + "HandIndex2", True)
    for side, s in (("Left", "l"), ("Right", "r")):
        add(side + "UpLeg", s + "_thigh", s + "_knee", "Hips", False, s + "_thigh")
        add(side + "Leg", s + "_knee", s + "_ankle", side + "UpLeg", True, s + "_shin")
        add(side + "Foot", s + "_ankle", s + "_toe", side + "Leg", True, s + "_foot")
        add(side + "ToeBase", s + "_toe", s + "_toe_end", side + "Foot", True, s + "_toe")
    return b


MIXAMO_PARTS = {
    "hips": "Hips", "spine": "Spine", "spine1": "Spine1", "spine2": "Spine2", "neck": "Neck", "head": "Head",
}
for _side, _s in (("Left", "l"), ("Right", "r")):
    MIXAMO_PARTS.update({
        _s + "_clav": _side + "Shoulder", _s + "_upperarm": _side + "Arm", _s + "_upperarm2": _side + "Arm",
        _s + "_forearm": _side + "ForeArm", _s + "_forearm2": _side + "ForeArm", _s + "_hand": _side + "Hand",
        _s + "_thigh": _side + "UpLeg", _s + "_thigh2": _side + "UpLeg", _s + "_shin": _side + "Leg",
        _s + "_shin2": _side + "Leg", _s + "_foot": _side + "Foot", _s + "_toe": _side + "ToeBase",
    })


def rigify_bones():
    """The deform bones of a rig generated by Rigify from the Human meta-rig, as a game export
    with 'Deform Bones Only' leaves them: two segments per limb bone, pelvis and breast leaves."""
    b = [
        ("DEF-spine", "hips", "spine", None, False, "hips"),
        ("DEF-spine.001", "spine", "spine1", "DEF-spine", True, "spine"),
        ("DEF-spine.002", "spine1", "spine2", "DEF-spine.001", True, "spine1"),
        ("DEF-spine.003", "spine2", "neck", "DEF-spine.002", True, "spine2"),
        ("DEF-spine.004", "neck", "neck_mid", "DEF-spine.003", True, "neck"),
        ("DEF-spine.005", "neck_mid", "head", "DEF-spine.004", True, None),
        ("DEF-spine.006", "head", "top", "DEF-spine.005", True, "head"),
    ]
    for S, s in (("L", "l"), ("R", "r")):
        b += [
            ("DEF-pelvis." + S, "hips", s + "_pelvis_end", "DEF-spine", False, None),
            ("DEF-breast." + S, s + "_breast", s + "_breast_end", "DEF-spine.003", False, None),
            ("DEF-shoulder." + S, s + "_clav", s + "_arm", "DEF-spine.003", False, s + "_clav"),
            ("DEF-upper_arm." + S, s + "_arm", s + "_arm_mid", "DEF-shoulder." + S, False, s + "_upperarm"),
            ("DEF-upper_arm." + S + ".001", s + "_arm_mid", s + "_fore", "DEF-upper_arm." + S, True, None),
            ("DEF-forearm." + S, s + "_fore", s + "_fore_mid", "DEF-upper_arm." + S + ".001", True, s + "_forearm"),
            ("DEF-forearm." + S + ".001", s + "_fore_mid", s + "_hand", "DEF-forearm." + S, True, None),
            ("DEF-hand." + S, s + "_hand", s + "_hand_end", "DEF-forearm." + S + ".001", True, s + "_hand"),
        ]
    for S, s in (("L", "l"), ("R", "r")):
        b += [
            ("DEF-thigh." + S, s + "_thigh", s + "_thigh_mid", "DEF-spine", False, s + "_thigh"),
            ("DEF-thigh." + S + ".001", s + "_thigh_mid", s + "_knee", "DEF-thigh." + S, True, None),
            ("DEF-shin." + S, s + "_knee", s + "_knee_mid", "DEF-thigh." + S + ".001", True, s + "_shin"),
            ("DEF-shin." + S + ".001", s + "_knee_mid", s + "_ankle", "DEF-shin." + S, True, None),
            ("DEF-foot." + S, s + "_ankle", s + "_toe", "DEF-shin." + S + ".001", True, s + "_foot"),
            ("DEF-toe." + S, s + "_toe", s + "_toe_end", "DEF-foot." + S, True, s + "_toe"),
        ]
    return b


RIGIFY_PARTS = {
    "hips": "DEF-spine", "spine": "DEF-spine.001", "spine1": "DEF-spine.002", "spine2": "DEF-spine.003",
    "neck": "DEF-spine.004", "head": "DEF-spine.006",
}
for _S, _s in (("L", "l"), ("R", "r")):
    RIGIFY_PARTS.update({
        _s + "_clav": "DEF-shoulder." + _S, _s + "_upperarm": "DEF-upper_arm." + _S,
        _s + "_upperarm2": "DEF-upper_arm." + _S + ".001", _s + "_forearm": "DEF-forearm." + _S,
        _s + "_forearm2": "DEF-forearm." + _S + ".001", _s + "_hand": "DEF-hand." + _S,
        _s + "_thigh": "DEF-thigh." + _S, _s + "_thigh2": "DEF-thigh." + _S + ".001",
        _s + "_shin": "DEF-shin." + _S, _s + "_shin2": "DEF-shin." + _S + ".001",
        _s + "_foot": "DEF-foot." + _S, _s + "_toe": "DEF-toe." + _S,
    })


def b_family_bones():
    b = [
        ("b_root", "root", "root_end", None, False, "root"),
        ("b_hips", "hips", "spine", "b_root", False, "hips"),
        ("b_spine0", "spine", "spine1", "b_hips", True, "spine"),
        ("b_spine1", "spine1", "spine2", "b_spine0", True, "spine1"),
        ("b_spine2", "spine2", "neck", "b_spine1", True, "spine2"),
        ("b_neck", "neck", "head", "b_spine2", True, "neck"),
        ("b_head", "head", "top", "b_neck", True, "head"),
    ]
    for s in ("l", "r"):
        p = "b_" + s + "_"
        b += [
            (p + "shoulder", s + "_clav", s + "_arm", "b_spine2", False, s + "_clav"),
            (p + "arm", s + "_arm", s + "_fore", p + "shoulder", True, s + "_upperarm"),
            (p + "forearm", s + "_fore", s + "_hand", p + "arm", True, s + "_forearm"),
            (p + "wrist", s + "_hand", s + "_hand_end", p + "forearm", True, s + "_hand"),
        ]
    for s in ("l", "r"):
        p = "b_" + s + "_"
        b += [
            (p + "upleg", s + "_thigh", s + "_knee", "b_hips", False, s + "_thigh"),
            (p + "leg", s + "_knee", s + "_ankle", p + "upleg", True, s + "_shin"),
            (p + "foot", s + "_ankle", s + "_toe", p + "leg", True, s + "_foot"),
            (p + "toe", s + "_toe", s + "_toe_end", p + "foot", True, s + "_toe"),
        ]
    return b


B_PARTS = {"hips": "b_hips", "spine": "b_spine0", "spine1": "b_spine1", "spine2": "b_spine2", "neck": "b_neck",
           "head": "b_head"}
for _s in ("l", "r"):
    _p = "b_" + _s + "_"
    B_PARTS.update({
        _s + "_clav": _p + "shoulder", _s + "_upperarm": _p + "arm", _s + "_upperarm2": _p + "arm",
        _s + "_forearm": _p + "forearm", _s + "_forearm2": _p + "forearm", _s + "_hand": _p + "wrist",
        _s + "_thigh": _p + "upleg", _s + "_thigh2": _p + "upleg", _s + "_shin": _p + "leg",
        _s + "_shin2": _p + "leg", _s + "_foot": _p + "foot", _s + "_toe": _p + "toe",
    })


# ----------------------------------------------------------------------------------------------
def clear_scene():
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob, do_unlink=True)
    for coll in (bpy.data.meshes, bpy.data.armatures, bpy.data.actions, bpy.data.materials,
                 bpy.data.cameras, bpy.data.lights):
        for block in list(coll):
            coll.remove(block)
    scene = bpy.context.scene
    scene.frame_start = 1
    scene.frame_end = 1
    scene.frame_set(1)


def build_armature(name, bones, height, obj_rotation_x_deg=0.0, obj_scale=1.0, turn_z_deg=0.0):
    """An armature object whose world placement is Rx(obj_rotation_x) * S(obj_scale); its bones
    are authored in the object's local space, so that the character stands in Blender's world
    as body_points() places it (turned about Z by turn_z_deg). Returns (object, {bone: role},
    {role: bone})."""
    pts = {n: turned(v, turn_z_deg) for n, v in body_points(height).items()}
    data = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = "XYZ"
    obj.rotation_euler = (math.radians(obj_rotation_x_deg), 0.0, 0.0)
    obj.scale = (obj_scale, obj_scale, obj_scale)
    bpy.context.view_layer.update()
    to_local = obj.matrix_world.inverted()
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    for bname, h, t, parent, conn, role in bones:
        eb = data.edit_bones.new(bname)
        eb.head = to_local @ pts[h]
        eb.tail = to_local @ pts[t]
        eb.roll = 0.0
        if parent:
            eb.parent = data.edit_bones[parent]
            eb.use_connect = conn
    bpy.ops.object.mode_set(mode="OBJECT")
    for pb in obj.pose.bones:
        pb.rotation_mode = "QUATERNION"
    roles = {bname: role for bname, _h, _t, _p, _c, role in bones if role}
    return obj, roles, {role: bname for bname, role in roles.items()}


def add_skinned_mesh(name, arm_obj, boxes, height, part_to_bone, turn_z_deg=0.0):
    verts, faces, groups = box_geometry(boxes, height, part_to_bone, turn_z_deg)
    to_local = arm_obj.matrix_world.inverted()  # the mesh object sits at the armature's origin
    me = bpy.data.meshes.new(name)
    me.from_pydata([to_local @ v for v in verts], [], faces)
    me.update()
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    ob.parent = arm_obj
    ob.matrix_parent_inverse = Matrix.Identity(4)
    for bone, idx in groups.items():
        vg = ob.vertex_groups.new(name=bone)
        vg.add(idx, 1.0, "REPLACE")
    mod = ob.modifiers.new("Armature", "ARMATURE")
    mod.object = arm_obj
    bpy.context.view_layer.update()
    return ob


# ----------------------------------------------------------------------------------------------
# Posing. A pose is {role: ("abs" | "rel", Quaternion)} in Blender's world frame plus a root
# offset; a bone without an entry turns with its parent. "abs" is the bone's world rotation
# from rest, "rel" is a rotation (in world axes at rest) after its parent's.
def apply_pose(arm_obj, bones, pose, root_offset, frame, prev_quats):
    M = arm_obj.matrix_world.copy()
    Mi = M.inverted()
    world = {}   # bone -> 4x4 world transform from rest (Blender world frame)
    for bname, _h, _t, parent, _c, role in bones:
        rest = arm_obj.data.bones[bname]
        head = M @ rest.head_local
        spec = pose.get(role) if role else None
        if parent is None:
            R = spec[1] if spec else Quaternion()
            W = Matrix.Translation(head + root_offset) @ R.to_matrix().to_4x4() @ Matrix.Translation(-head)
        else:
            Wp = world[parent]
            if spec is None:
                R = Wp.to_quaternion()
            elif spec[0] == "abs":
                R = spec[1]
            else:
                R = Wp.to_quaternion() @ spec[1]
            W = Matrix.Translation(Wp @ head) @ R.to_matrix().to_4x4() @ Matrix.Translation(-head)
        world[bname] = W
    for bname, _h, _t, parent, _c, _role in bones:
        rest = arm_obj.data.bones[bname]
        Rb = rest.matrix_local
        WL = Mi @ world[bname] @ M
        if parent is None:
            basis = Rb.inverted() @ WL @ Rb
        else:
            basis = Rb.inverted() @ (Mi @ world[parent] @ M).inverted() @ WL @ Rb
        pb = arm_obj.pose.bones[bname]
        q = basis.to_quaternion().normalized()
        if bname in prev_quats and prev_quats[bname].dot(q) < 0:
            q = -q
        prev_quats[bname] = q
        pb.rotation_quaternion = q
        pb.keyframe_insert("rotation_quaternion", frame=frame, group=bname)
        if parent is None:
            pb.location = basis.to_translation()
            pb.keyframe_insert("location", frame=frame, group=bname)


def qx(deg):
    return Quaternion((1, 0, 0), math.radians(deg))


def qy(deg):
    return Quaternion((0, 1, 0), math.radians(deg))


def qz(deg):
    return Quaternion((0, 0, 1), math.radians(deg))


def wave_pose(t, height):
    """A 1.5 s wave: the right arm up, its forearm waving, the left arm lowered, a sway."""
    k = height / BASE_HEIGHT
    w = 2 * math.pi * t / 1.5
    ramp = min(1.0, t / 0.4)
    pose = {
        "spine": ("rel", qy(2.0 * math.sin(w))),
        "spine2": ("rel", qz(4.0 * math.sin(w))),
        "head": ("rel", qx(-5.0 * ramp)),
        "l_upperarm": ("rel", qy(70.0 * ramp)),
        "r_upperarm": ("rel", qy(60.0 * ramp)),
        "r_forearm": ("rel", qy(ramp * (40.0 + 25.0 * math.sin(2 * w)))),
    }
    return pose, Vector((0.0, 0.0, -0.01 * k * (1 - math.cos(w)) / 2))


def key_wave(arm_obj, bones, height, fps=24, seconds=1.5):
    scene = bpy.context.scene
    scene.render.fps = fps
    scene.render.fps_base = 1.0
    n = int(round(seconds * fps))
    scene.frame_start = 1
    scene.frame_end = 1 + n
    arm_obj.animation_data_create()
    action = bpy.data.actions.new("Wave")
    arm_obj.animation_data.action = action
    prev = {}
    for i in range(n + 1):
        pose, off = wave_pose(i / fps, height)
        apply_pose(arm_obj, bones, pose, off, 1 + i, prev)
    return action


# ----------------------------------------------------------------------------------------------
# Measurements by Blender of the evaluated objects.
def mesh_world_bounds(mesh_objs):
    dg = bpy.context.evaluated_depsgraph_get()
    lo = Vector((1e9, 1e9, 1e9))
    hi = Vector((-1e9, -1e9, -1e9))
    count = 0
    for ob in mesh_objs:
        ev = ob.evaluated_get(dg)
        me = ev.to_mesh()
        mw = ev.matrix_world
        for v in me.vertices:
            p = mw @ v.co
            q = Vector(yup(p))
            lo = Vector(map(min, lo, q))
            hi = Vector(map(max, hi, q))
            count += 1
        ev.to_mesh_clear()
    return {"min": [r6(x) for x in lo], "max": [r6(x) for x in hi], "height": r6(hi.y - lo.y),
            "vertices": count}


def joints_world(arm_obj, posed):
    out = {}
    for bone in arm_obj.data.bones:
        if posed:
            p = arm_obj.matrix_world @ arm_obj.pose.bones[bone.name].head
        else:
            p = arm_obj.matrix_world @ bone.head_local
        out[bone.name] = yup(p)
    return out


NAMED = [("hips", "hips"), ("head", "head"), ("left_hand", "l_hand"), ("right_hand", "r_hand"),
         ("left_foot", "l_foot"), ("right_foot", "r_foot")]


def named_joints(all_joints, role_to_bone):
    return {key: {"name": role_to_bone[role], "position": all_joints[role_to_bone[role]]}
            for key, role in NAMED}


def glb_json(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, _version, _length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF"
    clen, ctype = struct.unpack_from("<II", data, 12)
    assert ctype == 0x4E4F534A
    return json.loads(data[20:20 + clen].decode("utf8"))


def write_json(path, obj):
    with open(path, "w", encoding="utf8", newline="\n") as f:
        json.dump(obj, f, indent=1, sort_keys=False)
        f.write("\n")


# ----------------------------------------------------------------------------------------------
def make_glb(fixture, convention, arm_name, bones, parts, height, rot_x, scale, meshes, sample_frames, turn_z=0.0):
    """Builds the rig and writes it with Blender's glTF exporter, or with its FBX exporter when
    `fixture` ends in .fbx (defaults: FBX binary 7.4, 'FBX Units Scale', -Z forward, Y up)."""
    clear_scene()
    arm_obj, _roles, role_to_bone = build_armature(arm_name, bones, height, rot_x, scale, turn_z)
    mesh_objs = [add_skinned_mesh(mname, arm_obj, boxes, height, parts, turn_z) for mname, boxes in meshes]
    action = key_wave(arm_obj, bones, height)
    scene = bpy.context.scene
    fps = scene.render.fps

    # Rest pose truth (the armature's rest position, as the exporter's bind pose).
    arm_obj.data.pose_position = "REST"
    bpy.context.view_layer.update()
    rest_mesh = mesh_world_bounds(mesh_objs)
    rest_joints = joints_world(arm_obj, posed=False)
    arm_obj.data.pose_position = "POSE"
    bpy.context.view_layer.update()

    samples = []
    for f in sample_frames:
        scene.frame_set(f)
        pj = joints_world(arm_obj, posed=True)
        samples.append({"frame": f, "time": r6(f / fps), "mesh": mesh_world_bounds(mesh_objs),
                        "joints": named_joints(pj, role_to_bone)})
    scene.frame_set(scene.frame_start)

    path = os.path.join(OUT, fixture)
    bpy.ops.object.select_all(action="DESELECT")
    fbx = fixture.endswith(".fbx")
    if fbx:
        bpy.ops.export_scene.fbx(filepath=path, use_selection=False)
        made_by = "Blender %s (%s), bpy.ops.export_scene.fbx defaults" % (BLENDER_VERSION, FBX_EXPORTER)
        generator = FBX_EXPORTER
    else:
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=False)
        made_by = "Blender %s (%s), bpy.ops.export_scene.gltf defaults, GLB" % (BLENDER_VERSION, GLTF_EXPORTER)
        generator = glb_json(path)["asset"].get("generator")
    top = max(rest_joints.items(), key=lambda kv: kv[1][1])
    facing = "the character faces +Z" if not turn_z else "this character faces -Z, turned 180 deg: its left on -X"
    truth = {
        "fixture": fixture,
        "made_by": made_by,
        "generator": generator,
        "convention": convention,
        "frame": "glTF: Y up, +Z forward (%s), metres; every position below is world space%s"
                 % (facing, " (Blender's scene, before the FBX exporter)" if fbx else ""),
        "armature_object": {"name": arm_obj.name, "rotation_x_deg": rot_x, "scale": scale},
        "mesh_objects": [ob.name for ob in mesh_objs],
        "rest": {
            "mesh": rest_mesh,
            "mesh_height": rest_mesh["height"],
            "top_joint": {"name": top[0], "height": top[1][1]},
            "hip_height": rest_joints[role_to_bone["hips"]][1],
            "joints": named_joints(rest_joints, role_to_bone),
            "all_joints": rest_joints,
        },
        "animation": {
            "index": 0, "name": action.name, "fps": fps,
            "frame_start": scene.frame_start, "frame_end": scene.frame_end,
            "time_of_frame": "frame / fps (the exporter keeps Blender's frame numbers: frame 1 is %.6f s)" % (1.0 / fps),
            "samples": samples,
        },
    }
    if turn_z:
        truth["roles_by_key"] = {role: bone for role, bone in sorted(role_to_bone.items())}
    write_json(os.path.join(OUT, fixture.rsplit(".", 1)[0] + ".truth.json"), truth)
    print("wrote %s: mesh height %.4f m, hips %.4f m" % (path, rest_mesh["height"], truth["rest"]["hip_height"]))


# ----------------------------------------------------------------------------------------------
# The walk (BVH). Walks toward -Y in Blender (+Z in Y-up files), 1.2 m/s, cycle 1 s, each foot
# flat and still on the floor for STANCE of every cycle, arms swinging against the legs.
WALK_FPS = 30
WALK_FRAMES = 73           # 2.4 s
WALK_SPEED = 1.2
WALK_CYCLE = 1.0
STANCE = 0.6               # fraction of a cycle each foot is planted (0.1 double support)
WALK_HEIGHT = 1.75


def walk_bones():
    """Mixamo's names without the namespace, no fingers and no HeadTop_End: each leaf bone's
    tail (the End Site) is where the body ends (top of the head, tip of the hand, of the toe)."""
    out = []
    for name, h, t, parent, conn, role in mixamo_bones(prefix=""):
        if name == "HeadTop_End" or "HandThumb" in name or "HandIndex" in name:
            continue
        if name.endswith("Hand"):
            t = h[0] + "_hand_end"
        out.append((name, h, t, parent, conn, role))
    return out


def stance_intervals(phase, t_end):
    """Stance [t0, t1) intervals of a foot whose stance starts at phase * cycle."""
    out = []
    c = -2
    while True:
        t0 = (c + phase) * WALK_CYCLE
        if t0 > t_end + WALK_CYCLE:
            break
        out.append((t0, t0 + STANCE * WALK_CYCLE))
        c += 1
    return out


def foot_target(side, t, pts, slide=0.0):
    """The ankle's position (Blender world) at time t, and whether the foot is planted. With
    `slide` (metres), a planted foot skates forward by that much over its stance, as the feet of
    captured motion do: from slide/2 behind its mark to slide/2 ahead of it."""
    phase = 0.0 if side == "l" else 0.5
    iv = stance_intervals(phase, 3.0)
    x = pts[side + "_ankle"].x
    z0 = pts[side + "_ankle"].z

    def plant_y(t0, t1):
        return -WALK_SPEED * (t0 + t1) / 2  # under the hips at mid-stance

    for i, (t0, t1) in enumerate(iv):
        if t0 - 1e-9 <= t < t1 - 1e-9:
            return Vector((x, plant_y(t0, t1) + slide * (0.5 - (t - t0) / (t1 - t0)), z0)), True
        if i + 1 < len(iv) and t1 - 1e-9 <= t < iv[i + 1][0] - 1e-9:
            u = (t - t1) / (iv[i + 1][0] - t1)
            s = (1 - math.cos(math.pi * u)) / 2
            y0, y1 = plant_y(t0, t1) - slide / 2, plant_y(*iv[i + 1]) + slide / 2
            y = y0 + s * (y1 - y0)
            return Vector((x, y, z0 + 0.08 * math.sin(math.pi * u))), False
    raise RuntimeError("no interval at %f" % t)


def walk_pose(t, pts, slide=0.0):
    hips = pts["hips"]
    bob = -0.07 + 0.022 * math.cos(4 * math.pi * (t / WALK_CYCLE - STANCE / 2))
    root = Vector((0.0, -WALK_SPEED * t, bob))
    pose = {}
    L1 = (pts["l_knee"] - pts["l_thigh"]).length
    L2 = (pts["l_ankle"] - pts["l_knee"]).length
    down = Vector((0, 0, -1))
    thigh_angle = {}
    ankle_ahead = {}   # metres the ankle is behind (+) or ahead of (-) the hips, along -Y
    for s in ("l", "r"):
        H = pts[s + "_thigh"] + root
        A, _planted = foot_target(s, t, pts, slide)
        d = (A - H).length
        if d > 0.995 * (L1 + L2):
            raise RuntimeError("walk: the leg cannot reach at t=%.3f (%.4f of %.4f)" % (t, d, L1 + L2))
        u = (A - H) / d
        n = Vector((0, -u.z, u.y))
        if n.y > 0:
            n = -n
        ca = (L1 * L1 + d * d - L2 * L2) / (2 * L1 * d)
        a = math.acos(max(-1.0, min(1.0, ca)))
        K = H + L1 * (math.cos(a) * u + math.sin(a) * n)
        qt = down.rotation_difference((K - H).normalized())
        qs = down.rotation_difference((A - K).normalized())
        pose[s + "_thigh"] = ("abs", qt)
        pose[s + "_shin"] = ("abs", qs)
        pose[s + "_foot"] = ("abs", Quaternion())
        thigh_angle[s] = qt.to_euler("XYZ").x  # < 0: thigh forward
        ankle_ahead[s] = A.y - H.y
    for s, other, sgn in (("l", "r", 1.0), ("r", "l", -1.0)):
        swing = 45.0 * ankle_ahead[other]  # degrees: forward (< 0) with the other foot ahead
        pose[s + "_upperarm"] = ("abs", qx(swing) @ qy(sgn * 75.0))
        pose[s + "_forearm"] = ("abs", qx(swing - 15.0) @ qy(sgn * 75.0))
    pose["spine2"] = ("rel", qz(0.15 * math.degrees(thigh_angle["l"] - thigh_angle["r"])))
    return pose, root


def make_walk(fixture, convention, rot_x, file_to_yup, slide=0.0):
    clear_scene()
    scene = bpy.context.scene
    scene.render.fps = WALK_FPS
    scene.render.fps_base = 1.0
    scene.frame_start = 1
    scene.frame_end = WALK_FRAMES
    bones = walk_bones()
    arm_obj, _roles, role_to_bone = build_armature("walk", bones, WALK_HEIGHT, rot_x, 1.0)
    pts = body_points(WALK_HEIGHT)
    arm_obj.animation_data_create()
    arm_obj.animation_data.action = bpy.data.actions.new("Walk")
    prev = {}
    planted = {"l": [], "r": []}
    for i in range(WALK_FRAMES):
        t = i / WALK_FPS
        pose, root = walk_pose(t, pts, slide)
        apply_pose(arm_obj, bones, pose, root, 1 + i, prev)
        for s in ("l", "r"):
            if foot_target(s, t, pts, slide)[1]:
                planted[s].append(i)

    # Blender evaluates the keyed walk: file frame i is Blender frame 1 + i.
    Mi = arm_obj.matrix_world.inverted()   # the BVH exporter writes armature space
    per_frame = []
    for i in range(WALK_FRAMES):
        scene.frame_set(1 + i)
        rec = {}
        for bname in arm_obj.data.bones.keys():
            w = arm_obj.matrix_world @ arm_obj.pose.bones[bname].head
            rec[bname] = (w, Mi @ w)
        per_frame.append(rec)
    scene.frame_set(1)

    def runs(frames):
        out, cur = [], []
        for f in frames:
            if cur and f != cur[-1] + 1:
                out.append(cur)
                cur = []
            cur.append(f)
        if cur:
            out.append(cur)
        return out

    stances = []
    for s, side in (("l", "left"), ("r", "right")):
        for run in runs(planted[s]):
            for role in (s + "_foot", s + "_toe"):
                bname = role_to_bone[role]
                ws = [per_frame[i][bname][0] for i in run]
                fs = [per_frame[i][bname][1] for i in run]
                mean_w = sum(ws, Vector()) / len(ws)
                mean_f = sum(fs, Vector()) / len(fs)
                drift = max((w - mean_w).length for w in ws)
                stance = {
                    "foot": side, "joint": bname, "first_frame": run[0], "last_frame": run[-1],
                    "first_time": r6(run[0] / WALK_FPS), "last_time": r6(run[-1] / WALK_FPS),
                    "position_file": [r6(x) for x in mean_f], "position_yup": yup(mean_w),
                    "max_drift_m": r6(drift),
                }
                if slide:
                    # How far the foot skates over the stance: the farthest it gets from where it
                    # is on the stance's first frame.
                    stance["slide_m"] = r6(max((w - ws[0]).length for w in ws))
                    stance["first_position_file"] = [r6(x) for x in fs[0]]
                    stance["last_position_file"] = [r6(x) for x in fs[-1]]
                stances.append(stance)
    hips_name = role_to_bone["hips"]
    h0, h1 = per_frame[0][hips_name][0], per_frame[-1][hips_name][0]

    path = os.path.join(OUT, fixture)
    bpy.ops.object.select_all(action="DESELECT")
    bpy.context.view_layer.objects.active = arm_obj
    arm_obj.select_set(True)
    bpy.ops.export_anim.bvh(filepath=path, frame_start=1, frame_end=WALK_FRAMES)
    rest = {b.name: (arm_obj.matrix_world @ b.head_local) for b in arm_obj.data.bones}
    rest_tails = {b.name: (arm_obj.matrix_world @ b.tail_local) for b in arm_obj.data.bones if not b.children}
    top_joint = max(rest.items(), key=lambda kv: kv[1].z)
    top = max(list(rest.items()) + [(n + " (End Site)", v) for n, v in rest_tails.items()], key=lambda kv: kv[1].z)
    truth = {
        "fixture": fixture,
        "made_by": "Blender %s (%s), bpy.ops.export_anim.bvh defaults" % (BLENDER_VERSION, BVH_EXPORTER),
        "convention": convention,
        "file_to_yup": file_to_yup,
        "units": "metres",
        "frames": WALK_FRAMES, "frame_time": r6(1.0 / WALK_FPS),
        "frame_of_time": "file frame i (0-based motion line) is at i * frame_time s; Blender frame 1 + i",
        "rest": {
            "top_joint": {"name": top_joint[0], "height": r6(top_joint[1].z)},
            "top_end_site": {"name": top[0], "height": r6(top[1].z)},
            "hip_height": r6(rest[hips_name].z),
            "joints": {key: {"name": role_to_bone[role], "position_yup": yup(rest[role_to_bone[role]]),
                             "position_file": [r6(x) for x in Mi @ rest[role_to_bone[role]]]} for key, role in NAMED},
        },
        "walk": {
            "speed_m_s": WALK_SPEED, "cycle_s": WALK_CYCLE, "stance_fraction": STANCE,
            **({"stance_slide_m": slide} if slide else {}),
            "direction_yup": [0, 0, 1],
            "hips_first_yup": yup(h0), "hips_last_yup": yup(h1),
            "travel_m": r6((h1 - h0).length),
        },
        "planted": stances,
    }
    write_json(os.path.join(OUT, fixture.rsplit(".", 1)[0] + ".truth.json"), truth)
    print("wrote %s: %d stances" % (path, len(stances) // 2))


# ----------------------------------------------------------------------------------------------
MIXAMO_MESHES = [("Alpha_Surface", BOXES), ("Alpha_Joints", JOINT_BOXES)]
SAMPLES = [1, 13, 25, 37]

make_glb("mixamo_blender.glb",
         "Mixamo character as Blender's FBX importer leaves it: armature object 'Armature' rotated +90 deg "
         "about X and scaled 0.01, bones in centimetres in the FBX's Y-up frame, two meshes parented to the "
         "armature object (so they carry the 0.01 too), 'mixamorig:' names",
         "Armature", mixamo_bones(), {p: "mixamorig:" + b for p, b in MIXAMO_PARTS.items()},
         1.70, 90.0, 0.01, MIXAMO_MESHES, SAMPLES)
make_glb("mixamo_blender_0012.glb",
         "the Mixamo rig of mixamo_blender.glb with 0.0012 on the armature object (bones authored in units "
         "of 1/0.0012 m, world height the same)",
         "Armature", mixamo_bones(), {p: "mixamorig:" + b for p, b in MIXAMO_PARTS.items()},
         1.70, 90.0, 0.0012, MIXAMO_MESHES, SAMPLES)
make_glb("rigify_blender.glb",
         "Rigify deform bones (DEF-spine ... DEF-spine.006, DEF-upper_arm.L and its .001 segment, ...), "
         "armature object 'rig' unscaled, metres, Z up in Blender",
         "rig", rigify_bones(), RIGIFY_PARTS, 1.80, 0.0, 1.0, [("Body", BOXES)], SAMPLES)
make_glb("b_family_blender.glb",
         "the b_ naming family (b_root, b_hips, b_spine0.., b_l_arm, b_l_forearm, b_l_wrist, b_l_upleg, "
         "b_l_leg, b_l_foot, b_l_toe), armature object unscaled, metres, a root bone on the floor",
         "Avatar", b_family_bones(), B_PARTS, 1.65, 0.0, 1.0, [("Body", BOXES)], SAMPLES)
make_walk("walk_zup.bvh",
          "Blender's BVH exporter writes armature space as it is: an armature built in Blender (Z up) gives a "
          "Z-up BVH (the file's Z is up, -Y forward), metres",
          0.0, "(x, y, z) -> (x, z, -y)")
make_walk("walk_blender.bvh",
          "a Y-up BVH from Blender: the armature object rotated +90 deg about X (as an FBX/BVH import leaves "
          "it), bones authored with local Y up, so the exporter's armature space is Y up, +Z forward, metres",
          90.0, "(x, y, z) -> (x, y, z)")
make_walk("walk_sliding.bvh",
          "the Y-up walk of walk_blender.bvh as captured motion gives it: every planted foot skates 4 cm "
          "forward over its stance (from 2 cm behind its mark to 2 cm ahead), still on the floor",
          90.0, "(x, y, z) -> (x, y, z)", slide=0.04)
# A character that faces the other way and whose names say nothing: Blender's default bone
# names (Bone, Bone.001, ...), the body turned 180 deg about Z (facing +Y in Blender, -Z in glTF,
# its left on -X), so that left and right can only be told from where the feet point.
DEFAULT_NAMES = {name: ("Bone" if k == 0 else "Bone.%03d" % k) for k, (name, *_rest) in enumerate(mixamo_bones(prefix=""))}
make_glb("facing_back_blender.glb",
         "Blender's default bone names (Bone, Bone.001, ... in the order of mixamo_bones), so no role by name; "
         "the character turned 180 deg about the vertical: it faces -Z in glTF, its left on -X; metres",
         "Armature", [(DEFAULT_NAMES[n], h, t, DEFAULT_NAMES[p] if p else None, c, r) for n, h, t, p, c, r in mixamo_bones(prefix="")],
         {part: DEFAULT_NAMES[b] for part, b in MIXAMO_PARTS.items()}, 1.75, 0.0, 1.0, [("Body", BOXES)], SAMPLES, turn_z=180.0)
# The Mixamo-named rig in metres, written by Blender's FBX exporter with two skinned meshes
# (two Armature-modifier meshes: the body, and boxes at the elbows, shoulders and knees);
# make_assimp.mjs converts it to fbx_two_skins.glb with `assimp export`.
make_glb("fbx_two_skins_blender.fbx",
         "a Mixamo-named rig (mixamorig:Hips ...) in metres, armature object 'Armature' unscaled, two "
         "skinned mesh objects ('Body' over every deforming bone, 'Joints' over the shoulders, elbows and "
         "knees), written by Blender's FBX exporter with its defaults (centimetres in the FBX)",
         "Armature", mixamo_bones(), {p: "mixamorig:" + b for p, b in MIXAMO_PARTS.items()},
         1.70, 0.0, 1.0, [("Body", BOXES), ("Joints", JOINT_BOXES)], SAMPLES)
print("Blender", BLENDER_VERSION, GLTF_EXPORTER, BVH_EXPORTER, FBX_EXPORTER)
