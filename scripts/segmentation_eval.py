#!/usr/bin/env python3
"""Segmentation against per-point labels: matched, merged, split and missed objects.

Usage: segmentation_eval.py FOLDER [-c CONFIG.json] [--set key=value]... [--methods euclidean,convex,lccp]
           [--min-iou 0.5] [--table-labels 1-9] [--object-min-label 20] [--json OUT.json] [--per-scene]
           [--every N] [--object-points LO-HI] [--group-by FIELD] [--folds K [--grid key=v1,v2,...]...]

Every PCD or PLY file in FOLDER with a `label` field is run through geograsp
(the Python module: build with -DGEOGRASP_PYTHON=ON, then PYTHONPATH=build/python,
or install it), and its objects (labels 2 + k of the result) are compared with
the file's own labels. The defaults are the Object Segmentation Database's (OSD):
labels 1-9 are the table, 20 and up are objects, 0 is neither.

A labelled object is
  matched  when one predicted object overlaps it with IoU >= --min-iou;
  merged   when not, and the predicted object holding most of its points also
           holds at least half of another labelled object;
  split    when not, and predicted objects hold at least half of its points
           between them (none enough alone);
  missed   otherwise (mostly table, or no object).
--every N reads organized clouds at every Nth row and column (from the first):
a sensor of 1/N the resolution, whose objects keep about 1/N^2 of their points
(unorganized clouds are skipped, named on stderr). --object-points LO-HI counts
only the labelled objects of LO to HI points (after --every); the others still
count as what a predicted object merges. Together they measure small objects.
Prints one line per scene with --per-scene, then the totals; --json writes both.
--group-by FIELD also counts the matched objects by the value of FIELD in each
object of NAME.truth.json beside the scene (geograsp-synth pairs write `group`:
twin, different, alone); objects without it, or scenes without a truth file,
count as "(none)".
--methods runs each cluster.method on every scene (read once) and prints the
methods side by side: matched, merged, split, missed, and the time per scene
(the clusters stage, and the whole method) of each, from the same run; lccp
needs a module built with PCL's segmentation (the geograsp_lccp target).
--folds K cross-validates the thresholds: the scenes (sorted by name) go to K
folds, scene i to fold i mod K; for each fold, every combination of the --grid
values (default: the convex segmentation's table.distance_threshold_m,
cluster.concavity_rad and cluster.roughness_factor, each at its default and
about a third below and above) is scored on the other folds, the one matching
the most objects there is chosen (a tie goes to the configured values), and it
is measured on the fold it never saw. It prints, per fold, the choice, its
recall where it was chosen and where it was not, and the configured values'
recall on that fold; then the held-out recall over all folds and its spread.
Exit status 0, 1 on a file it cannot read (named on stderr, the others still count).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np


def parse_range(text: str):
    lo, _, hi = text.partition("-")
    return int(lo), int(hi or lo)


def score_scene(truth: np.ndarray, predicted: np.ndarray, min_iou: float, object_min_label: int,
                object_points=None, matched_labels=None):
    """Counts for one scene; truth and predicted are per-point label arrays of equal length.
    object_points: (lo, hi) to count only the labelled objects of lo..hi points. matched_labels: a
    dict that gets each counted object's label -> whether it is matched."""
    truth = truth.reshape(-1).astype(np.int64)
    predicted = predicted.reshape(-1).astype(np.int64)
    ids = [int(t) for t in np.unique(truth) if t >= object_min_label]
    # Overlaps between labelled objects and predicted objects (labels >= 2).
    on_object = predicted >= 2
    pred_sizes = {int(p): int(n) for p, n in zip(*np.unique(predicted[on_object], return_counts=True))}
    overlap = {}  # truth id -> {predicted id: points in both}
    for t in ids:
        in_t = truth == t
        p, n = np.unique(predicted[in_t & on_object], return_counts=True)
        overlap[t] = {int(a): int(b) for a, b in zip(p, n)}
    sizes = {t: int(np.count_nonzero(truth == t)) for t in ids}
    counted = [t for t in ids if object_points is None or object_points[0] <= sizes[t] <= object_points[1]]
    counts = {"objects": len(counted), "matched": 0, "merged": 0, "split": 0, "missed": 0,
              "predicted": len(pred_sizes)}
    for t in counted:
        best_iou = 0.0
        for p, both in overlap[t].items():
            best_iou = max(best_iou, both / float(sizes[t] + pred_sizes[p] - both))
        if matched_labels is not None:
            matched_labels[t] = best_iou >= min_iou
        if best_iou >= min_iou:
            counts["matched"] += 1
            continue
        if overlap[t]:
            holder = max(overlap[t], key=lambda p: (overlap[t][p], -p))
            others = [u for u in ids if u != t and overlap[u].get(holder, 0) * 2 >= sizes[u]]
            if others:
                counts["merged"] += 1
                continue
            if sum(overlap[t].values()) * 2 >= sizes[t]:
                counts["split"] += 1
                continue
        counts["missed"] += 1
    return counts


