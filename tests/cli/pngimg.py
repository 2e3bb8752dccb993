"""PNG images for the tests, with the standard library only: read (8-bit
grey, RGB, RGBA, grey+alpha; not interlaced, not palette), write RGB,
crop, box-filter down to a size, and compare.

An image is (width, height, rows) where rows[y] is a bytes object of
width*3 RGB values (alpha composed over white)."""
import struct
import zlib


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, hdr = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = hdr
    if depth != 8 or interlace or ctype not in (0, 2, 4, 6):
        raise ValueError(f"{path}: unsupported PNG (depth {depth}, type {ctype})")
    bpp = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    raw = zlib.decompress(b"".join(idat))
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if ft == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif ft == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif ft == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif ft == 4:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                ul = prev[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + _paeth(left, prev[i], ul)) & 255
        prev = line
        if ctype == 2:
            rows.append(bytes(line))
            continue
        out = bytearray(w * 3)
        for x in range(w):
            if ctype == 0:
                g = line[x]
                out[3 * x:3 * x + 3] = bytes((g, g, g))
            elif ctype == 4:
                g, a = line[2 * x], line[2 * x + 1]
                v = (g * a + 255 * (255 - a)) // 255
                out[3 * x:3 * x + 3] = bytes((v, v, v))
            else:
                a = line[4 * x + 3]
                for c in range(3):
                    out[3 * x + c] = (line[4 * x + c] * a + 255 * (255 - a)) // 255
        rows.append(bytes(out))
    return w, h, rows


def write(path, img):
    w, h, rows = img
    raw = b"".join(b"\x00" + r for r in rows)

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xffffffff))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def crop(img, x0, y0, w, h):
    _, _, rows = img
    return w, h, [r[3 * x0:3 * (x0 + w)] for r in rows[y0:y0 + h]]


def scale(img, w2, h2):
    """Box filter (area average) to w2 x h2."""
    w, h, rows = img
    if w % w2 == 0 and h % h2 == 0:
        kx, ky = w // w2, h // h2
        out = []
        for j in range(h2):
            col = [sum(t) for t in zip(*rows[j * ky:(j + 1) * ky])]  # per byte
            line = bytearray(w2 * 3)
            n = kx * ky
            for i in range(w2):
                for c in range(3):
                    line[3 * i + c] = sum(col[3 * (i * kx + k) + c] for k in range(kx)) // n
            out.append(bytes(line))
        return w2, h2, out
    fx, fy = w / w2, h / h2
    out = []
    for j in range(h2):
        y0, y1 = int(j * fy), max(int(j * fy) + 1, int((j + 1) * fy))
        line = bytearray(w2 * 3)
        for i in range(w2):
            x0, x1 = int(i * fx), max(int(i * fx) + 1, int((i + 1) * fx))
            n = (y1 - y0) * (x1 - x0)
            for c in range(3):
                t = 0
                for y in range(y0, min(y1, h)):
                    r = rows[y]
                    t += sum(r[3 * x + c] for x in range(x0, min(x1, w)))
                line[3 * i + c] = t // n
        out.append(bytes(line))
    return w2, h2, out


def ink(img, level=200):
    """Fraction of pixels with a channel darker than level (not background)."""
    w, h, rows = img
    dark = 0
    for r in rows:
        for x in range(w):
            if min(r[3 * x], r[3 * x + 1], r[3 * x + 2]) < level:
                dark += 1
    return dark / (w * h)


def distinct_colours(img):
    w, h, rows = img
    return len({r[3 * x:3 * x + 3] for r in rows for x in range(w)})


def differ(a, b, tol):
    """Fraction of pixels where some channel of a and b differs by more than
    tol (the images have the same size)."""
    w, h, ra = a
    _, _, rb = b
    bad = 0
    for y in range(h):
        p, q = ra[y], rb[y]
        for x in range(w):
            i = 3 * x
            if (abs(p[i] - q[i]) > tol or abs(p[i + 1] - q[i + 1]) > tol or
                    abs(p[i + 2] - q[i + 2]) > tol):
                bad += 1
    return bad / (w * h)
