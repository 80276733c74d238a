#!/usr/bin/env python3
"""The HTML reports in a real browser (issue #20): Debian's chromium, headless, opens each page
from a file URL. Every page must run without a script or console error, its 3D view must render
(pixels in the canvas region differ from the background, in many colours), and the numbers it
shows must be those of the program's JSON for the same file.

    check_pages.py REULEAUX CHROMIUM MESHES_DIR

Pages checked: a mesh (analyze), a noisy point cloud with --patches (analyze), a grasp (grasp), a
part no grasp holds (grasp), an assembly's joints (joints), a part seen by two cameras
(visibility), and a batch index with its part pages and thumbnails (batch). On
every part page: the axes triad, a scale bar in the part's units, the tolerance label clear of
the bars; with an axis, the default view at least 45° off it and the axis glyph on screen over
more than a tenth of the view's width. Exit status 0 when all pass.
"""
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

REULEAUX, CHROMIUM, MESHES = sys.argv[1:4]
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAILED:", what)
    return condition


def run(*args):
    return subprocess.run([REULEAUX, *args], check=True, capture_output=True, text=True).stdout


def chromium(url, *extra):
    """Runs headless chromium on a file URL; software WebGL (SwiftShader), no GPU, no sandbox
    (tests may run as root in containers)."""
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
           "--enable-unsafe-swiftshader", "--window-size=1200,700", "--hide-scrollbars",
           "--virtual-time-budget=4000", *extra, url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def dom(path):
    hash_part = ""
    if "#" in path:
        path, hash_part = path.split("#", 1)
        hash_part = "#" + hash_part
    return chromium("file://" + os.path.abspath(path) + hash_part, "--dump-dom").stdout


def attribute(html, element_id, name):
    m = re.search(r'<[^>]*\bid="%s"[^>]*>' % re.escape(element_id), html)
    if not m:
        return None
    a = re.search(r'\b%s="([^"]*)"' % re.escape(name), m.group(0))
    return a.group(1) if a else None


def text_of(html, element_id):
    m = re.search(r'<(\w+)[^>]*\bid="%s"[^>]*>(.*?)</\1>' % re.escape(element_id), html, re.S)
    return re.sub(r"<[^>]+>", "", m.group(2)).strip() if m else None


