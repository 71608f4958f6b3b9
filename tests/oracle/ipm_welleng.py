"""welleng (an independent engine, test-only) reads an IPM file and propagates it on a
survey: prints the rows it took and, per station, md and the NEV covariance (m^2).

usage: python ipm_welleng.py MODEL.ipm SURVEY.csv TOTAL_FIELD_NT DIP_DEG DECLINATION_DEG
SURVEY.csv: md,inc,azi (metres, degrees, azimuth true north), tie-on first.
"""
import json
import sys
import warnings

import numpy as np
import welleng as we
from welleng.errors import tool_errors
from welleng.errors.edm_ipm import ipm_to_error_model, tool_from_ipm_model
from welleng.exchange.ipm import read_ipm


def main():
    ipm_path, survey_path, b_total, dip, dec = sys.argv[1:6]
    parsed = read_ipm(ipm_path)
    rows_in_file = sum(1 for line in open(ipm_path, encoding="latin-1") if line.strip() and not line.startswith("#"))
    # refuse rather than drop: a term welleng cannot evaluate is an error here
    tool_errors.STRICT_TERMS = True
    model = ipm_to_error_model(tool_from_ipm_model(parsed), strict=True)
    md, inc, azi = np.loadtxt(survey_path, delimiter=",", skiprows=1, unpack=True)
    header = we.survey.SurveyHeader(
        name="oracle", b_total=float(b_total), dip=float(dip), declination=float(dec), G=9.80665,
        latitude=60.0, longitude=2.0,
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s = we.survey.Survey(md=md, inc=inc, azi=azi, header=header, error_model=model)
        cov = np.asarray(s.err.errors.cov_NEVs)
    print(json.dumps({
        "rows_in_file": rows_in_file,
        "rows_taken": len(parsed.terms),
        "terms": len(model["terms"]),
        "warnings": [str(c.message)[:200] for c in caught],
        "stations": [{"md": float(m), "cov": c.tolist()} for m, c in zip(md, cov)],
    }))


if __name__ == "__main__":
    main()
