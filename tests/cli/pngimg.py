"""PNG images for the tests, with the standard library only: read (8-bit
grey, RGB, RGBA, grey+alpha; not interlaced, not palette), write RGB,
crop, box-filter down to a size, and compare.

An image is (width, height, rows) where rows[y] is a bytes object of
width*3 RGB values (alpha composed over white).

The loops over bytes run in C where they can (map over operator functions,
slices, bytes.translate): a figure of a million pixels is read, scaled and
compared in tenths of a second, not seconds; the results are those of the
byte-by-byte definitions (the comments give them)."""
import struct
import zlib
from itertools import accumulate, repeat
from operator import add, sub

_LOW = (255).__and__  # v & 255


def _lanes(n, v):
    """An integer of n byte lanes, each v."""
    return int.from_bytes(bytes((v,)) * n, "big")


def _add_mod(a, b):
    """(a[i] + b[i]) & 255, bytewise: added as integers with no carry between the bytes
    (the low 7 bits added, the top bit by exclusive or)."""
    n = len(a)
    if not n:
        return b""
    x, y, m7 = int.from_bytes(a, "big"), int.from_bytes(b, "big"), _lanes(n, 0x7F)
    return (((x & m7) + (y & m7)) ^ ((x ^ y) & ~m7 & _lanes(n, 0xFF))).to_bytes(n, "big")


def _wide(a):
    """The bytes of a as 16-bit lanes of one integer (a[0] the most significant)."""
    w = bytearray(2 * len(a))
    w[1::2] = a
    return int.from_bytes(w, "big")


def _unfilter(ft, line, prev, bpp):
    """The row line (a bytearray, filter type ft) unfiltered against the previous row."""
    stride = len(line)
    if ft == 1:  # Sub: line[i] += line[i - bpp]
        for c in range(bpp):
            line[c::bpp] = bytes(map(_LOW, accumulate(line[c::bpp])))
    elif ft == 2:  # Up: line[i] += prev[i]
        line[:] = _add_mod(line, prev)
    elif ft == 3:  # Average: line[i] += (line[i - bpp] + prev[i]) >> 1
        for i in range(min(bpp, stride)):
            line[i] = (line[i] + (prev[i] >> 1)) & 255
        for i in range(bpp, stride):
            line[i] = (line[i] + ((line[i - bpp] + prev[i]) >> 1)) & 255
    elif ft == 4:  # Paeth: line[i] += paeth(line[i - bpp], prev[i], prev[i - bpp])
        out = [(x + y) & 255 for x, y in zip(line[:bpp], prev)]  # paeth(0, b, 0) = b
        i = 0  # out[i] is the left neighbour of the next byte
        for x, b, c in zip(line[bpp:], prev[bpp:], prev):
            a = out[i]
            i += 1
            pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - c - c)
            if pa <= pb and pa <= pc:
                out.append((x + a) & 255)
            elif pb <= pc:
                out.append((x + b) & 255)
            else:
                out.append((x + c) & 255)
        line[:] = bytes(out)
    return line


def _over_white(v, a):
    """(v[i] * a[i] + 255 * (255 - a[i])) // 255, bytewise."""
    return bytes(map(int.__floordiv__, map(add, map(int.__mul__, v, a),
                                           map(int.__mul__, repeat(255), map(sub, repeat(255), a))),
                     repeat(255)))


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
        line = _unfilter(ft, bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)]), prev, bpp)
        prev = line
        if ctype == 2:
            rows.append(bytes(line))
            continue
        out = bytearray(w * 3)
        if ctype == 0:
            g = bytes(line)
            out[0::3] = out[1::3] = out[2::3] = g
        elif ctype == 4:
            g = _over_white(line[0::2], line[1::2])
            out[0::3] = out[1::3] = out[2::3] = g
        else:
            a = line[3::4]
            for c in range(3):
                out[c::3] = line[c::4] if a.count(255) == w else _over_white(line[c::4], a)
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
    """Box filter (area average) to w2 x h2: each output value is the integer mean
    (floor) of the input values of its box, per channel."""
    w, h, rows = img
    if w % w2 == 0 and h % h2 == 0:
        kx, ky = w // w2, h // h2
        n = kx * ky
        out = []
        for j in range(h2):
            band = rows[j * ky:(j + 1) * ky]
            col = band[0]  # the band's rows summed, per byte
            for r in band[1:]:
                col = list(map(add, col, r))
            line = bytearray(w2 * 3)
            for c in range(3):
                t = col[c::3 * kx]
                for k in range(1, kx):
                    t = list(map(add, t, col[3 * k + c::3 * kx]))
                line[c::3] = bytes(map(int.__floordiv__, t, repeat(n)))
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
                    t += sum(r[3 * x0 + c:3 * min(x1, w):3])
                line[3 * i + c] = t // n
        out.append(bytes(line))
    return w2, h2, out


def _flags(values, limit):
    """bytes of 1 where a value (0..255) is below limit, else 0."""
    return values.translate(bytes(1 if v < limit else 0 for v in range(256)))


def ink(img, level=200):
    """Fraction of pixels with a channel darker than level (not background)."""
    w, h, rows = img
    dark = 0
    for r in rows:
        f = _flags(r, level)
        # a pixel is dark when any of its channels is: the or of the three flags
        dark += (int.from_bytes(f[0::3], "big") | int.from_bytes(f[1::3], "big") |
                 int.from_bytes(f[2::3], "big")).bit_count()
    return dark / (w * h)


def distinct_colours(img):
    w, h, rows = img
    return len({c for r in rows for c in zip(r[0::3], r[1::3], r[2::3])})


def differ(a, b, tol):
    """Fraction of pixels where some channel of a and b differs by more than
    tol (the images have the same size)."""
    w, h, ra = a
    _, _, rb = b
    if tol < 0:
        return 1.0 if w * h else 0.0
    if tol >= 255:
        return 0.0
    n = 3 * w
    top = int.from_bytes(b"\x80\x00" * n, "big")  # 0x8000 in each lane
    lim = int.from_bytes((int(tol) + 1).to_bytes(2, "big") * n, "big")  # tol + 1 in each lane
    bad = 0
    for y in range(h):
        p, q = _wide(ra[y]), _wide(rb[y])
        # in 16-bit lanes: 0x8000 + p - q - (tol + 1) has its top bit set where p - q > tol
        # (no lane borrows: each stays within 0x8000 +- 511), and the same for q - p
        f = (((p + top - q - lim) | (q + top - p - lim)) & top).to_bytes(2 * n, "big")[0::2]
        # a pixel differs where any of its three channels does
        bad += (int.from_bytes(f[0::3], "big") | int.from_bytes(f[1::3], "big") |
                int.from_bytes(f[2::3], "big")).bit_count()
    return bad / (w * h)
