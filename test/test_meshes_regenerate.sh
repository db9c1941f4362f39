#!/bin/bash
# Checks that the committed wall meshes match config/machine.yaml: regenerates them into a
# temp dir, compares byte for byte, and checks that every facet faces the media side
# (disc: normal z > 0; bowl wall: normal points towards the z axis).
# Usage: test/test_meshes_regenerate.sh   (exit 0 = all good)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py=/usr/bin/python3   # system python with python3-yaml, not a pyenv one
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$py" "$repo/scripts/make_meshes.py" "$repo/config/machine.yaml" -o "$tmp" >/dev/null

status=0
for f in bowl_wall.stl disc.stl; do
  if ! cmp -s "$tmp/$f" "$repo/meshes/$f"; then
    echo "FAIL: meshes/$f differs from what scripts/make_meshes.py generates;" \
         "rerun it and commit the result" >&2
    status=1
  fi
done

# Orientation of the committed meshes: recompute each normal from the right-hand vertex order,
# and also check the normal written in the facet line.
"$py" - "$repo/meshes/disc.stl" "$repo/meshes/bowl_wall.stl" <<'PY' || status=1
import sys

def facets(path):
    normal, verts = None, []
    for line in open(path):
        t = line.split()
        if t[0] == "facet":
            normal = [float(x) for x in t[2:5]]
        elif t[0] == "vertex":
            verts.append([float(x) for x in t[1:4]])
        elif t[0] == "endloop":
            yield normal, verts
            verts = []

def cross(a, b):
    return [a[1]*b[2] - a[2]*b[1], a[2]*b[0] - a[0]*b[2], a[0]*b[1] - a[1]*b[0]]

def check(path, front):
    bad = 0
    for written, (v0, v1, v2) in facets(path):
        n = cross([v1[i] - v0[i] for i in range(3)], [v2[i] - v0[i] for i in range(3)])
        c = [(v0[i] + v1[i] + v2[i]) / 3 for i in range(3)]
        if front(n, c) <= 0 or front(written, c) <= 0:
            bad += 1
    if bad:
        print("FAIL: %s: %d facets face away from the media" % (path, bad), file=sys.stderr)
    return bad == 0

disc_ok = check(sys.argv[1], lambda n, c: n[2])                    # up
wall_ok = check(sys.argv[2], lambda n, c: -(n[0]*c[0] + n[1]*c[1]))  # dot(n, -radial)
sys.exit(0 if disc_ok and wall_ok else 1)
PY

[ "$status" -eq 0 ] && echo "OK: meshes up to date and facing the media"
exit "$status"
