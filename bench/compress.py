#!/usr/bin/env python3
"""bench/compress.py: gltfanim optimize against gltfpack on the same assets.

For each asset and each gltfpack mode (-af 0, default, -cc -af 0, -cc) it runs gltfpack, measures
gltfpack's error against the input with `gltfanim diff --match name` (gltfpack adds and drops nodes),
then runs `gltfanim optimize` at E = that max error (--meshopt for the -cc modes) and measures it the
same way. Per row: animation bytes (the bufferViews animation samplers use; the compressed length for
meshopt views), file bytes after gzip -9, max and p99 position error (origin + 3 cm shell points).
Also the raw-float : compressed ratio of the Pab character at 0.01 cm with a 3 cm shell.

Usage: bench/compress.py --gltfanim build/gltfanim [--gltfpack gltfpack] [--corpus ../shared/corpus]
                         [--json] [--assets a,b,...] [--resample HZ] [--from-json RUN.json]
"""
import argparse
import gzip
import json
import os
import struct
import subprocess
import sys
import tempfile

ASSETS = {
    "pab_character": "real/pab/pab_character.glb",
    "pab_run": "real/pab/pab_run.glb",
    "CesiumMan": "real/ozz_cesium_man/cesium_man.gltf",
    "RiggedSimple": "real/ozz_rigged_simple/rigged_simple.gltf",
    "BoxAnimated": "real/ozz_box_animated/box_animated.gltf",
    "InterpolationTest": "variants/InterpolationTest/interpolation_test.notex.gltf",
    "SimpleSkin": "real/assimp_simple_skin/simple_skin.gltf",
    "AnimatedMorphCube": "real/assimp_AnimatedMorphCube/AnimatedMorphCube.gltf",
}
MODES = [("-af 0", ["-af", "0"], False), ("default", [], False), ("-cc -af 0", ["-cc", "-af", "0"], True),
         ("-cc", ["-cc"], True)]


