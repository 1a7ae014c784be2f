#!/usr/bin/env python3
"""Writes the fuzz seed corpus: small, valid glTF 2.0 assets (.gltf JSON and .glb) that reach every
part of the loader and runtime: each interpolation, every animation path, normalized and sparse
accessors, node matrices, skins, morph weights, KHR_animation_pointer and EXT_meshopt_compression.

The seeds are generated here, by code, at build time; nothing is copied from a shared corpus.
Usage: fuzz/make_seeds.py OUT_DIR
"""
import base64
import json
import os
import struct
import sys

# EXT_meshopt_compression payloads made once with meshoptimizer 0.18's encoders:
# meshopt_encodeVertexBuffer of 4 float3 positions (0,0,0) (1,0,0) (1,1,0) (0,1,0), stride 12, and
# meshopt_encodeIndexBuffer of the uint32 triangles 0 1 2, 0 2 3.
MESHOPT_VERTICES = bytes.fromhex(
    "a000000133000000ffff01330000007e7d0000010c000000ff010c0000007e00000000000000000000000000000000"
    "0000000000000000000000000000000000000000")
MESHOPT_INDICES = bytes.fromhex("e1f000007687566778a9866589689801690000")
QUAD = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0]


class Asset:
    """Accumulates one binary buffer plus bufferViews/accessors, then renders .gltf or .glb."""

    def __init__(self):
        self.blob = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "gltfanim fuzz seeds"},
                    "bufferViews": [], "accessors": []}

    def view(self, data, **extra):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.doc["bufferViews"].append(dict(buffer=0, byteOffset=len(self.blob), byteLength=len(data), **extra))
        self.blob += data
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, fmt, values, type_, component, bounds=False, **extra):
        data = struct.pack("<%d%s" % (len(values), fmt), *values)
        accessor = dict(bufferView=self.view(data), componentType=component, count=0, type=type_, **extra)
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}[type_]
        accessor["count"] = len(values) // width
        if bounds:
            columns = [values[i::width] for i in range(width)]
            accessor["min"] = [min(c) for c in columns]
            accessor["max"] = [max(c) for c in columns]
        self.doc["accessors"].append(accessor)
        return len(self.doc["accessors"]) - 1

    def floats(self, values, type_, bounds=False):
        return self.accessor("f", values, type_, 5126, bounds)

    def times(self, values):
        return self.floats(values, "SCALAR", bounds=True)

    def animation(self, channels, name=None):
        """channels: (node, path, input, output, interpolation) tuples."""
        anim = {"channels": [], "samplers": []}
        for i, (node, path, input_, output, interpolation) in enumerate(channels):
            anim["samplers"].append({"input": input_, "output": output, "interpolation": interpolation})
            target = {"path": path}
            if node is not None:
                target["node"] = node
            anim["channels"].append({"sampler": i, "target": target})
        if name:
            anim["name"] = name
        self.doc.setdefault("animations", []).append(anim)
        return anim

    def finish(self):
        doc = dict(self.doc)
        for key in ("bufferViews", "accessors"):
            if not doc[key]:
                del doc[key]
        return doc

    def gltf(self):
        doc = self.finish()
        if self.blob:
            uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()
            doc["buffers"] = [{"byteLength": len(self.blob), "uri": uri}]
        return json.dumps(doc, separators=(",", ":")).encode()

    def external(self):
        """The document as-is: buffers were set by the seed (external URIs)."""
        return json.dumps(self.finish(), separators=(",", ":")).encode()

    def glb(self):
        doc = self.finish()
        bin_chunk = bytes(self.blob)
        if bin_chunk:
            doc["buffers"] = [{"byteLength": len(bin_chunk)}]
        text = json.dumps(doc, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        bin_chunk += b"\0" * (-len(bin_chunk) % 4)
        chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
        if bin_chunk:
            chunks += struct.pack("<II", len(bin_chunk), 0x004E4942) + bin_chunk
        return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def scene(a, roots, nodes):
    a.doc["scene"] = 0
    a.doc["scenes"] = [{"nodes": roots}]
    a.doc["nodes"] = nodes


def seed_minimal():
    return Asset()


def seed_linear_translation():
    a = Asset()
    scene(a, [0], [{"name": "root", "children": [1], "translation": [10, 0, 0]}, {"name": "child"}])
    a.animation([(1, "translation", a.times([0, 1]), a.floats([0, 0, 0, 2, 4, 6], "VEC3"), "LINEAR")], "move")
    return a


def seed_step_rotation_scale():
    a = Asset()
    scene(a, [0], [{"rotation": [0, 0, 0, 1], "scale": [1, 1, 1]}])
    t = a.times([0, 0.5, 1.5])
    r = a.floats([0, 0, 0, 1, 0, 0.7071068, 0, 0.7071068, 0, 1, 0, 0], "VEC4")
    s = a.floats([1, 1, 1, 2, 2, 2, 0.5, 0.5, 0.5], "VEC3")
    a.animation([(0, "rotation", t, r, "STEP"), (0, "scale", t, s, "STEP")])
    return a


def seed_cubic_spline():
    a = Asset()
    scene(a, [0], [{"children": [1]}, {"translation": [0, 1, 0]}])
    t = a.times([0, 1, 2])
    # per key: in-tangent, value, out-tangent
    v = a.floats([0, 0, 0, 0, 0, 0, 1, 0, 0,
                  1, 1, 0, 1, 2, 0, 1, 1, 0,
                  0, 0, 0, 3, 0, 0, 0, 0, 0], "VEC3")
    q = a.floats([0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,
                  0, 0, 0, 0, 0, 0.7071068, 0, 0.7071068, 0, 0, 0, 0,
                  0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0], "VEC4")
    a.animation([(1, "translation", t, v, "CUBICSPLINE"), (0, "rotation", t, q, "CUBICSPLINE")])
    return a


def seed_normalized_rotation():
    a = Asset()
    scene(a, [0], [{}])
    t = a.times([0, 1])
    r = a.accessor("h", [0, 0, 0, 32767, 0, 23170, 0, 23170], "VEC4", 5122, normalized=True)
    a.animation([(0, "rotation", t, r, "LINEAR")])
    return a


def seed_sparse_and_matrix():
    a = Asset()
    scene(a, [0, 1], [{"matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1]}, {"translation": [0, 0, 1]}])
    t = a.times([0, 1, 2, 3])
    out = a.floats([0] * 12, "VEC3")
    indices = a.view(struct.pack("<2H", 1, 3))
    values = a.view(struct.pack("<6f", 1, 1, 1, 5, 5, 5))
    a.doc["accessors"][out]["sparse"] = {"count": 2, "indices": {"bufferView": indices, "componentType": 5123},
                                         "values": {"bufferView": values}}
    zeros = {"componentType": 5126, "count": 4, "type": "VEC3",
             "sparse": {"count": 1, "indices": {"bufferView": indices, "componentType": 5123},
                        "values": {"bufferView": values, "byteOffset": 12}}}
    a.doc["accessors"].append(zeros)
    a.animation([(1, "translation", t, out, "LINEAR"), (1, "scale", t, len(a.doc["accessors"]) - 1, "STEP")])
    return a


def seed_skin_morph():
    a = Asset()
    pos = a.floats(QUAD, "VEC3", bounds=True)
    delta = a.floats([0, 0, 1] * 4, "VEC3", bounds=True)
    joints = a.accessor("B", [0, 1, 0, 0] * 4, "VEC4", 5121)
    weights = a.floats([0.5, 0.5, 0, 0] * 4, "VEC4")
    ibm = a.floats([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                    1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1], "MAT4")
    a.doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": pos, "JOINTS_0": joints, "WEIGHTS_0": weights},
                                        "targets": [{"POSITION": delta}, {"POSITION": delta}]}],
                        "weights": [0.25, 0.75], "name": "quad"}]
    a.doc["skins"] = [{"joints": [1, 2], "inverseBindMatrices": ibm, "skeleton": 1}]
    scene(a, [0, 1], [{"mesh": 0, "skin": 0, "name": "skinned"}, {"children": [2], "name": "hip"},
                      {"translation": [0, 1, 0], "name": "knee"}])
    t = a.times([0, 1])
    w = a.floats([0, 1, 1, 0], "SCALAR")
    r = a.floats([0, 0, 0, 1, 0.3826834, 0, 0, 0.9238795], "VEC4")
    a.animation([(0, "weights", t, w, "LINEAR"), (2, "rotation", t, r, "LINEAR")], "bend")
    a.animation([(None, "translation", t, a.floats([0] * 6, "VEC3"), "LINEAR")], "no node")
    return a


