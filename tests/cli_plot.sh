#!/bin/sh
# Tests of `gltfanim plot` (and of the demo's SVG, drawn by the same tools/svg_plot.c): on corpus assets
# (every interpolation, morph weights, a skin, trails in three views, a diff overlay, both themes) the
# SVG is valid XML (xmllint), renders (rsvg-convert) to a PNG that is not blank (a small zlib/struct PNG
# reader counts colours and non-background pixels), and has what it promises (one panel per channel,
# curves sampled densely rather than joining the keys, STEP drawn as steps); usage errors are one line.
# Usage: cli_plot.sh GLTFANIM CORPUS_DIR
# Exits 77 (ctest SKIP_RETURN_CODE) when the corpus, python3, xmllint or rsvg-convert is missing,
# saying which; prints one line per check and "N passed, N failed".

. "$(dirname "$0")/support/cli_checks.sh"
cli_begin "$@"
for tool in python3 xmllint rsvg-convert; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "SKIP: $tool is not installed (Debian: python3, libxml2-utils, librsvg2-bin; make deps-ci installs them)"
        exit 77
    fi
done
cli_workdir cli_plot
cli_timeout=60
cli_verb=plot

# The PNG reader: 8-bit RGB/RGBA, non-interlaced (what rsvg-convert writes). Prints the number of
# distinct colours and the share of pixels that differ from the top-left (background) pixel.
cat >"$work/png_stats.py" <<'EOF'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, header = 8, b"", None
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + length]
    if kind == b"IHDR": header = struct.unpack(">IIBBBBB", body)
    elif kind == b"IDAT": idat += body
    pos += 12 + length
width, height, depth, colour, _, _, interlace = header
assert depth == 8 and colour in (2, 6) and interlace == 0, "unexpected PNG layout %r" % (header,)
channels = 4 if colour == 6 else 3
raw = zlib.decompress(idat)
stride = width * channels
rows, previous, at = [], bytearray(stride), 0
for y in range(height):
    kind, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
    at += 1 + stride
    for i in range(stride):
        a = line[i - channels] if i >= channels else 0
        b = previous[i]
        c = previous[i - channels] if i >= channels else 0
        if kind == 1: line[i] = (line[i] + a) & 255
        elif kind == 2: line[i] = (line[i] + b) & 255
        elif kind == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif kind == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(bytes(line))
    previous = line
background = rows[0][:channels]
colours, other = set(), 0
for row in rows:
    for x in range(0, stride, channels):
        pixel = row[x:x + channels]
        colours.add(pixel)
        if pixel != background: other += 1
print(len(colours), "%.4f" % (other / float(width * height)))
EOF

# check_svg NAME FILE MIN_COLOURS: valid XML, renders, and is not blank (>= MIN_COLOURS distinct
# colours, at least 1 % of the pixels not the background).
check_svg() {
    name=$1 svg=$2 min=$3
    if xmllint --noout "$svg" 2>"$work/xmllint"; then pass "$name: xmllint"; else fail "$name: xmllint: $(head -n 2 "$work/xmllint")"; return; fi
    if rsvg-convert -w 240 "$svg" -o "$work/render.png" 2>"$work/rsvg"; then pass "$name: rsvg-convert renders it"
    else fail "$name: rsvg-convert: $(head -n 2 "$work/rsvg")"; return; fi
    stats=$(python3 "$work/png_stats.py" "$work/render.png" 2>&1)
    if python3 -c 'import sys; n, share = sys.argv[1].split(); sys.exit(0 if int(n) >= int(sys.argv[2]) and float(share) >= 0.01 else 1)' \
        "$stats" "$min" 2>/dev/null; then pass "$name: not blank ($stats: colours, share not background)"
    else fail "$name: blank or unreadable render: $stats"; fi
}
# svg_py NAME EXPRESSION FILE: a Python expression over the SVG's text `s` and its parsed tree `t`
# (xml.etree), with `polylines` = the points of every <polyline> as lists of (x, y).
svg_py() {
    name=$1 expression=$2 file=$3
    if python3 -c 'import sys, xml.etree.ElementTree as ET
s = open(sys.argv[2]).read()
t = ET.fromstring(s)
ns = "{http://www.w3.org/2000/svg}"
polylines = [[tuple(map(float, p.split(","))) for p in e.get("points").split()] for e in t.iter(ns + "polyline")]
texts = ["".join(e.itertext()) for e in t.iter(ns + "text")]
sys.exit(0 if eval("(" + sys.argv[1] + ")") else 1)' "$expression" "$file" 2>"$work/python"; then pass "$name"
    else fail "$name: $(tail -n 1 "$work/python")"; fi
}

