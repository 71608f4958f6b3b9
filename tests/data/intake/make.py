#!/usr/bin/env python3
"""Writes the intake fixtures: the readings of one simulated run, each file in the way a
field tool or a spreadsheet writes them. Run from the repository root:

    cargo run --release -- simulate --dip 73 --profile dual --seed 1 | python3 tests/data/intake/make.py

Every file carries the same numbers (9 decimals as the simulator prints them), so each
test compares what it reads with the plain file `reference.csv`.
"""
import sys
from pathlib import Path

OUT = Path(__file__).parent
rows = [l.split(",") for l in sys.stdin.read().splitlines() if l and not l.startswith("#")][1:]
assert len(rows) == 24, len(rows)
ANG, G, H = (slice(0, 3), slice(3, 6), slice(6, 9))


def write(name, text, bom=False):
    data = text.encode("utf-8")
    (OUT / name).write_bytes((b"\xef\xbb\xbf" if bom else b"") + data)


def lines(rs, fmt, eol="\n"):
    return "".join(fmt(r) + eol for r in rs)


def comma(x):
    return x.replace(".", ",")


# the plain file every other one is compared with
write("reference.csv", "ai,am,ao,gx,gy,gz,hx,hy,hz\n" + lines(rows, ",".join))

# a downhole tool's logger: instrument preamble, units in brackets, time and temperature
temps = [f"{24.8 + 0.1 * k:.1f}" for k in range(6)]
write(
    "logger-preamble.csv",
    "DMS-400 directional sensor module\nSerial number,SN40417\nOperator,J. Smith\nLogged,2025-03-14 09:12:44\n"
    "Time [s],Gx [g],Gy [g],Gz [g],Hx [G],Hy [G],Hz [G],Temp [°C]\n"
    + "".join(f"{2.5 * k:.1f}," + ",".join(r[G] + r[H]) + f",{temps[k]}\n" for k, r in enumerate(rows[:6])),
)

# Excel, European locale, "CSV UTF-8": BOM, CRLF, ';', decimal commas; all 24 rows
write("excel-semicolon.csv", "ai;am;ao;gx;gy;gz;hx;hy;hz\r\n" + lines(rows, lambda r: ";".join(map(comma, r)), "\r\n"), bom=True)

# LibreOffice Calc, German locale, "Text CSV" with tab as the field separator
write("libreoffice-tab.tsv", "gx\tgy\tgz\thx\thy\thz\n" + lines(rows[:4], lambda r: "\t".join(map(comma, r[G] + r[H]))))

# a script with csv.writer(quoting=csv.QUOTE_ALL): every field quoted, a label with a comma
write(
    "quoted.csv",
    '"ai","am","ao","gx","gy","gz","group"\r\n'
    + "".join(",".join(f'"{x}"' for x in r[:6]) + f',"roll, run {1 + k // 2}"\r\n' for k, r in enumerate(rows[:4])),
)

# a MEMS breakout on a microcontroller: ax…/mx… names, a comma after every value
write("mems-names.csv", "t_ms,ax,ay,az,mx,my,mz,\n" + "".join(f"{40 * k}," + ",".join(r[G] + r[H]) + ",\n" for k, r in enumerate(rows[:4])))

# an IMU vendor's export: '//' preamble, tabs, Acc_X…/Mag_X…, a gyroscope to ignore
write(
    "imu-export.txt",
    "// Start Time: Unknown\n// Update Rate: 100.0Hz\n// Firmware Version: 4.0.2\n"
    "PacketCounter\tAcc_X\tAcc_Y\tAcc_Z\tGyr_X\tGyr_Y\tGyr_Z\tMag_X\tMag_Y\tMag_Z\n"
    + "".join(f"{k}\t" + "\t".join(r[G]) + "\t0.001\t-0.002\t0.000\t" + "\t".join(r[H]) + "\n" for k, r in enumerate(rows[:4])),
)

# a calibration lab's table run with the drilling names Gx…/Bx… and a total field
write("bx-by-bz.csv", "ai,am,ao,Gx,Gy,Gz,Bx,By,Bz,Btotal\n" + lines(rows, lambda r: ",".join(r) + ",1.0000"))

# a table controller: a units row under the header
write("units-row.csv", "ai,am,ao,gx,gy,gz,hx,hy,hz\ndeg,deg,deg,g,g,g,G,G,G\n" + lines(rows[:4], ",".join))

# two runs of a logger joined with `cat`: the second repeats its comment and header
run = lambda rs, n: f"# table run {n}\nai,am,ao,gx,gy,gz,hx,hy,hz\n" + lines(rs, ",".join)
write("concatenated.csv", run(rows[:3], 1) + run(rows[3:6], 2))

# logging interrupted mid-line: the last line is short and has no line end
write("truncated.csv", "ai,am,ao,gx,gy,gz,hx,hy,hz\n" + lines(rows[:3], ",".join) + ",".join(rows[3][:5])[:-4])

# refused: decimal commas, then a row pasted with decimal points
write("mixed-decimals.csv", "gx;gy;gz\n" + lines(rows[:2], lambda r: ";".join(map(comma, r[G]))) + lines(rows[2:3], lambda r: ";".join(r[G])))

# refused: the raw field as hx… and a filtered copy as Bx…
write("duplicate-role.csv", "gx,gy,gz,hx,hy,hz,Bx,By,Bz\n" + lines(rows[:2], lambda r: ",".join(r[G] + r[H] + r[H])))

# refused: a logger that writes ERR for a failed reading
bad = [r[:] for r in rows[:4]]
bad[2][4] = "ERR"
write("non-numeric.csv", "ai,am,ao,gx,gy,gz,hx,hy,hz\n" + lines(bad, ",".join))

# refused: a line in the middle with a value missing
short = [r[:] for r in rows[:4]]
del short[1][8]
write("short-line.csv", "ai,am,ao,gx,gy,gz,hx,hy,hz\n" + lines(short, ",".join))
