#!/bin/sh
# make check-external: the CLI's MSH, VTK and SU2 files of every example geometry, and of one
# whose loops and feature are named, checked by outside tools: gmsh -check (no duplicate
# nodes or elements, no isolated nodes, a coherent mesh) and meshio (reads MSH, VTK and SU2
# back: the quads, the boundary lines, the names as MSH physical groups). Not part of make
# test; installs gmsh and python3-meshio with apt-get when they are missing.
set -eu
cli=${1:?usage: check_external.sh CLI}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! command -v gmsh >/dev/null 2>&1 || ! /usr/bin/python3 -c 'import meshio' 2>/dev/null; then
  echo "check-external: installing gmsh and python3-meshio"
  (apt-get update -qq && apt-get install -y -qq gmsh python3-meshio) >/dev/null 2>&1 || true
fi
command -v gmsh >/dev/null 2>&1 || { echo "check-external: gmsh is not installed (Debian: apt-get install gmsh)"; exit 1; }

# Names (issue 16) on every kind of statement that takes one.
printf 'crossblock 1\nsize 0.25\nrect 0 0 4 2 farfield\ncircle 1.5 1 0.4 cylinder\nfeature wake\n p 1.9 1\n p 3.5 1\nend\n' \
  >"$work/named.cbg"
inputs="$(ls examples/geometries/*.cbg) $work/named.cbg"
checked=0 failed=0
for input in $inputs; do
  name=$(basename "$input" .cbg)
  if ! "$cli" --quiet --msh --vtk --su2 -o "$work" "$input" 2>"$work/$name.err"; then
    echo "check-external: $input: the CLI refused it: $(cat "$work/$name.err")"
    failed=$((failed + 1))
    continue
  fi
  log=$(cd "$work" && gmsh -check "$name.msh" 2>&1 || true)  # it writes what it finds beside the file
  # gmsh says what it checks as Info lines, and what it finds as Warning or Error lines.
  if echo "$log" | grep -Eq '^(Warning|Error)'; then
    echo "check-external: gmsh -check $name.msh:"
    echo "$log" | grep -E '^(Warning|Error)'
    failed=$((failed + 1))
  fi
  if /usr/bin/python3 -c 'import meshio' 2>/dev/null; then
    # meshio warns that SU2 marker tags are strings (it numbers them): only a failure speaks.
    if ! /usr/bin/python3 - "$work/$name.msh" "$work/$name.vtk" "$work/$name.su2" >"$work/$name.meshio" 2>&1 <<'PY'
import sys, meshio
meshes = {}
for path in sys.argv[1:]:
    m = meshio.read(path)
    quads = sum(len(c.data) for c in m.cells if c.type == "quad")
    assert quads > 0, path + ": no quads"
    assert len(m.points) > 0, path + ": no points"
    meshes[path.rsplit(".", 1)[1]] = m
msh, vtk, su2 = meshes["msh"], meshes["vtk"], meshes["su2"]
count = lambda m, kind: sum(len(c.data) for c in m.cells if c.type == kind)
assert count(su2, "quad") == count(vtk, "quad") and len(su2.points) == len(vtk.points), "SU2: not the VTK mesh"
assert count(su2, "line") == count(msh, "line"), "SU2: not a marker line per MSH line"
if sys.argv[1].endswith("named.msh"):
    for name in ("farfield", "cylinder", "wake"):
        assert name in msh.field_data, "MSH: no physical group " + name
PY
    then
      echo "check-external: meshio could not read $name.msh / $name.vtk / $name.su2:"
      tail -n 3 "$work/$name.meshio"
      failed=$((failed + 1))
    fi
  fi
  checked=$((checked + 1))
done
echo "check-external: $checked files checked by gmsh -check$(/usr/bin/python3 -c 'import meshio' 2>/dev/null && echo ' and meshio'), $failed failed"
[ "$failed" -eq 0 ]
