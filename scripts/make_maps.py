#!/usr/bin/env python3
"""Generates the project's own reference maps in maps/ (deterministically, pure python3).

For each map NAME it writes
  maps/NAME.pgm     occupancy image (binary PGM P5): 0 occupied, 254 free, 205 unknown
  maps/NAME.yaml    ROS map_server description (resolution 0.05 m/px, trinary mode)
  maps/NAME_gt.png  ground truth in the Bormann scoring format: 8-bit grey, 255 = room space,
                    0 elsewhere; door openings are closed by 1-px black lines so every room
                    is its own white region.

Usage: python3 scripts/make_maps.py [OUT_DIR]   (default: maps/ next to this script's folder)
"""
import os
import struct
import sys
import zlib

OCC = 0
FREE = 254
UNKNOWN = 205


class Rng:
    """Small xorshift64* generator, so the output never depends on the Python version."""

    def __init__(self, seed):
        self.state = seed & 0xFFFFFFFFFFFFFFFF or 1

    def next(self):
        x = self.state
        x ^= (x >> 12)
        x ^= (x << 25) & 0xFFFFFFFFFFFFFFFF
        x ^= (x >> 27)
        self.state = x
        return (x * 0x2545F4914F6CDD1D) & 0xFFFFFFFFFFFFFFFF

    def randint(self, lo, hi):
        """Uniform integer in [lo, hi]."""
        return lo + (self.next() >> 11) % (hi - lo + 1)

    def chance(self, p):
        return (self.next() >> 11) / float(1 << 53) < p


class Plan:
    """A map under construction: the occupancy image and its ground truth."""

    def __init__(self, width, height):
        self.w = width
        self.h = height
        self.img = bytearray([UNKNOWN]) * (width * height)
        self.gt = bytearray(width * height)

    def rect(self, buf, x0, y0, x1, y1, value):
        """Fills [x0, x1) x [y0, y1), clipped to the image."""
        x0, x1 = max(0, x0), min(self.w, x1)
        for y in range(max(0, y0), min(self.h, y1)):
            row = y * self.w
            buf[row + x0:row + x1] = bytes([value]) * max(0, x1 - x0)

    def room(self, x0, y0, x1, y1):
        """Free room interior, white in the ground truth."""
        self.rect(self.img, x0, y0, x1, y1, FREE)
        self.rect(self.gt, x0, y0, x1, y1, 255)

    def door_h(self, wall_y0, wall_y1, x0, x1):
        """Opening [x0, x1) through a horizontal wall spanning rows [wall_y0, wall_y1)."""
        self.rect(self.img, x0, wall_y0, x1, wall_y1, FREE)
        self.rect(self.gt, x0, wall_y0, x1, wall_y1, 255)
        mid = (wall_y0 + wall_y1) // 2
        self.rect(self.gt, x0, mid, x1, mid + 1, 0)

    def door_v(self, wall_x0, wall_x1, y0, y1):
        """Opening [y0, y1) through a vertical wall spanning columns [wall_x0, wall_x1)."""
        self.rect(self.img, wall_x0, y0, wall_x1, y1, FREE)
        self.rect(self.gt, wall_x0, y0, wall_x1, y1, 255)
        mid = (wall_x0 + wall_x1) // 2
        self.rect(self.gt, mid, y0, mid + 1, y1, 0)

    def blob(self, cx, cy, radii, rng, gt_too=True):
        """Furniture: union of a few discs around (cx, cy); occupied, and black in the ground truth."""
        discs = [(cx, cy, radii[0])]
        for r in radii[1:]:
            discs.append((cx + rng.randint(-r, r), cy + rng.randint(-r, r), r))
        for (dx, dy, r) in discs:
            for y in range(dy - r, dy + r + 1):
                for x in range(dx - r, dx + r + 1):
                    if 0 <= x < self.w and 0 <= y < self.h and (x - dx) ** 2 + (y - dy) ** 2 <= r * r:
                        i = y * self.w + x
                        if self.img[i] == FREE:
                            self.img[i] = OCC
                            if gt_too:
                                self.gt[i] = 0

    def furniture_rect(self, x0, y0, x1, y1):
        for y in range(y0, y1):
            for x in range(x0, x1):
                i = y * self.w + x
                if self.img[i] == FREE:
                    self.img[i] = OCC
                    self.gt[i] = 0


