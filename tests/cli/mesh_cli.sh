#!/usr/bin/env bash
# `shadelab info` and `shadelab mesh` as real processes: counts on every format, a write-read
# round trip, and every bad mesh of tests/data/meshes/bad refused with exit 1, one stderr line
# naming the file, and no output file left behind.
# Usage: mesh_cli.sh PATH/TO/shadelab TESTS_DIR
set -u
bin=$1
data=$2/data/meshes
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

run() {  # run WANT_CODE COMMAND...: runs with a time limit, stdout/stderr to $tmp/out, $tmp/err
    local want=$1
    shift
    timeout 60 "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" != "$want" ]; then
        echo "FAIL $*: exit $got, expected $want"; sed 's/^/  stderr: /' "$tmp/err" | head -3; fail=1
        return 1
    fi
}
expect_line() {  # expect_line WHAT LINE: stdout has exactly this line
    grep -qxF -- "$2" "$tmp/out" || { echo "FAIL $1: no line '$2' in:"; sed 's/^/  /' "$tmp/out" | head -20; fail=1; }
}

# --- info on every format: the cube (8 vertices, 6 quads, 12 triangles) and STL (12 triangles)
for f in cube.obj cube_normals.obj cube.off cube_noff.off cube_ascii.ply cube_binary_le.ply cube_binary_be.ply \
         cube_double_int.ply cube_short_coords.ply; do
    run 0 "$bin" info "$data/$f" || continue
    expect_line "$f" "vertices: 8"
    expect_line "$f" "faces: 6"
    expect_line "$f" "triangles: 12"
    expect_line "$f" "polygon sizes: 4-gons: 6"
    expect_line "$f" "closed: yes"
    expect_line "$f" "bounds: min (-1, -1, -1) max (1, 1, 1)"
done
for f in cube_ascii.stl cube_binary.stl; do
    run 0 "$bin" info "$data/$f" || continue
    expect_line "$f" "vertices: 8"        # identical corners merged
    expect_line "$f" "faces: 12"
    expect_line "$f" "polygon sizes: 3-gons: 12"
    expect_line "$f" "closed: yes"
done
for f in pyramid.obj pyramid.off pyramid_extra_props.ply; do
    run 0 "$bin" info "$data/$f" || continue
    expect_line "$f" "vertices: 5"
    expect_line "$f" "faces: 5"
    expect_line "$f" "triangles: 6"
    expect_line "$f" "polygon sizes: 3-gons: 4, 4-gons: 1"
    expect_line "$f" "polygon size min/mean/max: 3 / 3.200 / 4"
done
run 0 "$bin" info "$data/cube_normals.obj" && expect_line "normals" "normals: given (from the file or analytic; they differ from Eq 14-37)"

# --- the encoding is named
for pair in "cube.obj:OBJ" "cube.off:OFF" "cube_ascii.ply:PLY (ascii)" "cube_binary_le.ply:PLY (binary_little_endian)" \
            "cube_binary_be.ply:PLY (binary_big_endian)" "cube_ascii.stl:STL (ascii)" "cube_binary.stl:STL (binary)"; do
    run 0 "$bin" info "$data/${pair%%:*}" && expect_line "${pair%%:*}" "format: ${pair#*:}"
done

# --- odd but legal meshes load and are described
run 0 "$bin" info "$data/odd/nonmanifold.obj" && {
    expect_line "nonmanifold" "non-manifold edges: 1"
    expect_line "nonmanifold" "half-edge mesh (OpenMesh): 2 faces kept, 1 rejected, 5 edges, 1 holes, 0 non-manifold vertices, Euler characteristic 2"
}
run 0 "$bin" info "$data/cube.off" &&
    expect_line "cube half-edge" "half-edge mesh (OpenMesh): 6 faces kept, 0 rejected, 12 edges, 0 holes, 0 non-manifold vertices, Euler characteristic 2"
