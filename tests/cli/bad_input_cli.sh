#!/usr/bin/env bash
# The bad-input corpus (tests/bad_input/) through the real command, as a lecturer would meet it.
# Usage: bad_input_cli.sh PATH/TO/shadelab TESTS_DIR
#
# Every bad mesh, scene and lesson file must give: exit 1; exactly one stderr line that names the
# file; no crash and no hang (each run is bounded by `timeout 20`); no output file left behind
# (the output folder is unchanged, no temporary files); and an existing output file untouched.
# Odd-but-legal meshes (mesh_ok/) and scenes (scene_ok/: a light inside an object, ...) load and
# render with exit 0, and their PFM holds no NaN or infinity.
set -u
bin=$1
tests=$2
corpus=$tests/bad_input
tmp=$(mktemp -d)
trap 'chmod -R u+rwx "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
fail=0 checked=0 skipped=0
limit=20

# run LABEL COMMAND...: runs with a time limit; sets $code, stderr in $tmp/err.
run() {
    local label=$1
    shift
    timeout -k 5 $limit "$@" >"$tmp/out" 2>"$tmp/err"
    code=$?
    if [ "$code" = 124 ] || [ "$code" = 137 ]; then
        echo "FAIL $label: no answer within $limit s (hang?)"
        fail=1
        return 1
    fi
    if [ "$code" -ge 128 ]; then
        echo "FAIL $label: killed by signal $((code - 128)) (crash)"
        sed 's/^/  stderr: /' "$tmp/err" | head -5
        fail=1
        return 1
    fi
    return 0
}

not_implemented() { grep -q "not implemented yet" "$tmp/err"; }

# expect_refusal LABEL NAME...: exit 1 and exactly one stderr line containing one of the NAMEs.
expect_refusal() {
    local label=$1
    shift
    checked=$((checked + 1))
    if [ "$code" != 1 ]; then
        echo "FAIL $label: exit $code, expected 1"
        sed 's/^/  stderr: /' "$tmp/err" | head -5
        fail=1
        return
    fi
    local lines
    lines=$(wc -l <"$tmp/err")
    local named=0 n
    for n in "$@"; do grep -qF -- "$n" "$tmp/err" && named=1; done
    if [ "$lines" != 1 ] || [ "$named" != 1 ]; then
        echo "FAIL $label: expected exactly one stderr line naming '$1', got $lines:"
        sed 's/^/  /' "$tmp/err" | head -5
        fail=1
    fi
}

# The output folder must hold exactly what it held before (no half-written or temporary files).
snapshot() { (cd "$1" && find . -mindepth 1 -printf '%p %s %T@\n' | sort) >"$tmp/snap.$2"; }
same_snapshot() {  # same_snapshot LABEL DIR
    snapshot "$2" after
    if ! cmp -s "$tmp/snap.before" "$tmp/snap.after"; then
        echo "FAIL $1: the output folder changed:"
        diff "$tmp/snap.before" "$tmp/snap.after" | sed 's/^/  /' | head -5
        fail=1
    fi
}

out=$tmp/out-dir
mkdir -p "$out"
printf 'an existing file that must survive\n' >"$out/existing.png"
printf 'an existing file that must survive\n' >"$out/existing.pfm"
cp "$out/existing.png" "$tmp/sentinel"

# refuse_render LABEL FILE [NAME...]: render must refuse FILE, leaving the outputs alone.
refuse_render() {
    local label=$1 file=$2
    shift 2
    local names=("$(basename "$file")" "$@")
    snapshot "$out" before
    run "$label: render" "$bin" render "$file" --shading flat --out "$out/new.png" || return
    if not_implemented; then skipped=$((skipped + 1)); return; fi
    expect_refusal "$label: render" "${names[@]}"
    [ -e "$out/new.png" ] && { echo "FAIL $label: render left $out/new.png behind"; fail=1; rm -f "$out/new.png"; }
    same_snapshot "$label: render" "$out"
    local existing=$out/existing.png
    [ "${ALT:-0}" = 1 ] && existing=$out/existing.pfm  # alternate PNG and PFM outputs
    ALT=$((1 - ${ALT:-0}))
    run "$label: render over an existing file" "$bin" render "$file" --shading gouraud --out "$existing" || return
    expect_refusal "$label: render over an existing file" "${names[@]}"
    cmp -s "$existing" "$tmp/sentinel" || { echo "FAIL $label: the existing output file was changed"; fail=1; }
}