def gltf_json(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        n = struct.unpack("<I", data[12:16])[0]
        return json.loads(data[20:20 + n])
    return json.loads(data)


def animation_bytes(path):
    d = gltf_json(path)
    acc = d.get("accessors", [])
    views = d.get("bufferViews", [])
    used = set()
    for a in d.get("animations", []):
        for s in a.get("samplers", []):
            for k in ("input", "output"):
                v = acc[s[k]].get("bufferView")
                if v is not None:
                    used.add(v)
    total = 0
    for v in used:
        ext = views[v].get("extensions", {})
        m = ext.get("EXT_meshopt_compression") or ext.get("KHR_meshopt_compression")
        total += m["byteLength"] if m else views[v]["byteLength"]
    return total


def file_bytes_gzip(path):
    """gzip -9 of the file plus every external (non data:) buffer and image it names."""
    total = len(gzip.compress(open(path, "rb").read(), 9))
    d = gltf_json(path)
    for b in d.get("buffers", []) + d.get("images", []):
        uri = b.get("uri")
        if uri and not uri.startswith("data:"):
            p = os.path.join(os.path.dirname(path), uri)
            if os.path.exists(p):
                total += len(gzip.compress(open(p, "rb").read(), 9))
    return total


def diff(gltfanim, a, b, shell):
    """max and p99 position error over every animation (nodes matched by name)."""
    r = subprocess.run([gltfanim, "diff", a, b, "--match", "name", "--shell", str(shell), "--format", "json"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("diff failed: " + r.stderr.strip())
    j = json.loads(r.stdout)
    worst = max([x["position"]["max"] for x in j["animations"]] + [0.0])
    p99 = max([x["position"]["p99"] for x in j["animations"]] + [0.0])
    weights = max([x["weights"]["max"] for x in j["animations"]] + [0.0])
    return worst, p99, weights


def named_copy(src, work, name):
    """A copy of src in `work` whose nodes all have unique names (gltfpack reorders, adds and drops nodes;
    `diff --match name` needs names). Files already named uniquely are used as they are."""
    data = open(src, "rb").read()
    glb = data[:4] == b"glTF"
    d = gltf_json(src)
    names = [n.get("name", "") for n in d.get("nodes", [])]
    if all(names) and len(set(names)) == len(names):
        return src
    for i, n in enumerate(d.get("nodes", [])):
        n["name"] = "%s#%d" % (n.get("name", "node"), i)
    text = json.dumps(d, separators=(",", ":")).encode()
    if glb:
        n = struct.unpack("<I", data[12:16])[0]
        rest = data[20 + n:]
        text += b" " * ((4 - len(text) % 4) % 4)
        body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
        out = os.path.join(work, name + ".named.glb")
        open(out, "wb").write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
        return out
    for b in d.get("buffers", []) + d.get("images", []):
        uri = b.get("uri")
        if uri and not uri.startswith("data:") and os.path.exists(os.path.join(os.path.dirname(src), uri)):
            target = os.path.join(work, uri)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            open(target, "wb").write(open(os.path.join(os.path.dirname(src), uri), "rb").read())
    out = os.path.join(work, name + ".named.gltf")
    open(out, "wb").write(text)
    return out


def optimize(gltfanim, src, dst, error, shell, meshopt, resample=0):
    cmd = [gltfanim, "optimize", src, dst, "--error", repr(float(error)), "--shell", str(shell), "--format", "json"]
    if meshopt:
        cmd.append("--meshopt")
    if resample:
        cmd += ["--resample", "%g" % resample]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("optimize failed: " + r.stderr.strip())
    return json.loads(r.stdout)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--gltfanim", default="build/gltfanim")
    p.add_argument("--gltfpack", default="gltfpack")
    p.add_argument("--corpus", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "corpus"))
    p.add_argument("--assets", default=",".join(ASSETS))
    p.add_argument("--shell", type=float, default=0.03)
    p.add_argument("--json", action="store_true")
    p.add_argument("--resample", type=float, default=0, help="pass --resample HZ to gltfanim optimize (0: off)")
    p.add_argument("--from-json", help="print the tables of a saved --json run instead of running")
    args = p.parse_args()
    if args.from_json:
        print_tables(json.load(open(args.from_json)))
        return
    work = tempfile.mkdtemp(prefix="bench_compress.")
    version = subprocess.run([args.gltfpack, "-v"], capture_output=True, text=True).stdout.strip().splitlines()
    results = {"gltfpack": version[0] if version else "?", "shell": args.shell, "assets": []}
    for name in args.assets.split(","):
        src = named_copy(os.path.join(args.corpus, ASSETS[name]), work, name)
        entry = {"asset": name, "file": ASSETS[name], "input_animation_bytes": animation_bytes(src), "rows": []}
        for label, flags, compressed in MODES:
            gp = os.path.join(work, "%s.gp.glb" % name)
            r = subprocess.run([args.gltfpack, "-i", src, "-o", gp] + flags, capture_output=True, text=True)
            if r.returncode != 0:
                entry["rows"].append({"mode": label, "error": "gltfpack failed: " + r.stderr.strip()[:200]})
                continue
            gmax, gp99, gweights = diff(args.gltfanim, src, gp, args.shell)
            # gltfanim's bound covers positions and morph weights alike
            bound = min(max(gmax, gweights, 1e-9), 1e3)
            out = os.path.join(work, "%s.ga%s" % (name, ".glb" if src.endswith(".glb") else ".gltf"))
            row = {"mode": label, "bound": bound,
                   "gltfpack": {"animation_bytes": animation_bytes(gp), "gzip_bytes": file_bytes_gzip(gp),
                                "max_error": gmax, "p99_error": gp99, "weights_error": gweights}}
            try:
                optimize(args.gltfanim, src, out, bound, args.shell, compressed, args.resample)
                omax, op99, oweights = diff(args.gltfanim, src, out, args.shell)
                row["gltfanim"] = {"animation_bytes": animation_bytes(out), "gzip_bytes": file_bytes_gzip(out),
                                   "max_error": omax, "p99_error": op99, "weights_error": oweights,
                                   "meshopt": compressed}
                row["smaller"] = row["gltfanim"]["animation_bytes"] < row["gltfpack"]["animation_bytes"]
                row["within"] = omax <= max(gmax, 1e-9) and oweights <= max(gweights, 1e-9)
            except RuntimeError as e:
                row["gltfanim"] = {"error": str(e)[:300]}
            entry["rows"].append(row)
        results["assets"].append(entry)
    # ACL's figure: raw float to compressed at 0.01 cm with a 3 cm shell
    src = os.path.join(args.corpus, ASSETS["pab_character"])
    raw = animation_bytes(src)
    ratio = {"asset": "pab_character", "error": 1e-4, "shell": 0.03, "raw_bytes": raw}
    for meshopt in (False, True):
        out = os.path.join(work, "ratio.glb")
        rep = optimize(args.gltfanim, src, out, 1e-4, 0.03, meshopt, args.resample)
        omax, op99, _ = diff(args.gltfanim, src, out, 0.03)
        key = "meshopt" if meshopt else "core"
        ratio[key] = {"bytes": rep["animation_bytes_after"], "ratio": raw / rep["animation_bytes_after"],
                      "max_error": omax, "p99_error": op99}
    results["ratio"] = ratio
    results["resample"] = args.resample
    if args.json:
        json.dump(results, sys.stdout, indent=1)
        print()
        return
    print_tables(results)


def print_tables(results):
    print("gltfpack: %s; shell %.3g m; animation bytes / gzip -9 file bytes / max / p99 error (m)" %
          (results["gltfpack"], results["shell"]))
    for entry in results["assets"]:
        print("\n%s (%s, input animation bytes %d)" % (entry["asset"], entry["file"], entry["input_animation_bytes"]))
        print("| mode | tool | anim bytes | gzip file | max error | p99 error | weights error | smaller, within |")
        print("|---|---|---:|---:|---:|---:|---:|---|")
        for row in entry["rows"]:
            if "gltfpack" not in row:
                print("| %s | gltfpack | %s |" % (row["mode"], row["error"]))
                continue
            g = row["gltfpack"]
            print("| %s | gltfpack | %d | %d | %.3g | %.3g | %.3g | |" % (
                row["mode"], g["animation_bytes"], g["gzip_bytes"], g["max_error"], g["p99_error"], g["weights_error"]))
            o = row["gltfanim"]
            if "error" in o:
                print("| %s | gltfanim | %s |" % (row["mode"], o["error"]))
            else:
                print("| %s | gltfanim%s | %d | %d | %.3g | %.3g | %.3g | %s, %s |" % (
                    row["mode"], " --meshopt" if o["meshopt"] else "", o["animation_bytes"], o["gzip_bytes"],
                    o["max_error"], o["p99_error"], o["weights_error"], "yes" if row["smaller"] else "NO",
                    "yes" if row["within"] else "NO"))
    r = results["ratio"]
    print("\nraw float : compressed, pab_character at 0.01 cm, 3 cm shell: %d bytes raw; core %.2f:1 (max %.3g m); "
          "meshopt %.2f:1 (max %.3g m)" % (r["raw_bytes"], r["core"]["ratio"], r["core"]["max_error"],
                                          r["meshopt"]["ratio"], r["meshopt"]["max_error"]))


if __name__ == "__main__":
    main()