def office():
    """About 40 x 25 m: eight rooms and a hall on both sides of a 2 m corridor."""
    p = Plan(800, 500)
    # Building shell: everything between the outer walls starts as wall, rooms are carved out.
    p.rect(p.img, 12, 24, 788, 476, OCC)
    # Corridor, 40 px = 2 m, between a 0.2 m (top) and a 0.15 m (bottom) wall.
    p.room(17, 232, 783, 272)
    # Top row (rows 29..228): A, B, C1/C2, hall, D; partition walls 0.15-0.25 m.
    p.room(17, 29, 157, 228)    # A
    p.room(161, 29, 297, 228)   # B
    p.room(300, 29, 436, 110)   # C1 (inner office, reached through C2)
    p.room(300, 114, 436, 228)  # C2
    p.room(441, 29, 640, 228)   # hall, 10 x 10 m
    p.room(644, 29, 783, 228)   # D
    # Bottom row (rows 275..471): E, F, G, H.
    p.room(17, 275, 217, 471)   # E
    p.room(221, 275, 341, 471)  # F
    p.room(345, 275, 585, 471)  # G (meeting room, two doors)
    p.room(589, 275, 783, 471)  # H
    # Doors 0.8-1.0 m (16-20 px).
    for (x0, x1) in [(100, 118), (230, 246), (360, 380), (470, 488), (600, 618), (700, 717)]:
        p.door_h(228, 232, x0, x1)
    for (x0, x1) in [(60, 78), (270, 288), (400, 420), (540, 556), (650, 669)]:
        p.door_h(272, 275, x0, x1)
    p.door_v(157, 161, 60, 78)     # A <-> B
    p.door_h(110, 114, 320, 338)   # C1 <-> C2
    return p


def ragged(p, rng, bump, dent):
    """Makes walls slightly ragged: free cells next to a wall become wall (bump), wall cells next to free become
    free (dent). Decided on a snapshot so the changes do not cascade."""
    w, h = p.w, p.h
    snap = bytes(p.img)
    for y in range(1, h - 1):
        for x in range(1, w - 1):
            i = y * w + x
            v = snap[i]
            n = (snap[i - 1], snap[i + 1], snap[i - w], snap[i + w])
            if v == FREE and OCC in n and rng.chance(bump):
                p.img[i] = OCC
            elif v == OCC and FREE in n and rng.chance(dent):
                # Only dent walls at least 3 px thick here, so a dent never opens a hole by itself.
                if snap[i - 1] == OCC and snap[i + 1] == OCC or snap[i - w] == OCC and snap[i + w] == OCC:
                    p.img[i] = FREE


