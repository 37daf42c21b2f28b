#!/usr/bin/env python3
"""Clearing trials on rendered clutter (issue 34), as GPD's clutter trials count them.

For each scene of CLUTTER_DIR (NAME.pcd with NAME.truth.json, from geograsp-synth clutter): the
robot takes the objects in geograsp's pick order. An attempt grasps the first object of the order
that has a grasp and has not failed in this state of the scene; it succeeds when its best grasp
holds its object and its hand clears the scene (the truth block's `success`). A success removes
the object: the scene is rendered again without it (geograsp-synth rerender) and seen anew. After
3 failures in a row, or when no object is left to try, the trial stops.

Prints one line per scene and the totals: clearance rate (objects removed / objects) and attempt
success (successes / attempts), then the failed attempts by object name; --json writes them, with
each scene's attempts (step, object, name, success, the truth criteria that failed, what the hand
met) and why its trial stopped.

Usage: clearing_trials.py CLUTTER_DIR [--build build] [--meshes data/samples/meshes]
                          [--json out.json] [--set key=value ...]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clutter_dir")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--meshes", default=os.path.join(root, "data", "samples", "meshes"))
    ap.add_argument("--json", help="write the per-scene and total figures here")
    ap.add_argument("--set", action="append", default=[], help="passed to geograsp-cli grasp")
    ap.add_argument("--max-failures", type=int, default=3)
    a = ap.parse_args()
    cli = os.path.join(a.build, "bin", "geograsp-cli")
    synth = os.path.join(a.build, "bin", "geograsp-synth")
    for tool in (cli, synth):
        if not os.access(tool, os.X_OK):
            sys.exit("clearing_trials: %s is not built (./scripts/setup.sh runtime)" % tool)
    scenes = sorted(f[:-4] for f in os.listdir(a.clutter_dir)
                    if f.endswith(".pcd") and os.path.exists(os.path.join(a.clutter_dir, f[:-4] + ".truth.json")))
    if not scenes:
        sys.exit("clearing_trials: no NAME.pcd with NAME.truth.json in %s" % a.clutter_dir)
    work = tempfile.mkdtemp(prefix="geograsp-trials-")
    totals = {"objects": 0, "removed": 0, "attempts": 0, "successes": 0}
    rows = []
    failed_by_name = {}
    try:
        for name in scenes:
            cloud = os.path.join(a.clutter_dir, name + ".pcd")
            with open(os.path.join(a.clutter_dir, name + ".truth.json")) as f:
                objects = len(json.load(f)["objects"])
            removed = attempts = successes = failures = 0
            tried = set()  # objects that failed in this state of the scene
            step = 0
            log = []  # one record per attempt
            stopped = "cleared"
            while failures < a.max_failures and removed < objects:
                out = os.path.join(work, "result.json")
                cmd = [cli, "grasp", cloud, "--truth", "auto", "-o", out, "-q"]
                for kv in a.set:
                    cmd += ["--set", kv]
                run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                if run.returncode not in (0, 3) or not os.path.exists(out):
                    sys.exit("clearing_trials: %s: geograsp-cli failed: %s" % (cloud, run.stderr.strip()))
                with open(out) as f:
                    doc = json.load(f)
                truth_block = doc.get("truth") or {}
                if "per_object" not in truth_block:
                    sys.exit("clearing_trials: %s: no truth verdict: %s" %
                             (cloud, truth_block.get("error", "the document has no truth block")))
                verdict = {p["object"]: p for p in truth_block["per_object"]}
                order = [k for k in doc["pick_order"] if doc["objects"][k]["grasps"] and k not in tried]
                if not order:
                    left = {}
                    for o in doc["objects"]:
                        why = "failed in this state" if o["id"] in tried else o["status"]
                        left[why] = left.get(why, 0) + 1
                    stopped = ("no object left to try (%s)" % ", ".join("%s %d" % kv for kv in sorted(left.items()))
                               if left else "no object found")
                    break
                k = order[0]
                attempts += 1
                p = verdict.get(k, {})
                grasp = p.get("grasp") or {}
                criteria = grasp.get("criteria") or {}
                record = {"step": step, "object": k, "name": p.get("name"), "success": bool(grasp.get("success")),
                          "failed": sorted(c for c, ok in criteria.items() if not ok),
                          "collision": grasp.get("collision")}
                log.append(record)
                if grasp.get("success") and p.get("truth_label") is not None:
                    successes += 1
                    removed += 1
                    failures = 0
                    tried = set()
                    step += 1
                    nxt = os.path.join(work, "%s_%02d.pcd" % (name, step))
                    truth = cloud[:-4] + ".truth.json"
                    r = subprocess.run([synth, "rerender", truth, nxt, "--without", str(p["truth_label"]),
                                        "--meshes", a.meshes], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                       text=True)
                    if r.returncode != 0:
                        sys.exit("clearing_trials: %s: rerender failed: %s" % (truth, r.stderr.strip()))
                    cloud = nxt
                else:
                    failures += 1
                    tried.add(k)
                    record["success"] = False
                    who = p.get("name") or "(no true object)"
                    failed_by_name[who] = failed_by_name.get(who, 0) + 1
            if failures >= a.max_failures:
                stopped = "%d failures in a row" % a.max_failures
            rows.append({"scene": name, "objects": objects, "removed": removed, "attempts": attempts,
                         "successes": successes, "stopped": stopped, "attempt_log": log})
            for key in totals:
                totals[key] += rows[-1][key]
            print("%-14s %d objects, %d removed, %d of %d attempts succeeded" %
                  (name, objects, removed, successes, attempts))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    clearance = totals["removed"] / max(1, totals["objects"])
    success = totals["successes"] / max(1, totals["attempts"])
    print("total: %d scenes, %d objects, clearance rate %.3f (%d removed), attempt success %.3f (%d of %d)" %
          (len(rows), totals["objects"], clearance, totals["removed"], success, totals["successes"],
           totals["attempts"]))
    by_name = sorted(failed_by_name.items(), key=lambda kv: (-kv[1], kv[0]))
    if by_name:
        print("failed attempts by object: " + ", ".join("%s %d" % kv for kv in by_name))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"scenes": rows, "totals": dict(totals, clearance_rate=round(clearance, 6),
                                                      attempt_success=round(success, 6),
                                                      failed_attempts_by_name=dict(by_name))}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
