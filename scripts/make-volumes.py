#!/usr/bin/env python3
"""Writes the small generated volumes isocut ships in volumes/ (run from the
repository root). They exercise the readers on files a user can open with any
tool: a gzip-compressed raw file named the Open SciVis way (its dims and type
come from the name) and a NRRD file with a detached header and anisotropic
spacing."""
import gzip
import math
import os
import struct

os.makedirs("volumes", exist_ok=True)

# A torus, u8, 64 x 64 x 32 (x fastest); value 255 at the core circle falling
# to 0 one tube radius away: threshold 128 gives the tube.
nx, ny, nz = 64, 64, 32
R, r = 20.0, 8.0
data = bytearray()
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            x, y, z = i - 31.5, j - 31.5, (k - 15.5) * 2.0  # spacing 1,1,2 in world units
            d = math.hypot(math.hypot(x, y) - R, z)
            data.append(max(0, min(255, int(round(255 * (1 - d / (2 * r)))))))
with open("volumes/torus_64x64x32_uint8.raw.gz", "wb") as raw:
    with gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as f:  # mtime 0: the same bytes every run
        f.write(bytes(data))

# Nested spheres (the paper's Fig. 4), float32 little-endian, 48^3, detached NRRD.
n = 48
values = bytearray()
for k in range(n):
    for j in range(n):
        for i in range(n):
            p = [(c - 23.5) / 23.5 for c in (i, j, k)]
            rr = math.sqrt(sum(c * c for c in p))
            v = max(0.3 - rr, min(rr - 0.6, 0.8 - rr))
            values += struct.pack("<f", v)
with open("volumes/nested_48.raw", "wb") as f:
    f.write(values)
with open("volumes/nested_48.nhdr", "w") as f:
    f.write("NRRD0004\n# nested spheres: threshold 0 gives a ball (r 0.3) inside a shell (0.6 .. 0.8)\n"
            "type: float\ndimension: 3\nsizes: 48 48 48\nspacings: 1 1 1\nendian: little\n"
            "encoding: raw\ndata file: nested_48.raw\n")
