#!/usr/bin/env python3
"""Lay the Sumner-Popovic cat/lion poses out as compare.sh reads FAUST_r.

usage: sumner_layout.py SUMNER_DIR OUT_DIR
  SUMNER_DIR: ../shared/data/SumnerDT_cat_lion (cat-poses/, lion-poses/, lion2cat)
  OUT_DIR gets vtx_5k/<shape>.off (the OBJ meshes as OFF, 0-based faces),
  corres/<shape>.vts and test_pairs_in_this_split.txt.

Ground truth in one index space, the lion's vertices k = 0..4999 (1-based in
the .vts files): a lion pose's entry k is vertex k, a cat pose's is
lion2cat[k] (pyFM's file, 0-based). Within a species that is the identity on
those vertices; across species it is lion2cat. There is no symmetric ground
truth: <shape>.sym.vts repeats <shape>.vts, so compare.sh's flip column is
meaningless here. Pairs: the reference pose to each pose of its species, and
lion-k -> cat-k for every pose (the direction of pyFM's example).
"""
import os
import sys


def obj_to_off(src, dst):
    verts, faces = [], []
    with open(src) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                verts.append(t[1:4])
            elif t[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in t[1:4]])
    with open(dst, "w") as f:
        f.write(f"OFF\n{len(verts)} {len(faces)} 0\n")
        f.writelines(" ".join(v) + "\n" for v in verts)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)
    return len(verts)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    os.makedirs(os.path.join(out, "vtx_5k"), exist_ok=True)
    os.makedirs(os.path.join(out, "corres"), exist_ok=True)
    with open(os.path.join(src, "lion2cat")) as f:
        lion2cat = [int(x) for x in f.read().split()]
    poses = ["reference", "01", "02", "03", "04"]
    for species in ("cat", "lion"):
        for p in poses:
            name = f"{species}-{p}"
            n = obj_to_off(
                os.path.join(src, f"{species}-poses", f"{name}.obj"),
                os.path.join(out, "vtx_5k", f"{name}.off"),
            )
            idx = [k + 1 for k in range(len(lion2cat))] if species == "lion" else [c + 1 for c in lion2cat]
            if max(idx) > n:
                sys.exit(f"{name}: ground-truth index {max(idx)} > {n} vertices")
            for suffix in (".vts", ".sym.vts"):
                with open(os.path.join(out, "corres", name + suffix), "w") as f:
                    f.write("\n".join(map(str, idx)) + "\n")
    pairs = [(f"{s}-reference", f"{s}-{p}") for s in ("cat", "lion") for p in poses[1:]]
    pairs += [(f"lion-{p}", f"cat-{p}") for p in poses]
    with open(os.path.join(out, "test_pairs_in_this_split.txt"), "w") as f:
        f.writelines(f"{a} {b}\n" for a, b in pairs)


if __name__ == "__main__":
    main()
