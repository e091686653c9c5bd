#!/usr/bin/env python3
"""Writes the project's own sample models, samples/models/*.obj + .mtl, for `capriccio render`.

Three scenes in metres, Y up (the OBJ habit), each material named as an architect would:
  city.obj       a town of extruded footprints (rectangles, L-shapes, polygonal towers) on streets,
                 after the paper's London scene;
  courtyard.obj  a cloister: an arcade of columns and round arches around a paved court;
  interior.obj   a room with a window and a door, a table, chairs and shelves.
Deterministic (a fixed seed): run it again and the files are the same.
"""
import math
import os
import random
import sys


class Obj:
    def __init__(self):
        self.v, self.vt, self.lines = [], [], []
        self.material = None

    def group(self, name, material):
        self.lines.append(f"o {name}")
        self.lines.append(f"usemtl {material}")

    def vertex(self, x, y, z):
        """World (x east, y north, z up) -> OBJ (x, z, -y): Y up."""
        self.v.append((x, z, -y))
        return len(self.v)

    def face(self, points, uv_scale=1.0, uvs=None):
        """A planar polygon of world points, counter-clockwise seen from outside; its texture
        coordinates are the points in the plane, in metres times `uv_scale`."""
        ids = [self.vertex(*p) for p in points]
        if uvs is None:
            n = normal(points)
            a = (1, 0, 0) if abs(n[2]) > 0.9 else (0, 0, 1)  # roofs: east; walls: up
            u = cross(a, n) if abs(n[2]) > 0.9 else cross(n, a)
            u = norm(u)
            w = cross(n, u)
            uvs = [(dot(p, u) * uv_scale, dot(p, w) * uv_scale) for p in points]
        tids = []
        for t in uvs:
            self.vt.append(t)
            tids.append(len(self.vt))
        self.lines.append("f " + " ".join(f"{i}/{t}" for i, t in zip(ids, tids)))

    def box(self, x0, y0, z0, x1, y1, z1, uv=1.0):
        self.prism([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], z0, z1, uv)

    def prism(self, footprint, z0, z1, uv=1.0, top=True, bottom=True):
        """A footprint (counter-clockwise, seen from above) extruded from z0 to z1."""
        n = len(footprint)
        for i in range(n):
            (ax, ay), (bx, by) = footprint[i], footprint[(i + 1) % n]
            self.face([(ax, ay, z0), (bx, by, z0), (bx, by, z1), (ax, ay, z1)], uv)
        if top:
            self.face([(x, y, z1) for x, y in footprint], uv)
        if bottom:
            self.face([(x, y, z0) for x, y in reversed(footprint)], uv)

    def write(self, path, materials):
        base = os.path.splitext(os.path.basename(path))[0]
        with open(path, "w") as f:
            f.write(f"# {base}: written by scripts/make-sample-models.py; metres, Y up\n")
            f.write(f"mtllib {base}.mtl\n")
            for x, y, z in self.v:
                f.write(f"v {x:.4f} {y:.4f} {z:.4f}\n")
            for u, v in self.vt:
                f.write(f"vt {u:.4f} {v:.4f}\n")
            f.write("\n".join(self.lines) + "\n")
        with open(os.path.splitext(path)[0] + ".mtl", "w") as f:
            f.write(f"# materials of {base}.obj: diffuse colours, scene-linear\n")
            for name, kd in materials.items():
                f.write(f"newmtl {name}\nKd {kd[0]:.3f} {kd[1]:.3f} {kd[2]:.3f}\nillum 1\n\n")


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    length = math.sqrt(dot(a, a)) or 1.0
    return (a[0] / length, a[1] / length, a[2] / length)


def normal(points):
    n = [0.0, 0.0, 0.0]
    for i, p in enumerate(points):  # Newell's method: any planar polygon, convex or not
        q = points[(i + 1) % len(points)]
        n[0] += (p[1] - q[1]) * (p[2] + q[2])
        n[1] += (p[2] - q[2]) * (p[0] + q[0])
        n[2] += (p[0] - q[0]) * (p[1] + q[1])
    return norm(n)


