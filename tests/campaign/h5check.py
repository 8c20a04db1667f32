"""Checks of runs.h5 for campaign_test.sh (h5py):
  h5check.py same A.h5 B.h5    the two files hold the same datasets, bit for bit, and attributes
  h5check.py csv F.h5 F.csv    runs.h5 holds runs.csv, column by column, value by value
Exit 0 if so; else a message and exit 1."""
import csv
import struct
import sys

import h5py
import numpy as np


def bad(msg):
    print("h5check: " + msg)
    sys.exit(1)


def attrs(obj):
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in obj.attrs.items()}


def same(a, b):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        if sorted(fa.keys()) != sorted(fb.keys()):
            bad(f"{a} and {b} hold different datasets: {sorted(fa.keys())} / {sorted(fb.keys())}")
        if {k: str(v) for k, v in attrs(fa).items()} != {k: str(v) for k, v in attrs(fb).items()}:
            bad(f"the file attributes of {a} and {b} differ")
        for k in fa:
            da, db = fa[k], fb[k]
            if da.dtype != db.dtype or da.shape != db.shape:
                bad(f"{k}: {da.dtype}{da.shape} in {a}, {db.dtype}{db.shape} in {b}")
            if da[()].tobytes() != db[()].tobytes():
                bad(f"{k}: the values of {a} and {b} differ")
            if attrs(da) != attrs(db):
                bad(f"{k}: the attributes of {a} and {b} differ")


def bits(x):
    return struct.pack("<d", x)


def vs_csv(h5, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, rows = rows[0], rows[1:]
    with h5py.File(h5, "r") as f:
        columns = attrs(f)["columns"].split(",")
        by_column = {attrs(f[k])["column"]: f[k] for k in f}
        if list(by_column) and sorted(by_column) != sorted(head):
            bad(f"columns: {sorted(by_column)} in {h5}, {sorted(head)} in {path}")
        if columns != head:
            bad(f"the columns attribute {columns} is not the header {head}")
        for j, col in enumerate(head):
            d = by_column[col][()]
            if len(d) != len(rows):
                bad(f"{col}: {len(d)} rows in {h5}, {len(rows)} in {path}")
            for i, r in enumerate(rows):
                t, v = r[j], d[i]
                if d.dtype.kind == "f":
                    ok = (t == "" and np.isnan(v)) or (t != "" and bits(float(t)) == bits(float(v)))
                elif d.dtype.kind in "iu":
                    ok = int(t) == int(v)
                else:
                    ok = t == v.decode()
                if not ok:
                    bad(f"{col}, row {i}: '{t}' in {path}, {v!r} in {h5}")


if __name__ == "__main__":
    if sys.argv[1] == "same":
        same(sys.argv[2], sys.argv[3])
    else:
        vs_csv(sys.argv[2], sys.argv[3])
