#!/usr/bin/python3
"""Checks a rendered campaign report against its summary.json (used by check_report.sh).
  check_report.py dom   DIR DOM_FILE PROBE_HTML   DOM of index.html: no script, every summary.json
                                                  number in a data-key cell, images exist and are valid
                                                  PNG/SVG; writes PROBE_HTML (loads every image in the
                                                  browser, test-only JavaScript, outside the report)
  check_report.py probe DOM_FILE                  the probe's DOM: every image has naturalWidth > 0
  check_report.py png   FILE W H                  FILE is a PNG of W x H pixels
Exit 0 ok, 1 a check failed. Independent of scripts/report: the number rule is restated here."""
import html.parser
import json
import os
import struct
import sys
import xml.etree.ElementTree as ET

NULL = "\u2014"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
    return cond


class Dom(html.parser.HTMLParser):
    """Collects <img src>, <script> and the text of every element with a data-key attribute."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.imgs, self.scripts, self.keys, self._open, self.links = [], 0, {}, [], []
        self.attrs_of = {}

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a.get("src"))
        if tag == "a" and a.get("href"):
            self.links.append(a.get("href"))
        if tag == "script":
            self.scripts += 1
        if tag == "body":
            self.attrs_of["body"] = a
        if tag in ("img", "br", "meta", "link", "input", "hr"):
            return
        self._open.append((tag, a.get("data-key"), []))

    def handle_endtag(self, tag):
        while self._open:
            t, key, text = self._open.pop()
            joined = "".join(text)
            if key is not None:
                self.keys.setdefault(key, []).append(" ".join(joined.split()))
            if self._open:
                self._open[-1][2].append(joined)
            if t == tag:
                break

    def handle_data(self, data):
        if self._open:
            self._open[-1][2].append(data)


def expected_text(v):
    if v is None:
        return NULL
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return format(v, ".4g")  # the report's stated rule: 4 significant digits
    return " ".join(str(v).split())


def same(cell, v):
    return cell == expected_text(v)


def leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, path + (str(k),))
    elif isinstance(node, list):
        for k, v in enumerate(node):
            yield from leaves(v, path + (str(k),))
    else:
        yield ".".join(path), node


def valid_image(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        if len(data) < 33 or data[12:16] != b"IHDR":
            return "PNG without IHDR"
        w, h = struct.unpack(">II", data[16:24])
        return None if w > 0 and h > 0 and b"IEND" in data[-12:] else f"PNG {w}x{h} or truncated"
    if path.endswith(".svg"):
        try:
            root = ET.fromstring(data)
        except ET.ParseError as e:
            return f"SVG not XML: {e}"
        return None if root.tag.endswith("svg") else f"root element {root.tag}"
    return "neither PNG nor SVG"


def cmd_dom(folder, dom_file, probe_html):
    report = os.path.join(os.path.abspath(folder), "report")
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(report, "index.html"), encoding="utf-8") as f:
        source = f.read()
    check("<script" not in source.lower(), "index.html holds <script>")
    dom = Dom()
    with open(dom_file, encoding="utf-8") as f:
        dom.feed(f.read())
    check(dom.scripts == 0, f"rendered DOM has {dom.scripts} <script> elements")
    # Every number, string and null the report shows from summary.json, in a data-key cell.
    sections = ("campaign", "campaign_seed", "facility", "planned", "passed", "failed", "errored",
                "reconciled", "wall_time_s", "scenarios_per_s", "jobs", "git_revision", "groups",
                "statistics", "solver", "requirements", "coverage", "failures", "svf_lockstep")
    n = 0
    for key, v in leaves({k: summary[k] for k in sections if k in summary}):
        cells = dom.keys.get(key)
        if not check(cells, f"summary.json {key} = {v!r}: no data-key cell"):
            continue
        n += 1
        for c in cells:
            check(same(c, v), f"summary.json {key} = {v!r}: the page prints {c!r} (expected {expected_text(v)!r})")
    check(n > 0, "no summary.json value found on the page")
    print(f"check_report: {n} summary.json values found on the page")
    # Every link resolves: the failures' pages, and from each page its run folder's files and plots
    # (two clicks from the top of the report to a failure's plots).
    def resolves(base, href, what):
        target = href.split("#")[0]
        if not target:
            return True
        return check("://" not in href and not href.startswith("/") and os.path.exists(os.path.join(base, target)),
                     f"{what}: <a href={href!r}> does not resolve")
    for href in dom.links:
        resolves(report, href, "index.html")
    for k, f in enumerate(summary.get("failures", [])):
        page = os.path.join(report, "runs", "".join(c if c.isalnum() or c in "-_." else "_" for c in f["id"]) + ".html")
        if not check(os.path.isfile(page), f"failure {f['id']}: no page {page}"):
            continue
        check(os.path.relpath(page, report) in [h.split("#")[0] for h in dom.links],
              f"failure {f['id']}: index.html does not link its page")
        sub = Dom()
        with open(page, encoding="utf-8") as fh:
            sub.feed(fh.read())
        for href in sub.links:
            resolves(os.path.dirname(page), href, os.path.basename(page))
        for src in sub.imgs:
            p = os.path.join(os.path.dirname(page), src)
            check(os.path.isfile(p) and valid_image(p) is None, f"{os.path.basename(page)}: <img src={src!r}> missing or broken")
    print(f"check_report: {len(dom.links)} links on the page, {len(summary.get('failures', []))} failure pages checked")
    check(dom.imgs, "no <img> in the page")
    for src in dom.imgs:
        if not check(src and "://" not in src and not src.startswith("/"), f"<img src={src!r}> not a relative link"):
            continue
        p = os.path.join(report, src)
        if not check(os.path.isfile(p), f"<img src={src!r}>: {p} missing"):
            continue
        bad = valid_image(p)
        check(bad is None, f"<img src={src!r}>: {bad}")
    # The probe: test-only page outside the report that loads each image as the report does
    # (same base URL) and records naturalWidth once every image has settled.
    imgs = "".join(f'<img src="{s}">' for s in dom.imgs if s)
    with open(probe_html, "w") as f:
        f.write(f'<!DOCTYPE html><html><head><base href="file://{report}/"></head><body>{imgs}<script>'
                "window.addEventListener('load',function(){var r=[];for(const i of document.images)"
                "{r.push(i.naturalWidth+'x'+i.naturalHeight+' '+i.getAttribute('src'))}"
                "document.body.setAttribute('data-loaded',r.join('|'))});</script></body></html>")
    print(f"check_report: {len(dom.imgs)} images referenced")


def cmd_probe(dom_file):
    dom = Dom()
    with open(dom_file, encoding="utf-8") as f:
        dom.feed(f.read())
    loaded = dom.attrs_of.get("body", {}).get("data-loaded")
    if not check(loaded is not None, "probe page did not report (load event never fired)"):
        return
    items = [i for i in loaded.split("|") if i]
    ok = 0
    for item in items:
        size, _, src = item.partition(" ")
        w, _, h = size.partition("x")
        ok += check(int(w) > 0 and int(h) > 0, f"image {src} did not load in the browser (naturalWidth {w})")
    print(f"check_report: {ok} of {len(items)} images loaded in the browser")


def cmd_png(path, w, h):
    if not check(os.path.isfile(path), f"{path} missing"):
        return
    with open(path, "rb") as f:
        data = f.read(24)
    if check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} not a PNG"):
        got = struct.unpack(">II", data[16:24])
        check(got == (int(w), int(h)), f"{path} is {got[0]}x{got[1]}, expected {w}x{h}")


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    {"dom": cmd_dom, "probe": cmd_probe, "png": cmd_png}[cmd](*args)
    for f in failures:
        print(f"check_report: FAIL {f}")
    sys.exit(1 if failures else 0)
