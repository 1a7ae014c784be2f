#!/usr/bin/env python3
"""The web viewer against the native CLI, in headless Chromium (tests/web.sh runs this).

    web_check.py GLTFANIM CORPUS_DIR WEB_DIR CHROMIUM

Serves a temporary folder (the viewer's files and the corpus assets, symlinked) with
`python3 -m http.server` on a free port, loads index.html?asset=...&dump=... in
`chromium --headless --no-sandbox --dump-dom`, and compares every world / joint matrix of the dump
with `gltfanim sample --format json` at the same times within 1e-6 (relative to max(1, |value|)).
Then two screenshots (`--screenshot`) at two times: the canvas must not be blank and must change.
Exit 0 on success, 1 on any failure.
"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from concurrent.futures import ThreadPoolExecutor

TOLERANCE = 1e-6

# (asset relative to the corpus, URL query after asset=, what, float32, animations, times)
# The first case is the contract's exact single-sample form; the others use the batch form.
CASES = [
    ("real/ozz_box_animated/box_animated.gltf", "t=1.25&dump=world", "world", False, [0], ["1.25"]),
    ("real/ozz_cesium_man/cesium_man.gltf", None, "world", False, [0], ["0", "0.3", "0.77", "1.5", "2"]),
    ("real/ozz_cesium_man/cesium_man.gltf", None, "joints", False, [0], ["0.1", "0.9", "1.6"]),
    # external .bin fetched beside the .gltf; STEP, CUBICSPLINE and LINEAR clips
    ("real/ozz_interpolation_test/interpolation_test.gltf", None, "world", False, [0, 2, 4, 5, 7],
     ["0", "0.4", "1.1", "2.5"]),
    # a GLB, 67 animated nodes, compared with the runtime's float pass (--float32: what the page draws)
    ("real/pab/pab_run.glb", None, "world", True, [0], ["0", "0.21", "0.5"]),
]


def fail(message):
    print("FAIL: " + message)
    return 1


def start_server(root):
    server = subprocess.Popen([sys.executable, "-u", "-m", "http.server", "0", "--bind", "127.0.0.1",
                               "--directory", root], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    deadline = time.time() + 60
    while time.time() < deadline:
        line = server.stdout.readline()
        match = re.search(r"port (\d+)", line)
        if match:
            return server, int(match.group(1))
        if server.poll() is not None:
            break
    server.kill()
    raise RuntimeError("python3 -m http.server did not start")


def chromium_args(chromium, extra):
    # swiftshader gives WebGL2 without a GPU; virtual time lets the asynchronous wasm and asset loads
    # finish before the DOM is dumped (and keeps the run short when they finish early).
    return [chromium, "--headless", "--no-sandbox", "--disable-gpu-sandbox", "--use-gl=angle",
            "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-first-run", "--mute-audio",
            "--virtual-time-budget=30000"] + extra


def run_chromium(chromium, extra, profile):
    args = chromium_args(chromium, extra + ["--user-data-dir=" + profile])
    result = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=240)
    return result.stdout


def dump_of(html):
    match = re.search(r'<pre id="dump"[^>]*>(.*?)</pre>', html, re.S)
    if not match:
        return None
    text = match.group(1).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    return json.loads(text) if text.strip() else None


def native(cli, path, animation, times, float32):
    args = [cli, "sample", path, "-a", str(animation), "--times", ",".join(times), "--format", "json", "-q"]
    if float32:
        args.append("--float32")
    out = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True, text=True).stdout
    return json.loads(out)["runs"][0]["samples"]


def compare(label, got, expected):
    if len(got) != len(expected):
        return [label + ": %d numbers, expected %d" % (len(got), len(expected))]
    errors = []
    for i, (g, e) in enumerate(zip(got, expected)):
        if g is None or abs(g - e) > TOLERANCE * max(1.0, abs(e)):
            errors.append("%s[%d] = %r, native %r" % (label, i, g, e))
        elif g != e:
            DIFFERENT[0] += 1
    return errors[:5]


DIFFERENT = [0]  # numbers within the tolerance but not printed identically


def check_case(cli, corpus, base_url, chromium, tmp, index, case):
    asset, query, what, float32, animations, times = case
    url = base_url + "index.html?asset=" + asset
    if query:
        url += "&" + query
    else:
        url += "&dump=%s&animation=%s&times=%s" % (what, ",".join(map(str, animations)), ",".join(times))
    if float32:
        url += "&float32=1"
    label = "%s %s%s" % (asset, what, " float32" if float32 else "")
    dump = dump_of(run_chromium(chromium, ["--dump-dom", url], os.path.join(tmp, "profile%d" % index)))
    if dump is None:
        return ["%s: no dump in the page (%s)" % (label, url)]
    if isinstance(dump, dict) and "error" in dump:
        return ["%s: the page reports %s" % (label, dump["error"])]
    samples = [dump] if query else dump
    if query:
        samples[0]["animation"], samples[0]["time"] = animations[0], times[0]
    errors = []
    expected_runs = {a: native(cli, os.path.join(corpus, asset), a, times, float32) for a in animations}
    if len(samples) != len(animations) * len(times):
        return ["%s: %d samples, expected %d" % (label, len(samples), len(animations) * len(times))]
    for i, sample in enumerate(samples):  # animations x times, in order
        animation, t = animations[i // len(times)], times[i % len(times)]
        expected = expected_runs[animation][i % len(times)]
        where = "%s a%s t=%s" % (label, animation, t)
        if sample.get("animation") != animation or abs(float(sample.get("time")) - float(t)) > 0:
            errors.append("%s: the page sampled animation %s at %s" % (where, sample.get("animation"), sample.get("time")))
            continue
        if what == "world":
            nodes = expected["nodes"]
            if sample["node_count"] != len(nodes):
                errors.append("%s: node_count %s, native %d" % (where, sample["node_count"], len(nodes)))
                continue
            errors += compare(where + " world", sample["world"], [v for n in nodes for v in n["world"]])
        else:
            joints = [v for s in expected["skins"] for m in s["joint_matrices"] for v in m]
            if sample["skin_count"] != len(expected["skins"]) or sample["joint_count"] * 16 != len(joints):
                errors.append("%s: %s skins / %s joints, native %d / %d" % (
                    where, sample["skin_count"], sample["joint_count"], len(expected["skins"]), len(joints) // 16))
                continue
            errors += compare(where + " joints", sample["joints"], joints)
    if not errors:
        print("ok   %s: %d samples match native gltfanim sample within %g" % (label, len(samples), TOLERANCE))
    return errors


def png_pixels(path):
    """RGB(A) rows of an 8-bit non-interlaced PNG (what Chromium writes), with the filters undone."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or interlace or color not in (2, 6):
        raise ValueError("unexpected PNG format %r" % (header,))
    bpp = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, bpp)])
        prev = line
    return rows


