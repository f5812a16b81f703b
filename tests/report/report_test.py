#!/usr/bin/env python3
"""The report page (tools/report.py), built from the committed results and loaded in headless
Chromium: every figure loads (the page's own script counts them into #figure-status once the
page has loaded), every case has its section, every committed result set appears, and the
benchmark section shows every table of docs/benchmarks.md.

    report_test.py --root SRC --out DIR                      # the page as written
    report_test.py --root SRC --out DIR --break-one-figure   # one figure overwritten with garbage:
                                                             # the check must find exactly that one
"""
import argparse
import html.parser
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


class Dom(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.status, self.text = {}, None, []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids[attrs["id"]] = attrs
            if attrs["id"] == "figure-status":
                self.status = attrs

    def handle_data(self, data):
        self.text.append(data)


def load_in_chromium(page):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        sys.exit("FAIL: chromium not found (the Makefile's `make deps` installs Debian's chromium)")
    with tempfile.TemporaryDirectory() as profile:
        run = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", f"--user-data-dir={profile}",
                              "--dump-dom", page.resolve().as_uri()], capture_output=True, text=True, timeout=180)
    if run.returncode != 0:
        sys.exit(f"FAIL: chromium exited with {run.returncode}:\n{run.stderr[-2000:]}")
    dom = Dom()
    dom.feed(run.stdout)
    return dom


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", type=Path, required=True)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--break-one-figure", action="store_true")
    args = parser.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    subprocess.run([sys.executable, str(args.root / "tools" / "report.py"), "--root", str(args.root),
                    "--out", str(args.out)], check=True)
    page = args.out / "index.html"
    images = page.read_text().count("<img ")
    broken = None
    if args.break_one_figure:
        broken = sorted((args.out / "figures").rglob("*.png"))[0]
        broken.write_bytes(b"not a picture\n" * 100)

    dom = load_in_chromium(page)
    failures = []
    if dom.status is None or "data-failed" not in dom.status:
        failures.append("the page's figure check did not run (#figure-status has no data-failed)")
    else:
        loaded, failed = int(dom.status["data-loaded"]), int(dom.status["data-failed"])
        status = "".join(dom.text)
        print(f"{loaded} of {images} figures loaded, {failed} failed")
        if images == 0:
            failures.append("the page shows no figure: the committed results hold some")
        if broken is None and (failed or loaded != images):
            failures.append(f"{failed} figure(s) failed to load, {loaded} of {images} loaded")
        if broken is not None and (failed != 1 or broken.relative_to(args.out).as_posix() not in status):
            failures.append(f"the broken figure {broken.name} was not the one failure found ({failed} failed)")
    cases = sorted(p.parent.name for p in (args.root / "cases").glob("*/main.cpp"))
    failures += [f"case {c} has no section (#case-{c})" for c in cases if f"case-{c}" not in dom.ids]
    text = "".join(dom.text)
    for results in sorted((args.root / "cases").glob("*/results/**/results.tsv")):
        folder = results.parent.relative_to(args.root).as_posix()
        if folder not in text:
            failures.append(f"committed result set {folder}/ does not appear")
    # The benchmark figures: the section after #benchmarks (the page's last) holds as many tables as
    # docs/benchmarks.md, whose every table has one separator row ("| --- |").
    bench_tables = sum(1 for line in (args.root / "docs" / "benchmarks.md").read_text().splitlines()
                       if line.startswith("| ---"))
    written = page.read_text()
    shown = written[written.find("id='benchmarks'"):].count("<table") if "id='benchmarks'" in written else 0
    if bench_tables == 0 or shown != bench_tables:
        failures.append(f"the benchmark section shows {shown} of docs/benchmarks.md's {bench_tables} tables")
    else:
        print(f"benchmarks: {shown} tables from docs/benchmarks.md")
    print(f"{len(cases)} cases: {' '.join(cases)}")
    if failures:
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print("pass" + (f": the broken figure {broken.name} was found" if broken else ""))


if __name__ == "__main__":
    main()