interp=$corpus/real/ozz_interpolation_test/interpolation_test.gltf
morph=$corpus/real/assimp_AnimatedMorphCube/AnimatedMorphCube.gltf
cesium=$corpus/real/ozz_cesium_man/cesium_man.gltf
rigged=$corpus/real/ozz_rigged_simple/rigged_simple.gltf
rigged_gp=$corpus/variants/RiggedSimple/rigged_simple.gp.glb
pab=$corpus/real/pab/pab_character.glb
box=$corpus/real/ozz_box_animated/box_animated.gltf
for f in "$interp" "$morph" "$cesium" "$rigged" "$rigged_gp" "$pab" "$box"; do
    if [ ! -f "$f" ]; then
        echo "FAILED: corpus file $f is missing"
        exit 1
    fi
done

# ---- every interpolation, sampled by the runtime ----------------------------------------------------
expect_rc "STEP scale of InterpolationTest" 0 plot "$interp" --animation "Step Scale" -o "$work/step.svg"
check_svg "STEP" "$work/step.svg" 4
svg_py "STEP: one panel, drawn as steps (vertical jumps at the keys)" '
len(polylines) == 3 and any(abs(a[0] - b[0]) < 0.05 and abs(a[1] - b[1]) > 10 for a, b in zip(polylines[0], polylines[0][1:])) and
any("scale - STEP, 5 keys" in x for x in texts)' "$work/step.svg"
expect_rc "CUBICSPLINE translation of InterpolationTest" 0 plot "$interp" --animation "CubicSpline Translation" -o "$work/cubic.svg"
check_svg "CUBICSPLINE" "$work/cubic.svg" 4
svg_py "CUBICSPLINE: the curve has hundreds of points, not one per key, and bends between keys" '
all(len(p) > 300 for p in polylines) and any("CUBICSPLINE" in x for x in texts) and
max(len(set(round(b[1] - a[1], 1) for a, b in zip(p, p[1:]))) for p in polylines) > 10' "$work/cubic.svg"
expect_rc "LINEAR rotation, Euler angles" 0 plot "$interp" --animation "Linear Rotation" -o "$work/rotation.svg"
svg_py "Euler angles are named and the unit says degrees" '
any("x angle" in x for x in texts) and any("rotation (deg, XYZ)" in x for x in texts)' "$work/rotation.svg"
expect_rc "the same as quaternion components" 0 plot "$interp" --animation "Linear Rotation" --rotation quaternion -o "$work/quat.svg"
svg_py "quaternion: four curves" 'len(polylines) == 4 and any("rotation (quaternion)" in x for x in texts)' "$work/quat.svg"

# ---- morph weights, a skinned character, trails, dark theme --------------------------------------------
expect_rc "morph weights" 0 plot "$morph" -o "$work/morph.svg"
check_svg "morph weights" "$work/morph.svg" 4
svg_py "a weights panel with one curve per target" 'any("weights - " in x for x in texts) and any("morph weight" in x for x in texts)' "$work/morph.svg"
expect_rc "CesiumMan, rotations only, at most 5 panels" 0 plot "$cesium" --channels rotation --max-panels 5 -o "$work/cesium.svg"
expect_grep "the note says how many channels were left out" "$err" '^note: 5 of 19 channels drawn \(--max-panels 5\)'
svg_py "five rotation panels and a note in the picture" '
sum(1 for x in texts if " - rotation - " in x) == 5 and any("14 more channels are not drawn" in x for x in texts)' "$work/cesium.svg"
for view in side top front; do
    expect_rc "pab trail, $view view" 0 plot "$pab" --animation walk --nodes Hips,Lefthand,RightFoot --trail "$view" -o "$work/trail_$view.svg"
