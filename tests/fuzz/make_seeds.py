#!/usr/bin/env python3
"""Writes the hand-made seed inputs of tests/fuzz/corpus/ (libFuzzer adds its
own finds there): valid inputs and the malformed cases issue 23 listed."""
import os
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def write(target, name, data):
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    with open(os.path.join(ROOT, target, "seed-" + name), "wb") as out:
        out.write(data if isinstance(data, bytes) else data.encode())


# Run configs.
write("config", "empty", "{}")
write("config", "ring", '{"map": "ring", "robots": 3, "method": "fbr", "seed": 2, "exploration": {"alpha": 0.25}}')
write("config", "team", '{"robots": 5, "team": {"cluster_model": "authors", "merge_compute_s": 1.5}, '
      '"starts": {"poses": [[1, 2, 0], [3, 4, 1.5]]}}')
write("config", "deep", "[" * 100000 + "]" * 100000)
write("config", "duplicate", '{"robots": 2, "robots": 3}')
write("config", "types", '{"robots": "three", "seed": -1, "time_limit_s": 1e400, "lidar": []}')
write("config", "unknown", '{"exploratoin": {"alpha": 2}}')
write("config", "not-json", "robots: 3")

# ROS maps: YAML, NUL, PGM bytes.
YAML = "image: map.pgm\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"


def pgm(width, height, pixels=None, claimed=None):
    w, h = claimed or (width, height)
    body = pixels if pixels is not None else bytes([254] * (width * height))
    return b"P5\n%d %d\n255\n" % (w, h) + body


write("ros_map", "valid", YAML.format(res=0.05).encode() + b"\0" + pgm(8, 6))
write("ros_map", "tiny-resolution", YAML.format(res=1e-9).encode() + b"\0" + pgm(8, 6))
write("ros_map", "huge-resolution", YAML.format(res=1e9).encode() + b"\0" + pgm(8, 6))
write("ros_map", "negative-resolution", YAML.format(res=-0.05).encode() + b"\0" + pgm(8, 6))
write("ros_map", "claims-30000", YAML.format(res=0.05).encode() + b"\0" + pgm(8, 6, claimed=(30000, 30000)))
write("ros_map", "truncated", YAML.format(res=0.05).encode() + b"\0" + pgm(8, 6)[:-10])
write("ros_map", "no-image-key", "resolution: 0.05\norigin: [0, 0, 0]\n\0")
write("ros_map", "yaml-garbage", "image: [unclosed\n\0P5\n")
write("ros_map", "ascii-pgm", YAML.format(res=0.05).encode() + b"\0P2\n2 2\n255\n0 254 254 0\n")

# Map snapshots off the wire: header as fuzz_map_wire.cpp reads it, then data.


def grid(width, height, resolution, selector, data, encoding=b""):
    head = struct.pack("<IIfdddd", width, height, resolution, 0.0, 0.0, 0.0, 1.0) + bytes([selector])
    return head + (encoding + b"\0" if selector == 2 else b"") + data


cells = bytes([0, 100, 255, 0] * 25)
write("map_wire", "zlib-valid", grid(10, 10, 0.05, 0, zlib.compress(cells)))
write("map_wire", "raw-valid", grid(10, 10, 0.05, 1, cells))
write("map_wire", "zlib-garbage", grid(100, 100, 0.05, 0, bytes([0xAB] * 256)))
write("map_wire", "bomb", grid(8192, 8192, 0.05, 0, zlib.compress(bytes([255]) * (8192 * 8192), 9)))
write("map_wire", "claims-1e10", grid(100000, 100000, 0.05, 0, zlib.compress(cells)))
write("map_wire", "wrong-resolution", grid(10, 10, 0.1, 1, cells))
write("map_wire", "png", grid(8, 8, 0.05, 2, cells[:64], b"png"))
write("map_wire", "short-raw", grid(10, 10, 0.05, 1, cells[:50]))
