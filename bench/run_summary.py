#!/usr/bin/env python3
"""The per-size figures of a bench/table1.sh run folder, as the README's Table 1 section gives them.

    python3 bench/run_summary.py out/table1-full-s45

One Markdown row per garment size with drapes: the drape phase (the dataset's garment.json to its
positions.npy, s), the median drape and fine-relaxation factorisation times of its sidecars (s), the
usable drapes, the position / shape error after refinement (mm; table1.json), the MLP / ridge / PCA
floor shape errors before refinement (the rule's training report), and the median over its drapes of
the mean static residual (vertex weights); then the noise floors and each rule's cold and warm
prediction / removal times. Standard library only. (The README's phases are the progress bars'
elapsed times, a few seconds shorter than the file times here.)
"""
import glob
import json
import os
import statistics as st
import sys

if len(sys.argv) != 2:
    sys.exit("usage: run_summary.py RUN_FOLDER (a bench/table1.sh -o folder)")
out = sys.argv[1]
sizes = ["tshirt S","tshirt M","tshirt L","tshirt XL","dress S","dress M","dress L","dress XL"]
t = json.load(open(out + "/table1.json"))
rules = {(r["garment"], r["size"]): r for r in t["rules"]}
print("| size | phase s | median drape s | median fine fact s | usable | pos / shape mm | MLP / ridge / PCA floor shape mm | static residual mean (median over drapes) |")
print("|---|---|---|---|---|---|---|---|")
for gs in sizes:
    g, s = gs.split()
    d = f"{out}/drapes/{g}-{s}"
    if not os.path.exists(d + "/positions.npy"): continue
    js = [json.load(open(f)) for f in glob.glob(d + "/drapes/*.json")]
    walls = [j["drape"]["wall_time_s"] for j in js if "drape" in j]
    fact = [j["drape"]["fine"]["time_split_s"]["factorization"] for j in js if "drape" in j and "fine" in j["drape"]]
    resid = [j["drape"]["static_residual"]["mean_residual_per_weight"] for j in js if "drape" in j and "static_residual" in j["drape"]]
    idx = json.load(open(d + "/index.json"))
    rows = idx["rows"] if isinstance(idx, dict) and "rows" in idx else idx
    t0 = os.path.getmtime(d + "/garment.json"); t1 = os.path.getmtime(d + "/positions.npy")
    r = rules.get((g, s))
    pe = "%.2f / %.2f" % (r["summary"]["position_error_mm"], r["summary"]["shape_error_mm"]) if r else "-"
    base = "-"
    if r:
        m = r["train"]["methods"]
        mean = lambda k: sum(b["shape_error_mm"] for b in m[k]["bodies"]) / len(m[k]["bodies"])
        base = " / ".join("%.2f" % mean(k) for k in ("mlp", "ridge", "pca_floor"))
    print(f"| {gs} | {t1-t0:.0f} | {st.median(walls):.1f} | {st.median(fact) if fact else 0:.2f} | {len(rows)} | {pe} | {base} | {st.median(resid) if resid else 0:.1f} |")
for nf in t["noise_floor"]:
    a = nf["all"]
    print(nf["garment"], nf["size"], {k: "%.2f / %.2f" % (v["mean_mm"], v["max_mm"]) for k, v in a.items()})
for r in t["rules"]:
    sm = r["summary"]
    print(r["garment"], r["size"], "predict %.2f ms refine %.1f ms (warm %.2f / %.1f) pbs %.1f s" % (1e3*sm["predict_time_s"], 1e3*sm["refine_time_s"], 1e3*sm["predict_warm_time_s"], 1e3*sm["refine_warm_time_s"], sm["pbs_time_s"]))
