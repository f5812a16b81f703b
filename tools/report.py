#!/usr/bin/env python3
"""Writes the project's report page, build/report/index.html: static, with its figures copied
beside it, so that it opens from the disk (no server) and can be moved as one folder.

For every case (cases/<name>/main.cpp), each result set it has: with --fresh DIR first the fresh
ones (DIR/<name>/<preset>/, as `make <name>` writes them), then the committed ones (every folder
under cases/<name>/results/ that holds a results.tsv), each marked as which. For each set: the
figures, the thesis check (check.tsv), the regression check (results.tsv against
reference/<name>/<set>.tsv by the gate's rule, Check::pass in cases/common/checks.cpp), the cost
(results.tsv's cost_*, runs.tsv) and the provenance (the tables' comment lines, the folder's
README, its git log). Then each case's speed-accuracy trade (results/trade/trade.tsv) and the
benchmark figures of docs/benchmarks.md. A case with no results says so.

A script in the page marks every figure that fails to load and counts them in #figure-status
(tests/report/report_test.py reads it in headless Chromium). Python 3 standard library only.

    python3 tools/report.py [--root .] [--out build/report] [--fresh build/cases]
"""
import argparse
import datetime
import html
import math
import re
import shutil
import subprocess
from pathlib import Path

PRESETS = ("ci", "paper", "thesis")  # listed first, in this order; other sets by name
FIGURES = (".png", ".svg")

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 75em; padding: 0 1em; line-height: 1.35; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 90%; }
th, td { border: 1px solid #bbb; padding: 0.15em 0.5em; text-align: left; vertical-align: top; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.pass td.status { background: #c8eec8; } tr.miss td.status { background: #f6c4c4; }
tr.miss td { background: #fdf0f0; }
.fresh { color: #05a; } .committed { color: #555; } .none { color: #a50; }
.note, .prov { color: #444; font-size: 90%; } pre { background: #f4f4f4; padding: 0.4em; overflow-x: auto; }
figure { display: inline-block; margin: 0.4em; vertical-align: top; }
figure img { max-width: 36em; border: 1px solid #ddd; } figure img.failed { outline: 4px solid red; }
#figure-status { font-weight: bold; }
"""

# Marks each image that did not load; runs at the page's load event, when every image has loaded
# or failed (images delay it; none is lazy).
CHECK_SCRIPT = """
window.addEventListener('load', () => {
  const images = Array.from(document.images);
  const failed = images.filter(i => !(i.complete && i.naturalWidth > 0));
  failed.forEach(i => i.classList.add('failed'));
  const status = document.getElementById('figure-status');
  status.dataset.loaded = images.length - failed.length;
  status.dataset.failed = failed.length;
  status.textContent = (images.length - failed.length) + ' of ' + images.length + ' figures loaded' +
    (failed.length ? '; FAILED: ' + failed.map(i => i.getAttribute('src')).join(' ') : '');
});
"""


def e(text):
    return html.escape(str(text))


def inline(text):
    text = e(text)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", text)


def markdown(text, top=3):
    """The little Markdown the project's READMEs use: headings, paragraphs, lists, tables, code."""
    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif line.startswith("```") or line.startswith("    "):
            fenced = line.startswith("```")
            i += fenced
            j = i
            while j < len(lines) and (not lines[j].startswith("```") if fenced else lines[j].startswith("    ")):
                j += 1
            out.append("<pre>" + e("\n".join(l if fenced else l[4:] for l in lines[i:j])) + "</pre>")
            i = j + fenced
        elif line.startswith("#"):
            level = min(6, top + len(line) - len(line.lstrip("#")) - 1)
            out.append(f"<h{level}>{inline(line.lstrip('#').strip())}</h{level}>")
            i += 1
        elif line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
                if not all(re.fullmatch(r":?-+:?", c) for c in cells):
                    rows.append(cells)
                i += 1
            out.append(html_table(rows[0], rows[1:], cell=inline))
        else:
            items = []
            while i < len(lines) and lines[i].strip() and not lines[i].startswith(("#", "|", "```", "    ")):
                if lines[i].startswith("- ") or not items:
                    items.append(lines[i])
                else:
                    items[-1] += " " + lines[i].strip()
                i += 1
            if items[0].startswith("- "):
                out.append("<ul>" + "".join(f"<li>{inline(x[2:])}</li>" for x in items) + "</ul>")
            else:
                out.append(f"<p>{inline(' '.join(items))}</p>")
    return "\n".join(out)


def html_table(header, rows, cell=e, row_class=None):
    def is_number(text):
        return re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|nan|inf", text.strip()) is not None

    head = "".join(f"<th>{cell(h)}</th>" for h in header)
    body = []
    for r in rows:
        cls = f' class="{row_class(r)}"' if row_class else ""
        tds = "".join(f'<td class="{"num" if is_number(c) else ("status" if c in ("pass", "miss") else "")}">{cell(c)}</td>'
                      for c in r)
        body.append(f"<tr{cls}>{tds}</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


def read_tsv(path):
    """(comment lines, header, rows). The header is the last comment line when it has tabs
    (runs.tsv: '# label<TAB>kind ...'), otherwise the first row."""
    comments, rows = [], []
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            comments.append(line.lstrip("#").strip())
        elif line.strip():
            rows.append(line.split("\t"))
    if comments and "\t" in comments[-1]:
        return comments[:-1], comments[-1].split("\t"), rows
    return comments, (rows[0] if rows else []), rows[1:]


def read_values(path):
    """results.tsv: its comment lines and {key: value text}."""
    comments, _, _ = read_tsv(path)
    values = {}
    for line in path.read_text().splitlines():
        fields = line.split("\t")
        if not line.startswith("#") and len(fields) >= 2:
            values[fields[0]] = fields[1]
    return comments, values


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def git(root, *args):
    try:
        run = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=30)
        return run.stdout.strip() if run.returncode == 0 else None
    except (OSError, subprocess.TimeoutExpired):
        return None


class ResultSet:
    def __init__(self, case, label, folder, fresh):
        self.case, self.label, self.folder, self.fresh = case, label, folder, fresh
        self.comments, self.values = read_values(folder / "results.tsv")
        self.slug = re.sub(r"[^A-Za-z0-9_.-]", "-", f"{case}-{'fresh' if fresh else 'committed'}-{label}")

    def thesis_check(self):
        path = self.folder / "check.tsv"
        return read_tsv(path)[1:] if path.exists() else None

    def regression_check(self, root):
        """Rows quantity, reference, ours, tolerance, status, by Check::pass: |ours - value| <= tolerance
        with ours finite; a quantity the set lacks is a miss. None without a reference."""
        path = root / "reference" / self.case / f"{self.label}.tsv"
        if not path.exists():
            return None, path
        rows = []
        for r in (r for r in read_tsv(path)[2] if len(r) >= 4):
            ours = self.values.get(r[0], "nan")
            ok = math.isfinite(number(ours)) and abs(number(ours) - number(r[2])) <= number(r[3])
            rows.append([r[0], r[2], ours, r[3], "pass" if ok else "miss"])
        return rows, path


def result_sets(root, case, fresh_dir):
    sets = []
    if fresh_dir and (fresh_dir / case).is_dir():
        sets += [ResultSet(case, d.name, d, True) for d in (fresh_dir / case).iterdir() if (d / "results.tsv").exists()]
    results = root / "cases" / case / "results"
    if results.is_dir():
        sets += [ResultSet(case, f.parent.relative_to(results).as_posix(), f.parent, False)
                 for f in results.rglob("results.tsv")]
    order = lambda s: (not s.fresh, s.label not in PRESETS, PRESETS.index(s.label) if s.label in PRESETS else 0, s.label)
    return sorted(sets, key=order)


def copy_figures(s, out):
    """Copies the set's PNG and SVG figures (the folder and its figures/) beside the page; returns
    (shown, svg link or None) per figure name, the PNG shown when both exist."""
    found = {}
    for folder in (s.folder, s.folder / "figures"):
        for f in sorted(folder.glob("*")) if folder.is_dir() else []:
            if f.suffix in FIGURES:
                found.setdefault(f.stem, {})[f.suffix] = f
    figures = []
    for stem, files in sorted(found.items()):
        target = out / "figures" / s.slug
        target.mkdir(parents=True, exist_ok=True)
        copied = {suffix: shutil.copy2(f, target / f.name) for suffix, f in files.items()}
        rel = {suffix: Path(c).relative_to(out).as_posix() for suffix, c in copied.items()}
        figures.append((rel.get(".png", rel.get(".svg")), rel.get(".svg")))
    return figures


def provenance(root, s):
    lines = [f"results.tsv: {c}" for c in s.comments]
    if (s.folder / "runs.tsv").exists():
        lines += [f"runs.tsv: {c}" for c in read_tsv(s.folder / "runs.tsv")[0]]
    if s.fresh:
        written = datetime.datetime.fromtimestamp((s.folder / "results.tsv").stat().st_mtime)
        lines.append(f"written {written:%Y-%m-%d %H:%M} in {s.folder}")
        log = None
    else:
        log = git(root, "log", "--format=%h %ad %s", "--date=short", "-n", "5", "--",
                  s.folder.relative_to(root).as_posix())
    parts = ["<p class='prov'>" + "<br>".join(e(l) for l in lines) + "</p>"]
    if not s.fresh:
        parts.append("<details><summary>git log of the folder</summary><pre>" +
                     e(log or "(no git history here: uncommitted, or not a git checkout)") + "</pre></details>")
    for readme in (s.folder / "README.md", s.folder.parent / "README.md"):
        if readme.exists() and readme.parent.name != "results":
            parts.append(f"<details><summary>{e(readme.relative_to(root) if not s.fresh else readme)}</summary>"
                         f"{markdown(readme.read_text(), top=4)}</details>")
            break
    return "\n".join(parts)


def pass_count(rows):
    return sum(r[-1] == "pass" for r in rows), len(rows)


def set_section(root, out, s):
    where = (f"<span class='fresh'>fresh: {e(s.folder)}</span>" if s.fresh
             else f"<span class='committed'>committed: {e(s.folder.relative_to(root))}/</span>")
    parts = [f"<h3 id='{s.slug}'>{e(s.case)} · {e(s.label)} <small>({where})</small></h3>", provenance(root, s)]
    cost = [f"{k} = {s.values[k]}" for k in ("cost_particle_steps", "cost_run_seconds") if k in s.values]
    parts.append(f"<p><strong>cost</strong>: {e(', '.join(cost) or 'not recorded')}</p>")
    if (s.folder / "runs.tsv").exists():
        _, header, rows = read_tsv(s.folder / "runs.tsv")
        parts.append(f"<details><summary>runs.tsv: {len(rows)} runs</summary>{html_table(header, rows)}</details>")
    figures = copy_figures(s, out)
    if figures:
        parts.append("".join(f"<figure><img src='{e(src)}' alt='{e(src)}'><figcaption>{e(Path(src).stem)}"
                             + (f" (<a href='{e(svg)}'>SVG</a>)" if svg and svg != src else "") + "</figcaption></figure>"
                             for src, svg in figures))
    else:
        parts.append("<p class='note'>no figures in this set (the refcheck tests run with --no-figures; "
                     f"<code>make {e(s.case)} PRESET={e(s.label)}</code> draws them)</p>")
    check = s.thesis_check()
    if check:
        header, rows = check
        ok, n = pass_count(rows)
        parts.append(f"<h4>against the thesis (check.tsv): {ok} of {n} pass</h4>")
        parts.append(html_table(header, rows, row_class=lambda r: r[-1]))
    else:
        parts.append("<p class='none'>no check.tsv</p>")
    rows, reference = s.regression_check(root)
    if rows is None:
        parts.append(f"<p class='note'>regression check: no reference {e(reference.relative_to(root))} for this set</p>")
    else:
        ok, n = pass_count(rows)
        custom = any("(custom)" in c for c in s.comments)
        parts.append(f"<h4>against the regression reference ({e(reference.relative_to(root))}): {ok} of {n} pass"
                     + (" (a custom run, --set or --param: not gated by it)" if custom else "") + "</h4>")
        ref_prov = [c for c in read_tsv(reference)[0] if c.startswith("Provenance")]
        parts.append("".join(f"<p class='prov'>{e(c)}</p>" for c in ref_prov))
        parts.append(html_table(["quantity", "reference", "ours", "tolerance", "status"], rows, row_class=lambda r: r[-1]))
    return "\n".join(parts)


def summary_row(root, s):
    check = s.thesis_check()
    thesis = "{} of {} pass".format(*pass_count(check[1])) if check else "–"
    rows, _ = s.regression_check(root)
    regression = "{} of {} pass".format(*pass_count(rows)) if rows is not None else "no reference"
    return [f"<a href='#{s.slug}'>{e(s.label)}</a>", "fresh" if s.fresh else "committed", thesis, regression,
            e(s.values.get("cost_particle_steps", "–")), e(s.values.get("cost_run_seconds", "–"))]


def benchmarks(root):
    """docs/benchmarks.md without its title: the speed figures against LAMMPS and their protocol."""
    path = root / "docs" / "benchmarks.md"
    if not path.exists():
        return "<p class='none'>docs/benchmarks.md is missing</p>"
    lines = path.read_text().splitlines()
    return markdown("\n".join(lines[1:] if lines and lines[0].startswith("# ") else lines), top=2)


def page(root, out, fresh_dir):
    cases = sorted(p.parent.name for p in (root / "cases").glob("*/main.cpp"))
    commit = git(root, "describe", "--always", "--dirty") or "unknown commit"
    body = [f"<h1>saltation: results</h1><p class='note'>Written {datetime.datetime.now():%Y-%m-%d %H:%M} "
            f"by tools/report.py from {e(commit)}. Per case: "
            + ("the fresh results in " + e(fresh_dir) + "/ first, then " if fresh_dir else "")
            + "the committed ones (cases/&lt;case&gt;/results/). <span id='figure-status'>figures not checked yet</span></p>"]
    overview, sections = [], []
    for case in cases:
        sets = result_sets(root, case, fresh_dir)
        title = (root / "cases" / case / "README.md").read_text().splitlines()[0].lstrip("# ") \
            if (root / "cases" / case / "README.md").exists() else case
        sections.append(f"<h2 id='case-{e(case)}' class='case'>{e(title)}</h2>")
        if not sets:
            sections.append(f"<p class='none'>no results yet: <code>make {e(case)} PRESET=ci</code> writes them "
                            f"to build/cases/{e(case)}/ci/</p>")
        sections += [set_section(root, out, s) for s in sets]
        trade = root / "cases" / case / "results" / "trade" / "trade.tsv"
        if trade.exists():
            comments, header, rows = read_tsv(trade)
            sections.append(f"<h3>{e(case)} · speed–accuracy trade (cases/{e(case)}/results/trade/trade.tsv)</h3>"
                            f"<p class='prov'>{'<br>'.join(e(c) for c in comments)}</p>{html_table(header, rows)}")
        elif (root / "cases" / case / "trade.conf").exists():
            sections.append(f"<p class='none'>no speed–accuracy table yet: <code>make {e(case)}-trade</code></p>")
        rows = [summary_row(root, s) for s in sets] or [["no results yet", "", "", "", "", ""]]
        overview.append(f"<h3><a href='#case-{e(case)}'>{e(case)}</a></h3>"
                        + html_table(["set", "source", "thesis", "regression", "particle-steps", "run seconds"],
                                     rows, cell=lambda c: c))
    body += ["<h2>Overview</h2>"] + overview + sections
    body += ["<h2 id='benchmarks'>Benchmarks against LAMMPS (docs/benchmarks.md)</h2>", benchmarks(root)]
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>saltation results</title>"
            f"<style>{STYLE}</style><script>{CHECK_SCRIPT}</script></head><body>\n" + "\n".join(body)
            + "\n</body></html>\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent, help="the project's root")
    parser.add_argument("--out", type=Path, default=Path("build/report"), help="folder of index.html and its figures")
    parser.add_argument("--fresh", type=Path, help="also the fresh results under this folder (build/cases)")
    args = parser.parse_args()
    root = args.root.resolve()
    shutil.rmtree(args.out / "figures", ignore_errors=True)
    args.out.mkdir(parents=True, exist_ok=True)
    fresh = args.fresh.resolve() if args.fresh else None
    (args.out / "index.html").write_text(page(root, args.out, fresh))
    print(f"report: {args.out / 'index.html'}")


if __name__ == "__main__":
    main()
