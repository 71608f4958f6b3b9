#!/usr/bin/env python3
"""Writes the committed seed corpus fuzz/corpus/{csv_parse,dip_parse,calibrate}/.

Seeds: CSVs from `drillcal simulate` (both profiles, several dips, noise-free and
noisy), the real SAP6 shots (data/real/sap6, from shared/ or tests/data), and
hand-written edge cases. The `calibrate` seeds carry the 8-byte option header of
fuzz/src/lib.rs (`options`). Re-running replaces the seed files (named by content
hash); files libFuzzer adds go to fuzz/work/, not here.

    python3 fuzz/make_corpus.py [path/to/drillcal]   # default target/release/drillcal
"""
import hashlib
import pathlib
import struct
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"
EXE = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "release" / "drillcal"

# AxisMap::all() order: permutations, then sign bits (bit k set: body axis k negated)
PERMS = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]]


def axis_index(text):
    src, sign, pending = [], [], 1
    for ch in text:
        if ch == "+":
            pending = 1
        elif ch in "-−":
            pending = -1
        else:
            src.append("xyz".index(ch.lower()))
            sign.append(pending)
            pending = 1
    bits = sum(1 << k for k in range(3) if sign[k] < 0)
    return PERMS.index(src) * 8 + bits


def field_byte(f):
    """The i8 v with 2**(v/8) nearest f (see `field` in fuzz/src/lib.rs)."""
    import math
    return round(8 * math.log2(f)) & 0xFF


def header(dip=None, g_axes=None, h_axes=None, corrected=False, g=None, h=None, dip_nan=False):
    flags, b = 0, bytearray(8)
    if dip is not None:
        flags |= 1
        b[1:3] = struct.pack("<h", round(dip * 256))
    if g_axes:
        flags |= 2
        b[3] = axis_index(g_axes)
    if h_axes:
        flags |= 4
        b[4] = axis_index(h_axes)
    if corrected:
        flags |= 8
    if g is not None:
        flags |= 16
        b[5] = field_byte(g)
    if h is not None:
        flags |= 32
        b[6] = field_byte(h)
    if dip_nan:
        flags |= 64
    b[0] = flags
    return bytes(b)


def write(target, data, label):
    if isinstance(data, str):
        data = data.encode()
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    name = f"{label}-{hashlib.sha1(data).hexdigest()[:10]}"
    (d / name).write_bytes(data)


def simulate(*args):
    return subprocess.run([str(EXE), "simulate", *args], check=True, capture_output=True, text=True).stdout


def real_sap6():
    # the full set (7 files) lives in shared/; tests/data/sap6 has a subset
    for base in [ROOT.parent / "shared" / "data" / "real" / "sap6", pathlib.Path("/work/shared/data/real/sap6"), ROOT / "tests" / "data" / "sap6"]:
        if base.is_dir() and list(base.glob("*.csv")):
            return sorted(base.glob("*.csv"))
    sys.exit("make_corpus: no data/real/sap6/*.csv found")


