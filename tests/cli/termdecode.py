"""Decoders of the terminal image protocols, written here from their
specifications (independently of src/plot/plot_termimg.c), and of X window
dumps (xwd), for the tests of figures in the terminal.  Images are pngimg's
(width, height, rows of RGB bytes)."""
import base64
import re
import struct

import pngimg


def png_image(data):
    """A PNG's bytes as an image (through pngimg.read)."""
    import tempfile
    with tempfile.NamedTemporaryFile(suffix=".png", delete=False) as f:
        f.write(data)
    return pngimg.read(f.name)


KITTY = re.compile(rb"\x1b_G([^;\x1b]*);([^\x1b]*)\x1b\\")
ITERM = re.compile(rb"\x1b\]1337;File=([^:\x07]*):([A-Za-z0-9+/=]*)\x07")
SIXEL = re.compile(rb"\x1bP([0-9;]*)q(.*?)\x1b\\", re.S)


def kitty(stream):
    """The PNG carried by the kitty graphics escapes in stream: (keys of the
    first chunk, png bytes), or None."""
    chunks = [c for c in KITTY.findall(stream) if b"a=q" not in c[0]]  # not the query
    if not chunks:
        return None
    keys = dict(kv.split(b"=", 1) for kv in chunks[0][0].split(b","))
    payload = b"".join(c[1] for c in chunks)
    more = [dict(kv.split(b"=", 1) for kv in c[0].split(b","))[b"m"] for c in chunks]
    if more[-1] != b"0" or any(m != b"1" for m in more[:-1]):
        raise ValueError(f"kitty: chunks' m= are {more}")
    return keys, base64.b64decode(payload)


def iterm(stream):
    """(arguments, png bytes) of iTerm2's inline image in stream, or None."""
    m = ITERM.search(stream)
    if not m:
        return None
    args = dict(kv.split(b"=", 1) for kv in m.group(1).split(b";"))
    return args, base64.b64decode(m.group(2))


def sixel(stream):
    """The pixels of the first sixel image in stream as an image, the
    unpainted ones white; None when there is none."""
    m = SIXEL.search(stream)
    if not m:
        return None
    data = m.group(2)
    pal = {}
    pixels = {}
    x = y = 0
    colour = 0
    w = h = 0
    i = 0
    n = len(data)

    def number(i):
        j = i
        while j < n and data[j:j + 1].isdigit():
            j += 1
        return int(data[i:j] or b"0"), j

    while i < n:
        c = data[i]
        if c == ord('"'):  # raster attributes: Pan; Pad; Ph; Pv
            vals = []
            i += 1
            while True:
                v, i = number(i)
                vals.append(v)
                if i < n and data[i] == ord(";"):
                    i += 1
                    continue
                break
            if len(vals) >= 4:
                w, h = vals[2], vals[3]
        elif c == ord("#"):
            i += 1
            reg, i = number(i)
            if i < n and data[i] == ord(";"):
                vals = []
                while i < n and data[i] == ord(";"):
                    v, i = number(i + 1)
                    vals.append(v)
                if vals[0] != 2:
                    raise ValueError("sixel: only RGB colours are decoded")
                pal[reg] = tuple(round(v * 255 / 100) for v in vals[1:4])
            colour = reg
        elif c == ord("!"):
            count, i = number(i + 1)
            ch = data[i] - 63
            for k in range(count):
                for b in range(6):
                    if ch >> b & 1:
                        pixels[(x + k, y + b)] = pal[colour]
            x += count
            i += 1
        elif c == ord("$"):
            x = 0
            i += 1
        elif c == ord("-"):
            x = 0
            y += 6
            i += 1
        elif 63 <= c <= 126:
            ch = c - 63
            for b in range(6):
                if ch >> b & 1:
                    pixels[(x, y + b)] = pal[colour]
            x += 1
            i += 1
        else:
            i += 1
    rows = []
    for yy in range(h):
        row = bytearray()
        for xx in range(w):
            row += bytes(pixels.get((xx, yy), (255, 255, 255)))
        rows.append(bytes(row))
    return (w, h, rows)


def xwd(path):
    """An X window dump (xwd, ZPixmap, 32 bits a pixel) as an image."""
    with open(path, "rb") as f:
        d = f.read()
    hd = struct.unpack(">25I", d[:100])
    hsize, ver, fmt, _depth, w, h = hd[:6]
    byte_order, bpp, bpl = hd[7], hd[11], hd[12]
    masks, ncolors = hd[14:17], hd[19]
    if ver != 7 or fmt != 2 or bpp != 32:
        raise ValueError(f"xwd: version {ver}, format {fmt}, {bpp} bits a pixel: not decoded")
    off = hsize + 12 * ncolors
    shifts = [(m & -m).bit_length() - 1 for m in masks]
    e = "<" if byte_order == 0 else ">"
    rows = []
    for y in range(h):
        px = struct.unpack(f"{e}{w}I", d[off + y * bpl: off + y * bpl + 4 * w])
        rows.append(bytes(b for p in px for b in ((p & masks[0]) >> shifts[0],
                                                   (p & masks[1]) >> shifts[1],
                                                   (p & masks[2]) >> shifts[2])))
    return (w, h, rows)


def compare(a, b):
    """(mean absolute difference a channel, the fraction of pixels off by more
    than 24 in a channel) of two images of one size."""
    (w, h, ra), (w2, h2, rb) = a, b
    if (w, h) != (w2, h2):
        raise ValueError(f"sizes differ: {w}x{h} and {w2}x{h2}")
    tot = 0
    far = 0
    for y in range(h):
        x, z = ra[y], rb[y]
        for i in range(0, 3 * w, 3):
            d = max(abs(x[i] - z[i]), abs(x[i + 1] - z[i + 1]), abs(x[i + 2] - z[i + 2]))
            tot += abs(x[i] - z[i]) + abs(x[i + 1] - z[i + 1]) + abs(x[i + 2] - z[i + 2])
            far += d > 24
    return tot / (3 * w * h), far / (w * h)
