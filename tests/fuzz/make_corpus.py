#!/usr/bin/python3
"""Writes the fuzz seed corpus (tests/fuzz/corpus/TARGET/) from the shipped
samples and the bad-input cases of the test suite. Deterministic: running it
again rewrites the same bytes. Usage: tests/fuzz/make_corpus.py [ROOT]"""
import json
import os
import struct
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
out = os.path.join(root, "tests", "fuzz", "corpus")


def put(target, name, data):
    os.makedirs(os.path.join(out, target), exist_ok=True)
    with open(os.path.join(out, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def lzf_decompress(src, size):
    """LZF (the PCD binary_compressed codec), decoder only."""
    dst, i = bytearray(), 0
    while i < len(src):
        ctrl = src[i]
        i += 1
        if ctrl < 32:
            dst += src[i:i + ctrl + 1]
            i += ctrl + 1
        else:
            n = ctrl >> 5
            if n == 7:
                n += src[i]
                i += 1
            ref = len(dst) - ((ctrl & 0x1f) << 8) - src[i] - 1
            i += 1
            for k in range(n + 2):
                dst.append(dst[ref + k])
    assert len(dst) == size
    return bytes(dst)


def lzf_literal(raw):
    """Valid LZF made of literal runs only."""
    out_ = bytearray()
    for k in range(0, len(raw), 32):
        chunk = raw[k:k + 32]
        out_.append(len(chunk) - 1)
        out_ += chunk
    return bytes(out_)


def lzf_prefix(stream, limit):
    """The longest prefix of an LZF stream made of whole operations within
    limit bytes, and the size it decodes to."""
    i = size = 0
    while i < len(stream):
        ctrl = stream[i]
        if ctrl < 32:
            step, out_ = 1 + ctrl + 1, ctrl + 1
        else:
            n = ctrl >> 5
            step = 3 if n == 7 else 2
            out_ = (n + stream[i + 1] if n == 7 else n) + 2
        if i + step > limit:
            break
        i += step
        size += out_
    return stream[:i], size


def lzf_seed(stream, size):
    """An input of the lzf fuzz target: the expected size (as the target reads it), then the stream."""
    return struct.pack("<I", size - 1) + stream


def read_sample_xyz(path, limit):
    """x, y, z of `limit` finite points spread over of a binary_compressed sample (fields x y z ...)."""
    data = open(path, "rb").read()
    header_end = data.index(b"DATA binary_compressed\n") + len(b"DATA binary_compressed\n")
    header = data[:header_end].decode()
    fields = next(l for l in header.splitlines() if l.startswith("FIELDS")).split()[1:]
    n = int(next(l for l in header.splitlines() if l.startswith("POINTS")).split()[1])
    packed, raw = struct.unpack("<II", data[header_end:header_end + 8])
    cols = lzf_decompress(data[header_end + 8:header_end + 8 + packed], raw)
    col = {f: struct.unpack("<%df" % n, cols[4 * n * k:4 * n * (k + 1)]) for k, f in enumerate(fields)}
    pts = [(col["x"][i], col["y"][i], col["z"][i]) for i in range(n) if col["z"][i] == col["z"][i]]
    step = max(1, len(pts) // limit)
    return pts[::step][:limit], data


def pcd_header(fields, size, type_, n, data, width=None, height=1):
    return ("# .PCD v0.7\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT %d\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n" %
            (" ".join(fields), " ".join(size), " ".join(type_), " ".join("1" for _ in fields),
             width if width is not None else n, height, n, data))


def main():
    objects = os.path.join(root, "data", "samples", "objects")
    pts, whole = read_sample_xyz(os.path.join(objects, "apple_on_side.pcd"), 300)
    xyz = ("x", "y", "z")
    n = len(pts)

    # PCD: a shipped file as it is, and the same points in every encoding.
    put("pcd", "sample_binary_compressed.pcd", whole)
    put("pcd", "ascii.pcd", pcd_header(xyz, "444", "FFF", n, "ascii") +
        "".join("%.6g %.6g %.6g\n" % p for p in pts))
    binary = b"".join(struct.pack("<3f", *p) for p in pts)
    put("pcd", "binary.pcd", pcd_header(xyz, "444", "FFF", n, "binary").encode() + binary)
    cols = b"".join(struct.pack("<%df" % n, *[p[a] for p in pts]) for a in range(3))
    lit = lzf_literal(cols)
    put("pcd", "literal_compressed.pcd",
        pcd_header(xyz, "444", "FFF", n, "binary_compressed").encode() + struct.pack("<II", len(lit), len(cols)) + lit)
    grid = pts[:20 * 15]
    put("pcd", "organized_rgb_label.pcd",
        pcd_header(("x", "y", "z", "rgb", "label"), ("4", "4", "4", "4", "4"), "FFFFU", len(grid), "binary",
                   20, 15).encode() +
        b"".join(struct.pack("<3fII", *p, 0xff8040, i % 3) for i, p in enumerate(grid)))
    put("pcd", "double_xyz.pcd", pcd_header(xyz, "888", "FFF", 50, "binary").encode() +
        b"".join(struct.pack("<3d", *p) for p in pts[:50]))
    put("pcd", "nan_organized.pcd", pcd_header(xyz, "444", "FFF", 4, "ascii", 2, 2) +
        "nan nan nan\n0 0 1\nnan nan nan\n0.1 0 1\n")
    # The bad inputs of tests/test_io.cpp and tests/test_cli.cpp.
    put("pcd", "huge_header.pcd", pcd_header(xyz, "444", "FFF", 10**9, "binary").encode() + bytes(1000))
    put("pcd", "truncated.pcd", pcd_header(xyz, "444", "FFF", n, "binary").encode() + binary[:len(binary) // 2])
    put("pcd", "lying_sizes.pcd", pcd_header(xyz, "444", "FFF", 5, "binary_compressed").encode() +
        struct.pack("<II", 4000000, 4000000) + b"\x01ab")
    put("pcd", "negative.pcd", pcd_header(xyz, "444", "FFF", 1, "ascii").replace("POINTS 1", "POINTS -5") + "1 2 3\n")
    put("pcd", "no_xyz.pcd", pcd_header(("a", "b"), "44", "FF", 1, "ascii") + "1 2\n")
    put("pcd", "header_only.pcd", "VERSION 0.7\nFIELDS x y z\n")

    # PLY: ascii, both binary byte orders, with faces and colours.
    def ply_header(fmt, count, extra=""):
        return ("ply\nformat %s 1.0\ncomment fuzz seed\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\n%send_header\n" % (fmt, count, extra))
    put("ply", "ascii.ply", ply_header("ascii", n) + "".join("%.6g %.6g %.6g\n" % p for p in pts))
    put("ply", "binary_le.ply", ply_header("binary_little_endian", n).encode() + binary)
    put("ply", "binary_be.ply", ply_header("binary_big_endian", n).encode() +
        b"".join(struct.pack(">3f", *p) for p in pts))
    colour = "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    put("ply", "colour_faces.ply",
        ply_header("binary_little_endian", 4, colour + "element face 2\nproperty list uchar int vertex_indices\n")
        .replace("end_header", "end_header").encode() +
        b"".join(struct.pack("<3f3B", *p, 200, 100, 50) for p in pts[:4]) +
        struct.pack("<B3i", 3, 0, 1, 2) + struct.pack("<B3i", 3, 1, 2, 3))
    put("ply", "double.ply", ply_header("ascii", 2).replace("float", "double") + "1 2 3\n4 5 6\n")
    put("ply", "crlf.ply", ply_header("ascii", 2).replace("\n", "\r\n") + "1 2 3\r\n-1e-3 +5 nan\r\n")
    put("ply", "truncated.ply", ply_header("binary_little_endian", n).encode() + binary[:100])
    put("ply", "no_vertex.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n")
    put("ply", "huge.ply", ply_header("binary_little_endian", 10**9).encode() + bytes(100))

    # Configuration: the documents we ship, then --set lines after an empty line.
    config_dir = os.path.join(root, "config")
    for name in sorted(os.listdir(config_dir)):
        if name.endswith(".json"):
            put("config", name, open(os.path.join(config_dir, name), "rb").read())
    hands = os.path.join(config_dir, "hands")
    for name in sorted(os.listdir(hands)):
        put("config", "hand_" + name, open(os.path.join(hands, name), "rb").read())
    put("config", "sets.txt", '{}\n\ntable.seed=7\ngrasp.w1=2.5\nhand.profile=robotiq-2f-85\n'
        'arm.T_base_camera=[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]\ncrop.max_z_m=1e308\ninput.frame=zup\n')
    put("config", "bad_sets.txt", '{"grasp": {"w1": "x"}}\n\ngrasp.w1=-1\nnope=1\n=3\ncrop.min_z_m=nan\n')

    # References: every accepted form and some refused ones.
    for name, text in [("line.txt", "0.01,0.02,0.5,0.05,0.02,0.5\n"), ("blanks.txt", "0 0 1  0.1 0 1"),
                       ("array.json", "[[0,0,1],[0.1,0,1]]"),
                       ("object.json", '{"contacts": [[0,0,1],[0.1,0,1]]}'),
                       ("five.txt", "1,2,3,4,5"), ("nan.txt", "nan,0,1,0,0,1"), ("word.txt", "a b c d e f")]:
        put("reference", name, text)

    # LZF: the start of the shipped sample's compressed block, literals only,
    # and a run made by a back-reference one byte behind.
    block = whole[whole.index(b"DATA binary_compressed\n") + len(b"DATA binary_compressed\n") + 8:]
    stream, size = lzf_prefix(block, 4096)
    put("lzf", "sample_prefix", lzf_seed(stream, size))
    put("lzf", "literals", lzf_seed(lzf_literal(bytes(range(100))), 100))
    put("lzf", "run_of_one_byte", lzf_seed(bytes([0, 7, 0xe0, 40, 0]), 1 + 49))
    put("lzf", "short_refs", lzf_seed(bytes([3, 1, 2, 3, 4, 0x20, 3, 0x40, 1]), 4 + 3 + 4))

    # Whole method: the sample's points in each encoding of targets.cpp.
    put("grasp", "floats_sample", bytes([0x00, 0x00]) + b"".join(struct.pack("<3f", *p) for p in pts))
    cx = sum(p[0] for p in pts) / n
    cy = max(p[1] for p in pts)
    cz = sum(p[2] for p in pts) / n
    def q(v, step):
        return max(-126, min(126, int(round(v / step))))
    on_table = bytes([0x03, 0x40]) + b"".join(
        struct.pack("<3b", q(p[0] - cx, 0.002), q(p[1] - cy, 0.001), q(p[2] - cz, 0.002)) for p in pts)
    put("grasp", "on_table_sample", on_table)
    put("grasp", "on_table_organized_allegro", bytes([0x07, 0x4e]) + on_table[2:])
    put("grasp", "on_table_robotiq_specials", bytes([0x93, 0xc0]) + on_table[2:] + b"\x80\x80\x80\x7f\x00\x81")
    put("grasp", "int16_line", bytes([0x02, 0x40]) + b"".join(struct.pack("<3h", 10 * i, 0, 0) for i in range(300)))
    put("grasp", "int8_plane", bytes([0x41, 0x40]) +
        b"".join(struct.pack("<3b", i, j, 0) for i in range(-10, 10) for j in range(-10, 10)))
    put("grasp", "two_points", bytes([0x41, 0x40]) + struct.pack("<6b", 0, 0, 0, 5, 0, 0))

    ros_corpus()


def pointcloud2_bytes(width, height, fields, point_step, data, bigendian=False, frame=b"camera"):
    """A sensor_msgs/PointCloud2 in ROS 1's serialization (little-endian, uint32 lengths)."""
    out = struct.pack("<III", 7, 100, 0) + struct.pack("<I", len(frame)) + frame
    out += struct.pack("<III", height, width, len(fields))
    for name, offset, datatype, count in fields:
        out += struct.pack("<I", len(name)) + name + struct.pack("<IBI", offset, datatype, count)
    out += struct.pack("<BII", int(bigendian), point_step, point_step * width)
    return out + struct.pack("<I", len(data)) + data + b"\x00"


def ros_corpus():
    xyz = [(b"x", 0, 7, 1), (b"y", 4, 7, 1), (b"z", 8, 7, 1)]
    pts = b"".join(struct.pack("<4f", 0.01 * k, -0.01 * k, 0.5, 0.0) for k in range(12))
    put("pointcloud2", "padded_4x3", pointcloud2_bytes(4, 3, xyz, 16, pts))
    f64 = b"".join(struct.pack("<ddd", 0.5, 0.01 * k, -0.01 * k) for k in range(5))
    put("pointcloud2", "float64_zxy", pointcloud2_bytes(5, 1, [(b"z", 0, 8, 1), (b"x", 8, 8, 1), (b"y", 16, 8, 1)],
                                                       24, f64))
    put("pointcloud2", "bigendian", pointcloud2_bytes(2, 1, xyz, 12, struct.pack(">6f", 1, 2, 3, 4, 5, 6), True))
    put("pointcloud2", "claims_huge", pointcloud2_bytes(0xFFFF, 0xFFFF, xyz, 16, pts))
    # tests/io/data/three_clouds.bag (python3-rosbag) whole and cut inside its second chunk.
    bag = open(os.path.join(root, "tests", "io", "data", "three_clouds.bag"), "rb").read()
    put("rosbag", "three_clouds", bag)
    put("rosbag", "three_clouds_cut", bag[:len(bag) // 2])
    for kind in ("lz4", "bz2"):
        packed = open(os.path.join(root, "tests", "io", "data", "three_clouds_%s.bag" % kind), "rb").read()
        put("rosbag", "three_clouds_" + kind, packed)
        put("rosbag", "three_clouds_%s_cut" % kind, packed[:len(packed) // 2])


if __name__ == "__main__":
    main()