def main():
    for t in ["csv_parse", "dip_parse", "calibrate"]:
        for f in (CORPUS / t).glob("*") if (CORPUS / t).is_dir() else []:
            f.unlink()

    sims = {}
    for dip, prof, seed, noise in [("73", "dual", "1", "0.001"), ("73", "common", "2", "0.001"), ("-35", "dual", "3", "0.001"),
                                   ("0", "common", "4", "0.001"), ("90", "dual", "5", "0"), ("61.8", "common", "6", "0"),
                                   ("-90", "common", "7", "0.01"), ("45", "dual", "8", "0.05")]:
        text = simulate("--dip", dip, "--profile", prof, "--seed", seed, "--noise-g", noise, "--noise-h", noise)
        sims[(dip, prof)] = text
        write("csv_parse", text, f"sim-{prof}-{dip}")
    dual = sims[("73", "dual")]
    lines = dual.splitlines()
    hdr, rows = lines[1], lines[2:]
    # only one triad, no angles, reordered / aliased / mixed-case columns
    def cols(keep, rename=None, delim=","):
        names = hdr.split(",")
        idx = [names.index(k) for k in keep]
        out = [delim.join((rename or {}).get(names[i], names[i]) for i in idx)]
        out += [delim.join(r.split(",")[i] for i in idx) for r in rows]
        return "\n".join(out) + "\n"
    write("csv_parse", cols(["gx", "gy", "gz"]), "only-g")
    write("csv_parse", cols(["hz", "hy", "hx"]), "only-h-reordered")
    write("csv_parse", cols(["gx", "gy", "gz", "hx", "hy", "hz"]), "no-angles")
    write("csv_parse", cols(["ai", "am", "ao", "gx", "gy", "gz"], {"ai": "Alpha_I", "am": "MIDDLE", "ao": "outer", "gx": "GX"}, ";"), "aliases-semicolon")
    write("csv_parse", cols(["ai", "am", "ao", "hx", "hy", "hz", "gx", "gy", "gz"], delim="\t"), "tab")
    write("csv_parse", "\ufeff" + dual.replace("\n", "\r\n"), "bom-crlf")
    write("csv_parse", "# comment\n\n" + hdr + ",temp,group\n" + "\n".join(f"{r},25.{i},{'r1' if i % 3 else ''}" for i, r in enumerate(rows)) + "\n", "temp-group")
    write("csv_parse", hdr + "\n" + "\n".join(rows[:9]) + "\n", "nine-rows")
    write("csv_parse", hdr + "\n" + "\n".join(rows[:1] * 12) + "\n", "identical-rows")
    write("csv_parse", hdr + "\n" + "\n".join(r + "," for r in rows) + "\n", "trailing-delim")
    bad = [
        ("empty", ""), ("blank", "\n\n  \n"), ("header-only", hdr + "\n"), ("comment-only", "# x\n#y"),
        ("ragged", hdr + "\n1,2,3\n"), ("nan-cell", "gx,gy,gz\n1,nan,0\n"), ("inf-cell", "gx,gy,gz\n1,inf,0\n"),
        ("empty-cell", "gx,gy,gz\n1,,0\n"), ("comma-decimal", "gx;gy;gz\n1,5;0;0\n"), ("dup-col", "gx,gy,gz,GX\n1,2,3,4\n"),
        ("dup-alias", "ai,alpha_i,am,ao,gx,gy,gz\n0,0,0,0,1,0,0\n"), ("missing-gz", "gx,gy\n1,0\n"), ("no-triad", "ai,am,ao\n1,2,3\n"),
        ("empty-name", "gx,,gz,gy\n1,2,3,4\n"), ("huge", "gx,gy,gz\n1e300,1e300,-1e300\n-1e300,1e300,1e300\n1e300,-1e300,1e300\n"),
        ("tiny", "gx,gy,gz\n" + "\n".join(f"{a}e-300,{b}e-300,{c}e-300" for a, b, c in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)] * 2) + "\n"),
        ("zeros", "gx,gy,gz,hx,hy,hz\n" + "0,0,0,0,0,0\n" * 12), ("long-line", "gx,gy,gz\n" + "1" * 5000 + ",0,0\n"),
        ("long-field", "gx,gy,gz,group\n1,0,0," + "g" * 300 + "\n"), ("many-cols", ",".join(f"c{i}" for i in range(70)) + "\n"),
        ("hex", "gx,gy,gz\n0x1,0,0\n"), ("plus-sign", "gx,gy,gz\n+1,-0,.5\n"), ("cr-only", "gx,gy,gz\r1,0,0\r"),
        ("latin1", b"gx,gy,gz\n1,0\xe9,0\n"), ("nul", b"gx,gy,gz\n1,\x000,0\n"), ("quoted", 'gx,gy,gz\n"1","0","0"\n'),
    ]
    for label, text in bad:
        write("csv_parse", text, label)
    # coplanar orientations: the sensor-frame step must name the unobservable parameters
    import math
    planar = "gx,gy,gz\n" + "".join(f"{math.cos(a):.9f},{math.sin(a):.9f},0.0\n" for a in [i * 0.5 for i in range(14)])
    write("csv_parse", planar, "coplanar")
    for f in real_sap6():
        write("csv_parse", f.read_bytes(), f"sap6-{f.stem}")
    # files as field tools and spreadsheets write them (tests/data/intake/make.py)
    for f in sorted((ROOT / "tests" / "data" / "intake").iterdir()):
        if f.suffix != ".py":
            write("csv_parse", f.read_bytes(), f"intake-{f.stem}")

    # dip_parse
    for t in ["73", "-35.5", "61°50'", "61d50m", "-35°30'15\"", "61 50 30", "12S", "12 n", "90", "-90", "90.0001", "1e3",
              "", " ", "+X+Y-Z", "-Y-X+Z", "−Y+Z−X", "xyz", "61°50′30″", "61º", "..", "0.5.5", "60'", "10d70m", "9" * 64,
              "9" * 65, "5ds", "- 12", "+12", "12.5d30m", "d", "0", "-0", "45°", "1 2 3 4", "+X+X+Z", "+X+Y", "x y z", "61d50m30s S"]:
        write("dip_parse", t, "dip")

    # calibrate: option header + CSV
    sap = {f.stem: f.read_bytes() for f in real_sap6()}
    for stem, data in sap.items():
        write("calibrate", header(g_axes="-Y+Z-X", h_axes="+X-Z+Y", g=9.81, h=50) + data, f"sap6-mapped-{stem}")
    write("calibrate", header() + sap["BB"], "sap6-raw-BB")
    write("calibrate", header(dip=68, g_axes="-Y+Z-X", h_axes="+X-Z+Y", corrected=True) + sap["HC"], "sap6-dip-HC")
    write("calibrate", header(dip=-68, g_axes="-Y+Z-X", h_axes="+X-Z+Y") + sap["HC"], "sap6-wrong-dip-HC")
    for (dip, prof), text in sims.items():
        write("calibrate", header(dip=float(dip), corrected=True) + text.encode(), f"sim-{prof}-{dip}")
        write("calibrate", header() + text.encode(), f"sim-nodip-{prof}-{dip}")
    write("calibrate", header(dip=73, g_axes="-X-Y-Z") + dual.encode(), "sim-mirrored-g")
    write("calibrate", header(dip=73, h_axes="+Y+X+Z") + dual.encode(), "sim-swapped-h")
    write("calibrate", header(dip_nan=True, dip=0) + dual.encode(), "sim-dip-nan")
    write("calibrate", header(dip=100) + dual.encode(), "sim-dip-100")
    write("calibrate", header(g=1e-4, h=3e4) + dual.encode(), "sim-fields")
    for label, text in [("nine-rows", hdr + "\n" + "\n".join(rows[:9]) + "\n"), ("identical", hdr + "\n" + "\n".join(rows[:1] * 12) + "\n"),
                        ("coplanar", planar), ("zeros", "gx,gy,gz,hx,hy,hz\n" + "0,0,0,0,0,0\n" * 12),
                        ("huge", "gx,gy,gz\n" + "\n".join(f"{a}e300,{b}e300,{c}e300" for a, b, c in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)] * 2) + "\n"),
                        ("tiny", "gx,gy,gz\n" + "\n".join(f"{a}e-300,{b}e-300,{c}e-300" for a, b, c in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)] * 2) + "\n"),
                        ("temp-group", "gx,gy,gz,group\n" + "\n".join(",".join(r.split(",")[3:6]) + (",a" if i < 8 else ",b" if i < 16 else ",") for i, r in enumerate(rows)) + "\n")]:
        write("calibrate", header(dip=73) + text.encode(), label)

    n = sum(1 for _ in CORPUS.glob("*/*"))
    size = sum(f.stat().st_size for f in CORPUS.glob("*/*"))
    print(f"make_corpus: {n} files, {size / 1024:.0f} KiB under {CORPUS.relative_to(ROOT)}")


main()