def png_pixels(path):
    """Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what chromium writes): (width, height, rows)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, "unsupported PNG layout %s" % (header,)
    channels = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up, corner = previous[i], previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def check_view(page, name, html=None):
    """A screenshot of the page: the 3D view (left of the 430 px side panel) is not blank, and where
    the page drew an axis glyph the screenshot shows it."""
    shot = os.path.join(os.path.dirname(page), name + ".png")
    chromium("file://" + os.path.abspath(page), "--screenshot=" + shot)
    if not check(os.path.exists(shot), name + ": chromium wrote a screenshot"):
        return
    width, height, rows = png_pixels(shot)
    if html and attribute(html, "status", "data-axis-pixels"):
        # The axis rod is the one thing in the page's ink (#1b2a41; a helix is drawn in it too):
        # counted in the 3D view outside the overlays (triad top left, scale bar top right, legend
        # at the bottom), its pixels must run over more than a tenth of the view's width.
        view_width = width - 440
        ink = sum(1 for y in range(0, height - 60) for x in range(0, view_width)
                  if not (x < 80 and y < 80) and not (x > view_width - 160 and y < 70)
                  and max(abs(a - b) for a, b in zip(rows[y][x], (0x1B, 0x2A, 0x41))) < 40)
        check(ink > 0.1 * view_width, "%s: the screenshot shows the axis glyph (%d ink pixels, the view %d wide)" % (name, ink, view_width))
    background = (0xF4, 0xF5, 0xF7)
    region = [rows[y][x] for y in range(0, height, 4) for x in range(0, width - 440, 4)]
    drawn = [p for p in region if max(abs(a - b) for a, b in zip(p, background)) > 24]
    colours = {tuple(c // 16 for c in p) for p in drawn}
    check(len(drawn) > 0.02 * len(region), "%s: the 3D view shows the part (%d of %d sampled pixels drawn)" % (name, len(drawn), len(region)))
    check(len(colours) >= 8, "%s: the view is shaded, not one flat colour (%d colours)" % (name, len(colours)))


def check_overlays(html, result, name, page=None):
    """The axes triad, the scale bar and (with an axis) the axis glyph, as the page measured them."""
    triad = re.search(r'<svg id="triad"[^>]*>(.*?)</svg>', html, re.S)
    check(triad is not None and len(re.findall(r"<line", triad.group(1))) == 3 and
          [t for t in re.findall(r">([xyz])</text>", triad.group(1))] == ["x", "y", "z"], name + ": the axes triad shows x, y and z")
    label = text_of(html, "scale-label") or ""
    unit = (result.get("input") or {}).get("unit") or "file units"
    pixels = float(attribute(html, "scale", "data-pixels") or 0)
    check(label.endswith(unit) and float(label.split()[0]) > 0, "%s: the scale bar says its length in %s (%r)" % (name, unit, label))
    check(40 <= pixels <= 300, "%s: the scale bar is %.0f px long" % (name, pixels))
    if 'id="spectrum"' in html:
        check(attribute(html, "spectrum", "data-tau-clear") == "1", name + ": the τ label is clear of the first bar")
    if "axis" in result["symmetry"] and page:
        # The first view's direction, as the page's data gives it, against the axis in the JSON.
        data = json.loads(re.search(r'<script type="application/json" id="reuleaux-data">(.*?)</script>', open(page).read(), re.S).group(1))
        view, axis = data["view"], result["symmetry"]["axis"]["direction"]
        cosine = abs(sum(a * b for a, b in zip(view, axis))) / math.sqrt(sum(a * a for a in view) * sum(b * b for b in axis))
        angle = math.degrees(math.acos(min(1.0, cosine)))
        shown, width = float(attribute(html, "status", "data-axis-pixels") or 0), float(attribute(html, "status", "data-view-width") or 1)
        check(angle >= 45, "%s: the default view is %.0f° off the axis (not down it)" % (name, angle))
        check(shown > 0.1 * width, "%s: the axis glyph spans %.0f px of the %.0f px view" % (name, shown, width))


def check_part_page(page, result, name, grasp=None):
    html = dom(page)
    check_overlays(html, result, name, page)
    check(attribute(html, "status", "data-ready") == "1", name + ": the view rendered (status data-ready=1)")
    errors = attribute(html, "status", "data-errors")
    check(errors is None, "%s: no script or console error (%s)" % (name, errors))
    s = result["symmetry"]
    check(text_of(html, "class") == s["class"], "%s: class %s on the page, %s in the JSON" % (name, text_of(html, "class"), s["class"]))
    check(text_of(html, "dof") == str(s["dof"]), name + ": degrees of freedom")
    shown = float(text_of(html, "margin"))
    check(abs(shown - s["margin"]) <= 5e-4 * abs(s["margin"]) + 1e-12, "%s: margin %s against %s" % (name, shown, s["margin"]))
    bars = [float(v) for v in re.findall(r'class="bar"[^>]*data-value="([^"]+)"', html)]
    spectrum = result.get("spectrum_corrected") or result["spectrum"]
    check(len(bars) == len(spectrum) and all(abs(a - b) <= 1e-12 * max(1, abs(b)) for a, b in zip(bars, spectrum)),
          "%s: spectrum bars %s against %s" % (name, bars, spectrum))
    if "pitch" in s:
        check(abs(float(text_of(html, "pitch")) - s["pitch"]) <= 5e-4 * abs(s["pitch"]), name + ": pitch")
    motions = len(re.findall(r'data-kind="invisible"', html))
    check(motions == len(result["invisible_motions"]), "%s: one play button per invisible motion (%d, %d)" % (name, motions, len(result["invisible_motions"])))
    if result.get("group") and grasp is None:  # a grasp page is made without the group search
        g = result["group"]
        check((text_of(html, "group") or "").startswith(g["name"]), "%s: group %s against %s" % (name, text_of(html, "group"), g["name"]))
        shown = len(re.findall(r'data-kind="element"', html))
        check(shown == min(60, len(g["elements"]) + len(g["improper"])), "%s: one play button per group element (%d)" % (name, shown))
        mirrors = sum(e["kind"] == "mirror" for e in g["improper"])
        check(attribute(html, "status", "data-mirrors") == str(min(9, mirrors)), "%s: every mirror plane drawn (%d)" % (name, mirrors))
        buttons = re.findall(r'<button[^>]*data-kind="([^"]+)"(?:[^>]*data-breaking="(\d+)")?', html)
        breaking = [k for k, (kind, n) in enumerate(buttons) if kind == "element" and n and int(n) > 0]
        if breaking:
            played = dom(page + "#play=%d" % breaking[0])
            check(attribute(played, "status", "data-breaking-shown") == buttons[breaking[0]][1],
                  "%s: playing an element highlights its breaking regions (%s of %s)" % (name, attribute(played, "status", "data-breaking-shown"), buttons[breaking[0]][1]))
    motion_error = attribute(html, "status", "data-motion-error")
    check(motion_error is not None and float(motion_error) < 1e-8,
          "%s: the played motions are exp of the twists (closed form against RK4 in the page: %s of the size)" % (name, motion_error))
    if motions:
        played = dom(page + "#play=0")
        check(attribute(played, "status", "data-playing") == "invisible" and attribute(played, "status", "data-errors") is None,
              name + ": #play=0 plays the first invisible motion without error")
    if grasp is not None and grasp["found"]:
        eps = float(text_of(html, "epsilon"))
        check(abs(eps - grasp["epsilon"]) <= 5e-4 * abs(grasp["epsilon"]), "%s: ε %s against %s" % (name, eps, grasp["epsilon"]))
        check(attribute(html, "status", "data-fingers") == str(len(grasp["contacts"])), name + ": every finger drawn")
    if grasp is not None and not grasp["found"]:
        check(text_of(html, "epsilon") is None and (text_of(html, "no-grasp") or "").startswith("No grasp"),
              "%s: a page without a grasp says so and shows no ε (%r)" % (name, text_of(html, "no-grasp")))
        check(text_of(html, "no-grasp-legend") is not None and "fingers go on" not in (text_of(html, "legend") or ""),
              name + ": the legend does not tell where fingers go when none hold the part")
    check_view(page, name, html)


def main():
    work = tempfile.mkdtemp(prefix="reuleaux_pages_")
    try:
        mesh = os.path.join(MESHES, "generated", "thread.obj")
        page = os.path.join(work, "thread.html")
        run("analyze", mesh, "--html", page)
        check_part_page(page, json.loads(run("analyze", mesh, "--json")), "mesh")

        cloud = os.path.join(MESHES, "generated", "torus_noisy.pcd")
        page = os.path.join(work, "torus_noisy.html")
        run("analyze", cloud, "--patches", "--html", page)
        result = json.loads(run("analyze", cloud, "--patches", "--json"))
        check_part_page(page, result, "cloud")
        check("patch" in (text_of(dom(page), "legend") or ""), "cloud: coloured by patch when --patches ran")

        box = os.path.join(MESHES, "generated", "box.off")
        page = os.path.join(work, "box_grasp.html")
        grasp = json.loads(subprocess.run([REULEAUX, "grasp", box, "--json", "--html", page], capture_output=True, text=True).stdout)
        check_part_page(page, json.loads(run("analyze", box, "--json")), "grasp", grasp)

        cylinder = os.path.join(MESHES, "generated", "capped_cylinder.obj")
        page = os.path.join(work, "cylinder_grasp.html")
        grasp = json.loads(subprocess.run([REULEAUX, "grasp", cylinder, "--json", "--no-refine", "--html", page], capture_output=True, text=True).stdout)
        check(not grasp["found"], "no grasp holds the capped cylinder")
        check_part_page(page, json.loads(run("analyze", cylinder, "--json")), "no grasp", grasp)

        stacked = os.path.join(os.path.dirname(MESHES), "tests", "data", "stacked_boxes.3mf")
        page = os.path.join(work, "joints.html")
        joints = json.loads(run("joints", stacked, "--json", "--html", page))
        html = dom(page)
        check(attribute(html, "status", "data-ready") == "1" and attribute(html, "status", "data-errors") is None,
              "joints: the page rendered without error (%s)" % attribute(html, "status", "data-errors"))
        rows = re.findall(r'<tr class="joint"', html)
        check(len(rows) == len(joints["joints"]) > 0, "joints: one row per joint (%d)" % len(rows))
        check(int(attribute(html, "status", "data-glyphs") or 0) >= len(joints["joints"]), "joints: each joint's axis or plane drawn")
        areas = [float(v) for v in re.findall(r'class="area" data-value="([^"]+)"', html)]
        check(areas == [j["contact_area"] for j in joints["joints"]], "joints: contact areas as in the JSON (%s)" % areas)
        factors = [f["name"] for j in joints["joints"] for f in j["factors"]]
        check(len(re.findall(r'data-kind="factor"', html)) == len(factors), "joints: a play button per factor")
        played = dom(page + "#play=%d" % (len(factors) - 1))
        check(attribute(played, "status", "data-playing") == factors[-1], "joints: #play=K moves the child part along factor K")
        check_overlays(html, {"symmetry": {}, "input": {}}, "joints")
        check_view(page, "joints")

        cylinder = os.path.join(MESHES, "generated", "capped_cylinder.obj")
        page = os.path.join(work, "visibility.html")
        vis = json.loads(run("visibility", cylinder, "--view", "-40,60,60", "--view", "40,20,-60", "--json", "--html", page))
        html = dom(page)
        check(attribute(html, "status", "data-ready") == "1" and attribute(html, "status", "data-errors") is None,
              "visibility: the page rendered without error (%s)" % attribute(html, "status", "data-errors"))
        check(attribute(html, "status", "data-frusta") == "2", "visibility: a frustum per camera")
        unseen, drawn = int(attribute(html, "status", "data-unseen") or -1), int(attribute(html, "status", "data-elements") or 0)
        check(0 < unseen < drawn and vis["combined"]["visible_area_fraction"] < 1,
              "visibility: the surface is coloured by the views that see it (%d of %d faces unseen)" % (unseen, drawn))
        motions = sum(len(v["invisible_motions"]) for v in vis["views"]) + len(vis["combined"]["invisible_motions"])
        check(len(re.findall(r'data-kind="invisible"', html)) == motions > 0, "visibility: a play button per invisible motion of each view and of all")
        played = dom(page + "#play=%d" % (motions - 1))
        check(attribute(played, "status", "data-playing") == "all", "visibility: the last button plays the union's invisible motion")
        check_overlays(html, {"symmetry": {}, "input": vis.get("input") or {}}, "visibility")
        check_view(page, "visibility", html)

        folder = os.path.join(work, "parts")
        os.makedirs(folder)
        for f in ("box.off", "sphere.obj", "helicoid.off", "plane_noisy.ply"):
            shutil.copy(os.path.join(MESHES, "generated", f), folder)
        open(os.path.join(folder, "broken.stl"), "w").write("solid nothing\nendsolid\n")
        index = os.path.join(work, "report", "index.html")
        subprocess.run([REULEAUX, "batch", folder, "--html", index, "--out", os.path.join(work, "batch.jsonl"), "--quiet"],
                       capture_output=True, text=True)
        lines = [json.loads(l) for l in open(os.path.join(work, "batch.jsonl"))]
        html = dom(index)
        check(re.search(r'<body[^>]*data-ready="1"', html) is not None, "index: the script ran")
        check(len(re.findall(r"<tr", html)) == len(lines) + 1, "index: one row per file (%d files)" % len(lines))
        # Filters and sorting, given in the address: the rows shown are those the JSON says.
        helical = dom(index + "#class=helical")
        check(len(re.findall(r"<tr", helical)) == 1 + sum(l.get("symmetry", {}).get("class") == "helical" for l in lines),
              "index: #class=helical shows the helical files only")
        ordered = dom(index + "#sort=-margin")
        margins = [float(m) for m in re.findall(r'<td class="num">([-0-9.e+]+)</td><td class="num">', ordered)]
        expected = sorted((l["symmetry"]["margin"] for l in lines if l.get("ok")), reverse=True)
        check(len(margins) == len(expected) and all(abs(a - b) <= 5e-4 * b for a, b in zip(margins, expected)),
              "index: #sort=-margin orders by margin, largest first (%s, %s)" % (margins, expected))
        links = re.findall(r'<a href="([^"]+)"', html)
        check(len(links) == 4, "index: the four analysed files link to their pages (%s)" % links)
        by_file = {l["file"]: l for l in lines}
        thumbs = re.findall(r'<img src="([^"]+)" class="thumb"', html)
        check(len(thumbs) == len(links), "index: a thumbnail per analysed file (%d of %d)" % (len(thumbs), len(links)))
        for thumb in thumbs:
            width, height, rows = png_pixels(os.path.join(work, "report", thumb))
            background = (0xF4, 0xF5, 0xF7)
            drawn = [p for row in rows for p in row if max(abs(a - b) for a, b in zip(p, background)) > 24]
            shades = {tuple(c // 8 for c in p) for p in drawn}
            check(width == height == 96 and len(drawn) > 0.05 * width * height and len(shades) >= 3,
                  "index: thumbnail %s decodes and shows the part (%d drawn pixels, %d shades)" % (thumb, len(drawn), len(shades)))
        for link in links:
            page = os.path.join(work, "report", link)
            result = next(l for f, l in by_file.items() if os.path.basename(f) in link)
            check_part_page(page, result, "batch page " + os.path.basename(result["file"]))
            check(attribute(dom(page), "index-link", "href") == "index.html", "batch page %s links back to the index" % os.path.basename(link))
    finally:
        if failures:
            print("pages kept in", work)
        else:
            shutil.rmtree(work)
    print("%d failures" % len(failures))
    return 1 if failures else 0


sys.exit(main())
