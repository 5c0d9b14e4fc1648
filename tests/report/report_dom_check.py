#!/usr/bin/env python3
"""report.browser's check of one page: report_dom_check.py PAGE DOM.

PAGE is a report.html, DOM what the browser made of it (--dump-dom, after the load event). The
rates are computed here from the attempts.jsonl beside PAGE, by the lines' own fields (Detect SR:
detection_success over the attempts; Grasp SR: grasp_success over the detected; 8.4 per mode;
8.2 and 8.3: Task SR by each task's last verdict, Detect SR and Grasp SR over the picks), with
their 95% Wilson intervals, and must appear in the DOM's text as report prints a rate:
"93.8% (90/96) [87.0, 97.1]". Every <img> must have loaded (the page's own script counts them
into the body's data-images and data-images-broken) and its file must exist beside the page, and
no src or href may leave the machine.
"""
import html.parser
import json
import math
import os
import re
import sys
import urllib.parse


def wilson(k, n):
    if n == 0:
        return 0.0, 1.0
    z = 1.959963984540054
    p = k / n
    centre = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, (centre - half) / (1 + z * z / n)), (centre + half) / (1 + z * z / n)


def shown(k, n):
    lo, hi = wilson(k, n)
    return "%.1f%% (%d/%d) [%.1f, %.1f]" % (100 * k / n if n else 0, k, n, 100 * lo, 100 * hi)


def detect_grasp(lines):
    detected = [a for a in lines if a["detection_success"]]
    return (shown(len(detected), len(lines)),
            shown(sum(1 for a in detected if a["grasp_success"]), len(detected)))


def expected_rates(lines):
    protocol = lines[0]["protocol"]
    rates = {}
    if protocol == "selection":
        for mode in ("auto", "manual"):
            rates["Detect SR (%s)" % mode], rates["Grasp SR (%s)" % mode] = detect_grasp(
                [a for a in lines if a["mode"] == mode])
    elif protocol in ("insitu", "pnp"):
        tasks = {}
        for a in lines:
            tasks.setdefault((a["trial"], a["task"]), []).append(a)
        done = 0
        for task in tasks.values():
            verdicts = [a["task_success"] for a in task if "task_success" in a]
            done += verdicts[-1] if verdicts else any(a["grasp_success"] for a in task)
        rates["Task SR"] = shown(done, len(tasks))
        picks = [a for a in lines if a.get("phase", "pick") == "pick"]
        rates["Detect SR (picks)"], rates["Grasp SR (picks)"] = detect_grasp(picks)
    else:
        rates["Detect SR"], rates["Grasp SR"] = detect_grasp(lines)
    return rates


class Page(html.parser.HTMLParser):
    """The text, the <img> sources, every src and href, and the body's attributes."""

    def __init__(self):
        super().__init__()
        self.text, self.images, self.links, self.body = [], [], [], {}

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "body":
            self.body = attrs
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        for key in ("src", "href"):
            if key in attrs:
                self.links.append((tag, key, attrs[key]))

    def handle_data(self, data):
        self.text.append(data)


def main(page_file, dom_file):
    where = os.path.dirname(os.path.abspath(page_file))
    name = os.path.basename(where)
    with open(os.path.join(where, "attempts.jsonl")) as f:
        lines = [json.loads(line) for line in f if line.strip()]
    with open(dom_file) as f:
        dom = f.read()
    page = Page()
    page.feed(dom)
    text = re.sub(r"\s+", " ", "".join(page.text))
    failures = []
    if "<body" not in dom:
        failures.append("the browser gave no DOM")
    for rate, value in expected_rates(lines).items():
        if value not in text:
            failures.append("%s %s is not on the page" % (rate, value))
    if not page.body.get("data-images"):
        failures.append("the page's load script did not run (no data-images on the body)")
    elif page.body.get("data-images-broken") != "0":
        failures.append("%s of %s images did not load" % (page.body.get("data-images-broken"),
                                                           page.body.get("data-images")))
    for src in page.images:
        path = os.path.join(where, urllib.parse.unquote(src))
        if not src or urllib.parse.urlparse(src).scheme or not os.path.isfile(path):
            failures.append("img %r: no such file beside the page" % src)
    for tag, key, link in page.links:
        if urllib.parse.urlparse(link).scheme or link.startswith("//"):
            failures.append("<%s %s=%r> leaves the machine" % (tag, key, link))
    if failures:
        for f in failures:
            print("report.browser: %s/report.html: %s" % (name, f), file=sys.stderr)
        return 1
    print("report.browser: %s/report.html: %d rates, %d images (all loaded), %d links local" %
          (name, len(expected_rates(lines)), len(page.images), len(page.links)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