def cluttered():
    """About 30 x 22.5 m: a vertical corridor, an L-shaped room, furniture, sensor noise, ragged walls, holes."""
    rng = Rng(20261214)
    p = Plan(600, 450)
    p.rect(p.img, 10, 15, 590, 435, OCC)
    p.room(272, 20, 310, 430)  # corridor, 38 px = 1.9 m
    # Left side.
    p.room(15, 20, 268, 180)   # L1
    # L2: L-shaped, the lower right corner is the small room S.
    p.room(15, 184, 268, 316)
    p.room(15, 316, 146, 430)
    p.room(150, 320, 268, 430)  # S
    # Right side.
    p.room(314, 20, 585, 150)   # R1
    p.room(314, 154, 450, 430)  # R2
    p.room(454, 154, 585, 300)  # R3
    p.room(454, 304, 585, 430)  # R4
    # Doors.
    p.door_v(268, 272, 90, 108)    # L1
    p.door_v(268, 272, 230, 248)   # L2
    p.door_v(268, 272, 360, 378)   # S
    p.door_v(310, 314, 60, 78)     # R1
    p.door_v(310, 314, 250, 268)   # R2
    p.door_v(450, 454, 200, 218)   # R2 <-> R3
    p.door_v(450, 454, 370, 388)   # R2 <-> R4
    # Furniture: shelves along walls, tables, round tables, irregular blobs.
    p.furniture_rect(15, 30, 27, 150)      # shelf in L1
    p.furniture_rect(80, 60, 180, 100)     # table in L1
    p.furniture_rect(330, 24, 560, 36)     # shelf in R1
    p.furniture_rect(360, 80, 420, 120)    # desk in R1
    p.furniture_rect(480, 70, 540, 110)    # desk in R1
    p.furniture_rect(470, 330, 570, 345)   # bench in R4
    p.furniture_rect(160, 400, 260, 426)   # cabinet in S
    p.blob(80, 240, [14, 8, 8], rng)       # L2
    p.blob(200, 260, [10, 6], rng)         # L2
    p.blob(60, 380, [12, 7, 7], rng)       # L2, lower leg
    p.blob(380, 220, [16, 10, 9], rng)     # R2
    p.blob(400, 360, [12], rng)            # R2, round table
    p.blob(520, 220, [18, 8], rng)         # R3
    p.blob(520, 390, [9, 6], rng)          # R4
    ragged(p, rng, bump=0.06, dent=0.04)
    # Missing wall pixels: 1-px holes right through a wall (laser passing a gap, seen through glass).
    for (x, y) in [(100, 180), (101, 180), (100, 181), (100, 182), (100, 183)]:
        p.img[y * p.w + x] = FREE
    for (x, y0, y1) in [(450, 170, 171), (310, 300, 301), (146, 350, 351)]:
        for y in range(y0, y1):
            for xx in range(x, x + 4):
                p.img[y * p.w + xx] = FREE
    for xx in range(590 - 5, 590):  # one hole through the outer wall
        p.img[120 * p.w + xx] = FREE
    # Sensor noise: obstacle specks of 1-3 px inside free space (ground truth keeps them as room space),
    # a few unknown specks, and a few free specks outside the building.
    for _ in range(160):
        x, y = rng.randint(16, 584), rng.randint(21, 429)
        sw, sh = rng.randint(1, 3), rng.randint(1, 2)
        for yy in range(y, y + sh):
            for xx in range(x, x + sw):
                if p.img[yy * p.w + xx] == FREE:
                    p.img[yy * p.w + xx] = OCC
    for _ in range(25):
        x, y = rng.randint(16, 584), rng.randint(21, 429)
        for yy in range(y, y + 2):
            for xx in range(x, x + 2):
                if p.img[yy * p.w + xx] == FREE:
                    p.img[yy * p.w + xx] = UNKNOWN
    for _ in range(30):
        x, y = rng.randint(0, 599), rng.randint(0, 449)
        if p.img[y * p.w + x] == UNKNOWN and p.gt[y * p.w + x] == 0 and not (10 <= x < 590 and 15 <= y < 435):
            p.img[y * p.w + x] = FREE
    return p


def write_pgm(path, w, h, data):
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h))
        f.write(bytes(data))


def png_chunk(kind, payload):
    body = kind + payload
    return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def write_png_grey8(path, w, h, data):
    raw = bytearray()
    for y in range(h):
        raw.append(0)  # filter type None
        raw += data[y * w:(y + 1) * w]
    png = b"\x89PNG\r\n\x1a\n"
    png += png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
    png += png_chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    png += png_chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def write_yaml(path, image, origin):
    with open(path, "w") as f:
        f.write("image: %s\n" % image)
        f.write("resolution: 0.05\n")
        f.write("origin: [%.1f, %.1f, 0.0]\n" % origin)
        f.write("negate: 0\n")
        f.write("occupied_thresh: 0.65\n")
        f.write("free_thresh: 0.196\n")
        f.write("mode: trinary\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "maps")
    os.makedirs(out, exist_ok=True)
    for name, make, origin in [("office", office, (-5.0, -3.0)), ("cluttered", cluttered, (-2.0, -1.5))]:
        p = make()
        write_pgm(os.path.join(out, name + ".pgm"), p.w, p.h, p.img)
        write_yaml(os.path.join(out, name + ".yaml"), name + ".pgm", origin)
        write_png_grey8(os.path.join(out, name + "_gt.png"), p.w, p.h, p.gt)
        print("wrote %s (%dx%d)" % (os.path.join(out, name), p.w, p.h))


if __name__ == "__main__":
    main()