done
check_svg "trail side" "$work/trail_side.svg" 6
svg_py "three nodes, nine channel panels, three trails" '
sum(1 for x in texts if x.startswith("node ") and " - " in x) == 9 and any("side view" in x for x in texts) and
sum(1 for x in texts if x in ("node 22 '"'"'Lefthand'"'"'", "node 61 '"'"'RightFoot'"'"'", "node 67 '"'"'Hips'"'"'")) == 3' "$work/trail_side.svg"
svg_py "top view names its axes" 'any(x == "-z (m)" for x in texts) and any("top view" in x for x in texts)' "$work/trail_top.svg"
expect_rc "dark theme, time window, size" 0 plot "$box" --theme dark --from 0.5 --to 2 --size 640x700 -o "$work/dark.svg"
check_svg "dark theme" "$work/dark.svg" 4
svg_py "640 x 700, dark background, window 0.5-2 s" '
t.get("width") == "640" and t.get("height") == "700" and "#1b1d23" in s and any("over 0.5-2 s" in x for x in texts)' "$work/dark.svg"
expect_rc "SVG on stdout" 0 plot "$box"
expect_grep "stdout is the SVG" "$out" '^<svg xmlns="http://www.w3.org/2000/svg"'

# ---- diff overlay ---------------------------------------------------------------------------------------
expect_rc "diff overlay of gltfpack's output" 0 plot "$rigged" --diff "$rigged_gp" --match name --trail front -o "$work/diff.svg"
check_svg "diff overlay" "$work/diff.svg" 6
svg_py "the world error panel, dashed curves, filled bands" '
any(x.startswith("World position error (gltfanim diff") for x in texts) and "stroke-dasharray=\"5 3\"" in s and
"<polygon" in s and any(x.startswith("diff: position max") for x in texts)' "$work/diff.svg"
expect_rc "diff by index across different hierarchies" 1 plot "$rigged" --diff "$rigged_gp"
expect_grep "says to match by name" "$err" 'DIFF_NODE_COUNT_MISMATCH'

# ---- the demo's SVG comes from the same writer ----------------------------------------------------------
mkdir "$work/demo"
expect_rc "demo" 0 demo --out "$work/demo"
check_svg "demo arcs" "$work/demo/cargo_ship_arcs.svg" 6
svg_py "demo: four tip arcs and the ship, the cross-fade legend" '
len(polylines) == 5 and any("cross-fade 3-4 s" in x for x in texts)' "$work/demo/cargo_ship_arcs.svg"

# ---- errors ---------------------------------------------------------------------------------------------
echo keep >"$work/keep.svg"
expect_rc "a file that does not load" 1 plot "$work/missing.gltf" -o "$work/keep.svg"
expect_grep "-o: a failed run leaves OUT as it was" "$work/keep.svg" '^keep$'
expect_rc "a file without animations" 1 plot "$corpus/real/ozz_triangle/triangle.gltf"
expect_grep "says so" "$err" 'has no animations to plot'
expect_rc "too short for its panels" 2 plot "$cesium" --size 960x200
expect_grep "names --size" "$err" '^gltfanim plot: --size: 200 px is too short for 48 panels'
usage_error "unknown animation" "$box" --animation walk
usage_error "unknown node" "$box" --nodes nothing
usage_error "unknown channel" "$box" --channels position
usage_error "bad size" "$box" --size 10x10
usage_error "size without x" "$box" --size 960
usage_error "unknown theme" "$box" --theme blue
usage_error "--to before --from" "$box" --from 2 --to 1
usage_error "negative --from" "$box" --from -1
usage_error "--samples 1" "$box" --samples 1
usage_error "--match without --diff" "$box" --match name
usage_error "unknown --trail" "$box" --trail back
usage_error "missing FILE"
expect_rc "--help" 0 plot --help

cli_end