def seed_animation_pointer():
    a = Asset()
    a.doc["extensionsUsed"] = ["KHR_animation_pointer"]
    scene(a, [0], [{"name": "n"}])
    t = a.times([0, 1])
    anim = a.animation([(None, "pointer", t, a.floats([0, 0, 0, 1, 2, 3], "VEC3"), "LINEAR")])
    anim["channels"][0]["target"]["extensions"] = {"KHR_animation_pointer": {"pointer": "/nodes/0/translation"}}
    return a


def seed_meshopt():
    a = Asset()
    a.doc["extensionsUsed"] = ["EXT_meshopt_compression"]
    a.doc["extensionsRequired"] = ["EXT_meshopt_compression"]
    vertices = a.view(MESHOPT_VERTICES)
    indices = a.view(MESHOPT_INDICES)
    for source, offset, size, stride, count, mode in ((vertices, 0, 48, 12, 4, "ATTRIBUTES"),
                                                      (indices, 48, 24, 4, 6, "TRIANGLES")):
        src = a.doc["bufferViews"][source]
        a.doc["bufferViews"].append({"buffer": 1, "byteOffset": offset, "byteLength": size, "extensions": {"EXT_meshopt_compression": {
            "buffer": 0, "byteOffset": src["byteOffset"], "byteLength": src["byteLength"], "byteStride": stride,
            "count": count, "mode": mode}}})
    a.doc["bufferViews"][-2]["byteStride"] = 12
    a.doc["accessors"].append({"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3",
                               "min": [0, 0, 0], "max": [1, 1, 0]})
    a.doc["accessors"].append({"bufferView": 3, "componentType": 5125, "count": 6, "type": "SCALAR"})
    a.doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]
    scene(a, [0], [{"mesh": 0}])
    return a


