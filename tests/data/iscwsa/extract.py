# Copies what tests/iscwsa.rs needs from the shared extract of ISCWSA's Rev5 example
# workbooks (SRC, see its PROVENANCE.md) into tests/data/iscwsa/, values unchanged:
# header.json, survey.csv and model.csv whole; totals.csv for every survey station (the
# workbook's rows below the last station are spreadsheet fill, md 0, and are dropped);
# terms.csv for every term at a subset of stations: the tie-on, the vertical section and
# the first three inclined stations, then every 15th station and the last.
# Run from the repository root: python3 tests/data/iscwsa/extract.py [SRC]
import csv, os, shutil, sys

SRC = sys.argv[1] if len(sys.argv) > 1 else "/work/shared/data/iscwsa"
DST = "tests/data/iscwsa"

for well in ("well1", "well2"):
    src, dst = os.path.join(SRC, well), os.path.join(DST, well)
    os.makedirs(dst, exist_ok=True)
    for f in ("header.json", "survey.csv", "model.csv"):
        shutil.copyfile(os.path.join(src, f), os.path.join(dst, f))
    with open(os.path.join(src, "survey.csv")) as f:
        survey = list(csv.DictReader(f))
    n = len(survey)
    first_inclined = next(k for k, r in enumerate(survey) if float(r["inc"]) > 0)
    keep = set(range(first_inclined + 3)) | set(range(first_inclined + 3, n, 15)) | {n - 1}
    with open(os.path.join(src, "totals.csv")) as f:
        lines = f.read().splitlines()
    assert [l.split(",")[0] for l in lines[1 : n + 1]] == [r["md"] for r in survey]
    with open(os.path.join(dst, "totals.csv"), "w") as f:
        f.write("\n".join(lines[: n + 1]) + "\n")
    with open(os.path.join(src, "terms.csv")) as f:
        lines = f.read().splitlines()
    out, per_term = [lines[0]], {}
    for l in lines[1:]:
        term = l.split(",")[1]
        k = per_term.get(term, 0)
        per_term[term] = k + 1
        if k < n and k in keep:
            assert l.split(",")[0] == survey[k]["md"], (well, term, k)
            out.append(l)
    with open(os.path.join(dst, "terms.csv"), "w") as f:
        f.write("\n".join(out) + "\n")
