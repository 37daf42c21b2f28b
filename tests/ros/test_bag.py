#!/usr/bin/env python3
"""batch on a ROS 1 bag against batch on the same clouds as PCD files.

  test_bag.py CLI SOURCE_DIR

Writes bags of bundled clouds with the rosbag API (write_bag.py: padded float32
points, read in place; uncompressed and lz4), and with float64 points in another field order
(uncompressed and bz2)
(copied; clouds without a VIEWPOINT: a message has none, TF gives its frame); `batch BAG --topic T` must give each message the record `batch` gives
its PCD file, but for input; --every 2, -j 2, --resume and --shard work on
messages; a bag cut short gives the messages before the cut, then an error
record, and exit status 1.
"""
import json
import os
import subprocess
import sys
import tempfile

cli, src = sys.argv[1:3]
here = os.path.dirname(os.path.abspath(__file__))
tmp = tempfile.mkdtemp(prefix="geograsp-bag-")
clouds = [os.path.join(src, "data", "samples", p) for p in
          ("real/osd_learn33.pcd", "real/milk.pcd", "scenes/clear_5.pcd", "scenes/clear_7.pcd")]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def batch(*args):
    out = os.path.join(tmp, "out.jsonl")
    p = subprocess.run([cli, "batch", *args, "-o", out, "-q", "--set", "output.timings=false"], capture_output=True,
                       text=True)
    with open(out) as f:
        return p.returncode, [json.loads(line) for line in f], p.stderr


def strip(record):
    r = dict(record)
    for k in ("input", "name", "index"):
        r.pop(k, None)
    return r


def write(name, layout, compression="none"):
    path = os.path.join(tmp, name)
    subprocess.run([sys.executable, os.path.join(here, "write_bag.py"), path, "/camera/depth/points",
                    "--layout", layout, "--compression", compression, *clouds], check=True, stdout=subprocess.DEVNULL)
    return path


status, files, _ = batch(*clouds)
check(status == 0 and len(files) == len(clouds), "batch on the PCD files")
by_index = {r["index"]: r for r in files}
for layout, compression in (("padded", "none"), ("float64", "none"), ("padded", "lz4"), ("float64", "bz2")):
    bag = write("%s_%s.bag" % (layout, compression), layout, compression)
    layout = "%s/%s" % (layout, compression)
    status, recs, err = batch(bag, "--topic", "/camera/depth/points", "-j", "2")
    check(status == 0 and len(recs) == len(clouds), "%s: one record per message (%s)" % (layout, err.strip()))
    for r in recs:
        i = r["input"]["message_index"]
        check(strip(r) == strip(by_index[i]), "%s: message %d equals %s but for input" %
              (layout, i, os.path.basename(clouds[i])))
        check(r["input"]["topic"] == "/camera/depth/points" and r["input"]["stamp"]["sec"] == 1000 + i and
              r["input"]["path"] == bag, "%s: message %d's input names the bag, topic and stamp" % (layout, i))

bag = os.path.join(tmp, "padded_none.bag")
status, recs, _ = batch(bag, "--topic", "/camera/depth/points", "--every", "2")
check(sorted(r["input"]["message_index"] for r in recs) == [0, 2], "--every 2: messages 0 and 2")
status, recs, err = batch(bag)
check(status != 0 and "needs --topic" in err and "/camera/depth/points" in err,
      "a bag without --topic: an error that lists its cloud topics")

# A message the method refuses (a z-up cloud without its camera pose): its error line names the message.
zup = os.path.join(tmp, "zup.bag")
subprocess.run([sys.executable, os.path.join(here, "write_bag.py"), zup, "/camera/depth/points", clouds[1],
                os.path.join(src, "data", "samples", "real", "haf_table1_zup.pcd")], check=True, stdout=subprocess.DEVNULL)
status, recs, err = batch(zup, "--topic", "/camera/depth/points")
check(status == 1 and "zup.bag: message 1 on /camera/depth/points: the cloud is in a z-up frame" in err,
      "a message the method refuses: exit 1, its line names the bag and the message")
check(sorted(("error" in r, r["input"].get("message_index")) for r in recs) == [(False, 0), (True, 1)],
      "a message the method refuses: its own error record, the other message's record whole")

# --shard 1/2 then --resume with everything: the rest only.
out = os.path.join(tmp, "resume.jsonl")
subprocess.run([cli, "batch", bag, "--topic", "/camera/depth/points", "--shard", "1/2", "-o", out, "-q",
                "--set", "output.timings=false"], check=True)
subprocess.run([cli, "batch", bag, "--topic", "/camera/depth/points", "--resume", "-o", out, "-q",
                "--set", "output.timings=false"], check=True)
with open(out) as f:
    idx = sorted(json.loads(line)["input"]["message_index"] for line in f)
check(idx == [0, 1, 2, 3], "--shard 1/2, then --resume: each message once (%s)" % idx)

# Cut inside the third message.
with open(bag, "rb") as f:
    data = f.read()
offsets = [data.find(b"between %d" % i) for i in range(len(clouds))]
cut = os.path.join(tmp, "cut.bag")
with open(cut, "wb") as f:
    f.write(data[:offsets[1] + (offsets[2] - offsets[1]) // 2])
status, recs, err = batch(cut, "--topic", "/camera/depth/points")
good = [r for r in recs if "error" not in r]
bad = [r for r in recs if "error" in r]
check(status == 1, "a cut bag: exit status 1 (%d)" % status)
check(sorted(r["input"]["message_index"] for r in good) == [0, 1], "a cut bag: the messages before the cut")
check(len(bad) == 1 and "truncated" in bad[0]["error"] and bad[0]["input"]["path"] == cut,
      "a cut bag: one error record naming the bag: %s" % (bad[0]["error"] if bad else None))
check(all(strip(r) == strip(by_index[r["input"]["message_index"]]) for r in good),
      "a cut bag: its whole messages' records are unchanged")

if failures:
    sys.exit("%d checks failed" % len(failures))
print("all checks passed")
