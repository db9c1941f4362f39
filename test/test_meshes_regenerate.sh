#!/bin/bash
# Checks the committed meshes in meshes/:
#  - they match what scripts/make_meshes.py generates from config/machine.yaml,
#    config/workpieces.yaml and config/materials.yaml (regenerated into a temp dir, compared
#    byte for byte);
#  - machine walls: every facet faces the media side (disc: normal z > 0; bowl wall: normal
#    points towards the z axis);
#  - closed bodies (workpieces, force sensor, media display meshes): the expected `solid` region
#    blocks are present, the surface is watertight (every edge, joined by exact vertex coordinates,
#    is used by exactly two triangles in opposite directions), the normals point outwards (signed
#    volume > 0) and the volume and region areas equal those of the geometry in the config within
#    1e-6 relative.
# Usage: test/test_meshes_regenerate.sh   (exit 0 = all good)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py=/usr/bin/python3   # system python with python3-yaml, not a pyenv one
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$py" "$repo/scripts/make_meshes.py" "$repo/config/machine.yaml" \
  --workpieces "$repo/config/workpieces.yaml" --materials "$repo/config/materials.yaml" \
  -o "$tmp" >/dev/null

status=0
for path in "$tmp"/*.stl; do
  f="$(basename "$path")"
  if ! cmp -s "$path" "$repo/meshes/$f"; then
    echo "FAIL: meshes/$f differs from what scripts/make_meshes.py generates;" \
         "rerun it and commit the result" >&2
    status=1
  fi
done

# Geometry of the committed meshes. Expected values are computed here from the config with the
# closed-form volume of each polyhedron, independently of the generator.
"$py" - "$repo" <<'PY' || status=1
import math
import os
import sys

import yaml

repo = sys.argv[1]
meshes = os.path.join(repo, "meshes")
ok = True


def fail(msg):
    global ok
    ok = False
    print("FAIL: " + msg, file=sys.stderr)


def load(name):
    with open(os.path.join(repo, "config", name)) as f:
        return yaml.safe_load(f)


def read_stl(path):
    """[(solid name, [(written normal, [v0, v1, v2])])] in file order; checks the block structure."""
    solids, current, normal, verts = [], None, None, []
    for line in open(path):
        t = line.split()
        if not t:
            continue
        if t[0] == "solid":
            current = (t[1] if len(t) > 1 else "", [])
        elif t[0] == "endsolid":
            if current is None or (t[1] if len(t) > 1 else "") != current[0]:
                fail("%s: endsolid %r does not close solid %r" % (path, t[1:], current and current[0]))
            solids.append(current)
            current = None
        elif t[0] == "facet":
            normal = tuple(float(x) for x in t[2:5])
        elif t[0] == "vertex":
            verts.append(tuple(float(x) for x in t[1:4]))
        elif t[0] == "endloop":
            current[1].append((normal, verts))
            verts = []
    if current is not None:
        fail("%s: solid %r is not closed" % (path, current[0]))
    return solids


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1]*b[2] - a[2]*b[1], a[2]*b[0] - a[0]*b[2], a[0]*b[1] - a[1]*b[0]]


def dot(a, b):
    return a[0]*b[0] + a[1]*b[1] + a[2]*b[2]


def close(value, expected, rel=1e-6):
    return abs(value - expected) <= rel * abs(expected)


# ---- machine walls: facing the media
def check_walls(path, front):
    bad = 0
    for _, facets in read_stl(path):
        for written, (v0, v1, v2) in facets:
            n = cross(sub(v1, v0), sub(v2, v0))
            c = [(v0[i] + v1[i] + v2[i]) / 3 for i in range(3)]
            if front(n, c) <= 0 or front(written, c) <= 0:
                bad += 1
    if bad:
        fail("%s: %d facets face away from the media" % (path, bad))


machine = load("machine.yaml")
check_walls(os.path.join(meshes, machine["disc"]["mesh_file"]), lambda n, c: n[2])                     # up
check_walls(os.path.join(meshes, machine["bowl"]["mesh_file"]), lambda n, c: -(n[0]*c[0] + n[1]*c[1]))  # to the axis


# ---- closed bodies
def check_body(file_name, regions, volume, areas=None):
    """regions: expected solid names in order; volume: m^3; areas: {region: m^2} to check."""
    path = os.path.join(meshes, file_name)
    solids = read_stl(path)
    names = [name for name, _ in solids]
    if names != regions:
        fail("%s: solids %s, expected %s" % (file_name, names, regions))
    directed = {}
    total, area = 0.0, {}
    for name, facets in solids:
        if not facets:
            fail("%s: region %s is empty" % (file_name, name))
        for written, (v0, v1, v2) in facets:
            n = cross(sub(v1, v0), sub(v2, v0))
            length = math.sqrt(dot(n, n))
            if length == 0.0:
                fail("%s: degenerate triangle %s" % (file_name, (v0, v1, v2)))
                continue
            if dot(n, written) < 0.999999 * length:
                fail("%s: facet normal %s disagrees with the vertex order" % (file_name, written))
            total += dot(v0, cross(v1, v2)) / 6.0
            area[name] = area.get(name, 0.0) + 0.5 * length
            for a, b in ((v0, v1), (v1, v2), (v2, v0)):
                directed[(a, b)] = directed.get((a, b), 0) + 1
    # Watertight and consistently oriented: each directed edge once, and its reverse once.
    open_edges = sum(1 for (a, b), k in directed.items() if k != 1 or directed.get((b, a), 0) != 1)
    if open_edges:
        fail("%s: %d edges not shared by exactly two opposite triangles (not watertight)" % (file_name, open_edges))
    if not total > 0.0:
        fail("%s: signed volume %g <= 0 (normals point inwards)" % (file_name, total))
    elif not close(total, volume):
        fail("%s: volume %.9e m^3, expected %.9e" % (file_name, total, volume))
    for name, expected in (areas or {}).items():
        if not close(area.get(name, 0.0), expected):
            fail("%s: region %s has area %.9e m^2, expected %.9e" % (file_name, name, area.get(name, 0.0), expected))
    return solids


def polygon_area(n, r):
    """Area of the regular n-gon with its corners on the circle of radius r."""
    return 0.5 * n * r * r * math.sin(2.0 * math.pi / n)


cfg = load("workpieces.yaml")
density = {k: float(v["density"]) for k, v in load("materials.yaml")["materials"].items()}

# Workpieces: the adapters make up the volume that gives the mass at the material's density.
wp = cfg["workpiece"]
edge = float(wp["cube_edge"])
for key, regions in (("variant_a", ["measured_face", "body"]), ("variant_b", ["measured_face", "channel", "body"])):
    top = float(wp[key]["adapter_top"])
    areas = {"measured_face": edge * edge}
    if top > 0.0:
        areas["channel"] = 2.0 * edge * top
    solids = check_body(wp[key]["mesh_file"], regions, float(wp["mass"]) / density[wp["material"]], areas)
    # The measured face: the cube's +z face, x_w = x + edge/2 = 0 .. edge.
    face = [v for name, facets in solids if name == "measured_face" for _, vs in facets for v in vs]
    if face and not (all(v[2] == 0.5 * edge for v in face)
                     and min(v[0] for v in face) == -0.5 * edge and max(v[0] for v in face) == 0.5 * edge):
        fail("%s: measured_face is not the cube's +z face" % wp[key]["mesh_file"])

# Force sensor: cube of the mass at the density plus the contact body (an n-gon prism).
fs = cfg["force_sensor"]
side = (float(fs["mass"]) / density[fs["material"]]) ** (1.0 / 3.0)
n, r, h = int(fs["contact_segments"]), 0.5 * float(fs["contact_diameter"]), float(fs["contact_height"])
check_body(fs["mesh_file"], ["contact_body", "body"], side ** 3 + polygon_area(n, r) * h,
           {"contact_body": polygon_area(n, r) + n * 2.0 * r * math.sin(math.pi / n) * h,
            "body": 6.0 * side * side - polygon_area(n, r)})

# Media display meshes. Angle-cut shapes: cross-section area * length (Cavalieri). The UV sphere is
# a stack of n-gon frusta between latitude rings (its side quads are planar trapezoids).
for name, m in cfg["display_media"].items():
    if m["shape"] == "sphere":
        R, n, bands = 0.5 * float(m["diameter"]), int(m["segments"]), int(m["bands"])
        ring = [(R * math.cos(math.pi * k / bands), polygon_area(n, R * math.sin(math.pi * k / bands)))
                for k in range(bands + 1)]
        volume = sum((z1 - z2) / 3.0 * (a1 + a2 + math.sqrt(a1 * a2)) for (z1, a1), (z2, a2) in zip(ring, ring[1:]))
    elif m["shape"] == "angle_cut_cylinder":
        volume = polygon_area(int(m["segments"]), 0.5 * float(m["diameter"])) * float(m["length"])
    elif m["shape"] == "angle_cut_prism":
        volume = math.sqrt(3.0) / 4.0 * float(m["edge"]) ** 2 * float(m["length"])
    else:
        fail("display_media.%s: unknown shape %r" % (name, m["shape"]))
        continue
    check_body(m["mesh_file"], ["body"], volume)

sys.exit(0 if ok else 1)
PY

[ "$status" -eq 0 ] && echo "OK: meshes up to date, walls facing the media, bodies closed with the expected volumes"
exit "$status"
