#!/usr/bin/python3
"""A small YOLO-format dataset (Ultralytics layout) of drawn shapes, one look per class, for the
training smoke test of scripts/train-signs (tests/stack/signs/train_signs_test.cpp). Not sign
imagery: it checks that training runs and exports a model the backend loads, nothing more.

    make_smoke_dataset.py OUT_DIR [--images 20] [--seed 1]
"""
import argparse
import os
import random

from PIL import Image, ImageDraw

NAMES = ["stop", "parking", "priority", "crosswalk", "highway_entrance", "highway_exit", "roundabout",
         "one_way", "no_entry", "traffic_light_red", "traffic_light_yellow", "traffic_light_green"]
COLOURS = [(200, 20, 20), (20, 60, 200), (230, 200, 20), (20, 90, 220), (20, 150, 40), (20, 120, 40),
           (30, 80, 210), (30, 60, 190), (210, 10, 10), (250, 30, 30), (250, 200, 0), (30, 230, 60)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--images", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    n_val = max(2, a.images // 5)
    for split in ("train", "val"):
        os.makedirs(os.path.join(a.out, "images", split), exist_ok=True)
        os.makedirs(os.path.join(a.out, "labels", split), exist_ok=True)
    for i in range(a.images):
        split = "val" if i < n_val else "train"
        w, h = 640, 480
        img = Image.new("RGB", (w, h), tuple(rng.randint(60, 160) for _ in range(3)))
        d = ImageDraw.Draw(img)
        d.rectangle([0, h // 2, w, h], fill=(90, 90, 95))
        lines = []
        for _ in range(rng.randint(1, 3)):
            c = rng.randrange(len(NAMES))
            s = rng.randint(16, 120)
            x, y = rng.randint(0, w - s), rng.randint(0, h - s)
            if c >= 9:  # a housing with one lit lamp
                d.rectangle([x, y, x + s // 2, y + s], fill=(25, 25, 25))
                lamp = c - 9
                d.ellipse([x + 2, y + 2 + lamp * s // 3, x + s // 2 - 2, y + (lamp + 1) * s // 3 - 2], fill=COLOURS[c])
                bw = s // 2
            else:
                shape = c % 3
                if shape == 0:
                    d.ellipse([x, y, x + s, y + s], fill=COLOURS[c])
                elif shape == 1:
                    d.rectangle([x, y, x + s, y + s], fill=COLOURS[c])
                else:
                    d.polygon([(x + s / 2, y), (x + s, y + s / 2), (x + s / 2, y + s), (x, y + s / 2)], fill=COLOURS[c])
                d.rectangle([x + s / 3, y + s / 3, x + 2 * s / 3, y + 2 * s / 3], fill=(255, 255, 255) if c % 2 else (0, 0, 0))
                bw = s
            lines.append(f"{c} {(x + bw / 2) / w:.6f} {(y + s / 2) / h:.6f} {bw / w:.6f} {s / h:.6f}\n")
        img.save(os.path.join(a.out, "images", split, f"{i:05d}.png"))
        with open(os.path.join(a.out, "labels", split, f"{i:05d}.txt"), "w") as f:
            f.writelines(lines)
    with open(os.path.join(a.out, "data.yaml"), "w") as f:
        # the first line names the command, as aurigasim's datasets do (train-signs records it)
        f.write(f"# drawn-shapes smoke dataset (make_smoke_dataset.py --images {a.images} --seed {a.seed})\n")
        f.write(f"path: {os.path.abspath(a.out)}\ntrain: images/train\nval: images/val\nnames:\n")
        f.writelines(f"  {i}: {n}\n" for i, n in enumerate(NAMES))


if __name__ == "__main__":
    main()