run 0 "$bin" info "$data/odd/open_box.obj" && { expect_line "open box" "boundary edges: 4"; expect_line "open box" "closed: no"; }
run 0 "$bin" info "$data/odd/isolated_vertices.obj" && expect_line "isolated" "isolated vertices: 2"
run 0 "$bin" info "$data/odd/duplicate_vertices.obj" && expect_line "duplicate v" "duplicate vertices: 1"
run 0 "$bin" info "$data/odd/duplicate_faces.obj" && expect_line "duplicate f" "duplicate faces: 1"
run 0 "$bin" info "$data/odd/zero_area.obj" && expect_line "zero area" "degenerate faces: 1"

# --- scene info: bench-sphere (DESIGN.md: UV sphere 64 x 32: 1986 vertices, 2048 faces)
run 0 "$bin" info bench-sphere && {
    expect_line "bench info" "    vertices: 1986"
    expect_line "bench info" "    faces: 2048"
    expect_line "bench info" "lights: 1"
}

# --- mesh SCENE --out, then info on what was written, in every format
for ext in off obj ply stl; do
    run 0 "$bin" mesh bench-sphere --out "$tmp/x.$ext" || continue
    run 0 "$bin" info "$tmp/x.$ext" || continue
    expect_line "x.$ext" "vertices: 1986"
    if [ $ext = stl ]; then
        expect_line "x.$ext" "faces: 3968"
    else
        expect_line "x.$ext" "faces: 2048"
        expect_line "x.$ext" "polygon sizes: 3-gons: 128, 4-gons: 1920"
    fi
    expect_line "x.$ext" "triangles: 3968"
    expect_line "x.$ext" "closed: yes"
done
run 0 "$bin" mesh bench-sphere --slices 16 --out "$tmp/a.ply" --ascii && head -2 "$tmp/a.ply" | grep -qx "format ascii 1.0" ||
    { echo "FAIL --ascii did not write ascii PLY"; fail=1; }
run 0 "$bin" mesh "$data/pyramid.off" --out "$tmp/p.obj" && run 0 "$bin" info "$tmp/p.obj" &&
    expect_line "pyramid via mesh" "polygon sizes: 3-gons: 4, 4-gons: 1"

# --- bad meshes: exit 1, one stderr line naming the file, no output file left behind
for f in "$data"/bad/*; do
    run 1 "$bin" info "$f" || continue
    if [ "$(wc -l <"$tmp/err")" != 1 ] || ! grep -qF -- "$f" "$tmp/err"; then
        echo "FAIL info $f: expected one stderr line naming the file, got:"; sed 's/^/  /' "$tmp/err"; fail=1
    fi
    run 1 "$bin" mesh "$f" --out "$tmp/bad_out.obj" || continue
    grep -qF -- "$f" "$tmp/err" || { echo "FAIL mesh $f: error does not name the file"; fail=1; }
    [ ! -e "$tmp/bad_out.obj" ] || { echo "FAIL mesh $f left $tmp/bad_out.obj behind"; fail=1; rm -f "$tmp/bad_out.obj"; }
done
run 1 "$bin" info "$tmp/missing.obj" && grep -qF "$tmp/missing.obj: no such file" "$tmp/err" ||
    { echo "FAIL missing file message"; fail=1; }

# An existing output file is untouched when the input is bad; a bad extension writes nothing.
echo "keep me" >"$tmp/keep.obj"
run 1 "$bin" mesh "$data/bad/obj_nan.obj" --out "$tmp/keep.obj"
[ "$(cat "$tmp/keep.obj")" = "keep me" ] || { echo "FAIL existing output was changed"; fail=1; }
run 1 "$bin" mesh bench-sphere --out "$tmp/x.xyz" && grep -qF "$tmp/x.xyz" "$tmp/err" || { echo "FAIL bad extension"; fail=1; }
[ ! -e "$tmp/x.xyz" ] || { echo "FAIL x.xyz written"; fail=1; }
leftovers=$(find "$tmp" -name '.*tmp*' | wc -l)
[ "$leftovers" = 0 ] || { echo "FAIL temporary files left: $leftovers"; fail=1; }

[ $fail = 0 ] && echo "mesh_cli: all checks passed"
exit $fail
