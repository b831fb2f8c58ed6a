#!/usr/bin/env python3
"""Writes the libFuzzer seed corpus under tests/fuzz/corpus/ (deterministic; python3 standard library only).

    python3 tests/fuzz/make_corpus.py

corpus/map_image/: one option byte (bit 0 negate, bit 1/2 thresholds) + image bytes for decodeMapImage.
corpus/pipeline/:  small map images (two rooms and a door, a corridor, clutter) for the whole pipeline.
corpus/map_yaml/:  ROS map_server YAML naming the fixture image map.pgm written by the target.
corpus/config/:    configuration YAML mirroring ag::Params.
Files named crash_* are inputs that once crashed a target (kept as seeds and replayed by ctest); this script
leaves them alone.
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus")


def png(width, height, colour_type, bit_depth, rows, claimed=None):
    """rows: list of bytes objects (one scanline each, without filter byte); claimed: (w, h) for the header."""
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + r for r in rows)
    cw, ch = claimed if claimed else (width, height)
    ihdr = struct.pack(">IIBBBBB", cw, ch, bit_depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def pgm(width, height, pixels, maxval=255):
    head = b"P5\n%d %d\n%d\n" % (width, height, maxval)
    if maxval > 255:
        return head + b"".join(struct.pack(">H", v) for v in pixels)
    return head + bytes(pixels)


def two_rooms(width=40, height=24, door=(5, 9)):
    """Two rooms split by a wall with a door; 0 occupied, 254 free, 205 unknown outside."""
    px = []
    for r in range(height):
        for c in range(width):
            border = r in (0, height - 1) or c in (0, width - 1)
            wall = c == width // 2 and not (door[0] <= r < door[1])
            px.append(0 if (border or wall) else 254)
    return px


def corridor(width=48, height=30):
    px = []
    for r in range(height):
        for c in range(width):
            in_corr = 12 <= r < 18
            room_top = r < 12 and (c % 16) not in (0, 15) and r > 1
            door_top = r == 11 and (c % 16) in (6, 7, 8)
            wall = (r in (11, 18) and not door_top) or (r < 12 and (c % 16) in (0, 15)) or r in (1, 29)
            free = (in_corr or room_top or door_top) and not wall
            px.append(254 if free else 0)
    return px


def clutter(width=36, height=36):
    px = two_rooms(width, height, (10, 16))
    for (c, r) in [(5, 5), (6, 5), (25, 25), (8, 20), (9, 20), (9, 21), (28, 8)]:
        px[r * width + c] = 0
    for (c, r) in [(3, 30), (30, 3)]:
        px[r * width + c] = 205
    return px


def write(sub, name, data):
    d = os.path.join(OUT, sub)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def main():
    w, h = 40, 24
    rooms = two_rooms(w, h)
    rows8 = [bytes(rooms[r * w:(r + 1) * w]) for r in range(h)]
    images = {
        "pgm_p5.pgm": pgm(w, h, rooms),
        "pgm_p5_16bit.pgm": pgm(w, h, [v * 257 for v in rooms], 65535),
        "pgm_p2.pgm": (b"P2\n# ascii\n%d %d\n255\n" % (w, h)) + " ".join(map(str, rooms)).encode() + b"\n",
        "png_grey.png": png(w, h, 0, 8, rows8),
        "png_grey16.png": png(w, h, 0, 16, [b"".join(struct.pack(">H", v * 257) for v in row) for row in rows8]),
        "png_grey_alpha.png": png(w, h, 4, 8, [bytes(x for v in row for x in (v, 255 if v else 0)) for row in rows8]),
        "png_rgb.png": png(w, h, 2, 8, [bytes(x for v in row for x in (v, v, v)) for row in rows8]),
        "png_rgba.png": png(w, h, 6, 8, [bytes(x for v in row for x in (v, v, v, 255)) for row in rows8]),
        "png_1x1.png": png(1, 1, 0, 8, [b"\xfe"]),
        "pgm_1x1.pgm": pgm(1, 1, [254]),
        "png_truncated.png": png(w, h, 0, 8, rows8)[:60],
        "png_huge_header.png": png(w, h, 0, 8, rows8, claimed=(100000, 100000)),
        "pgm_huge_header.pgm": b"P5\n100000 100000\n255\n" + bytes(rooms),
        "text.png": b"this is not an image\n",
        "pbm_p1.pbm": (b"P1\n%d %d\n" % (w, h)) + "".join("1" if v == 0 else "0" for v in rooms).encode() + b"\n",
        "pbm_p4.pbm": (b"P4\n%d %d\n" % (w, h)) + b"".join(
            bytes(sum(0x80 >> k for k in range(8) if c + k < w and rooms[r * w + c + k] == 0) for c in range(0, w, 8))
            for r in range(h)),
        "ppm_p3.ppm": (b"P3\n%d %d\n255\n" % (w, h)) + " ".join("%d %d %d" % (v, v, v) for v in rooms).encode(),
        "ppm_p6.ppm": (b"P6\n%d %d\n255\n" % (w, h)) + bytes(x for v in rooms for x in (v, v, v)),
    }
    for i, (name, data) in enumerate(sorted(images.items())):
        write("map_image", name, bytes([i % 8]) + data)

    write("pipeline", "two_rooms.pgm", pgm(w, h, rooms))
    write("pipeline", "corridor.pgm", pgm(48, 30, corridor()))
    write("pipeline", "clutter.pgm", pgm(36, 36, clutter()))
    write("pipeline", "all_free.pgm", pgm(16, 16, [254] * 256))
    write("pipeline", "all_occupied.pgm", pgm(16, 16, [0] * 256))
    write("pipeline", "two_rooms.png", png(w, h, 0, 8, rows8))

    yamls = {
        "full.yaml": "image: map.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
                     "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
        "minimal.yaml": "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
        "negate.yaml": "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 1\n",
        "scale.yaml": "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: scale\n",
        "raw.yaml": "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: raw\n",
        "flow.yaml": "{image: map.pgm, resolution: 0.05, origin: [0.5, 0.5, 1.57], occupied_thresh: 0.9, "
                     "free_thresh: 0.1}\n",
        "missing_image.yaml": "image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n",
        "bad_resolution.yaml": "image: map.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n",
        "nan_resolution.yaml": "image: map.pgm\nresolution: .nan\norigin: [0, 0, 0]\n",
        "crossed.yaml": "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.1\nfree_thresh: 0.9\n",
        "types.yaml": "image: [map.pgm]\nresolution: fast\norigin: 3\n",
    }
    for name, text in yamls.items():
        write("map_yaml", name, text)

    configs = {
        "full.yaml": "map:\n  default_resolution_m: 0.05\n  occupied_thresh: 0.65\n  free_thresh: 0.196\n"
                     "  unknown_is_obstacle: true\npreprocess:\n  speck_max_area_m2: 0.05\nvoronoi:\n"
                     "  clearance_m: 0.15\n  dead_end_rounds: 3\nrooms:\n  door_width_m: 1.0\n"
                     "  corridor_width_m: 1.8\nareas:\n  min_area_m2: 0.5\n  split_corridors: false\n"
                     "plan:\n  robot_radius_m: 0.2\n  shorten: true\n",
        "one.yaml": "voronoi: {clearance_m: 0.2}\n",
        "empty.yaml": "",
        "unknown_key.yaml": "voronoi:\n  clearence_m: 0.2\n",
        "unknown_stage.yaml": "render:\n  dpi: 300\n",
        "out_of_range.yaml": "rooms:\n  neck_ratio: 1.5\n",
        "wrong_type.yaml": "voronoi:\n  dead_end_rounds: many\n",
        "bool.yaml": "areas:\n  split_corridors: yes\n",
        "not_a_map.yaml": "- a\n- b\n",
        "nested.yaml": "rooms:\n  door_width_m: {a: 1}\n",
    }
    for name, text in configs.items():
        write("config", name, text)


if __name__ == "__main__":
    main()