def city(path):
    rng = random.Random(1851)
    o = Obj()
    block, street = 40.0, 12.0
    o.group("ground", "Asphalt")
    size = 4 * block + 5 * street
    o.face([(0, 0, 0), (size, 0, 0), (size, size, 0), (0, size, 0)], 0.1)
    count = 0
    for bx in range(4):
        for by in range(4):
            x0, y0 = street + bx * (block + street), street + by * (block + street)
            o.group(f"pavement_{bx}_{by}", "Pavement")
            o.box(x0 - 2, y0 - 2, 0, x0 + block + 2, y0 + block + 2, 0.15, 0.5)
            # Each block: four plots, each a rectangle, an L or a polygonal tower.
            for px in range(2):
                for py in range(2):
                    count += 1
                    cx, cy = x0 + px * block / 2, y0 + py * block / 2
                    w = block / 2 - 2
                    kind = rng.choice(["rect", "rect", "ell", "tower"])
                    h = rng.choice([9, 12, 15, 18, 21]) + (18 if kind == "tower" else 0)
                    mat = rng.choice(["Brick", "Portland stone", "Stucco"])
                    o.group(f"building_{count}", mat)
                    if kind == "rect":
                        d = rng.uniform(0.55, 1.0) * w
                        fp = [(cx + 1, cy + 1), (cx + 1 + w, cy + 1), (cx + 1 + w, cy + 1 + d),
                              (cx + 1, cy + 1 + d)]
                    elif kind == "ell":
                        a, b = w * 0.45, w * 0.5
                        fp = [(cx + 1, cy + 1), (cx + 1 + w, cy + 1), (cx + 1 + w, cy + 1 + a),
                              (cx + 1 + b, cy + 1 + a), (cx + 1 + b, cy + 1 + w),
                              (cx + 1, cy + 1 + w)]
                    else:
                        sides = rng.choice([6, 8])
                        r = w / 2
                        fp = [(cx + 1 + r + r * math.cos(2 * math.pi * k / sides),
                               cy + 1 + r + r * math.sin(2 * math.pi * k / sides))
                              for k in range(sides)]
                    o.prism(fp, 0.15, h, 0.25, top=False, bottom=False)
                    o.group(f"roof_{count}", "Lead roof")
                    o.face([(x, y, h) for x, y in fp], 0.25)
    o.write(path, {"Asphalt": (0.09, 0.09, 0.10), "Pavement": (0.45, 0.44, 0.42),
                   "Brick": (0.42, 0.18, 0.11), "Portland stone": (0.72, 0.69, 0.62),
                   "Stucco": (0.80, 0.76, 0.66), "Lead roof": (0.30, 0.32, 0.35)})


def arch(o, x0, x1, y, z_spring, depth, z_top, segments=12):
    """A round arch between columns at x0 and x1 in the plane y..y+depth: the wall above the
    opening up to z_top, as a ring of quads (front, back and soffit)."""
    r = (x1 - x0) / 2
    cx = x0 + r
    for k in range(segments):
        a0 = math.pi * k / segments
        a1 = math.pi * (k + 1) / segments
        p0 = (cx + r * math.cos(a0), z_spring + r * math.sin(a0))
        p1 = (cx + r * math.cos(a1), z_spring + r * math.sin(a1))
        # the spandrel: from the curve up to z_top
        q0, q1 = (p0[0], z_top), (p1[0], z_top)
        for yy, flip in ((y, False), (y + depth, True)):
            quad = [(p0[0], yy, p0[1]), (p1[0], yy, p1[1]), (q1[0], yy, q1[1]),
                    (q0[0], yy, q0[1])]
            o.face(list(reversed(quad)) if not flip else quad, 0.5)
        # soffit (the underside of the arch)
        o.face([(p0[0], y, p0[1]), (p0[0], y + depth, p0[1]), (p1[0], y + depth, p1[1]),
                (p1[0], y, p1[1])], 0.5)


