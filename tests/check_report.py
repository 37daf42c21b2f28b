#!/usr/bin/python3
"""batch --report end to end: the HTML is well formed and self-contained (no
network resource, no script), it shows every cloud, and headless Chromium
renders it (checked on the screenshot: the header band, the thumbnails'
contact discs). Usage: check_report.py GEOGRASP_CLI ROOT [CHROMIUM]"""
import html.parser
import os
import shutil
import subprocess
import sys
import tempfile

cli, root = sys.argv[1], sys.argv[2]
chromium = sys.argv[3] if len(sys.argv) > 3 else ""
VOID = {"meta", "img", "br", "hr", "input", "link", "source", "wbr", "area", "base", "col", "embed", "track"}


class Checker(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.images, self.cards, self.doctype = [], [], 0, 0, False

    def handle_decl(self, decl):
        self.doctype = self.doctype or decl.lower() == "doctype html"

    def handle_starttag(self, tag, attrs):
        if tag in ("script", "link", "iframe", "object", "embed"):
            self.errors.append("<%s> in a self-contained report" % tag)
        for name, value in attrs:
            if name in ("src", "href", "srcset", "action", "poster") and value and not value.startswith(("data:", "#")):
                self.errors.append("%s=%r loads a resource" % (name, value[:80]))
            if name == "class" and value and value.split()[0] == "card":
                self.cards += 1
        if tag == "img":
            self.images += 1
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1][0] != tag:
            self.errors.append("</%s> at line %d closes %s" % (tag, self.getpos()[0],
                                                             self.stack[-1] if self.stack else "nothing"))
            return
        self.stack.pop()

    def handle_data(self, data):
        if "url(" in data and ("http:" in data or "https:" in data):
            self.errors.append("a CSS url() to the network")


def main():
    tmp = tempfile.mkdtemp()
    try:
        ds = os.path.join(tmp, "ds")
        shutil.copytree(os.path.join(root, "data", "samples", "scenes"), os.path.join(ds, "scenes"))
        os.makedirs(os.path.join(ds, "real"))
        shutil.copy(os.path.join(root, "data", "samples", "real", "milk.pcd"), os.path.join(ds, "real"))
        with open(os.path.join(ds, "real", "grasp.txt"), "w") as f:
            f.write("0.01,0.02,0.6,0.06,0.02,0.6\n")
        with open(os.path.join(ds, "real", "broken.pcd"), "w") as f:
            f.write("VERSION .7\nFIELDS x y z\nPOINTS 1000000000\n")
        report = os.path.join(tmp, "report.html")
        run = subprocess.run([cli, "batch", ds, "-o", os.path.join(tmp, "r.jsonl"), "--report", report,
                              "--reference", "grasp.txt", "--truth", "auto", "-q", "--set", "render.report_thumbnails=6"],
                             capture_output=True, text=True)
        assert run.returncode == 1, run.stderr  # the broken file
        text = open(report, encoding="utf-8").read()
        checker = Checker()
        checker.feed(text)
        checker.close()
        errors = checker.errors + ["unclosed <%s> from line %d" % (t, p[0]) for t, p in checker.stack]
        assert checker.doctype, "no <!DOCTYPE html>"
        assert not errors, "\n".join(errors)
        records = len(open(os.path.join(tmp, "r.jsonl")).read().splitlines())
        assert checker.cards == records == 7, (checker.cards, records)
        assert checker.images == 5, checker.images  # the first 6 inputs (render.report_thumbnails) hold the broken one
        for needle in ("Time per object against its size", "Best rank per object", "Distance to the reference",
                       "Success against the friction coefficient", "broken.pcd", "error: ", "(all)"):
            assert needle in text, "the report lacks %r" % needle
        print("report: well formed, self-contained, %d clouds, %d thumbnails" % (checker.cards, checker.images))

        # Two shards merged: the same cards, without thumbnails.
        for k in (1, 2):
            subprocess.run([cli, "batch", ds, "-q", "--shard", "%d/2" % k, "-o", os.path.join(tmp, "s%d.jsonl" % k)],
                           capture_output=True)
        merged = os.path.join(tmp, "merged.html")
        run = subprocess.run([cli, "merge", os.path.join(tmp, "s1.jsonl"), os.path.join(tmp, "s2.jsonl"), "-q",
                              "--report", merged], capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        m = Checker()
        m.feed(open(merged, encoding="utf-8").read())
        m.close()
        assert not m.errors and not m.stack and m.cards == 7 and m.images == 0, (m.errors, m.cards, m.images)
        print("merge --report: well formed, 7 clouds from two shards")

        # grasp --render / --annotated-out end to end, {name} with several clouds.
        scenes = os.path.join(ds, "scenes")
        clouds = [os.path.join(scenes, "clear_5.pcd"), os.path.join(ds, "real", "milk.pcd")]
        run = subprocess.run([cli, "grasp", *clouds, "-q", "-o", os.path.join(tmp, "g.json"), "--view", "side",
                              "--render", os.path.join(tmp, "{name}.png"), "--annotated-out",
                              os.path.join(tmp, "{name}.ply"), "--set", "render.width_px=640",
                              "--set", "render.height_px=400"], capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        for name in ("clear_5", "milk"):
            png = open(os.path.join(tmp, name + ".png"), "rb").read()
            assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[16:24] == (640).to_bytes(4, "big") + (400).to_bytes(4, "big")
            ply = open(os.path.join(tmp, name + ".ply"), "rb").read()
            assert ply.startswith(b"ply\nformat binary_little_endian 1.0\n") and b"element face" in ply
        run = subprocess.run([cli, "grasp", *clouds, "-q", "--render", os.path.join(tmp, "one.png")],
                             capture_output=True, text=True)
        assert run.returncode == 2 and "{name}" in run.stderr, run.stderr
        print("grasp --render/--annotated-out: PNG 640x400 and PLY per cloud; one file for two clouds refused")

        if not chromium:
            print("chromium not found: the screenshot check did not run")
            return
        shot = os.path.join(tmp, "shot.png")
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                        "--disable-background-networking", "--disable-component-update", "--disable-sync",
                        "--user-data-dir=" + os.path.join(tmp, "profile"), "--hide-scrollbars",
                        "--window-size=1280,2400", "--screenshot=" + shot, "file://" + report],
                       capture_output=True, timeout=120)
        from PIL import Image
        img = Image.open(shot).convert("RGB")
        assert img.size == (1280, 2400), img.size
        px = img.load()
        header = sum(1 for x in range(0, 1280, 8) for y in range(2, 60, 4) if px[x, y] == (0x1f, 0x3b, 0x5c))
        assert header > 0.8 * (1280 // 8) * 15, "no header band in the screenshot (%d)" % header
        magenta = sum(1 for x in range(1280) for y in range(300, 2400, 2) if px[x, y] == (255, 0, 255))
        assert magenta > 50, "no thumbnail contact discs in the screenshot (%d pixels)" % magenta
        print("chromium: the report rendered (header band, %d magenta contact pixels)" % magenta)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


main()
