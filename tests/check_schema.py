"""Validates geograsp-cli output against docs/output-schema.json (python3-jsonschema)."""
import json
import os
import subprocess
import sys
import tempfile

import jsonschema

cli, root = sys.argv[1], sys.argv[2]
schema = json.load(open(os.path.join(root, "docs", "output-schema.json")))
jsonschema.Draft7Validator.check_schema(schema)
validator = jsonschema.Draft7Validator(schema)
samples = os.path.join(root, "data", "samples", "real")

with tempfile.TemporaryDirectory() as tmp:
    bad = os.path.join(tmp, "bad.pcd")
    open(bad, "w").write("not a cloud")
    runs = [
        [os.path.join(samples, "osd_learn33.pcd")],
        [os.path.join(samples, "milk.pcd"), "--set", "grasp.top_k=3"],
        [os.path.join(samples, "milk.pcd"), "--set", "grasp.max_amplitude_m=0.01"],
        [os.path.join(samples, "osd_learn0.pcd"), bad, "--set", "output.timings=false"],
        [os.path.join(samples, "haf_table1_zup.pcd"), "-c", os.path.join(root, "config", "haf-zup.json")],
        [os.path.join(samples, "osd_learn0.pcd"), "--hand", "robotiq-2f-85", "--arm", "pa10-mhi"],
        [os.path.join(samples, "osd_learn0.pcd"), "--set", "hand.fingers=4", "--set", "grasp.top_k=2"],
        [os.path.join(samples, "osd_learn0.pcd"), "--set", "hand.enabled=false"],
        [os.path.join(samples, "osd_learn0.pcd"), "--set", "arm.enabled=false"],
    ]
    failures = 0
    for args in runs:
        out = subprocess.run([cli, "grasp", "-q"] + args, capture_output=True, text=True).stdout
        doc = json.loads(out)
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.path))
        for e in errors[:5]:
            print("%s: %s at %s" % (" ".join(args), e.message, "/".join(map(str, e.path))))
        failures += len(errors)
    print("validated %d documents, %d errors" % (len(runs), failures))
    sys.exit(1 if failures else 0)