def courtyard(path):
    o = Obj()
    side, bay, depth = 36.0, 4.0, 4.0
    o.group("court_floor", "Paving")
    o.face([(-10, -10, 0), (side + 10, -10, 0), (side + 10, side + 10, 0), (-10, side + 10, 0)],
           0.5)
    bays = int(side / bay)
    col_r, z_spring = 0.35, 3.6
    z_top = z_spring + bay / 2 + 0.6
    n = 0
    # Four arcades, each a row of columns with arches, built along +x then rotated.
    for s in range(4):
        def place(x, y, z, s=s):
            for _ in range(s):
                x, y = side - y, x
            return (x, y, z)

        sub = Obj()
        for i in range(bays + 1):
            x = i * bay
            sub.group(f"column_{s}_{i}", "Column stone")
            sides = 12
            fp = [(x + col_r * math.cos(2 * math.pi * k / sides),
                   col_r * math.sin(2 * math.pi * k / sides)) for k in range(sides)]
            sub.prism(fp, 0, z_spring, 1.0, top=False, bottom=False)
            sub.group(f"capital_{s}_{i}", "Column stone")
            sub.box(x - 0.5, -0.5, z_spring - 0.3, x + 0.5, 0.5, z_spring, 1.0)
            sub.group(f"pier_{s}_{i}", "Arch stone")  # the wall between two arches
            sub.box(x - 0.5, -0.5, z_spring, x + 0.5, 0.5, z_top, 1.0)
        for i in range(bays):
            sub.group(f"arch_{s}_{i}", "Arch stone")
            arch(sub, i * bay + 0.5, (i + 1) * bay - 0.5, -0.5, z_spring, 1.0, z_top)
        sub.group(f"cornice_{s}", "Arch stone")
        sub.box(-0.6, -0.7, z_top, side + 0.6, 0.7, z_top + 0.5, 1.0)
        sub.group(f"back_wall_{s}", "Plaster")
        sub.box(-depth, -depth - 0.5, 0, side + depth, -depth, z_top + 4, 0.5)
        sub.group(f"upper_wall_{s}", "Plaster")
        sub.box(0, -depth, z_top + 0.5, side, -0.6, z_top + 4, 0.5)
        sub.group(f"roof_{s}", "Roof tiles")
        sub.face([(-depth, -depth - 0.5, z_top + 4), (side + depth, -depth - 0.5, z_top + 4),
                  (side, 0.7, z_top + 0.5), (0, 0.7, z_top + 0.5)], 0.5)
        # copy into the scene, rotated about the court's centre
        base = len(o.v)
        for (x, y, z) in sub.v:
            wx, wy, wz = place(x, -z, y)  # back from OBJ axes to world, then rotate
            o.v.append((wx, wz, -wy))
        tbase = len(o.vt)
        o.vt.extend(sub.vt)
        for line in sub.lines:
            if line.startswith("f "):
                parts = []
                for p in line[2:].split():
                    i, t = p.split("/")
                    parts.append(f"{int(i) + base}/{int(t) + tbase}")
                o.lines.append("f " + " ".join(parts))
            else:
                o.lines.append(line)
        n += 1
    # A fountain in the middle.
    c = side / 2
    o.group("fountain_basin", "Column stone")
    fp = [(c + 3 * math.cos(2 * math.pi * k / 24), c + 3 * math.sin(2 * math.pi * k / 24))
          for k in range(24)]
    o.prism(fp, 0, 0.6, 1.0, bottom=False)
    o.group("fountain_water", "Water")
    fp2 = [(c + 2.8 * math.cos(2 * math.pi * k / 24), c + 2.8 * math.sin(2 * math.pi * k / 24))
           for k in range(24)]
    o.face([(x, y, 0.62) for x, y in fp2], 1.0)
    o.group("fountain_column", "Column stone")
    fp3 = [(c + 0.3 * math.cos(2 * math.pi * k / 12), c + 0.3 * math.sin(2 * math.pi * k / 12))
           for k in range(12)]
    o.prism(fp3, 0.6, 2.2, 1.0, bottom=False)
    o.write(path, {"Paving": (0.55, 0.50, 0.42), "Column stone": (0.78, 0.74, 0.66),
                   "Arch stone": (0.70, 0.64, 0.55), "Plaster": (0.82, 0.70, 0.52),
                   "Roof tiles": (0.50, 0.22, 0.14), "Water": (0.10, 0.22, 0.30)})


