#!/usr/bin/env python3
"""The batch report in a real browser (Debian's chromium, headless): runs
`pathwarp batch` on a few scenarios, then loads DIR/report.html and checks that
  - the page logs no console message at all (errors, warnings, failed loads),
  - its summary table has one row per scenario of summary.json, each with a
    verdict cell and a section the row links to, every figure decoded,
  - a screenshot of it is not blank (many colours, much non-white).
The checker is first shown to fail on a page with a console error and a
broken image. Usage: report_browser_test.py PATHWARP SOURCE_DIR
"""
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

from PIL import Image

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--hide-scrollbars", "--enable-logging=stderr", "--v=0"]


def fail(message):
    print(f"report_browser_test: {message}", file=sys.stderr)
    sys.exit(1)


def chromium(work, url, *args):
    """Runs headless chromium on `url` with a fresh profile; returns (stdout, stderr)."""
    browser = shutil.which("chromium")
    if browser is None:
        fail("chromium not found (tools/setup.sh installs the Debian package chromium)")
    profile = tempfile.mkdtemp(dir=work, prefix="profile-")
    p = subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", *args, url],
                       capture_output=True, text=True, timeout=240, check=False, cwd=work)
    if p.returncode != 0:
        fail(f"chromium exited with {p.returncode}: {p.stderr[-2000:]}")
    return p.stdout, p.stderr


def console_messages(stderr):
    # chromium logs every console message (and script error) as CONSOLE(line)] "text"
    return [line for line in stderr.splitlines() if "CONSOLE" in line]


class Dom(html.parser.HTMLParser):
    """Rows of table#summary, section ids, and images with their natural sizes unknown."""

    def __init__(self):
        super().__init__()
        self.in_summary = self.in_body = False
        self.rows = []  # (class, data-scenario, href)
        self.sections = set()
        self.images = 0
        self.svgs = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and a.get("id") == "summary":
            self.in_summary = True
        elif tag == "tbody" and self.in_summary:
            self.in_body = True
        elif tag == "tr" and self.in_body:
            self.rows.append([a.get("class"), a.get("data-scenario"), None])
        elif tag == "a" and self.in_body and self.rows and self.rows[-1][2] is None:
            self.rows[-1][2] = a.get("href")
        elif tag == "section":
            self.sections.add(a.get("id"))
        elif tag == "img":
            self.images += 1
        elif tag == "svg":
            self.svgs += 1

    def handle_endtag(self, tag):
        if tag == "table":
            self.in_summary = self.in_body = False


def screenshot_is_blank(path):
    img = Image.open(path).convert("RGB")
    small = img.resize((img.width // 4, img.height // 4))
    pixels = list(small.getdata())
    colours = len(set(pixels))
    non_white = sum(1 for p in pixels if sum(p) < 720) / len(pixels)
    return colours < 50 or non_white < 0.05, colours, non_white


def check_page(work, page, expected_rows):
    """The checks on one page; returns a list of problems."""
    url = "file://" + os.path.abspath(page)
    problems = []
    dom_text, stderr = chromium(work, url, "--dump-dom", "--virtual-time-budget=5000")
    problems += [f"console: {m}" for m in console_messages(stderr)]
    dom = Dom()
    dom.feed(dom_text)
    if len(dom.rows) != len(expected_rows):
        problems.append(f"table#summary has {len(dom.rows)} rows, expected {len(expected_rows)}")
    for (cls, name, href), expected in zip(dom.rows, expected_rows):
        if name != expected:
            problems.append(f"row for {name!r}, expected {expected!r}")
        if cls not in ("pass", "fail", "error"):
            problems.append(f"row {name!r}: class {cls!r}")
        if not href or href[1:] not in dom.sections:
            problems.append(f"row {name!r}: link {href!r} to no section")
    shot = os.path.join(work, "shot.png")
    chromium(work, url, f"--screenshot={shot}", "--window-size=1280,1600")
    blank, colours, non_white = screenshot_is_blank(shot)
    if blank:
        problems.append(f"screenshot blank: {colours} colours, {non_white:.1%} non-white")
    return problems, dom


def main():
    pathwarp, source = sys.argv[1], sys.argv[2]
    work = tempfile.mkdtemp(prefix="pathwarp-report-")
    try:
        # a page that must fail the checks: a script error and an image that does not load
        bad = os.path.join(work, "bad.html")
        with open(bad, "w") as f:
            f.write('<!DOCTYPE html><html><head><link rel="icon" href="data:,"></head><body>'
                    '<table id="summary"><tbody><tr class="pass" data-scenario="a"><td>'
                    '<a href="#s-a">a</a></td></tr></tbody></table>'
                    '<img src="missing.png"><script>console.error("deliberate")</script>'
                    '</body></html>')
        problems, _ = check_page(work, bad, ["a", "b"])
        if not any("deliberate" in p for p in problems) or not any("rows" in p for p in problems):
            fail(f"the checker does not catch a broken page: {problems}")

        # the batch's report: two scenarios that pass and one that does not load
        scenarios = os.path.join(work, "scenarios")
        os.makedirs(scenarios)
        for name in ("car-parallel-park.yaml", "tt-dock-collision.yaml"):
            shutil.copy(os.path.join(source, "scenarios", name), scenarios)
        with open(os.path.join(scenarios, "broken.yaml"), "w") as f:
            f.write("units: parsec\n")
        out = os.path.join(work, "batch")
        p = subprocess.run([pathwarp, "batch", scenarios, "-j", "2", "-o", out],
                           capture_output=True, text=True, check=False)
        if p.returncode not in (0, 2) or "report.html" not in p.stdout:
            fail(f"pathwarp batch: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
        with open(os.path.join(out, "summary.json")) as f:
            expected = [row["scenario"] for row in json.load(f)["scenarios"]]
        if sorted(expected) != ["broken", "car-parallel-park", "tt-dock-collision"]:
            fail(f"summary.json scenarios: {expected}")
        problems, dom = check_page(work, os.path.join(out, "report.html"), expected)
        # per passing scenario: path, angles, still; two plots
        if dom.images < 6 or dom.svgs < 4:
            problems.append(f"{dom.images} images and {dom.svgs} plots, expected >= 6 and >= 4")
        text = open(os.path.join(out, "report.html")).read()
        if re.search(r"(src|href)=\"(https?:)?//", text):
            problems.append("the page refers to the network")
        if problems:
            fail("\n".join(problems))
        print(f"report_browser_test: ok ({len(expected)} rows, {dom.images} images, "
              f"{dom.svgs} plots)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
