#!/usr/bin/env python3
"""Writes the hostile-input corpus of test/data/bad/ and its MANIFEST (issue 9).

Every file is small (the multi-megabyte cases are generated at test time by
test/test_hostile_inputs.cpp). Run from anywhere: `python3 test/data/bad/make_corpus.py`.
MANIFEST rows: <file> TAB <mode> TAB <needles> TAB <extra arguments>. mode `object`: `medial_grasp plan <file>`;
mode `hand`: `medial_grasp plan salt_can --hand <file>`; mode `odd`: a valid-but-odd object that
must either succeed or fail with the needle. Needles are '|'-separated substrings that must all
appear in stderr (besides the leading `error:` and the file's name).
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
rows = []


def put(name, data, mode, needles, args=""):
    path = os.path.join(HERE, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    if mode:
        rows.append((name, mode, needles, args))


def link(name, target, mode, needles):
    path = os.path.join(HERE, name)
    if os.path.lexists(path):
        os.remove(path)
    os.symlink(target, path)
    rows.append((name, mode, needles, ""))


# A 10 cm tetrahedron, outward winding.
TV = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
TF = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def obj(verts, faces, extra=""):
    s = "".join("v %r %r %r\n" % tuple(v) for v in verts)
    s += "".join("f " + " ".join(str(i) for i in f) + "\n" for f in faces)
    return s + extra


def obj1(verts, faces):  # 0-based faces given, written 1-based
    return obj(verts, [[i + 1 for i in f] for f in faces])


def stl_binary(tris, count=None, header=b"binary stl written by make_corpus.py", trailer=b""):
    h = header.ljust(80, b" ")[:80]
    n = len(tris) if count is None else count
    body = b""
    for t in tris:
        body += struct.pack("<3f", 0, 0, 0)
        for v in t:
            body += struct.pack("<3f", *v)
        body += b"\0\0"
    return h + struct.pack("<I", n) + body + trailer


TT = [[TV[i] for i in f] for f in TF]


def stl_ascii(tris, end=True):
    s = "solid t\n"
    for t in tris:
        s += " facet normal 0 0 0\n  outer loop\n"
        for v in t:
            s += "   vertex %s %s %s\n" % tuple(v)
        s += "  endloop\n endfacet\n"
    return s + ("endsolid t\n" if end else "")


def ply_ascii(verts, faces, nv=None, nf=None, extra_header=""):
    s = "ply\nformat ascii 1.0\n%selement vertex %s\nproperty float x\nproperty float y\nproperty float z\n" % (
        extra_header, len(verts) if nv is None else nv)
    s += "element face %s\nproperty list uchar int vertex_indices\nend_header\n" % (len(faces) if nf is None else nf)
    s += "".join("%s %s %s\n" % tuple(v) for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in faces)
    return s


def ply_binary(verts, faces, nv=None, nf=None, cut=None):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n") % (
        len(verts) if nv is None else nv, len(faces) if nf is None else nf)
    body = b"".join(struct.pack("<3f", *v) for v in verts)
    body += b"".join(struct.pack("<B", len(f)) + struct.pack("<%di" % len(f), *f) for f in faces)
    data = head.encode() + body
    return data if cut is None else data[:cut]


def off(verts, faces, nv=None, nf=None):
    s = "OFF\n%s %s 0\n" % (len(verts) if nv is None else nv, len(faces) if nf is None else nf)
    s += "".join("%s %s %s\n" % tuple(v) for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in faces)
    return s


# ---- OBJ -----------------------------------------------------------------------------------
put("obj_empty.obj", "", "object", "empty file")
put("obj_whitespace_only.obj", "\n  \n\t\n\n", "object", "no vertices or no faces")
put("obj_comments_only.obj", "# nothing here\n# at all\n", "object", "no vertices or no faces")
put("obj_vertices_no_faces.obj", obj(TV, []), "object", "no vertices or no faces")
put("obj_faces_no_vertices.obj", "f 1 2 3\nf 1 3 4\n", "object", "")
put("obj_nan_vertex.obj", obj(TV[:3] + [("nan", 0, 0.1)], [[i + 1 for i in f] for f in TF]).replace("'nan'", "nan"),
    "object", "")
put("obj_inf_vertex.obj", obj1(TV, TF).replace("v 0 0 0.1", "v 0 0 inf"), "object", "")
put("obj_overflow_coordinate.obj", obj1(TV, TF).replace("v 0 0 0.1", "v 0 0 1e999"), "object", "")
put("obj_giant_coordinates.obj", obj1([(x * 1e6, y * 1e6, z * 1e6) for x, y, z in TV], TF), "object",
    "beyond the sane extent")
put("obj_index_out_of_range.obj", obj(TV, [[1, 2, 3], [1, 2, 99]]), "object", "indexes vertex")
put("obj_zero_index.obj", obj(TV, [[0, 1, 2], [1, 2, 3]]), "object", "")
put("obj_negative_index_out_of_range.obj", obj(TV, [[-1, -2, -9]]), "object", "")
put("obj_index_overflow.obj", obj(TV, [[1, 2, 99999999999999999999999]]), "object", "")
put("obj_two_vertex_faces.obj", obj(TV, [[1, 2], [2, 3], [3, 4]]), "object", "no triangle with non-zero area")
put("obj_collinear_faces.obj", obj([(0, 0, 0), (0.05, 0, 0), (0.1, 0, 0), (0.2, 0, 0)], [[1, 2, 3], [2, 3, 4], [1, 3, 4]]),
    "object", "no triangle with non-zero area")
put("obj_zero_area_faces.obj", obj(TV, [[1, 1, 2], [3, 3, 3], [4, 4, 1]]), "object", "no triangle with non-zero area")
put("obj_all_vertices_coincide.obj", obj([(0.3, 0.3, 0.3)] * 4, [[1, 2, 3], [1, 3, 4]]), "object", "zero extent")
put("obj_microscopic.obj", obj1([(x * 1e-9, y * 1e-9, z * 1e-9) for x, y, z in TV], TF), "object", "")
put("obj_flat_square.obj", obj([(0, 0, 0), (0.1, 0, 0), (0.1, 0.1, 0), (0, 0.1, 0)], [[1, 2, 3], [1, 3, 4]]), "object", "")
put("obj_garbage_text.obj", "this is not\nan OBJ file }{ at all\nv v v\nf f f\n", "object", "")
put("obj_random_bytes.obj", bytes((i * 7919 + 13) % 256 for i in range(3000)), "object", "")
put("obj_nul_bytes.obj", obj1(TV, TF).encode()[:40] + b"\0" * 64 + obj1(TV, TF).encode()[40:], "object", "")
put("obj_huge_polygon_degenerate.obj", obj(TV, [[1] * 20000]), "object", "no triangle with non-zero area")
put("obj_letters_in_face.obj", obj(TV, []) + "f 1/x 2/y 3/z\n", "object", "")

# ---- STL -----------------------------------------------------------------------------------
put("stl_empty.stl", "", "object", "empty file")
put("stl_truncated_header.stl", b"\1" * 60, "object", "shorter than the 84-byte header")
put("stl_huge_count.stl", stl_binary([], count=0xFFFFFFFF), "object", "header claims")
put("stl_count_exceeds_size.stl", stl_binary(TT[:2], count=1000), "object", "truncated or lying count")
put("stl_count_below_size.stl", stl_binary(TT, count=1), "object", "")
put("stl_truncated_triangle.stl", stl_binary(TT)[:84 + 50 * 3 + 17], "object", "truncated or lying count")
put("stl_zero_triangles.stl", stl_binary([]), "object", "")
put("stl_nan_vertex.stl", stl_binary(TT[:3] + [[(0, 0, 0), (float("nan"), 0, 0), (0, 0, 0.1)]]), "object", "non-finite")
put("stl_inf_vertex.stl", stl_binary(TT[:3] + [[(0, 0, 0), (float("inf"), 0, 0), (0, 0, 0.1)]]), "object", "non-finite")
put("stl_degenerate_triangles.stl", stl_binary([[(0, 0, 0), (0.1, 0, 0), (0.2, 0, 0)]] * 5), "object",
    "no triangle with non-zero area")
put("stl_binary_posing_as_ascii.stl", stl_binary(TT, header=b"solid facet normal pretending to be ascii"), "odd", "")
put("stl_ascii_nan.stl", stl_ascii(TT).replace("vertex 0 0 0.1", "vertex 0 0 nan"), "object", "")
put("stl_ascii_truncated.stl", stl_ascii(TT)[:150], "object", "")
put("stl_ascii_no_endsolid.stl", stl_ascii(TT, end=False), "object", "no 'endsolid' after the last facet")
put("stl_ascii_quad_facet.stl", stl_ascii(TT[:1] + [TV]), "object", "facet 1 has more than 3 vertices")
put("stl_ascii_garbage.stl", "solid x\nfacet normal 0 0 0\nouter loop\nvertex a b c\nendloop\nendfacet\nendsolid\n", "object", "")
put("stl_giant.stl", stl_binary([[(x * 1e30, y * 1e30, z * 1e30) for x, y, z in t] for t in TT]), "object",
    "beyond the sane extent")

# ---- PLY -----------------------------------------------------------------------------------
put("ply_empty.ply", "", "object", "empty file")
put("ply_no_magic.ply", "plx\nformat ascii 1.0\nend_header\n", "object", "no 'ply' magic")
put("ply_no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 4\n", "object", "no end_header")
put("ply_huge_counts.ply", ply_ascii(TV, TF, nv=4000000000, nf=4000000000), "object", "more than the limit")
put("ply_lying_counts.ply", ply_ascii(TV, TF, nv=900000, nf=900000), "object", "truncated or lying counts")
put("ply_negative_count.ply", ply_ascii(TV, TF, nv=-4), "object", "malformed count")
put("ply_index_out_of_range.ply", ply_ascii(TV, [[0, 1, 2], [0, 1, 77]]), "object", "")
put("ply_negative_index.ply", ply_ascii(TV, [[0, 1, -3]]), "object", "")
put("ply_nan_vertex.ply", ply_ascii(TV[:3] + [("nan", 0, 0.1)], TF), "object", "")
put("ply_binary_truncated.ply", ply_binary(TV, TF, cut=200), "object", "")
put("ply_binary_lying_counts.ply", ply_binary(TV, TF, nv=100000, nf=100000), "object", "truncated or lying counts")
put("ply_binary_bad_list_count.ply", ply_binary(TV, TF)[:-13] + struct.pack("<B", 255) + struct.pack("<3i", 0, 1, 2), "object", "")
put("ply_unknown_format.ply", ply_ascii(TV, TF).replace("format ascii 1.0", "format klingon 9.9"), "object", "")
put("ply_unknown_property_type.ply", ply_ascii(TV, TF).replace("property float y", "property int128 y"), "object",
    "line 5: property 'y' has the unknown type 'int128'")
put("ply_property_before_element.ply", ply_ascii(TV, TF, extra_header="property float w\n"), "object",
    "property 'w' comes before any element")
put("ply_ascii_short_face.ply", ply_ascii(TV, TF)[:-6] + "\n" + " " * 16 + "\n", "object",
    "file ends in face 3 (of 4)")

# ---- OFF -----------------------------------------------------------------------------------
put("off_empty.off", "", "object", "empty file")
put("off_no_magic.off", "4 4 0\n" + "".join("%s %s %s\n" % v for v in TV), "object", "no 'OFF' magic")
put("off_no_counts.off", "OFF\n# nothing\n", "object", "no vertex and face counts")
put("off_huge_counts.off", off(TV, TF, nv=99999999999, nf=99999999999), "object", "more than the limit")
put("off_lying_counts.off", off(TV, TF, nv=500000, nf=4), "object", "truncated or lying counts")
put("off_negative_count.off", off(TV, TF, nv=-1), "object", "malformed count")
put("off_index_out_of_range.off", off(TV, [[0, 1, 2], [0, 1, 1234]]), "object", "")
put("off_nan_vertex.off", off(TV[:3] + [("nan", 0, 0.1)], TF), "object", "")
put("off_truncated.off", off(TV, TF)[:30], "object", "")
put("off_zero_vertex_face.off", off(TV, [[]] * 4), "object", "")
put("off_short_face.off", off(TV, [[0, 2, 1], [0, 1]]).replace("2 0 1", "3 0 1"), "object",
    "line 8: face 1 announces 3 corners but lists 2 indices")
put("off_missing_faces.off", off(TV, TF[:2], nf=4) + "# " + "padding " * 4 + "\n", "object",
    "ends after 4 vertex and 2 face lines")
put("off_two_coordinates.off", off(TV, TF).replace("0 0.1 0\n", "0 0.1\n"), "object",
    "line 5: vertex 2 has 2 coordinates, expected 3")

# ---- Not a mesh at all ---------------------------------------------------------------------
put("unknown_extension.xyz", "0 0 0\n1 1 1\n", "object", "unknown mesh extension")
put("no_extension", obj1(TV, TF), "object", "unknown mesh extension")
link("link_to_dev_zero.obj", "/dev/zero", "object", "not a regular file")
link("dangling_link.stl", "does_not_exist.stl", "object", "")

# ---- OctoMap ---------------------------------------------------------------------------------
BT = "# Octomap OcTree binary file\n"
OT = "# Octomap OcTree file\n"


def bt(size, res, data, tree_id="OcTree"):
    return (BT + "id %s\nsize %s\nres %s\ndata\n" % (tree_id, size, res)).encode() + data


# Root with child 0 an occupied leaf (bits 01), children 1..7 unknown: 2 nodes.
ONE_LEAF = bytes([0b00000010, 0])
put("octomap_empty.bt", "", "object", "empty file")
put("octomap_no_header.bt", "hello octomap\n", "object", "not an OctoMap file")
put("octomap_header_only.bt", BT, "object", "")
put("octomap_truncated.bt", bt(9, 0.01, bytes([0xFF, 0xFF])), "object", "")
put("octomap_size_lies.bt", bt(4000000000, 0.01, ONE_LEAF), "object", "")
put("octomap_zero_resolution.bt", bt(2, 0, ONE_LEAF), "object", "resolution")
put("octomap_negative_resolution.bt", bt(2, -0.05, ONE_LEAF), "object", "resolution")
put("octomap_nan_resolution.bt", bt(2, "nan", ONE_LEAF), "object", "resolution")
put("octomap_giant_resolution.bt", bt(2, 1e30, ONE_LEAF), "object", "resolution")
put("octomap_pruned_giant_leaf.bt", bt(2, 0.001, ONE_LEAF), "object", "finest voxels")
put("octomap_free_only.bt", bt(2, 0.01, bytes([0b00000001, 0])), "object", "")
put("octomap_wrong_tree_type.ot", (OT + "id ColorOcTree\nsize 1\nres 0.01\ndata\n").encode() + b"\0" * 8, "object", "")
put("octomap_unknown_tree_type.ot", (OT + "id NoSuchTree\nsize 1\nres 0.01\ndata\n").encode() + b"\0" * 8, "object", "")
put("octomap_ot_truncated.ot", (OT + "id OcTree\nsize 5\nres 0.01\ndata\n").encode() + b"\x01\x02", "object", "")
put("octomap_garbage_after_header.bt", bt(3, 0.02, bytes((i * 31 + 7) % 256 for i in range(512))), "object", "")
link("octomap_link_to_dev_zero.bt", "/dev/zero", "object", "not a regular file")

# ---- Hands: URDF + companion -------------------------------------------------------------------
GRIPPER = open(os.path.join(HERE, "..", "..", "..", "sim", "models", "parallel_gripper.urdf")).read()
COMPANION = open(os.path.join(HERE, "..", "..", "..", "sim", "models", "parallel_gripper.hand.json")).read()
put("support/gripper.urdf", GRIPPER, None, None)
put("support/gripper.hand.json", COMPANION.replace('"parallel_gripper.urdf"', '"gripper.urdf"'), None, None)


def hand(name, urdf_text, needles):
    """A broken URDF with a valid companion beside it; planned with --hand <name>.urdf."""
    put(name + ".urdf", urdf_text, "hand", needles)
    put(name + ".hand.json", COMPANION.replace('"parallel_gripper.urdf"', '"%s.urdf"' % name), None, None)


def companion(name, text, needles):
    """A broken companion of the valid support/gripper.urdf; planned with --hand <name>.hand.json."""
    put(name + ".hand.json", text.replace('"parallel_gripper.urdf"', '"support/gripper.urdf"'), "hand", needles)


LIMIT = '<limit lower="0" upper="0.045" effort="20" velocity="0.1"/>'
hand("hand_missing_limit", GRIPPER.replace(LIMIT, "", 1), "")
hand("hand_limits_reversed", GRIPPER.replace(LIMIT, '<limit lower="0.045" upper="0" effort="20" velocity="0.1"/>', 1), "")
hand("hand_nan_limit", GRIPPER.replace(LIMIT, '<limit lower="nan" upper="0.045" effort="20" velocity="0.1"/>', 1), "")
hand("hand_loop", GRIPPER.replace("</robot>", '  <joint name="loop_joint" type="fixed">\n    <parent link="right_jaw"/>'
                                  '<child link="palm"/>\n  </joint>\n</robot>'), "")
hand("hand_unknown_joint_type", GRIPPER.replace('type="prismatic"', 'type="screw"', 1), "")
hand("hand_floating_joint", GRIPPER.replace('name="palm_joint" type="fixed"', 'name="palm_joint" type="floating"'), "")
hand("hand_unknown_child_link", GRIPPER.replace('<child link="left_jaw"/>', '<child link="no_such_link"/>'), "")
hand("hand_unknown_mimic", GRIPPER.replace('mimic joint="left_jaw_joint"', 'mimic joint="no_such_joint"'), "")
hand("hand_zero_axis", GRIPPER.replace('<axis xyz="0 -1 0"/>', '<axis xyz="0 0 0"/>'), "")
hand("hand_nan_origin", GRIPPER.replace('<origin xyz="0 0.05 0" rpy="0 0 0"/>', '<origin xyz="0 nan 0" rpy="0 0 0"/>'), "")
hand("hand_negative_box", GRIPPER.replace('<box size="0.05 0.01 0.02"/>', '<box size="-0.05 0.01 0.02"/>', 1), "")
hand("hand_missing_mesh", GRIPPER.replace('<box size="0.05 0.01 0.02"/>', '<mesh filename="package://nowhere/jaw.stl"/>', 1), "")
hand("hand_empty", "", "")
hand("hand_not_xml", "{ this is: not xml ]", "")
hand("hand_no_links", '<?xml version="1.0"?>\n<robot name="nothing"/>\n', "")
hand("hand_two_roots", GRIPPER.replace("</robot>", '  <link name="orphan"/>\n</robot>'), "")
hand("hand_entity_bomb", '<?xml version="1.0"?>\n<!DOCTYPE lolz [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">'
     '<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;"><!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">]>\n'
     '<robot name="&d;"><link name="hand_base"/></robot>\n', "")
put("hand_no_companion.urdf", GRIPPER, "hand", "companion file")

companion("hand_bad_json", COMPANION[:200], "malformed JSON")
companion("hand_wrong_schema", COMPANION.replace("medial_grasp/hand/1", "medial_grasp/hand/99"), "unsupported schema")
companion("hand_companion_unknown_joint", COMPANION.replace('"left_jaw_joint": 0.0', '"no_such_joint": 0.0'), "not a movable joint")
companion("hand_companion_unknown_link", COMPANION.replace('"tool_frame": "tcp"', '"tool_frame": "no_such_link"'), "not in the URDF")
companion("hand_companion_non_unit", COMPANION.replace('"finger_direction": [\n    0.0,\n    0.0,\n    1.0', '"finger_direction": [\n    0.0,\n    0.0,\n    7.0'), "unit vector")
companion("hand_companion_nan", COMPANION.replace('"aperture": 0.09', '"aperture": NaN'), "malformed JSON")
companion("hand_companion_negative_aperture", COMPANION.replace('"aperture": 0.09', '"aperture": -0.09'), "aperture")
companion("hand_companion_value_outside_limits", COMPANION.replace('"left_jaw_joint": 0.0', '"left_jaw_joint": 5.0'), "outside")
companion("hand_companion_missing_urdf", COMPANION.replace('"parallel_gripper.urdf"', '"missing.urdf"'), "")
companion("hand_companion_urdf_is_dev_zero", COMPANION.replace('"parallel_gripper.urdf"', '"/dev/zero"'), "")
companion("hand_companion_urdf_is_itself", COMPANION.replace('"parallel_gripper.urdf"', '"hand_companion_urdf_is_itself.hand.json"'), "")
companion("hand_companion_not_object", "[1, 2, 3]", "top level must be a JSON object")
companion("hand_companion_wrong_types", COMPANION.replace('"palm_links": [\n    "palm"\n  ]', '"palm_links": "palm"'), "palm_links")
companion("hand_companion_no_fingers", COMPANION.replace('"fingers": [', '"fingers_": ['), "fingers")

# ---- Valid but odd ---------------------------------------------------------------------------
# A 6 cm box without its top (open), a box wound inward, two separate boxes, a box in millimetres.
def box(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6),
         (3, 0, 4), (3, 4, 7)]
    return v, f


bv, bf = box((0, 0, 0), (0.06, 0.06, 0.08))
put("odd_open_box.obj", obj1(bv, [f for f in bf if f not in [(4, 5, 6), (4, 6, 7)]]), "odd", "open mesh")
put("odd_inward_winding.obj", obj1(bv, [(a, c, b) for a, b, c in bf]), "odd", "re-oriented outward")
bv2, bf2 = box((0.15, 0, 0), (0.21, 0.06, 0.08))
put("odd_two_shells.obj", obj1(bv + bv2, bf + [tuple(i + 8 for i in f) for f in bf2]), "odd", "separate shells")
put("odd_millimetres.obj", obj1([(x * 1000, y * 1000, z * 1000) for x, y, z in bv], bf), "odd", "sampling rays per side|--units mm")
rows.append(("odd_millimetres.obj", "odd", "", "--units mm"))

# What each rejection must say, where the row above left it open.
NEEDLES = {
    "obj_whitespace_only.obj": "no vertex ('v') lines",
    "obj_comments_only.obj": "no vertex ('v') lines",
    "obj_vertices_no_faces.obj": "no face ('f') lines",
    "obj_index_out_of_range.obj": "line 6: face index 99 out of range",
    "obj_faces_no_vertices.obj": "line 1: face index 1 out of range",
    "obj_nan_vertex.obj": "line 4: vertex coordinate 'nan' is not a finite number",
    "obj_inf_vertex.obj": "'inf' is not a finite number",
    "obj_overflow_coordinate.obj": "'1e999' is not a finite number",
    "obj_zero_index.obj": "face index 0",
    "obj_negative_index_out_of_range.obj": "face index -9 out of range",
    "obj_index_overflow.obj": "is not an integer",
    "obj_microscopic.obj": "smaller than the sampling resolution",
    "obj_flat_square.obj": "coplanar",
    "obj_garbage_text.obj": "line 3: vertex coordinate 'v'",
    "obj_random_bytes.obj": "NUL byte",
    "obj_nul_bytes.obj": "NUL byte",
    "obj_letters_in_face.obj": "'1/x'",
    "stl_count_below_size.stl": "room for 4 triangles",
    "stl_zero_triangles.stl": "no vertices or no faces",
    "stl_ascii_nan.stl": "'nan' is not a finite number",
    "stl_ascii_truncated.stl": "file ends inside facet 1",
    "stl_ascii_garbage.stl": "'a' is not a finite number",
    "ply_index_out_of_range.ply": "face 1 indexes vertex 77, out of range [0, 4)",
    "ply_negative_index.ply": "face 0 indexes vertex -3, out of range [0, 4)",
    "ply_nan_vertex.ply": "vertex 3 (of 4), property 'x': 'nan' is not a finite number",
    "ply_binary_truncated.ply": "file ends in vertex 2 (of 4), property 'y'",
    "ply_binary_bad_list_count.ply": "after 3 of the 255 items its list length announces",
    "ply_unknown_format.ply": "PLY format 'klingon' is not ascii",
    "off_index_out_of_range.off": "line 8: face 1 indexes vertex 1234, out of range [0, 4)",
    "off_nan_vertex.off": "line 6: vertex 3 coordinate 'nan' is not a finite number",
    "off_truncated.off": "truncated or lying counts",
    "off_zero_vertex_face.off": "truncated or lying counts",
    "dangling_link.stl": "no such file",
    "octomap_header_only.bt": "could not read it as a binary OcTree",
    "octomap_truncated.bt": "truncated",
    "octomap_size_lies.bt": "Tree size mismatch",
    "octomap_free_only.bt": "no occupied voxel",
    "octomap_wrong_tree_type.ot": "not an OcTree",
    "octomap_unknown_tree_type.ot": "could not read it as a full OcTree",
    "octomap_ot_truncated.ot": "truncated",
    "octomap_garbage_after_header.bt": "Tree size mismatch",
    "hand_missing_limit.urdf": "without limits",
    "hand_limits_reversed.urdf": "invalid limits",
    "hand_nan_limit.urdf": "not a valid float",
    "hand_loop.urdf": "two parents",
    "hand_unknown_joint_type.urdf": "no known type [screw]",
    "hand_floating_joint.urdf": "unsupported type",
    "hand_unknown_child_link.urdf": "no_such_link",
    "hand_unknown_mimic.urdf": "mimics unknown joint",
    "hand_zero_axis.urdf": "zero or non-finite axis",
    "hand_nan_origin.urdf": "[nan]",
    "hand_negative_box.urdf": "non-positive",
    "hand_missing_mesh.urdf": "not found",
    "hand_empty.urdf": "document empty",
    "hand_not_xml.urdf": "urdfdom rejected",
    "hand_no_links.urdf": "No link elements",
    "hand_two_roots.urdf": "Two root links",
    "hand_entity_bomb.urdf": "'robot'",
    "hand_companion_missing_urdf.hand.json": "missing.urdf|cannot open",
    "hand_companion_urdf_is_dev_zero.hand.json": "/dev/zero|not a regular file",
    "hand_companion_urdf_is_itself.hand.json": "urdfdom rejected",
}
rows = [(n, m, NEEDLES.get(n, nd) if m != "odd" else nd, a) for n, m, nd, a in rows]
missing = [n for n, m, nd, a in rows if m != "odd" and not nd]
assert not missing, "rows without a needle: %s" % missing

with open(os.path.join(HERE, "MANIFEST"), "w") as f:
    f.write("# file\tmode\tneedles\targs (written by make_corpus.py; edit the script, not this file)\n")
    for name, mode, needles, args in rows:
        f.write("%s\t%s\t%s\t%s\n" % (name, mode, needles, args))
print("%d corpus files" % len(rows))