def check_screenshots(base_url, chromium, tmp):
    asset = "real/ozz_cesium_man/cesium_man.gltf"
    shots = []
    for i, t in enumerate(["0.2", "1.2"]):
        path = os.path.join(tmp, "shot%d.png" % i)
        url = base_url + "index.html?asset=%s&t=%s&view=canvas" % (asset, t)
        run_chromium(chromium, ["--window-size=320,240", "--hide-scrollbars", "--screenshot=" + path, url],
                     os.path.join(tmp, "profile-shot%d" % i))
        if not os.path.isfile(path):
            return ["screenshot at t=%s: no PNG written" % t]
        shots.append(png_pixels(path))
    errors = []
    background = shots[0][0][0]
    for t, pixels in zip(["0.2", "1.2"], shots):
        total = sum(len(row) for row in pixels)
        drawn = sum(1 for row in pixels for p in row if max(abs(p[k] - background[k]) for k in range(3)) > 24)
        colors = len({p for row in pixels for p in row})
        if drawn < total * 0.005 or colors < 16:
            errors.append("screenshot at t=%s is blank: %d of %d pixels drawn, %d colours" % (t, drawn, total, colors))
        else:
            print("ok   screenshot t=%s: %d of %d pixels drawn, %d colours" % (t, drawn, total, colors))
    changed = sum(1 for ra, rb in zip(shots[0], shots[1]) for a, b in zip(ra, rb) if a != b)
    if changed < 100:
        errors.append("the screenshots at t=0.2 and t=1.2 differ in %d pixels only" % changed)
    else:
        print("ok   screenshots change between t=0.2 and t=1.2: %d pixels differ" % changed)
    return errors


def main():
    if len(sys.argv) != 5:
        print(__doc__)
        return 2
    cli, corpus, web_dir, chromium = sys.argv[1:]
    tmp = tempfile.mkdtemp(prefix="ga-web-")
    server = None
    try:
        root = os.path.join(tmp, "www")
        os.mkdir(root)
        for name in ("index.html", "viewer.js", "gltfanim_viewer.js", "gltfanim_viewer.wasm"):
            os.symlink(os.path.join(os.path.abspath(web_dir), name), os.path.join(root, name))
        os.symlink(os.path.join(os.path.abspath(corpus), "real"), os.path.join(root, "real"))
        server, port = start_server(root)
        base_url = "http://127.0.0.1:%d/" % port
        jobs = [(check_case, (cli, corpus, base_url, chromium, tmp, i, case)) for i, case in enumerate(CASES)]
        jobs.append((check_screenshots, (base_url, chromium, tmp)))
        # Three browsers at a time: each mostly waits on its own start-up.
        with ThreadPoolExecutor(max_workers=3) as pool:
            results = list(pool.map(lambda job: job[0](*job[1]), jobs))
        errors = [e for r in results for e in r]
        for e in errors:
            fail(e)
        print("web: %d checks, %d failures; %d matrix entries differ from native within the tolerance, the "
              "rest are printed identically" % (len(jobs), len(errors), DIFFERENT[0]))
        return 1 if errors else 0
    finally:
        if server:
            server.kill()
            server.wait()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
