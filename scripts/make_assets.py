#!/usr/bin/env python3
"""Writes covsim's meshes: assets/robot.obj/.mtl and assets/cylinder.obj/.mtl.

Deterministic (fixed-precision text, fixed order), standard library only. Run from anywhere:

    python3 scripts/make_assets.py            # writes into <repo>/assets
    python3 scripts/make_assets.py --out DIR  # writes into DIR

Frame: metres, z up, +x forward. Every face is a triangle wound counter-clockwise seen from
outside; no normals are written (the loader generates them). Each closed part is checked to
have a positive signed volume (outward winding) before anything is written.
"""

import argparse
import math
import os
import sys

# ---------------------------------------------------------------------------------------------
# Geometry: parts are (material, vertices, triangles) with 0-based indices local to the part.


def _vec_cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _signed_volume(vertices, triangles):
    total = 0.0
    for i, j, k in triangles:
        a, b, c = vertices[i], vertices[j], vertices[k]
        cr = _vec_cross(b, c)
        total += a[0] * cr[0] + a[1] * cr[1] + a[2] * cr[2]
    return total / 6.0


def prism(centre, u, v, axis, radius, length, sides, phase=0.0):
    """A closed regular prism (cylinder) of `sides` sides.

    The base circle lies at `centre`, spanned by unit vectors u, v with u x v = axis; the
    prism extends `length` along `axis`. Vertex k of each ring is at angle phase + 2 pi k/sides
    from u towards v.
    """
    assert all(abs(a - b) < 1e-12 for a, b in zip(_vec_cross(u, v), axis)), "u x v != axis"
    vertices = []
    for ring in (0.0, length):
        for k in range(sides):
            a = phase + 2.0 * math.pi * k / sides
            cu, sv = radius * math.cos(a), radius * math.sin(a)
            vertices.append(tuple(centre[d] + cu * u[d] + sv * v[d] + ring * axis[d]
                                  for d in range(3)))
    triangles = []
    for k in range(sides):
        b0, b1 = k, (k + 1) % sides
        t0, t1 = b0 + sides, b1 + sides
        triangles.append((b0, b1, t1))  # side quad b0 b1 t1 t0, outward
        triangles.append((b0, t1, t0))
    for k in range(1, sides - 1):
        triangles.append((sides, sides + k, sides + k + 1))  # far cap, normal +axis
        triangles.append((0, k + 1, k))  # near cap, normal -axis
    return vertices, triangles


def box(lo, hi):
    """An axis-aligned box from corner lo to corner hi."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    vertices = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
                (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [(0, 3, 2, 1),  # -z
             (4, 5, 6, 7),  # +z
             (0, 1, 5, 4),  # -y
             (2, 3, 7, 6),  # +y
             (1, 2, 6, 5),  # +x
             (3, 0, 4, 7)]  # -x
    triangles = []
    for a, b, c, d in quads:
        triangles += [(a, b, c), (a, c, d)]
    return vertices, triangles


# ---------------------------------------------------------------------------------------------
# The assets.

X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)

ROBOT_RADIUS = 0.4
CHASSIS_BASE, CHASSIS_HEIGHT, CHASSIS_SIDES = 0.05, 0.25, 24
WHEEL_RADIUS, WHEEL_WIDTH, WHEEL_Y, WHEEL_SIDES = 0.06, 0.04, 0.30, 16
CAMERA_LO, CAMERA_HI = (0.24, -0.07, 0.30), (0.36, 0.07, 0.40)

ROBOT_MATERIALS = [("chassis", (0.80, 0.80, 0.80)),
                   ("wheel", (0.20, 0.20, 0.20)),
                   ("camera", (0.05, 0.05, 0.05))]

CYLINDER_SIDES = 32
CYLINDER_MATERIALS = [("obstacle", (0.55, 0.47, 0.38))]


def robot_parts():
    parts = [("chassis", "chassis",
              prism((0.0, 0.0, CHASSIS_BASE), X, Y, Z, ROBOT_RADIUS, CHASSIS_HEIGHT,
                    CHASSIS_SIDES))]
    for name, y in (("wheel_left", WHEEL_Y), ("wheel_right", -WHEEL_Y)):
        # A wheel centred at (0, y, r), axis along -y from y + width/2 (x cross z = -y).
        parts.append((name, "wheel",
                      prism((0.0, y + WHEEL_WIDTH / 2, WHEEL_RADIUS), X, Z, (0.0, -1.0, 0.0),
                            WHEEL_RADIUS, WHEEL_WIDTH, WHEEL_SIDES)))
    parts.append(("camera", "camera", box(CAMERA_LO, CAMERA_HI)))
    return parts


def cylinder_parts():
    return [("cylinder", "obstacle", prism((0.0, 0.0, 0.0), X, Y, Z, 1.0, 1.0, CYLINDER_SIDES))]


# ---------------------------------------------------------------------------------------------
# Writing.


def _num(x):
    s = "%.6f" % x
    return "0.000000" if s == "-0.000000" else s


def obj_text(title, mtl_name, parts):
    lines = ["# %s" % title,
             "# Written by scripts/make_assets.py; edit that script, not this file.",
             "# Metres, z up, +x forward; triangles counter-clockwise seen from outside.",
             "mtllib %s" % mtl_name]
    base = 1
    for name, material, (vertices, triangles) in parts:
        volume = _signed_volume(vertices, triangles)
        if volume <= 0.0:
            raise SystemExit("make_assets.py: part %s is wound inside out" % name)
        lines += ["", "o %s" % name, "usemtl %s" % material]
        lines += ["v %s %s %s" % tuple(_num(c) for c in p) for p in vertices]
        lines += ["f %d %d %d" % tuple(base + i for i in t) for t in triangles]
        base += len(vertices)
    return "\n".join(lines) + "\n"


def mtl_text(title, materials):
    lines = ["# %s" % title,
             "# Written by scripts/make_assets.py; edit that script, not this file."]
    for name, (r, g, b) in materials:
        lines += ["", "newmtl %s" % name,
                  "Ka 0.000000 0.000000 0.000000",
                  "Kd %s %s %s" % (_num(r), _num(g), _num(b)),
                  "Ks 0.000000 0.000000 0.000000",
                  "d 1.000000",
                  "illum 1"]
    return "\n".join(lines) + "\n"


def write(path, text):
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(text)


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(here, "..", "assets"),
                        help="output folder (default: the repository's assets/)")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    write(os.path.join(args.out, "robot.obj"),
          obj_text("covsim unicycle robot: radius 0.4 m, chassis z 0.05-0.30, camera at +x",
                   "robot.mtl", robot_parts()))
    write(os.path.join(args.out, "robot.mtl"), mtl_text("covsim robot materials", ROBOT_MATERIALS))
    write(os.path.join(args.out, "cylinder.obj"),
          obj_text("covsim unit cylinder obstacle: radius 1, height 1, axis z, base z = 0",
                   "cylinder.mtl", cylinder_parts()))
    write(os.path.join(args.out, "cylinder.mtl"),
          mtl_text("covsim obstacle material", CYLINDER_MATERIALS))


if __name__ == "__main__":
    main(sys.argv[1:])