def truth_field(cloud_path, field):
    """label -> the value of `field` of each object in the truth file beside the cloud (NAME.truth.json);
    empty when there is none or it cannot be read."""
    path = os.path.splitext(cloud_path)[0] + ".truth.json"
    try:
        with open(path) as f:
            doc = json.load(f)
        return {int(o["label"]): str(o[field]) for o in doc.get("objects", []) if field in o and "label" in o}
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        return {}


def make_settings(geograsp, pairs, config=None):
    """Settings from `config` (a JSON file, as the CLI's -c) with the given key=value pairs applied;
    raises ValueError naming the bad one."""
    try:
        settings = geograsp.Settings.from_json(config) if config else geograsp.Settings()
    except (ValueError, OSError, geograsp.Error) as e:
        raise ValueError(str(e)) from None
    for kv in pairs:
        key, sep, value = kv.partition("=")
        if not sep:
            raise ValueError(f"--set {kv}: expected key=value")
        try:
            settings.set(key, value)
        except (ValueError, geograsp.Error) as e:
            raise ValueError(f"--set {kv}: {e}") from None
    return settings


def labelled_scenes(geograsp, folder, failed):
    """(file name, path, cloud) of each PCD or PLY file in `folder` with a label field, sorted by
    name; a file that cannot be read is named on stderr and appended to `failed`."""
    for name in sorted(f for f in os.listdir(folder) if f.lower().endswith((".pcd", ".ply"))):
        path = os.path.join(folder, name)
        try:
            cloud = geograsp.read_cloud(path)
        except (geograsp.Error, OSError, ValueError) as e:
            print(f"segmentation_eval: {path}: {e}", file=sys.stderr)
            failed.append(path)
            continue
        if cloud.labels is not None:
            yield name, path, cloud