def interior(path):
    o = Obj()
    w, d, h = 6.0, 8.0, 3.2
    t = 0.2
    o.group("floor", "Oak floor")
    o.box(0, 0, -t, w, d, 0, 1.0)
    o.group("ceiling", "Ceiling")
    o.box(0, 0, h, w, d, h + t, 1.0)
    o.group("wall_west", "Plaster")
    o.box(-t, 0, 0, 0, d, h, 1.0)
    o.group("wall_south", "Plaster")
    o.box(0, -t, 0, w, 0, h, 1.0)
    # The north wall has a door; the east wall a window (the wall in pieces around it).
    o.group("wall_north", "Plaster")
    o.box(0, d, 0, 3.5, d + t, h, 1.0)
    o.box(4.5, d, 0, w, d + t, h, 1.0)
    o.box(3.5, d, 2.2, 4.5, d + t, h, 1.0)
    o.group("door", "Painted wood")
    o.box(3.5, d + t - 0.05, 0, 4.5, d + t, 2.2, 1.0)
    o.group("wall_east", "Plaster")
    o.box(w, 0, 0, w + t, 2.0, h, 1.0)
    o.box(w, 6.0, 0, w + t, d, h, 1.0)
    o.box(w, 2.0, 0, w + t, 6.0, 0.9, 1.0)
    o.box(w, 2.0, 2.6, w + t, 6.0, h, 1.0)
    o.group("window_frame", "Painted wood")
    for y in (2.0, 3.0, 4.0, 5.0, 5.94):
        o.box(w + 0.05, y, 0.9, w + 0.11, y + 0.06, 2.6, 1.0)
    o.box(w + 0.05, 2.0, 1.72, w + 0.11, 6.0, 1.78, 1.0)
    o.group("skirting", "Painted wood")
    o.box(0, 0, 0, 0.02, d, 0.12, 1.0)
    o.box(0, 0, 0, w, 0.02, 0.12, 1.0)
    o.group("table_top", "Walnut")
    o.box(1.8, 3.0, 0.72, 4.0, 5.0, 0.76, 1.0)
    o.group("table_legs", "Walnut")
    for x, y in ((1.85, 3.05), (3.9, 3.05), (1.85, 4.9), (3.9, 4.9)):
        o.box(x, y, 0, x + 0.06, y + 0.06, 0.72, 1.0)
    for i, (x, y) in enumerate(((1.3, 3.6), (4.1, 3.6), (1.3, 4.4), (4.1, 4.4))):
        o.group(f"chair_{i + 1}", "Linen")
        o.box(x, y, 0.42, x + 0.45, y + 0.45, 0.47, 1.0)
        back = x if x < 2 else x + 0.4
        o.box(back, y, 0.47, back + 0.05, y + 0.45, 0.95, 1.0)
        for lx, ly in ((x, y), (x + 0.4, y), (x, y + 0.4), (x + 0.4, y + 0.4)):
            o.box(lx, ly, 0, lx + 0.05, ly + 0.05, 0.42, 1.0)
    o.group("shelves", "Walnut")
    for z in (0.4, 0.9, 1.4, 1.9):
        o.box(0.02, 1.0, z, 0.35, 3.0, z + 0.03, 1.0)
    o.box(0.02, 0.97, 0, 0.35, 1.0, 2.0, 1.0)
    o.box(0.02, 3.0, 0, 0.35, 3.03, 2.0, 1.0)
    o.group("books", "Book cloth")
    rng = random.Random(7)
    for z in (0.43, 0.93, 1.43):
        y = 1.05
        while y < 2.9:
            bw = rng.uniform(0.03, 0.07)
            o.box(0.05, y, z, 0.3, y + bw, z + rng.uniform(0.2, 0.3), 1.0)
            y += bw + 0.005
    o.group("rug", "Rug")
    o.box(1.2, 2.4, 0, 4.6, 5.6, 0.01, 0.5)
    o.write(path, {"Oak floor": (0.45, 0.30, 0.17), "Ceiling": (0.85, 0.85, 0.82),
                   "Plaster": (0.78, 0.74, 0.68), "Painted wood": (0.90, 0.90, 0.86),
                   "Walnut": (0.25, 0.15, 0.09), "Linen": (0.66, 0.62, 0.52),
                   "Book cloth": (0.35, 0.12, 0.10), "Rug": (0.40, 0.14, 0.12)})


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "samples", "models")
    os.makedirs(out, exist_ok=True)
    city(os.path.join(out, "city.obj"))
    courtyard(os.path.join(out, "courtyard.obj"))
    interior(os.path.join(out, "interior.obj"))


if __name__ == "__main__":
    main()
