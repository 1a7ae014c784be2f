#!/usr/bin/env node
// three.js r187 reference timing for bench/mix.c case (c): three normal layers (walk 0.5, jog 0.3,
// crossarms 0.6) plus an additive run (0.4) on the upper body (tracks of the Spine1 subtree), on the
// Pab character; per frame mixer.update(1/60) + root.updateMatrixWorld(true), 1 and 1000 instances
// (each its own cloned scene and mixer). Prints ns per node per frame (--json for JSON).
// three is not vendored: install it in a scratch folder and run with NODE_PATH or a node_modules link:
//   npm install --prefix /tmp/deps three@0.187.0
//   NODE_PATH=/tmp/deps/node_modules node bench/mix_three.mjs ../shared/corpus/real/pab/pab_character.glb
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const require = createRequire(import.meta.url);
function resolveThree(sub) {
  for (const base of (process.env.NODE_PATH || '').split(':').filter(Boolean).concat([process.cwd()])) {
    const p = path.join(base, sub);
    if (fs.existsSync(p)) return pathToFileURL(p).href;
  }
  return pathToFileURL(require.resolve(sub)).href;
}
if (typeof globalThis.ProgressEvent === 'undefined') globalThis.ProgressEvent = class extends Event {};
const THREE = await import(resolveThree('three/build/three.module.js'));
const { GLTFLoader } = await import(resolveThree('three/examples/jsm/loaders/GLTFLoader.js'));
const { clone } = await import(resolveThree('three/examples/jsm/utils/SkeletonUtils.js'));

const args = process.argv.slice(2);
const json = args.includes('--json');
const file = args.find(a => !a.startsWith('--')) || '../shared/corpus/real/pab/pab_character.glb';

// GLB without images: node has no image decoder.
const raw = fs.readFileSync(file);
const jsonLength = raw.readUInt32LE(12);
const doc = JSON.parse(raw.subarray(20, 20 + jsonLength).toString('utf8'));
const binStart = 20 + jsonLength;
const bin = raw.subarray(binStart + 8, binStart + 8 + raw.readUInt32LE(binStart));
delete doc.images; delete doc.textures; delete doc.samplers;
const strip = o => { if (o && typeof o === 'object') for (const k of Object.keys(o)) { if (/texture$/i.test(k)) delete o[k]; else strip(o[k]); } };
(doc.materials || []).forEach(strip);
let js = Buffer.from(JSON.stringify(doc)); js = Buffer.concat([js, Buffer.alloc((4 - js.length % 4) % 4, 0x20)]);
const b = Buffer.concat([bin, Buffer.alloc((4 - bin.length % 4) % 4)]);
const head = Buffer.alloc(12), jh = Buffer.alloc(8), bh = Buffer.alloc(8);
jh.writeUInt32LE(js.length, 0); jh.writeUInt32LE(0x4e4f534a, 4); bh.writeUInt32LE(b.length, 0); bh.writeUInt32LE(0x004e4942, 4);
const glb = Buffer.concat([head, jh, js, bh, b]);
glb.writeUInt32LE(0x46546c67, 0); glb.writeUInt32LE(2, 4); glb.writeUInt32LE(glb.length, 8);
const gltf = await new Promise((res, rej) => new GLTFLoader().parse(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.length), '', res, rej));

const byName = n => gltf.animations.find(c => c.name === n);
const upper = new Set();
gltf.scene.getObjectByName('Spine1').traverse(o => upper.add(o.name));
const additive = byName('run').clone();
additive.tracks = additive.tracks.filter(t => upper.has(THREE.PropertyBinding.parseTrackName(t.name).nodeName));
THREE.AnimationUtils.makeClipAdditive(additive, 0, additive, 1);
let nodes = 0; gltf.scene.traverse(() => nodes++);
const nodeCount = doc.nodes.length;

function instance(root) {
  const mixer = new THREE.AnimationMixer(root);
  for (const [name, w] of [['walk', 0.5], ['jog', 0.3], ['crossarms', 0.6]]) mixer.clipAction(byName(name).clone()).setEffectiveWeight(w).play();
  mixer.clipAction(additive.clone(), undefined, THREE.AdditiveAnimationBlendMode).setEffectiveWeight(0.4).play();
  return { root, mixer };
}

function measure(count, frames) {
  const list = [];
  for (let i = 0; i < count; i++) list.push(instance(i === 0 ? gltf.scene : clone(gltf.scene)));
  for (const x of list) { x.mixer.update(0.37 * list.indexOf(x)); x.root.updateMatrixWorld(true); }
  const results = [];
  for (let r = 0; r < 3; r++) {
    const start = process.hrtime.bigint();
    for (let f = 0; f < frames; f++) for (const x of list) { x.mixer.update(1 / 60); x.root.updateMatrixWorld(true); }
    results.push(Number(process.hrtime.bigint() - start) / (frames * count * nodeCount));
  }
  results.sort((a, c) => a - c);
  return results[1];
}

const one = measure(1, 3000), many = measure(1000, 4);
if (json) process.stdout.write(JSON.stringify({ benchmark: 'mix_three', three: THREE.REVISION, nodes: nodeCount,
  unit: 'ns per glTF node per frame (mixer.update + updateMatrixWorld)', c_layers_additive: { instances_1: one, instances_1000: many } }) + '\n');
else process.stdout.write(`three.js r${THREE.REVISION}: case (c), ${nodeCount} glTF nodes (${nodes} objects): ` +
  `${one.toFixed(1)} ns/node (1 instance), ${many.toFixed(1)} ns/node (1000 instances)\n`);
