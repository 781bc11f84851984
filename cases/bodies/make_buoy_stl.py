"""Write buoy.stl, the body of cases/fluid_stl_buoy_3d.toml: a vertical 24-sided prism of
circumradius 0.1 m from z = -0.05 to +0.1 m on a cone down to z = -0.15 m (ASCII STL, m,
the origin at the still-water line on the axis).  Run from this folder:
    python make_buoy_stl.py"""

import math

SIDES, RADIUS, Z_TOP, Z_SHOULDER, Z_TIP = 24, 0.1, 0.1, -0.05, -0.15


def ring(z):
    return [(RADIUS * math.cos(2 * math.pi * k / SIDES), RADIUS * math.sin(2 * math.pi * k / SIDES), z)
            for k in range(SIDES)]


top, shoulder = ring(Z_TOP), ring(Z_SHOULDER)
top_centre, tip = (0.0, 0.0, Z_TOP), (0.0, 0.0, Z_TIP)
triangles = []
for k in range(SIDES):
    n = (k + 1) % SIDES
    triangles += [(top_centre, top[k], top[n]),                 # lid, normal up
                  (shoulder[k], shoulder[n], top[n]), (shoulder[k], top[n], top[k]),   # side
                  (tip, shoulder[n], shoulder[k])]              # cone, normal down and out
with open("buoy.stl", "w") as stl:
    stl.write("solid buoy\n")
    for triangle in triangles:
        stl.write("  facet normal 0 0 0\n    outer loop\n")
        for x, y, z in triangle:
            stl.write(f"      vertex {x:.12g} {y:.12g} {z:.12g}\n")
        stl.write("    endloop\n  endfacet\n")
    stl.write("endsolid buoy\n")
