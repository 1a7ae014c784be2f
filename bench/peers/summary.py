#!/usr/bin/env python3
"""Table of bench/peers/compare.sh results: per cell the median over rounds (min-max in brackets), then
each gltfanim column's ratio to the best ozz median of that cell (ozz time / gltfanim time)."""
import glob, json, os, statistics, sys

out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/ga-compare"
cells = [("pab_run, 1 instance, seq", "pab_run", "1_seq_world"),
         ("pab_run, 1000 instances, seq", "pab_run", "1k_seq_world"),
         ("atlas 15 s, 1 instance, seq", "atlas", "1_seq_world"),
         ("cesium, 1 instance, seq", "cesium", "1_seq_world"),
         ("pab_run, random times", "pab_run", "1_rnd_world"),
         ("atlas, random times", "atlas", "1_rnd_world")]
label_of = {"pab_run": ("pab_run", "pab_run (corpus)"), "atlas": ("atlas", "pab_character atlas 15 s"),
            "cesium": ("cesium", "cesium_man (corpus)")}
runs = {}  # producer -> asset -> cell -> [values]
for path in sorted(glob.glob(os.path.join(out, "*.json"))):
    producer = os.path.basename(path).split(".")[0]
    with open(path) as f:
        try:
            data = json.load(f)
        except ValueError:  # a run still in progress
            continue
    for row in data["rows"]:
        for key, labels in label_of.items():
            if row["asset"] in labels:
                for cell, value in row["ns_per_node"].items():
                    runs.setdefault(producer, {}).setdefault(key, {}).setdefault(cell, []).append(value)
producers = sorted(runs)
print("| cell, ns per node (sample + world) | " + " | ".join(producers) + " |")
print("|---" * (len(producers) + 1) + "|")
for title, asset, cell in cells:
    row = []
    for p in producers:
        values = runs.get(p, {}).get(asset, {}).get(cell, [])
        row.append("%.1f (%.1f-%.1f)" % (statistics.median(values), min(values), max(values)) if values else "-")
    print("| %s | %s |" % (title, " | ".join(row)))
print()
ozz = [p for p in producers if p.startswith("ozz")]
ours = [p for p in producers if not p.startswith("ozz")]
print("| cell, ratio to the best ozz | " + " | ".join(ours) + " |")
print("|---" * (len(ours) + 1) + "|")
for title, asset, cell in cells:
    medians = [statistics.median(runs[p][asset][cell]) for p in ozz if runs[p].get(asset, {}).get(cell)]
    row = []
    for p in ours:
        values = runs.get(p, {}).get(asset, {}).get(cell, [])
        row.append("%.2fx" % (min(medians) / statistics.median(values)) if medians and values else "-")
    print("| %s | %s |" % (title, " | ".join(row)))