def fix_meshopt_buffers(a, data):
    """The meshopt seed's fallback buffer 1 has no data of its own."""
    doc = json.loads(data)
    doc["buffers"].append({"byteLength": 72, "extensions": {"EXT_meshopt_compression": {"fallback": True}}})
    return json.dumps(doc, separators=(",", ":")).encode()


def seed_external_uri():
    """External buffer: fuzz_load serves any URI from memory as 256 floats 0, 1, 2, ... (1024 bytes)."""
    a = Asset()
    scene(a, [0], [{"name": "n", "children": [1]}, {"name": "m"}])
    a.doc["buffers"] = [{"byteLength": 1024, "uri": "sub%20dir/ext.bin"}]
    a.doc["bufferViews"] = [{"buffer": 0, "byteOffset": 0, "byteLength": 16},
                            {"buffer": 0, "byteOffset": 16, "byteLength": 48}]
    a.doc["accessors"] = [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "SCALAR",
                           "min": [0], "max": [3]},
                          {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}]
    a.animation([(1, "translation", 0, 1, "LINEAR"), (0, "scale", 0, 1, "STEP")], "external")
    return a


def seed_quantized():
    """Quantized animation outputs the spec allows: normalized BYTE rotations, normalized UNSIGNED_BYTE
    and UNSIGNED_SHORT morph weights (a mesh with two targets)."""
    a = Asset()
    pos = a.floats(QUAD, "VEC3", bounds=True)
    delta = a.floats([0, 0, 1] * 4, "VEC3", bounds=True)
    a.doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": pos}, "targets": [{"POSITION": delta}, {"POSITION": delta}]}]}]
    scene(a, [0], [{"children": [1], "mesh": 0}, {}])
    t = a.times([0, 0.5, 1])
    r = a.accessor("b", [0, 0, 0, 127, 0, 90, 0, 90, 0, 127, 0, 0], "VEC4", 5120, normalized=True)
    w8 = a.accessor("B", [0, 255, 128, 128, 255, 0], "SCALAR", 5121, normalized=True)
    w16 = a.accessor("H", [0, 65535, 32768, 32768, 65535, 0], "SCALAR", 5123, normalized=True)
    a.animation([(1, "rotation", t, r, "STEP"), (0, "weights", t, w8, "LINEAR")], "quantized8")
    a.animation([(0, "weights", t, w16, "LINEAR")], "quantized16")
    return a

SEEDS = [seed_minimal, seed_linear_translation, seed_step_rotation_scale, seed_cubic_spline,
         seed_normalized_rotation, seed_sparse_and_matrix, seed_skin_morph, seed_animation_pointer, seed_meshopt,
         seed_external_uri, seed_quantized]


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_seeds.py OUT_DIR")
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for make in SEEDS:
        name = make.__name__[len("seed_"):]
        asset = make()
        gltf = asset.external() if make is seed_external_uri else asset.gltf()
        if make is seed_meshopt:
            gltf = fix_meshopt_buffers(asset, gltf)
        with open(os.path.join(out, name + ".gltf"), "wb") as f:
            f.write(gltf)
        if make is not seed_meshopt and make is not seed_external_uri:
            with open(os.path.join(out, name + ".glb"), "wb") as f:
                f.write(asset.glb())
    # A few raw strings for targets that take base64, URIs or JSON fragments.
    extras = {"base64.txt": base64.b64encode(struct.pack("<12f", *QUAD)), "uri.txt": b"data:application/gltf-buffer;base64,AAAA",
              "path.txt": b"textures/a%20b/../c.bin", "json.txt": b'{"a":[1,-0.5e3,true,null,"\\u00e9"]}'}
    for name, data in extras.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
    print("fuzz seeds: %d files in %s" % (len(os.listdir(out)), out))


if __name__ == "__main__":
    main()
