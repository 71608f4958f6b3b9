"""welleng's ISCWSA/OWSG covariances for the OWSG models on tests/data/owsg/oracle_well.csv.

Run by tests/oracle/welleng_owsg.sh (which makes the pinned venv). Writes, per model,
tests/data/owsg/welleng_<short name>.csv: md, nn, ee, vv, ne, nv, ev (m²), the oracle
figures tests/owsg.rs compares drillcal's propagation with. welleng is an independent
engine (its own reading of the OWSG sheets), a test oracle only.
"""
import csv
import pathlib
import sys

import numpy as np
import welleng as we

ROOT = pathlib.Path(__file__).resolve().parents[2]
WELL = ROOT / "tests/data/owsg/oracle_well.csv"
# every embedded OWSG model welleng knows by name (it has no MWD+HRGM)
MODELS = [
    "MWD+SRGM",
    "MWD+SRGM+SAG",
    "MWD+SRGM+AX",
    "MWD+SRGM+AX+SAG",
    "MWD+IFR1",
    "MWD+IFR1+AX",
    "MWD+IFR1+AX+SAG",
    "MWD+IFR1+MS",
    "MWD+IFR1+SAG",
    "MWD+IFR1+SAG+MS",
    "MWD+IFR2+AX+SAG",
    "MWD+IFR2+SAG",
    "MWD+IFR2+SAG+MS",
    "EMS+SRGM",
    "EMS+SRGM+AX",
    "EMS+SRGM+AX+SAG",
    "EMS+SRGM+SAG",
]


def read_well(path):
    head, rows = {}, []
    for line in path.read_text().splitlines():
        if not line or line.startswith("#"):
            continue
        k, *v = line.split(",")
        if k == "md":
            continue
        try:
            rows.append([float(k)] + [float(x) for x in v])
        except ValueError:
            head[k] = float(v[0])
    return head, np.array(rows)


def main():
    head, st = read_well(WELL)
    for name in MODELS:
        h = we.survey.SurveyHeader(
            latitude=head["latitude"],
            b_total=head["total field"],
            dip=head["dip"],
            declination=head["declination"],
            G=9.80665,
            azi_reference="true",
            depth_unit="meters",
        )
        s = we.survey.Survey(md=st[:, 0], inc=st[:, 1], azi=st[:, 2], header=h, error_model=name)
        c = s.cov_nev
        out = ROOT / f"tests/data/owsg/welleng_{name}.csv"
        with out.open("w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["md", "nn", "ee", "vv", "ne", "nv", "ev"])
            for md, m in zip(st[:, 0], c):
                w.writerow([f"{md:g}"] + [f"{x:.10g}" for x in (m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[0, 2], m[1, 2])])
        print(f"{name}: {len(c)} stations -> {out.relative_to(ROOT)}", file=sys.stderr)


if __name__ == "__main__":
    main()
