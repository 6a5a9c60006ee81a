#!/usr/bin/env python3
"""Writes the mesh test corpus: small valid files of every format and the bad-input files.

The files are committed; this script documents how each was made (rerun it to regenerate:
`python3 tests/data/meshes/make_corpus.py`). Valid files are in this folder, odd-but-legal ones in
odd/, and inputs that must be refused (exit 1, one line naming the file) in bad/.
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# Unit cube [-1, 1]^3: vertex i has x from bit 0, y from bit 1, z from bit 2; quads counter-
# clockwise seen from outside.
CUBE_V = [((1 if i & 1 else -1), (1 if i & 2 else -1), (1 if i & 4 else -1)) for i in range(8)]
CUBE_F = [(0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]
# A square pyramid: base quad + 4 triangles (mixed polygon sizes), apex at y = 1.
PYR_V = [(-1, 0, -1), (1, 0, -1), (1, 0, 1), (-1, 0, 1), (0, 1, 0)]
PYR_F = [(0, 1, 2, 3), (3, 2, 4), (2, 1, 4), (1, 0, 4), (0, 3, 4)]


def write(rel, data):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode) as f:
        f.write(data)


def obj(verts, faces, extra=""):
    s = "# test mesh\n" + "".join("v %g %g %g\n" % v for v in verts)
    return s + extra + "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in faces)


def off(verts, faces):
    s = "OFF\n%d %d 0\n" % (len(verts), len(faces))
    s += "".join("%g %g %g\n" % v for v in verts)
    return s + "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)


def ply_ascii(verts, faces):
    s = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % len(verts)
    s += "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces)
    s += "".join("%g %g %g\n" % v for v in verts)
    return s + "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)


def ply_binary(verts, faces, endian="<", vtype="f", count_type="B", index_type="i",
               extra_props=False, vcount=None, fcount=None):
    fmt = "binary_little_endian" if endian == "<" else "binary_big_endian"
    names = {"f": "float", "d": "double", "i": "int", "B": "uchar", "h": "short"}
    h = "ply\nformat %s 1.0\ncomment made by make_corpus.py\n" % fmt
    h += "element vertex %d\n" % (len(verts) if vcount is None else vcount)
    h += "property %s x\nproperty %s y\nproperty %s z\n" % ((names[vtype],) * 3)
    if extra_props:
        h += "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    h += "element face %d\n" % (len(faces) if fcount is None else fcount)
    h += "property list %s %s vertex_indices\n" % (names[count_type], names[index_type])
    if extra_props:
        h += "property list uchar float texcoord\nproperty int flags\n"
        h += "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
        h += "element material 1\nproperty list uchar uchar name\n"
    h += "end_header\n"
    b = h.encode()
    for v in verts:
        b += struct.pack(endian + vtype * 3, *v)
        if extra_props:
            b += struct.pack("BBB", 200, 100, 50)
    for f in faces:
        b += struct.pack(endian + count_type, len(f)) + struct.pack(endian + index_type * len(f), *f)
        if extra_props:
            b += struct.pack(endian + "B2f", 2, 0.25, 0.75) + struct.pack(endian + "i", 7)
    if extra_props:
        b += struct.pack(endian + "2i", 0, 1) + struct.pack(endian + "2i", 1, 2)
        b += struct.pack("B", 3) + b"abc"
    return b


def triangles(verts, faces):
    for f in faces:
        for k in range(1, len(f) - 1):
            yield (verts[f[0]], verts[f[k]], verts[f[k + 1]])


def stl_ascii(verts, faces):
    s = "solid cube\n"
    for t in triangles(verts, faces):
        s += "  facet normal 0 0 0\n    outer loop\n"
        s += "".join("      vertex %g %g %g\n" % p for p in t)
        s += "    endloop\n  endfacet\n"
    return s + "endsolid cube\n"


def stl_binary(verts, faces, count=None):
    tris = list(triangles(verts, faces))
    b = b"solid-looking binary header".ljust(80, b" ")  # binary files may start with "solid"
    b += struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        b += struct.pack("<3f", 0, 0, 0)
        for p in t:
            b += struct.pack("<3f", *p)
        b += struct.pack("<H", 0)
    return b


def main():
    # --- Valid files (cube: 8 vertices, 6 quads, 12 triangles; pyramid: 5 vertices, 1 quad + 4 triangles)
    write("cube.obj", obj(CUBE_V, CUBE_F))
    # File normals (x, 2y, z), deliberately unnormalized and unlike Eq 14-37's, so a test sees
    # they are kept (normalized to (x, 2y, z)/sqrt6).
    normals = "".join("vn %g %g %g\n" % (x, 2 * y, z) for x, y, z in CUBE_V)
    write("cube_normals.obj", "# vertex normals (x, 2y, z), v/vt/vn corners\n" +
          "".join("v %g %g %g\n" % v for v in CUBE_V) + normals + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n" +
          "g cube\ns 1\nusemtl white\n" +
          "".join("f " + " ".join("%d/%d/%d" % (i + 1, k + 1, i + 1) for k, i in enumerate(f)) + "\n" for f in CUBE_F))
    # Negative (relative) indices: each face refers back to the vertices just defined.
    rel = "# relative indices\n"
    for f in PYR_F:
        rel += "".join("v %g %g %g\n" % PYR_V[i] for i in f)
        rel += "f " + " ".join(str(-len(f) + k) for k in range(len(f))) + "\n"
    write("pyramid_relative.obj", rel)
    write("pyramid.obj", obj(PYR_V, PYR_F))
    write("cube.off", off(CUBE_V, CUBE_F))
    write("pyramid.off", "# comment before the header\nOFF 5 5 8\n# inline counts on the header line\n" +
          "".join("%g %g %g\n" % v for v in PYR_V) + "\n" +
          "".join("%d %s 0.5 0.5 0.5\n" % (len(f), " ".join(map(str, f))) for f in PYR_F))
    write("cube_noff.off", "NOFF\n8 6 12\n" + "".join("%g %g %g %g %g %g\n" % (v + tuple(c / 3**0.5 for c in v))
                                                      for v in CUBE_V) +
          "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in CUBE_F))
    write("cube_ascii.ply", ply_ascii(CUBE_V, CUBE_F))
    write("cube_binary_le.ply", ply_binary(CUBE_V, CUBE_F))
    write("cube_binary_be.ply", ply_binary(CUBE_V, CUBE_F, endian=">"))
    write("cube_double_int.ply", ply_binary(CUBE_V, CUBE_F, vtype="d", count_type="i", index_type="i"))
    write("cube_short_coords.ply", ply_binary(CUBE_V, CUBE_F, endian=">", vtype="h"))
    write("pyramid_extra_props.ply", ply_binary(PYR_V, PYR_F, extra_props=True))
    write("cube_ascii.stl", stl_ascii(CUBE_V, CUBE_F))
    write("cube_binary.stl", stl_binary(CUBE_V, CUBE_F))

    # --- Odd but legal: must load
    write("odd/nonmanifold.obj", obj([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)],
                                     [(0, 1, 2), (1, 0, 3), (0, 1, 4)]))  # edge 0-1 shared by 3 faces
    write("odd/open_box.obj", obj(CUBE_V, CUBE_F[:5]))  # top missing: a hole with 4 boundary edges
    write("odd/isolated_vertices.obj", obj(CUBE_V + [(5, 5, 5), (6, 6, 6)], CUBE_F))
    write("odd/duplicate_vertices.obj", obj(CUBE_V + [CUBE_V[0]], CUBE_F))
    write("odd/duplicate_faces.obj", obj(CUBE_V, CUBE_F + [CUBE_F[0]]))
    write("odd/zero_area.obj", obj([(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0)], [(0, 1, 2), (0, 1, 3)]))

    # --- Bad inputs: each must be refused with one line naming the file
    for ext in ("obj", "off", "ply", "stl"):
        write("bad/empty." + ext, "")
    rng = random.Random(1234)
    garbage = bytes(rng.randrange(256) for _ in range(2000))
    for ext in ("obj", "off", "ply", "stl"):
        write("bad/garbage." + ext, garbage)
    full = ply_binary(CUBE_V, CUBE_F)
    write("bad/truncated_binary.ply", full[:len(full) - 20])
    write("bad/truncated_header.ply", full[:30])
    write("bad/ply_lies_more_vertices.ply", ply_ascii(CUBE_V, CUBE_F).replace("element vertex 8", "element vertex 9"))
    write("bad/ply_lies_fewer_faces.ply", ply_ascii(CUBE_V, CUBE_F).replace("element face 6", "element face 5"))
    write("bad/ply_binary_lies_more_faces.ply", ply_binary(CUBE_V, CUBE_F, fcount=7))
    write("bad/ply_binary_lies_fewer_vertices.ply", ply_binary(CUBE_V, CUBE_F, vcount=7))
    write("bad/ply_2gb_count.ply", ply_binary(CUBE_V, CUBE_F, vcount=2147483648))
    write("bad/ply_binary_big_count.ply", ply_binary(CUBE_V, CUBE_F, vcount=40000000))
    write("bad/ply_index_out_of_range.ply", ply_ascii(CUBE_V, CUBE_F).replace("\n4 4 5 7 6\n", "\n4 4 5 7 8\n"))
    write("bad/ply_face_two_corners.ply", ply_ascii(CUBE_V, CUBE_F).replace("\n4 4 5 7 6\n", "\n2 4 5\n"))
    write("bad/ply_nan.ply", ply_binary([(float("nan"), 0, 0)] + CUBE_V[1:], CUBE_F))
    write("bad/ply_inf.ply", ply_ascii([(float("inf"), 0, 0)] + CUBE_V[1:], CUBE_F))
    write("bad/ply_1e30.ply", ply_binary([(1e30, 0, 0)] + CUBE_V[1:], CUBE_F))
    write("bad/ply_huge_list.ply", ply_binary(CUBE_V, CUBE_F, count_type="i")[:-(4 + 4 * 4)]
          + struct.pack("<i", 1000000000) + b"\0" * 16)
    write("bad/obj_index_zero.obj", obj(CUBE_V, []) + "f 0 1 2\n")
    write("bad/obj_index_negative_out_of_range.obj", obj(CUBE_V, []) + "f -1 -2 -9\n")
    write("bad/obj_index_out_of_range.obj", obj(CUBE_V, []) + "f 1 2 9\n")
    write("bad/obj_face_two_vertices.obj", obj(CUBE_V, []) + "f 1 2\n")
    write("bad/obj_repeated_corner.obj", obj(CUBE_V, []) + "f 1 2 1\n")
    write("bad/obj_nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write("bad/obj_inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n")
    write("bad/obj_1e30.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n")
    write("bad/obj_1e400.obj", "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n")
    write("bad/points_only.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")  # no faces: nothing to shade
    write("bad/obj_two_coordinates.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write("bad/obj_bad_normal_index.obj", obj(CUBE_V, []) + "vn 0 0 1\nf 1//1 2//1 3//2\n")
    write("bad/off_nan.off", off([(0, 0, float("nan"))] + CUBE_V[1:], CUBE_F))
    write("bad/off_1e30.off", off([(0, 0, 1e30)] + CUBE_V[1:], CUBE_F))
    write("bad/off_2gb_count.off", "OFF\n2147483648 1 0\n0 0 0\n")
    write("bad/off_999999999.off", "OFF\n999999999 999999999 0\n0 0 0\n")
    write("bad/off_negative_valence.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n")
    write("bad/off_negative_count.off", "OFF\n-3 1 0\n0 0 0\n")
    write("bad/off_header_lies_more.off", off(CUBE_V, CUBE_F).replace("8 6 0", "8 7 0"))
    write("bad/off_header_lies_fewer.off", off(CUBE_V, CUBE_F).replace("8 6 0", "8 5 0"))
    write("bad/off_face_two_vertices.off", "OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n2 0 1\n")
    write("bad/off_valence_exceeds_line.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000 0 1 2\n")
    write("bad/off_index_out_of_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")
    write("bad/stl_nan.stl", stl_ascii(CUBE_V, CUBE_F).replace("vertex -1 -1 -1", "vertex -1 nan -1", 1))
    write("bad/stl_truncated.stl", stl_ascii(CUBE_V, CUBE_F)[:300])
    write("bad/stl_binary_count_lies.stl", stl_binary(CUBE_V, CUBE_F, count=13))
    b = bytearray(stl_binary(CUBE_V, CUBE_F))
    b[84 + 12:84 + 16] = struct.pack("<f", float("inf"))
    write("bad/stl_binary_inf.stl", bytes(b))
    write("bad/stl_facet_two_vertices.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
          "endloop\nendfacet\nendsolid x\n")
    # A directory named like a mesh file (git keeps it through the file inside).
    write("bad/directory.obj/README", "a directory named like a mesh: `shadelab info` must refuse it\n")


if __name__ == "__main__":
    main()