def summary_line(total, scenes, clusters_ms, seconds, min_iou):
    n = max(total["objects"], 1)
    return (f"{scenes} scenes, {total['objects']} labelled objects: matched {total['matched']} "
            f"({total['matched'] / n:.3f}) at IoU >= {min_iou}, merged {total['merged']}, split {total['split']}, "
            f"missed {total['missed']}; {total['predicted']} predicted objects; "
            f"per scene {clusters_ms / max(scenes, 1):.1f} ms in the clusters stage, "
            f"{1000 * seconds / max(scenes, 1):.1f} ms in all")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder")
    ap.add_argument("-c", "--config", help="a JSON configuration file, as the CLI's -c (before --set)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a geograsp setting, as the CLI's --set (repeatable)")
    ap.add_argument("--min-iou", type=float, default=0.5)
    ap.add_argument("--table-labels", default="1-9", help="labels of the table (unused but for the report)")
    ap.add_argument("--object-min-label", type=int, default=20)
    ap.add_argument("--json", help="write the per-scene and total counts here")
    ap.add_argument("--per-scene", action="store_true")
    ap.add_argument("--methods", help="comma-separated cluster.method values to run side by side")
    ap.add_argument("--every", type=int, default=1, metavar="N",
                    help="organized clouds at every Nth row and column (a sensor of 1/N the resolution)")
    ap.add_argument("--object-points", metavar="LO-HI",
                    help="count only the labelled objects of LO to HI points (e.g. 200-350)")
    ap.add_argument("--group-by", metavar="FIELD",
                    help="also count the matched objects by this field of the scenes' truth files")
    ap.add_argument("--folds", type=int, default=0, metavar="K",
                    help="cross-validate the --grid thresholds over K folds of the scenes")
    ap.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                    help="a setting's candidate values for --folds (repeatable)")
    a = ap.parse_args()
    if a.folds:
        if a.folds < 2 or a.methods:
            print("segmentation_eval: --folds needs K >= 2 and no --methods", file=sys.stderr)
            return 2
        return cross_validate(a)
    try:
        object_points = parse_range(a.object_points) if a.object_points else None
    except ValueError:
        print(f"segmentation_eval: --object-points {a.object_points}: expected LO-HI", file=sys.stderr)
        return 2
    if a.every < 1:
        print(f"segmentation_eval: --every {a.every}: expected 1 or more", file=sys.stderr)
        return 2

    import geograsp  # after argparse: --help works without the module

    methods = [m for m in a.methods.split(",") if m] if a.methods else [None]
    try:
        settings = {m: make_settings(geograsp, a.set + ([f"cluster.method={m}"] if m else []), a.config)
                    for m in methods}
    except ValueError as e:
        print(f"segmentation_eval: {e}", file=sys.stderr)
        return 2
    if not os.path.isdir(a.folder):
        print(f"segmentation_eval: {a.folder}: not a folder", file=sys.stderr)
        return 2
    keys = ("objects", "matched", "merged", "split", "missed", "predicted")
    total = {m: dict.fromkeys(keys, 0) for m in methods}
    seconds = dict.fromkeys(methods, 0.0)
    clusters_ms = dict.fromkeys(methods, 0.0)
    scenes = {m: [] for m in methods}
    groups = {m: {} for m in methods}  # --group-by: value -> [objects, matched]
    unread = []
    failed = 0
    for name, path, cloud in labelled_scenes(geograsp, a.folder, unread):
        if a.every > 1:
            if not cloud.organized:
                print(f"segmentation_eval: {path}: not organized; --every needs rows and columns, skipped",
                      file=sys.stderr)
                continue
            n = a.every
            cloud = geograsp.Cloud(points=np.ascontiguousarray(cloud.points[::n, ::n]),
                                   labels=np.ascontiguousarray(cloud.labels[::n, ::n]), frame=cloud.frame,
                                   viewpoint=cloud.viewpoint, path=cloud.path, format=cloud.format)
        value_of = truth_field(path, a.group_by) if a.group_by else {}  # --group-by: label -> value
        for m in methods:
            try:
                t0 = time.perf_counter()
                result = geograsp.compute_grasps(cloud, settings=settings[m])
                seconds[m] += time.perf_counter() - t0
            except (geograsp.Error, OSError, ValueError) as e:
                print(f"segmentation_eval: {path}: {e}", file=sys.stderr)
                failed += 1
                continue
            matched_labels = {}
            c = score_scene(cloud.labels, result.labels, a.min_iou, a.object_min_label, object_points,
                            matched_labels)
            if a.group_by:
                for label, ok in matched_labels.items():
                    g = groups[m].setdefault(value_of.get(label, "(none)"), [0, 0])
                    g[0] += 1
                    g[1] += int(ok)
            c["clusters_ms"] = round(result.timings_ms.get("clusters", 0.0), 3)
            clusters_ms[m] += c["clusters_ms"]
            scenes[m].append({"file": name, **c})
            for k in keys:
                total[m][k] += c[k]
            if a.per_scene:
                label = f"{m:10s} " if m else ""
                print(f"{label}{name:24s} {c['matched']:3d}/{c['objects']:<3d} merged {c['merged']:2d}"
                      f"  split {c['split']:2d}  missed {c['missed']:2d}  predicted {c['predicted']:3d}")
    if methods == [None]:
        print(summary_line(total[None], len(scenes[None]), clusters_ms[None], seconds[None], a.min_iou))
    else:
        print(f"{'method':10s} {'matched':>14s} {'merged':>6s} {'split':>5s} {'missed':>6s} {'predicted':>9s}"
              f" {'clusters ms':>11s} {'all ms':>7s}   (per scene, {len(scenes[methods[0]])} scenes)")
        for m in methods:
            t, k = total[m], max(len(scenes[m]), 1)
            print(f"{m:10s} {t['matched']:4d}/{t['objects']:<3d} {t['matched'] / max(t['objects'], 1):.3f}"
                  f" {t['merged']:6d} {t['split']:5d} {t['missed']:6d} {t['predicted']:9d}"
                  f" {clusters_ms[m] / k:11.1f} {1000 * seconds[m] / k:7.1f}")
    if a.group_by:
        print(f"by {a.group_by}:")
        for m in methods:
            parts = [f"{v} {g[1]}/{g[0]} ({g[1] / max(g[0], 1):.3f})" for v, g in sorted(groups[m].items())]
            print(f"{(m or ''):10s} " + ", ".join(parts))
    if a.json:
        def block(m):
            n = max(total[m]["objects"], 1)
            b = {"total": total[m], "recall": total[m]["matched"] / n, "scenes": scenes[m],
                 "clusters_ms_per_scene": clusters_ms[m] / max(len(scenes[m]), 1),
                 "ms_per_scene": 1000 * seconds[m] / max(len(scenes[m]), 1)}
            if a.group_by:
                b["groups"] = {v: {"objects": g[0], "matched": g[1]} for v, g in sorted(groups[m].items())}
            return b
        doc = {"schema": "geograsp-segmentation-eval/1", "folder": a.folder, "min_iou": a.min_iou,
               "settings": a.set, "every": a.every, "object_points": list(object_points) if object_points else None}
        if methods == [None]:
            doc.update(block(None))
        else:
            doc["methods"] = {m: block(m) for m in methods}
        with open(a.json, "w") as f:
            json.dump(doc, f, indent=1)
    return 1 if failed or unread else 0


