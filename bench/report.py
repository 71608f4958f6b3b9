#!/usr/bin/env python3
"""Writes BENCHMARKS.md from the outputs of scripts/bench.sh (stdlib only).

    python3 bench/report.py bench/out BENCHMARKS.md
"""
import json
import os
import pathlib
import platform
import re
import subprocess
import sys

OUT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "bench/out")
DEST = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "BENCHMARKS.md")
ROOT = pathlib.Path(__file__).resolve().parent.parent
CRIT = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "criterion"

TARGETS = {"native_24_ms": 0.1, "wasm_24_ms": 0.3, "native_1m_s": 0.6, "whole_path_speedup": 3.5, "wasm_native_ratio": 1.6, "scipy_speedup": 25.0}


def load(name, default=None):
    p = OUT / name
    if not p.exists():
        return default
    return json.loads(p.read_text())


def crit_file(bench_id):
    """Criterion's estimates of `group/function`, or of an ungrouped id (its `/` becomes `_`)."""
    for d in [bench_id, bench_id.replace("/", "_")]:
        p = CRIT / d / "new" / "estimates.json"
        if p.exists():
            return json.loads(p.read_text())
    return None


def crit_ms(bench_id):
    """Criterion's median estimate (ms) of a benchmark id such as `calibrate_24/parse`."""
    e = crit_file(bench_id)
    return e and e["median"]["point_estimate"] / 1e6


def crit_ci_ms(bench_id):
    e = crit_file(bench_id)
    if not e:
        return None
    e = e["median"]["confidence_interval"]
    return e["lower_bound"] / 1e6, e["upper_bound"] / 1e6


def fmt_t(ms):
    if ms is None:
        return "—"
    if ms < 1:
        return f"{ms * 1000:.1f} µs"
    if ms < 1000:
        return f"{ms:.{2 if ms < 10 else 1}f} ms"
    return f"{ms / 1000:.2f} s"


def ratio(a, b, digits=2):
    return f"{a / b:.{digits}f}" if a is not None and b else "—"


def cmd(*args):
    try:
        return subprocess.run(args, capture_output=True, text=True, check=True).stdout.strip()
    except Exception:
        return "?"


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"


def mark(ok):
    return "**met**" if ok else "**not met**"


def first_table_breakdown(a, wc):
    """Where the first table's time goes: until the core is ready, then the table."""
    rows = [("served, cached", "first_table_ms_median5_cached", "first_table_core_ready_ms_median5_cached"),
            ("single file from file://", "first_table_ms_median5_file", "first_table_core_ready_ms_median5_file")]
    rows = [(n, wc[t], wc[c]) for n, t, c in rows if wc.get(t) is not None and wc.get(c) is not None]
    if not rows:
        return
    a("")
    a("Where the first table's time goes (the marks `drillcal:core-ready` and `drillcal:first-table`")
    a("that www/main.js and www/views/profile.js set, from navigation start):")
    a("")
    a("| page | core ready | then the profile call and the table | first table |")
    a("|---|---:|---:|---:|")
    for name, total, ready in rows:
        a(f"| {name} | {ready:.0f} ms ({100 * ready / total:.0f} %) | {total - ready:.0f} ms | {total:.0f} ms |")
    a("")
    a("Until the core is ready the page parses its HTML and one script (www/app.js: main.js, its modules, the")
    a(f"wasm-bindgen glue and uPlot, bundled by esbuild), fetches the {wc.get('wasm_bytes', 0) / 1e6:.2f} MB wasm (preloaded), whose")
    a("compilation starts before the views mount, and evaluates uPlot (its first Intl use costs tens of ms) while")
    a("the wasm compiles; from file:// the wasm is decoded from the page's base64 block (`Uint8Array.fromBase64`)")
    a("and compiled without streaming, but no request is made. After it, the first `profile()` of the session")
    a("takes `profile_73_first_call_ms_median5` (it finds the accelerometer optima once; later calls")
    a("`profile_73_361_ms_median50`); the rest is the table's layout. The orientation lists, the sensitivity")
    a("curves and the dilution sweep (`dilution_sweep_181_ms_median10`) come after the mark.")