refuse_info() {
    local label=$1 file=$2
    shift 2
    run "$label: info" "$bin" info "$file" || return
    if not_implemented; then skipped=$((skipped + 1)); return; fi
    expect_refusal "$label: info" "$(basename "$file")" "$@"
}

# ---- bad meshes: render (also as bench-sphere --mesh), info, mesh conversion
for f in "$corpus"/mesh/*/*; do
    name=${f#"$corpus"/}
    refuse_render "$name" "$f"
    refuse_info "$name" "$f"
    snapshot "$out" before
    run "$name: bench-sphere --mesh" "$bin" render bench-sphere --mesh "$f" --shading flat --size 32x32 --out "$out/new.png" || continue
    if ! not_implemented; then
        expect_refusal "$name: bench-sphere --mesh" "$(basename "$f")"
        same_snapshot "$name: bench-sphere --mesh" "$out"
    fi
    run "$name: mesh" "$bin" mesh "$f" --out "$out/new.obj" || continue
    if ! not_implemented; then
        expect_refusal "$name: mesh" "$(basename "$f")"
        same_snapshot "$name: mesh" "$out"
    fi
done

# ---- files that are not files: a directory named like a mesh or scene, a FIFO (must not block),
# an endless device, an unreadable file (skipped when running as root: root reads anything).
mkdir -p "$tmp/special/dir.obj" "$tmp/special/dir.json"
mkfifo "$tmp/special/fifo.obj" 2>/dev/null
ln -s /dev/zero "$tmp/special/zero.stl"
ln -s /dev/urandom "$tmp/special/random.ply"
for f in "$tmp"/special/*; do
    refuse_render "special/$(basename "$f")" "$f"
done
cp "$corpus/mesh_ok/obj/non_manifold.obj" "$tmp/special/unreadable.obj"
chmod 000 "$tmp/special/unreadable.obj"
if [ "$(id -u)" = 0 ]; then
    echo "note: running as root, the unreadable-file case cannot be tested (root reads mode-000 files)"
else
    refuse_render "special/unreadable.obj" "$tmp/special/unreadable.obj"
fi
chmod 644 "$tmp/special/unreadable.obj"

# ---- bad scenes
for f in "$corpus"/scene/*.json; do
    refuse_render "scene/$(basename "$f")" "$f"
    refuse_info "scene/$(basename "$f")" "$f"
    # The same file through trace.
    snapshot "$out" before
    run "scene/$(basename "$f"): trace" "$bin" trace "$f" --shading gouraud --scanline 10 --out "$out/new.json" || continue
    if ! not_implemented; then
        expect_refusal "scene/$(basename "$f"): trace" "$(basename "$f")"
        same_snapshot "scene/$(basename "$f"): trace" "$out"
    fi
done

# ---- bad lessons: export refuses, writes nothing; an earlier export of the same lesson survives.
for f in "$corpus"/lesson/*.json; do
    label="lesson/$(basename "$f")"
    stem=$(basename "$f" .json)
    names=("$(basename "$f")")
    # A lesson whose figure names a bad scene file may name that file instead.
    while read -r s; do names+=("$(basename "$s")"); done < <(grep -oE '"scene": *"[^"]*\.json"' "$f" | sed 's/.*"\([^"]*\)"$/\1/')
    rm -rf "$tmp/figs"
    run "$label: export" "$bin" export "$f" --out "$tmp/figs" || continue
    if not_implemented; then skipped=$((skipped + 1)); continue; fi
    expect_refusal "$label: export" "${names[@]}"
    if [ -d "$tmp/figs" ] && [ -n "$(find "$tmp/figs" -type f)" ]; then
        echo "FAIL $label: export left files behind:"; find "$tmp/figs" -type f | head -3 | sed 's/^/  /'; fail=1
    fi
    mkdir -p "$tmp/figs2/$stem"
    cp "$tmp/sentinel" "$tmp/figs2/$stem/fig.png"
    run "$label: export over an earlier export" "$bin" export "$f" --out "$tmp/figs2" || continue
    expect_refusal "$label: export over an earlier export" "${names[@]}"
    cmp -s "$tmp/figs2/$stem/fig.png" "$tmp/sentinel" || { echo "FAIL $label: an existing figure was changed"; fail=1; }
done

# ---- options that would ask for hours of ray tracing are refused at once, naming the scene,
# and leave no file (a scene file's own size is checked when it loads; --size and --supersample
# can ask for much more).
for args in "soft-shadow --size 8000x8000 --supersample 16" "mirror-sphere --size 8000x8000 --supersample 16"; do
    scene=${args%% *}
    # shellcheck disable=SC2086
    run "ray budget: $args" "$bin" render $args --shading raytrace --out "$tmp/budget.png" || continue
    expect_refusal "ray budget: $args" "$scene"
    grep -q "rays" "$tmp/err" || { echo "FAIL ray budget: $args: the message does not say why"; fail=1; }
    [ ! -e "$tmp/budget.png" ] || { echo "FAIL ray budget: $args: left an output file"; fail=1; }
done

# ---- a trace file whose operand name is longer than the 15 characters names are kept in:
# refused, naming the file and the operand.
run "trace: long operand name (write)" "$bin" trace bench-sphere --size 32x32 --shading gouraud --scanline 16 \
    --out "$tmp/good_trace.json"
if [ "$code" = 0 ]; then
    sed '0,/"y4",/s//"y4_and_then_some",/' "$tmp/good_trace.json" >"$tmp/long_name.json"
    if run "trace: long operand name" "$bin" diff "$tmp/long_name.json" "$tmp/good_trace.json"; then
        expect_refusal "trace: long operand name" "long_name.json"
        grep -q "y4_and_then_some" "$tmp/err" || { echo "FAIL trace: long operand name: the operand is not named"; fail=1; }
    fi
    rm -f "$tmp/good_trace.json" "$tmp/long_name.json"
else
    echo "FAIL trace: long operand name: could not write the trace to alter (exit $code)"; fail=1
fi

# ---- odd but legal: loads and renders, and the result holds no NaN or infinity.
no_nan() {  # no_nan LABEL FILE.pfm
    local header
    header=$(head -n 3 "$2" | wc -c)  # "PF", "W H", scale: then the floats
    if od -An -v -tf4 -w4 -j "$header" "$2" 2>/dev/null | grep -qiE 'nan|inf'; then
        echo "FAIL $1: the PFM holds NaN or infinity"; fail=1
    fi
}
for f in "$corpus"/mesh_ok/*/* "$corpus"/scene_ok/*.json; do
    name=${f#"$corpus"/}
    for shading in flat gouraud phong raytrace; do
        run "$name: render $shading" "$bin" render "$f" --shading "$shading" --size 48x48 --out "$tmp/ok.pfm" || continue
        if not_implemented; then skipped=$((skipped + 1)); continue; fi
        checked=$((checked + 1))
        if [ "$code" != 0 ]; then
            echo "FAIL $name: render $shading exit $code, expected 0"; sed 's/^/  stderr: /' "$tmp/err" | head -3; fail=1
            continue
        fi
        [ -s "$tmp/ok.pfm" ] || { echo "FAIL $name: render $shading wrote no image"; fail=1; continue; }
        no_nan "$name: render $shading" "$tmp/ok.pfm"
        rm -f "$tmp/ok.pfm"
    done
    run "$name: info" "$bin" info "$f" || continue
    if ! not_implemented; then
        checked=$((checked + 1))
        [ "$code" = 0 ] || { echo "FAIL $name: info exit $code, expected 0"; sed 's/^/  stderr: /' "$tmp/err" | head -3; fail=1; }
    fi
done

echo "bad_input_cli: $checked checks, $skipped skipped (not implemented yet)"
if [ "$fail" != 0 ]; then echo "bad_input_cli: FAILED"; exit 1; fi
echo "bad_input_cli: all passed"