DEFAULT_GRID = ["table.distance_threshold_m=0.004,0.006,0.008", "cluster.concavity_rad=0.35,0.5,0.65",
                "cluster.roughness_factor=1.8,2.4,3.0"]


def cross_validate(a) -> int:
    import itertools

    import geograsp

    grid = []
    for g in a.grid or DEFAULT_GRID:
        key, sep, values = g.partition("=")
        if not sep or not values:
            print(f"segmentation_eval: --grid {g}: expected key=v1,v2,...", file=sys.stderr)
            return 2
        grid.append((key, values.split(",")))
    combos = [tuple(zip([k for k, _ in grid], vs)) for vs in itertools.product(*[v for _, v in grid])]
    try:
        base = make_settings(geograsp, a.set, a.config)
        settings = [make_settings(geograsp, a.set + [f"{k}={v}" for k, v in c], a.config) for c in combos]
    except ValueError as e:
        print(f"segmentation_eval: {e}", file=sys.stderr)
        return 2
    # The combination equal to the configured values wins ties (else the first listed).
    def distance(c):
        return sum(abs(float(v) - float(base[k])) / max(abs(float(base[k])), 1e-9) for k, v in c)
    preference = sorted(range(len(combos)), key=lambda i: (distance(combos[i]), i))
    rank = {i: r for r, i in enumerate(preference)}
    if not os.path.isdir(a.folder):
        print(f"segmentation_eval: {a.folder}: not a folder", file=sys.stderr)
        return 2
    counts = []  # per scene: (objects, [matched per combination], matched with the configured values)
    names = []
    failed = []
    for name, path, cloud in labelled_scenes(geograsp, a.folder, failed):
        row, objects = [], 0
        for s in settings + [base]:
            c = score_scene(cloud.labels, geograsp.compute_grasps(cloud, settings=s).labels, a.min_iou,
                            a.object_min_label, None)
            row.append(c["matched"])
            objects = c["objects"]
        counts.append((objects, row[:-1], row[-1]))
        names.append(name)
    k = a.folds
    folds = []
    held_matched = held_objects = 0
    for f in range(k):
        train = [i for i in range(len(counts)) if i % k != f]
        test = [i for i in range(len(counts)) if i % k == f]
        train_objects = sum(counts[i][0] for i in train)
        test_objects = sum(counts[i][0] for i in test)
        score = [sum(counts[i][1][j] for i in train) for j in range(len(combos))]
        best = max(range(len(combos)), key=lambda j: (score[j], -rank[j]))
        held = sum(counts[i][1][best] for i in test)
        as_configured = sum(counts[i][2] for i in test)
        held_matched += held
        held_objects += test_objects
        folds.append({"fold": f + 1, "scenes": [names[i] for i in test], "chosen": dict(combos[best]),
                      "train": [score[best], train_objects], "held_out": [held, test_objects],
                      "configured_held_out": [as_configured, test_objects]})
        chosen = " ".join(f"{kk}={v}" for kk, v in combos[best])
        print(f"fold {f + 1} ({len(test)} scenes): chose {chosen}: {score[best]}/{train_objects} "
              f"({score[best] / max(train_objects, 1):.3f}) where chosen, held out {held}/{test_objects} "
              f"({held / max(test_objects, 1):.3f}); the configured values there {as_configured}/{test_objects} "
              f"({as_configured / max(test_objects, 1):.3f})")
    rates = [fo["held_out"][0] / max(fo["held_out"][1], 1) for fo in folds]
    configured_all = sum(c[2] for c in counts)
    all_objects = sum(c[0] for c in counts)
    print(f"cross-validated ({k} folds, {len(combos)} combinations, {len(counts)} scenes): held out "
          f"{held_matched}/{held_objects} ({held_matched / max(held_objects, 1):.3f}), folds "
          f"{min(rates):.3f}-{max(rates):.3f}; the configured values {configured_all}/{all_objects} "
          f"({configured_all / max(all_objects, 1):.3f}), tuned on all of these scenes")
    if a.json:
        with open(a.json, "w") as out:
            json.dump({"schema": "geograsp-segmentation-eval/1", "folder": a.folder, "min_iou": a.min_iou,
                       "settings": a.set, "grid": [[kk, v] for kk, v in grid], "folds": folds,
                       "held_out": [held_matched, held_objects],
                       "configured": [configured_all, all_objects]}, out, indent=1)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
