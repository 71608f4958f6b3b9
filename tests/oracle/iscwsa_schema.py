"""drillcal's ISCWSA model JSON against ISCWSA's own schema, by an independent validator.

usage: PYTHON iscwsa_schema.py DRILLCAL_BINARY   (PYTHON: tests/oracle/schema_venv.sh's)

jsonschema (pinned in the venv) with a referencing registry over tests/data/owsg/schemas/
(ISCWSA's schemas folder, copied unchanged) validates, against schemas/model.json:
- ISCWSA's published models (the embedded OWSG set A in src/field/well/models/ and
  tests/data/owsg/*.json): they must give 0 errors, which shows the validator and the
  registry work;
- drillcal's exports: `errormodel --format json` plain (ISCWSA MWD Rev5 with the module's
  terms), MWD+SRGM+AX, MWD+IFR1+AX, MWD+IFR1+MS (with an MSA report of a simulated survey)
  and MWD+IFR2 (+SAG), of a calibration simulated here;
and checks each export's hash_value and model_uuid by ISCWSA's rules (RFC 8785 canonical
form, UUID v5) computed here independently of drillcal. Prints one line per file and its
errors; exit 1 on any error or when a file could not be made.
"""
import glob
import hashlib
import json
import math
import os
import subprocess
import sys
import tempfile
import uuid

from jsonschema import Draft202012Validator, FormatChecker
from referencing import Registry, Resource

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCHEMAS = os.path.join(ROOT, "tests", "data", "owsg", "schemas")
BASE = "https://raw.githubusercontent.com/iscwsa/error-models/main/schemas/"
NAMESPACE = uuid.UUID("7c9fcf73-f032-422d-b9aa-a2d69fa46e1d")


def registry():
    r = Registry()
    for path in glob.glob(os.path.join(SCHEMAS, "**", "*.json"), recursive=True):
        doc = json.load(open(path, encoding="utf-8"))
        rel = os.path.relpath(path, SCHEMAS).replace(os.sep, "/")
        r = r.with_resource(doc.get("$id", BASE + rel), Resource.from_contents(doc))
    return r


def es_number(x):
    """A number as ECMAScript writes it (RFC 8785 section 3.2.2.3)."""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if x == 0 or not math.isfinite(x):
        return "0"
    # the shortest digits that read back: Python's repr gives them
    r = repr(abs(x))
    m, _, e = r.partition("e")
    int_part, _, frac = m.partition(".")
    digits = (int_part + frac).lstrip("0")
    lead = len(int_part + frac) - len((int_part + frac).lstrip("0"))
    n = len(int_part) + (int(e) if e else 0) - lead
    digits = digits.rstrip("0")
    k = len(digits)
    if k <= n <= 21:
        s = digits + "0" * (n - k)
    elif 0 < n <= 21:
        s = digits[:n] + "." + digits[n:]
    elif -6 < n <= 0:
        s = "0." + "0" * (-n) + digits
    else:
        s = digits[0] + ("." + digits[1:] if k > 1 else "") + "e" + ("+" if n - 1 >= 0 else "-") + str(abs(n - 1))
    return ("-" if x < 0 else "") + s


def canonical(v):
    if v is None:
        return "null"
    if isinstance(v, (bool, int, float)):
        return es_number(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ",".join(canonical(x) for x in v) + "]"
    keys = sorted(v, key=lambda k: k.encode("utf-16-be"))
    return "{" + ",".join(json.dumps(k, ensure_ascii=False) + ":" + canonical(v[k]) for k in keys) + "}"


def content_hash(doc):
    body = {k: v for k, v in doc.items() if k not in ("hash_value", "$schema")}
    return hashlib.sha256(canonical(body).encode("utf-8")).hexdigest()


def identity_errors(doc):
    out = []
    if doc.get("hash_value") != content_hash(doc):
        out.append(f"hash_value {doc.get('hash_value')} is not {content_hash(doc)} (RFC 8785 SHA-256)")
    meta = doc.get("metadata", {})
    want = str(uuid.uuid5(NAMESPACE, meta.get("model_id", "")))
    if meta.get("model_uuid") != want:
        out.append(f"model_uuid {meta.get('model_uuid')} is not {want} (UUID v5 of model_id)")
    return out


def run(args, out=None):
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    if out:
        open(out, "w", encoding="utf-8").write(p.stdout)
    return p.stdout


def exports(binary, t):
    """(name, JSON text) of each export, of a calibration and a survey simulated here."""
    b = binary
    run([b, "simulate", "--dip", "73", "--profile", "dual", "--seed", "7", "--out", f"{t}/run.csv"])
    run([b, "calibrate", f"{t}/run.csv", "--dip", "73", "--g", "9.80665", "--h", "51000", "--meta", "module=SN1234",
         "--meta", "date=2026-03-01", "--format", "json"], f"{t}/cal.json")
    run([b, "simulate", "--dip", "73", "--seed", "7", "--survey", "--shots", "30", "--axial", "800", "--residual-bias", "70",
         "--residual-scale", "0.0016", "--out", f"{t}/survey.csv"])
    run([b, "apply", f"{t}/cal.json", f"{t}/survey.csv", "--correct", "msa", "--format", "json"], f"{t}/msa.json")
    cal = f"{t}/cal.json"
    cases = [
        ("plain (Rev5 with the module's terms)", []),
        ("MWD+SRGM+AX", ["--reference", "srgm", "--correction", "axial"]),
        ("MWD+IFR1+AX", ["--reference", "ifr1", "--correction", "axial"]),
        ("MWD+IFR1+MS", ["--reference", "ifr1", "--msa", f"{t}/msa.json"]),
        ("MWD+IFR2(+SAG)", ["--reference", "ifr2"]),
    ]
    return [(name, run([b, "errormodel", cal, *extra, "--format", "json"])) for name, extra in cases]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    schema = json.load(open(os.path.join(SCHEMAS, "model.json"), encoding="utf-8"))
    v = Draft202012Validator(schema, registry=registry(), format_checker=FormatChecker())
    failed = 0

    def check(name, doc, identity):
        nonlocal failed
        errors = [f"{'/'.join(map(str, e.absolute_path)) or '(top)'}: {e.message}" for e in v.iter_errors(doc)]
        if identity:
            errors += identity_errors(doc)
        print(f"{'ok  ' if not errors else 'FAIL'} {name}: {len(errors)} errors")
        for e in errors:
            print("     ", e)
        failed += bool(errors)

    published = sorted(glob.glob(os.path.join(ROOT, "src", "field", "well", "models", "[AB]*.json")))
    published += sorted(glob.glob(os.path.join(ROOT, "tests", "data", "owsg", "*.json")))
    for path in published:
        # ISCWSA's own files: schema-valid, and their identities by the same rules
        check(f"published {os.path.relpath(path, ROOT)}", json.load(open(path, encoding="utf-8")), True)
    if len(published) < 20:
        print(f"FAIL only {len(published)} published models found")
        failed += 1
    with tempfile.TemporaryDirectory() as t:
        try:
            made = exports(sys.argv[1], t)
        except RuntimeError as e:
            print("FAIL", e)
            sys.exit(1)
        for name, text in made:
            check(f"drillcal errormodel {name}", json.loads(text), True)
    print(f"{len(published) + len(made)} files, {failed} with errors")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