def main():
    res = load("native-residuals.json", {})
    wn = load("wasm-node.json", {})
    wc = load("wasm-chromium.json")
    blas_env = load("openblas-env.json", {})
    scipy = [json.loads(l) for l in (OUT / "scipy.jsonl").read_text().splitlines() if l.strip()] if (OUT / "scipy.jsonl").exists() else []
    sp = {(r["rows"] < 1000 and "24" or "1m", r["start"]): r for r in scipy}

    n = {k: crit_ms(k) for k in ["profile/73", "profile/73_curves361", "dilution_sweep/181", "sf_fit/24", "calibrate_24/parse_calibrate",
                                 "calibrate_24/calibrate_parsed", "calibrate_24/parse", "calibrate_24/parse_calibrate_json", "rows_1m/parse_calibrate", "rows_1m/parse_calibrate_1thread", "rows_1m/parse", "rows_1m/sf_fit",
                                 "temperature/5x24_order2", "temperature_1m/cooling_order3", "temperature_1m/cooling_order3_1thread", "accuracy/compare_73", "monte_carlo/100_runs_73",
                                 "uncertainty/1000_stations_rev5", "live_24/update_profiles", "live_24/update_grid15"]}
    w = lambda key: (wn.get(key) or {}).get("median_ms")
    rows_1m = res.get("calibrate_1m", {}).get("rows") or wn.get("calibrate_1m_rows") or 1000008

    L = []
    a = L.append
    a("# Benchmarks")
    a("")
    a("Written by `bash scripts/bench.sh` (do not edit by hand: re-run it). Medians; criterion's for")
    a("native, `performance.now()` over repeated calls for wasm (warm: V8 has tiered the hot functions")
    a("up), `time.perf_counter()` for SciPy.")
    a("")
    a("## Machine")
    a("")
    a(f"- date: {(OUT / 'date.txt').read_text().strip() if (OUT / 'date.txt').exists() else '?'}")
    src = load("source.json")
    if src:
        a(f"- source: commit {src['commit']}{' with uncommitted changes in src/ or Cargo.toml' if src['dirty'] else ''} (fingerprint {src['fingerprint']})"
          + ("" if src["consistent"] else " — **src/ changed during the builds: the numbers may mix versions**"))
    a(f"- CPU: {cpu_model()}, `nproc` = {cmd('nproc')}")
    a(f"- {cmd('rustc', '--version')}; node {cmd('node', '--version')} (V8 {wn.get('v8', '?')})")
    if scipy:
        s0 = scipy[0]
        blas = ", ".join(f"{b.get('internal_api')} {b.get('version')} kernel {b.get('architecture')}, {b.get('num_threads')} threads" for b in (s0.get("blas") or []))
        env_note = ", ".join(f"{k}={v}" for k, v in blas_env.items() if v) or "neither set"
        a(f"- Python {cmd(str(ROOT / 'bench/.venv/bin/python'), '-c', 'import platform; print(platform.python_version())')}, "
          f"NumPy {s0['numpy']}, SciPy {s0['scipy']}; BLAS: {blas} (OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE: {env_note} in the environment; unset for the baseline run)")
    if wc:
        a(f"- Chromium {wc.get('chromium', '?')} (headless, bench/wasm-bench.mjs)")
    for f, what in [("load-start.txt", "start"), ("load-end.txt", "end")]:
        if (OUT / f).exists():
            m = re.search(r"load average: (.*)", (OUT / f).read_text())
            a(f"- load average at the {what}: {m.group(1) if m else '?'} (the machine is shared: 2 cores)")
    a("")
    a("Command: `bash scripts/bench.sh` (release build, LTO, one codegen unit; wasm: `wasm-pack build --release`, `wasm-opt -O3`).")
    a("")
    a("Data: `drillcal simulate --dip 73 --profile dual --seed 1` — 24 rows, both triads, table angles, so all")
    a(f"three steps run (sf, za, xa) — and the same with `--repeats 41667`: {rows_1m:,} rows, "
      f"{(OUT / 'dual1m.csv').stat().st_size / 1e6:.1f} MB of CSV." if (OUT / "dual1m.csv").exists() else "")
    a("")
    a("## Native vs wasm")
    a("")
    a("wasm times are of the JS exports, so they include passing the text into wasm and converting the result")
    a("to JS objects (for 1M rows: a million-row `quality.rows` array); native times stop at the Rust value.")
    a("")
    hdr = "| operation | native | wasm (node) | wasm / native |"
    sep = "|---|---:|---:|---:|"
    if wc:
        hdr += " wasm (Chromium) | Chromium / native |"
        sep += "---:|---:|"
    a(hdr)
    a(sep)
    chrom = lambda key: wc.get(key) if wc else None
    table = [
        ("`Profile::new(73)` + 361-point curves — JS `profile('73', 30, 10, 361)`", n["profile/73_curves361"], w("profile_73_curves361"), chrom("profile_73_361_ms_median50")),
        ("dilution sweep, 181 dips — JS `dilutionSweep(181)`", n["dilution_sweep/181"], w("dilution_sweep_181"), chrom("dilution_sweep_181_ms_median10")),
        ("parse + calibrate, 24 rows — JS `calibrateCsv(text, {dip: '73'})`", n["calibrate_24/parse_calibrate"], w("calibrate_24"), None),
        (f"parse + calibrate, {rows_1m:,} rows — same call", n["rows_1m/parse_calibrate"], w("calibrate_1m"), None),
        ("temperature: 5 set-points × 24 rows, order 2, parse + calibrate — JS `calibrateCsv(text, {dip: '73', temp_order: 2})`", n["temperature/5x24_order2"], w("temperature_5x24"), None),
        (f"temperature: {rows_1m:,}-row cooling record, order 3 — same call with `temp_order: 3`", n["temperature_1m/cooling_order3"], w("temperature_1m"), None),
        ("accuracy prediction, dual vs common at 73° — JS `accuracy('73', {})`", n["accuracy/compare_73"], w("accuracy_73"), None),
        ("position uncertainty, 1,000 stations, ISCWSA MWD Rev5 — JS `uncertaintyCsv(text, 'rev5', {sigma: 2})` (native without the CSV)", n["uncertainty/1000_stations_rev5"], w("uncertainty_1000"), None),
        ("Monte Carlo, 100 runs at 73° (200 calibrations) — JS `monteCarloChunk(73, {}, 0, 100)`", n["monte_carlo/100_runs_73"], w("monte_carlo_100"), None),
        ("live update after the 24th station, adaptive over the profiles' orientations — JS `AcquireSession.push` of the line that completes it (target ≤ 5 ms native, ≤ 15 ms page)", n["live_24/update_profiles"], None, chrom("live_24_update_profiles_ms_median11")),
        ("live update after the 24th station, adaptive over the 15° grid — same call", n["live_24/update_grid15"], None, chrom("live_24_update_grid15_ms_median11")),
    ]
    ratios = []
    for name, nat, wasm, ch in table:
        r = nat and wasm and wasm / nat
        if r:
            ratios.append((name, r))
        row = f"| {name} | {fmt_t(nat)} | {fmt_t(wasm)} | {ratio(wasm, nat)} |"
        if wc:
            row += f" {fmt_t(ch)} | {ratio(ch, nat)} |"
        a(row)
    a("")
    a("Native only:")
    a("")
    a("| operation | native |")
    a("|---|---:|")
    for k, name in [("profile/73", "`Profile::new(73)` (no curves)"), ("calibrate_24/parse_calibrate_json", "parse + calibrate 24 rows + `serde_json::to_string` of the report (a proxy for the wasm export's conversion to JS)"), ("calibrate_24/calibrate_parsed", "calibrate 24 rows from parsed samples (`calibrate::calibrate`)"),
                    ("calibrate_24/parse", "parse 24 rows (`csv::parse`)"), ("sf_fit/24", "sensor-frame step, accelerometer, 24 rows"),
                    ("rows_1m/parse", f"parse {rows_1m:,} rows"), ("rows_1m/sf_fit", f"sensor-frame step, accelerometer, {rows_1m:,} rows"),
                    ("live_24/update_profiles", "live update, 24 stations: calibrate + `adaptive::propose` over the profiles' orientations"),
                    ("live_24/update_grid15", "live update, 24 stations: calibrate + `adaptive::propose` over the 15° grid (6,384 orientations)")]:
        if n[k] is None:
            continue
        ci = crit_ci_ms(k)
        a(f"| {name} | {fmt_t(n[k])}" + (f" ({fmt_t(ci[0])} – {fmt_t(ci[1])})" if ci else "") + " |")
    a("")
    a("Natively the triads run side by side and long passes in parallel blocks on both cores; the page's worker is one")
    a("thread. The same calls natively on a one-thread pool, and wasm against that:")
    a("")
    a("| operation | native, one thread | native, every core | wasm (node) / one thread |")
    a("|---|---:|---:|---:|")
    for k1, k, wk, name in [("rows_1m/parse_calibrate_1thread", "rows_1m/parse_calibrate", "calibrate_1m", f"parse + calibrate, {rows_1m:,} rows"),
                            ("temperature_1m/cooling_order3_1thread", "temperature_1m/cooling_order3", "temperature_1m", f"temperature: {rows_1m:,}-row cooling record, order 3")]:
        a(f"| {name} | {fmt_t(n[k1])} | {fmt_t(n[k])} | {ratio(w(wk), n[k1])} |")
    if wc:
        a("")
        a("Page bench in Chromium (bench/wasm-bench.mjs; its own data sets, so not in the ratio table):")
        a("")
        a("| measurement | value |")
        a("|---|---:|")
        for k, v in wc.items():
            if k in ("bench", "chromium"):
                continue
            a(f"| `{k}` | {v:,} |" if isinstance(v, (int, float)) else f"| `{k}` | {v} |")
        first_table_breakdown(a, wc)
    a("")
    a("## drillcal vs SciPy")
    a("")
    a("bench/scipy_baseline.py (a baseline, not product code) fits the same sensor-frame model (docs/MODEL.md §3.1:")
    a("residual |M(r − b)| − F, M upper triangular, 9 parameters, F = 1) to the accelerometer of the same files")
    a("with `scipy.optimize.least_squares(method='lm')` and an analytic Jacobian, from the same algebraic")
    a("ellipsoid start drillcal uses (the start is part of the timed fit), and from M = I, b = 0.")
    a("Like for like is drillcal's step 1 alone (`sensor_frame::fit`, one triad); the full drillcal")
    a("calibration does much more (two triads, three steps, uncertainties, quality report) and is listed too.")
    a("")
    a("| data | drillcal step 1 | SciPy, ellipsoid start | speed-up | SciPy, identity start | speed-up | residual RMS drillcal | residual RMS SciPy | iterations drillcal / SciPy nfev |")
    a("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    speedups, resid_ok = [], []
    whole = None
    for key, label, nat_key, res_key in [("24", "24 rows", "sf_fit/24", "sf_fit_24"), ("1m", f"{rows_1m:,} rows", "rows_1m/sf_fit", "sf_fit_1m")]:
        e, i = sp.get((key, "ellipsoid")), sp.get((key, "identity"))
        nat = n[nat_key]
        dr = res.get(res_key, {})
        se = e and e["fit_s_median"] * 1000
        si = i and i["fit_s_median"] * 1000
        if nat and se:
            speedups.append((label, se / nat))
        if e and dr:
            resid_ok.append((label, dr["residual_rms"], e["residual_rms"], dr["residual_rms"] <= e["residual_rms"] * (1 + 1e-9)))
        a(f"| {label} | {fmt_t(nat)} | {fmt_t(se)} | {ratio(se, nat, 1)}× | {fmt_t(si)} | {ratio(si, nat, 1)}× | "
          f"{dr.get('residual_rms', float('nan')):.9g} | {e['residual_rms'] if e else float('nan'):.9g} | {dr.get('iterations', '?')} ({dr.get('termination', '?')}) / {e['nfev'] if e else '?'} |")
    a("")
    a("Parsing and the whole product path:")
    a("")
    a("| data | drillcal `csv::parse` | `numpy.loadtxt` | speed-up | drillcal parse + full calibration (2 triads, 3 steps) | SciPy parse + step-1 fit (1 triad, ellipsoid start) | speed-up |")
    a("|---|---:|---:|---:|---:|---:|---:|")
    for key, label, p_key, c_key in [("24", "24 rows", "calibrate_24/parse", "calibrate_24/parse_calibrate"), ("1m", f"{rows_1m:,} rows", "rows_1m/parse", "rows_1m/parse_calibrate")]:
        e = sp.get((key, "ellipsoid"))
        if not e:
            continue
        pp = e["parse_s"] * 1000
        tot = pp + e["fit_s_median"] * 1000
        a(f"| {label} | {fmt_t(n[p_key])} | {fmt_t(pp)} | {ratio(pp, n[p_key], 1)}× | {fmt_t(n[c_key])} | {fmt_t(tot)} | {ratio(tot, n[c_key], 1)}× |")
        if key == "1m" and n[c_key]:
            whole = (tot / n[c_key], label)
    a("")
    a("## Targets")
    a("")
    a("Where the time of the targets not met goes, and what meeting them would take: docs/PROFILE.md.")
    a("")
    a("| target | measured | |")
    a("|---|---:|---|")
    def at_most(label, ms, limit, unit):
        """A row 'label ≤ limit unit', the measured time `ms` shown in `unit` (ms or s)."""
        if ms is None:
            return
        v = ms if unit == "ms" else ms / 1000
        a(f"| {label} ≤ {limit} {unit} | {v:.4g} {unit} | {mark(v <= limit)} |")

    at_most("24-row two-triad three-step calibration (parse + calibrate), native", n["calibrate_24/parse_calibrate"], TARGETS["native_24_ms"], "ms")
    at_most("the same in wasm (node, `calibrateCsv`)", w("calibrate_24"), TARGETS["wasm_24_ms"], "ms")
    at_most(f"{rows_1m:,}-row parse + calibrate, native", n["rows_1m/parse_calibrate"], TARGETS["native_1m_s"], "s")
    v = w("calibrate_1m")
    if v is not None:
        a(f"| (the same in wasm, node: for information, no separate target) | {v / 1000:.2f} s | — |")
    if whole:
        a(f"| whole path ≥ {TARGETS['whole_path_speedup']}× faster than SciPy's (parse + one-triad fit), {whole[1]} | {whole[0]:.1f}× | {mark(whole[0] >= TARGETS['whole_path_speedup'])} |")
    cli = load("cli-1m.json")
    if cli:
        ratio_mem = cli["peak_rss_kb_max"] * 1024 / cli["file_bytes"]
        a(f"| CLI `drillcal calibrate` of the {cli['file_bytes'] / 1e6:.1f} MB file, end to end (read, calibrate, write JSON): peak memory ≤ 1.5× the file | "
          f"{cli['wall_s']:.2f} s, {cli['peak_rss_kb_max'] / 1024:.0f} MB = {ratio_mem:.2f}× | {mark(ratio_mem <= 1.5)} |")
    if wc and wc.get("page_calibrate_1m_rows_ms_median3") is not None:
        at_most(f"the page in Chromium: the {rows_1m:,}-row file chosen, read, parsed, calibrated and drawn (a fresh worker)",
                wc["page_calibrate_1m_rows_ms_median3"], 1.5, "s")
        at_most("the page: cached, first table after load", wc.get("first_table_ms_median5_cached"), 250, "ms")
    if wc and wc.get("first_table_ms_median5_no_cache") is not None:
        at_most("the page: first visit served locally, first table", wc["first_table_ms_median5_no_cache"], 300, "ms")
    if wc and wc.get("first_table_ms_median5_file") is not None:
        at_most("the single file from file://, first table", wc["first_table_ms_median5_file"], 250, "ms")
    at_most("position uncertainty of a 1,000-station survey, native", n["uncertainty/1000_stations_rev5"], 20, "ms")
    at_most("the same in wasm (node, the page's worker runs the same export)", w("uncertainty_1000"), 50, "ms")
    at_most("live update, 24 stations (calibrate + adaptive proposal over the 15° grid), native", n["live_24/update_grid15"], 5, "ms")
    if wc and wc.get("live_24_update_grid15_ms_median11") is not None:
        at_most("the same in the page (Chromium: the wasm session's push that completes the 24th station)", wc["live_24_update_grid15_ms_median11"], 15, "ms")
    at_most("temperature, 5 set-points × 24 rows, order 2, native", n["temperature/5x24_order2"], 1, "ms")
    at_most("the same in wasm (node)", w("temperature_5x24"), 3, "ms")
    at_most(f"temperature, {rows_1m:,}-row cooling record, order 3, native", n["temperature_1m/cooling_order3"], 2.5, "s")
    at_most("the same in wasm (node)", w("temperature_1m"), 2.5, "s")
    for name, r in ratios:
        short = name.split(" — ")[0]
        a(f"| wasm (node) / native ≤ {TARGETS['wasm_native_ratio']}: {short} | {r:.2f} | {mark(r <= TARGETS['wasm_native_ratio'])} |")
    for label, s in speedups:
        ok = next((x[3] for x in resid_ok if x[0] == label), False)
        rr = next(((x[1], x[2]) for x in resid_ok if x[0] == label), (float("nan"),) * 2)
        a(f"| ≥ {TARGETS['scipy_speedup']:.0f}× faster than SciPy at equal or better residuals (step 1, {label}) | {s:.1f}×, RMS {rr[0]:.6g} vs {rr[1]:.6g} | {mark(s >= TARGETS['scipy_speedup'] and ok)} |")
    a("")
    # sections this report does not write (measured by other commands, each of which its
    # section names) are kept from the file as it was
    written = {line for line in L if line.startswith("## ")}
    kept, keep = [], False
    for line in (DEST.read_text().split("\n") if DEST.exists() else []):
        if line.startswith("## "):
            keep = line not in written
        if keep:
            kept.append(line)
    L += kept
    DEST.write_text("\n".join(L).rstrip("\n") + "\n")
    print(f"report: wrote {DEST}")


main()
