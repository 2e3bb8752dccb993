#!/usr/bin/env python3
"""Checks the structure of an SVG written by the plotting layer.

usage: check_svg.py FILE [--paths N] [--glyphs N] [--images N] [--max-bytes N]

The file must be well-formed XML with an <svg> root.  Cairo draws text as
glyph outlines: each glyph shape is a <path> inside a <symbol> in <defs>,
and each drawn character is a <use> of one (cairo 1.18, Debian 13: a <g
id="glyph-..."> instead of the <symbol>).  So "paths" counts the <path>
elements outside <symbol> (the drawing itself), "glyphs" the <use> elements
(drawn characters), "images" the <image> elements (heatmaps).  Only the
Python standard library is used.  Exit status 0 when every check holds.
"""
import os
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    path = argv[1]
    want = {}
    i = 2
    while i < len(argv):
        key = argv[i].lstrip("-")
        want[key] = int(argv[i + 1])
        i += 2
    try:
        tree = ET.parse(path)
    except (ET.ParseError, OSError) as e:
        print(f"{path}: not well-formed XML: {e}", file=sys.stderr)
        return 1
    root = tree.getroot()
    ok = True
    if root.tag != SVG + "svg":
        print(f"{path}: root element is {root.tag}, not svg", file=sys.stderr)
        ok = False

    got = {"paths": 0, "glyphs": 0, "images": 0}

    def walk(node, in_symbol):
        for child in node:
            tag = child.tag
            sym = in_symbol or tag == SVG + "symbol" or (
                tag == SVG + "g" and child.get("id", "").startswith("glyph"))
            if tag == SVG + "path" and not sym:
                got["paths"] += 1
            elif tag == SVG + "use":
                got["glyphs"] += 1
            elif tag == SVG + "image":
                got["images"] += 1
            walk(child, sym)

    walk(root, False)
    size = os.path.getsize(path)
    for key in ("paths", "glyphs", "images"):
        if key in want and got[key] != want[key]:
            print(f"{path}: {got[key]} {key}, expected {want[key]}", file=sys.stderr)
            ok = False
    if "max-bytes" in want and size > want["max-bytes"]:
        print(f"{path}: {size} bytes, more than {want['max-bytes']}", file=sys.stderr)
        ok = False
    print(f"{path}: {got['paths']} paths, {got['glyphs']} glyphs, {got['images']} images, "
          f"{size} bytes: {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
