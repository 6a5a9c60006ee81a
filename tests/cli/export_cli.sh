#!/usr/bin/env bash
# `shadelab export` and `shadelab diff` as real processes: the default lesson exports with an
# index, a second export is byte-identical, malformed lesson files give exit 1 with one stderr
# line naming the file and the field and write nothing; diff finds the first divergence.
# Usage: export_cli.sh PATH/TO/shadelab TESTS_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"

# 1. The default lesson by name, quick, twice: same bytes.
check "export 03-gouraud" 0 "$bin" export 03-gouraud --quick --out "$tmp/a"
check "export again" 0 "$bin" export 03-gouraud --quick --out "$tmp/b"
for f in index.md index.json 03-gouraud/scanline-interpolation.png 03-gouraud/scanline-interpolation.svg \
         03-gouraud/triptych.png 03-gouraud/mach-profile.svg; do
    [ -s "$tmp/a/$f" ] || { echo "FAIL export: missing $f"; fail=1; }
done
diff -r "$tmp/a" "$tmp/b" >/dev/null || { echo "FAIL export: two exports differ"; diff -rq "$tmp/a" "$tmp/b" | head; fail=1; }
grep -q '<text' "$tmp/a/03-gouraud/scanline-interpolation.svg" || { echo "FAIL export: the SVG has no text labels"; fail=1; }
head -c 8 "$tmp/a/03-gouraud/triptych.png" | od -An -c | grep -q 'P   N   G' || { echo "FAIL export: not a PNG"; fail=1; }
grep -q '"03-gouraud/scanline-interpolation.png"' "$tmp/a/index.json" || { echo "FAIL export: index.json lists no figure"; fail=1; }
# The index is a handout: the lesson's steps in order, each with its text and figure.
grep -q '^4\. \*\*Incremental steps\.\*\* Moving down one scanline' "$tmp/a/index.md" &&
    grep -q '(Figure: incremental-step\.)' "$tmp/a/index.md" ||
    { echo "FAIL export: index.md lacks the lesson's steps"; fail=1; }
python3 -c "import json,sys; l=json.load(open(sys.argv[1]))['lessons'][0]; assert len(l['steps']) == 7 and l['steps'][3]['figure'] == 'incremental-step'" \
    "$tmp/a/index.json" || { echo "FAIL export: index.json lacks the lesson's steps"; fail=1; }

# 1b. --scale 2: every PNG at twice its figure's size, the SVGs the same bytes; out of range:
# one line, nothing written.
check "export --scale 2" 0 "$bin" export 03-gouraud --quick --scale 2 --out "$tmp/s2"
python3 - "$tmp/a" "$tmp/s2" <<'PY' || { echo "FAIL export --scale 2: PNG sizes"; fail=1; }
import json, struct, sys
a, b = sys.argv[1], sys.argv[2]
def size(path):
    d = open(path, "rb").read(24)
    return struct.unpack(">II", d[16:24])
figs = json.load(open(a + "/index.json"))["lessons"][0]["figures"]
assert figs and json.load(open(b + "/index.json"))["png_scale"] == 2
for f in figs:
    for rel in f["files"]:
        if rel.endswith(".png"):
            w, h = size(a + "/" + rel)
            assert (w, h) == (f["width"], f["height"]), rel
            assert size(b + "/" + rel) == (2 * w, 2 * h), rel
        else:
            assert open(a + "/" + rel, "rb").read() == open(b + "/" + rel, "rb").read(), rel
PY
check "export --scale 5" 1 "$bin" export 03-gouraud --quick --scale 5 --out "$tmp/s5"
one_line_naming "export --scale 5" "--scale: 5 is out of range [1, 4]"
[ ! -e "$tmp/s5" ] || { echo "FAIL export --scale 5: wrote output"; fail=1; }

# 2. Malformed lessons: exit 1, one line naming the file and the field, no output folder.
good="$2/../lessons/03-gouraud.json"
[ -f "$good" ] || good="$(dirname "$0")/../../lessons/03-gouraud.json"
bad() {  # bad NAME FIELD PYTHON-EDIT
    local name=$1 field=$2 edit=$3
    python3 - "$good" "$tmp/$name.json" "$edit" <<'PY'
import json, sys
l = json.load(open(sys.argv[1]))
exec(sys.argv[3])
open(sys.argv[2], "w").write(json.dumps(l))
PY
    check "bad lesson $name" 1 "$bin" export "$tmp/$name.json" --out "$tmp/out-$name"
    one_line_naming "bad lesson $name" "$tmp/$name.json" "$field"
    [ ! -e "$tmp/out-$name" ] || { echo "FAIL bad lesson $name: wrote $tmp/out-$name"; fail=1; }
}
bad kind "figures[1].kind: unknown figure kind 'pie'" 'l["figures"][1]["kind"] = "pie"'
bad scene "figures[0].scene: 'no-such-scene' is neither a built-in scene nor a file" 'l["figures"][0]["scene"] = "no-such-scene"'
bad noscene "figures[4].scene: missing (required)" 'del l["figures"][4]["scene"]'
bad range "figures[6].cols.values[0]: 2 is out of range [3, 1024]" 'l["figures"][6]["cols"]["values"][0] = 2'
bad kd "figures[1].set.color: 1.5 is out of range [0, 1]" 'l["figures"][1]["set"]["color"] = 1.5'
bad key "steps[0].colour: unknown key" 'l["steps"][0]["colour"] = 1'
printf '{"title": "t",\n "steps": [\n' >"$tmp/trunc.json"
check "bad lesson json" 1 "$bin" export "$tmp/trunc.json" --out "$tmp/out-trunc"
one_line_naming "bad lesson json" "$tmp/trunc.json:3: not valid JSON"
[ ! -e "$tmp/out-trunc" ] || { echo "FAIL bad json: wrote output"; fail=1; }
# A bad lesson after a good one: still nothing written.
check "good then bad" 1 "$bin" export 03-gouraud "$tmp/kind.json" --quick --out "$tmp/out-mixed"
[ ! -e "$tmp/out-mixed" ] || { echo "FAIL good then bad: wrote output"; fail=1; }
check "no such lesson" 1 "$bin" export 99-nothing --out "$tmp/out-none"
one_line_naming "no such lesson" "99-nothing"

# 3. diff: equal traces exit 0; a changed span start exits 1 naming it.
check "trace" 0 "$bin" trace gouraud-demo --shading gouraud --size 160x160 --scanline 80 --out "$tmp/t1.json"
check "diff equal" 0 "$bin" diff "$tmp/t1.json" "$tmp/t1.json"
python3 - "$tmp/t1.json" "$tmp/t2.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
for e in t["events"]:
    if e["kind"] == "span-setup":
        for o in e["operands"]:
            if o[0] == "x4":
                o[1] = 12.0
        break
json.dump(t, open(sys.argv[2], "w"))
PY
check "diff differ" 1 "$bin" diff "$tmp/t1.json" "$tmp/t2.json"
grep -q "scanline 80, span start x4: [0-9.]* against 12 (operand of dIdx)" "$tmp/out" || { echo "FAIL diff: unexpected report:"; cat "$tmp/out"; fail=1; }
check "diff bad file" 1 "$bin" diff "$tmp/t1.json" "$tmp/trunc.json"
one_line_naming "diff bad file" "$tmp/trunc.json"

[ $fail = 0 ] && echo "export_cli: all passed"
exit $fail
