// Loads the wasm core: from pkg/ on the served page, or from the blocks that
// scripts/single-file.mjs inlines into dist/drillcal.html (recognized by #drillcal-wasm).
// The glue is bundled into app.js (and into the single file) with the page's modules.
// biome-ignore lint/suspicious/noTsIgnore: www/pkg is there after scripts/build-web.sh only
// @ts-ignore -- then its .d.ts types the glue (`any`): the exports' types are Bindings below
import * as wasm from '../pkg/drillcal.js';

// The types of what the core sends and takes: www/types, generated from the Rust types by
// scripts/types.sh (ts-rs). Each export maps to them here, once; the shapes that src/wasm
// assembles itself (marked "wasm:") are spelled from those types.
/**
 * @typedef {import('../types/Options').Options} CalibrationOptions
 * @typedef {import('../types/Report').Report} CalibrationReport
 * @typedef {import('../types/ApplyOptions').ApplyOptions} ApplyOptions
 * @typedef {import('../types/ApplyReport').ApplyReport} ApplyReport
 * @typedef {import('../types/AppliedSurvey').AppliedSurvey} AppliedSurvey
 * @typedef {import('../types/CalibrationChange').CalibrationChange} CalibrationChange
 * @typedef {import('../types/Certificate').Certificate} Certificate
 * @typedef {import('../types/UnitOptions').UnitOptions} UnitOptions
 * @typedef {import('../types/CheckExample').CheckExample} CheckExample
 * @typedef {import('../types/FieldAt').FieldAt} FieldAt
 * @typedef {import('../types/FieldUnit').FieldUnit} FieldUnit
 * @typedef {import('../types/Profile').Profile} Profile
 * @typedef {import('../types/Timing').Timing} Timing
 * @typedef {import('../types/DipSweep').DipSweep} DipSweep
 * @typedef {import('../types/AccuracyOptions').AccuracyOptions} AccuracyOptions
 * @typedef {import('../types/DualVersusCommon').DualVersusCommon} DualVersusCommon
 * @typedef {import('../types/RatioSweep').RatioSweep} RatioSweep
 * @typedef {import('../types/McSums').McSums} McSums
 * @typedef {import('../types/MonteCarlo').MonteCarlo} MonteCarlo
 * @typedef {import('../types/OptimizeOptions').OptimizeOptions} OptimizeOptions
 * @typedef {import('../types/OptimizedVersusCandidates').OptimizedVersusCandidates} OptimizedVersusCandidates
 * @typedef {import('../types/HeaderOptions').HeaderOptions} HeaderOptions
 * @typedef {import('../types/Uncertainty').Uncertainty} Uncertainty
 * @typedef {import('../types/SideBySide').SideBySide} SideBySide
 * @typedef {import('../types/Simulation').Simulation} Simulation
 * @typedef {import('../types/TempCo').TempCo} TempCo
 * @typedef {import('../types/WarningWithMessage').WarningWithMessage} Warning
 */
/**
 * What the page sends where the core takes a type: any field may be left out, also inside
 * (serde's defaults; a field the core needs and does not get is named in its error).
 * @template T
 * @typedef {{[K in keyof T]?: T[K] extends object ? Input<T[K]> : T[K]}} Input
 */
/**
 * A calibration as the exports take it: a report (the calibration file's JSON) or its text.
 * @typedef {CalibrationReport | string} CalibrationIn
 * wasm: a calibration's options as the page sends them (every field has its default).
 * @typedef {Input<CalibrationOptions>} CalibrationOptionsIn
 * wasm: `simulate`'s options and result.
 * @typedef {{dip?: string, profile?: string, seed?: number, noise_g?: number, noise_h?: number,
 *   repeats?: number, temps?: number[], cooling?: [number, number], tempco?: TempCo}} SimulateOptions
 * @typedef {{csv: string, truth: Simulation}} SimulationResult
 * wasm: `profile` adds the normalized curves as Float64Arrays.
 * @typedef {{name: string, alpha_m_deg: Float64Array, g_norm: Float64Array, h_norm: Float64Array}} ProfileCurves
 * @typedef {Profile & {curves: ProfileCurves[]}} ProfileResult
 * wasm: an error model as JSON and IPM text (`notes`, `bench_only` in `wellSideBySide`).
 * @typedef {{json: object, ipm: string | null, ipm_error?: string | null}} ModelText
 * @typedef {ModelText & {notes: string[], bench_only: boolean}} ModelWithNotes
 * wasm: the Well panel's options and result.
 * @typedef {{header?: Input<HeaderOptions>, sigma?: number, ellipses?: number, units?: Input<UnitOptions>, generic?: string,
 *   reference?: string, correction?: string, msa_report?: unknown, calibration_file?: string}} WellOptions
 * @typedef {SideBySide & {generic_model: ModelWithNotes, module_model: ModelWithNotes | null, survey_notes: string[]}} WellResult
 * wasm: `applyCsv` adds the core's stations for the Well tab (`survey`), or why there are none.
 * @typedef {ApplyReport & {csv?: string, survey?: AppliedSurvey, survey_error?: string}} AppliedResult
 * wasm: the input limits.
 * @typedef {{max_bytes: number, max_rows: number, max_line: number, max_field: number, max_columns: number}} Limits
 * @typedef {{push(chunk: Uint8Array): void, bytes(): number, calibrate(options?: CalibrationOptionsIn): CalibrationReport, free(): void}} CsvStream
 * An error model for `uncertaintyCsv`: 'rev5' (or none), an OWSG short name ('MWD+IFR1+AX'),
 * or a model's JSON (object or text), ISCWSA's or drillcal's.
 * The live acquisition (src/wasm/acquire.rs, SPEC §12): what a session gives (its events per
 * pushed chunk, its snapshot), in the core's types; wasm: its options and the Demo device's.
 * @typedef {import('../types/Angles').Angles} TableAngles
 * @typedef {import('../types/Station').Station} AcquireStation
 * @typedef {import('../types/Live').Live} LiveCalibration
 * @typedef {import('../types/Snapshot').Snapshot} AcquireSnapshot
 * @typedef {import('../types/Event').Event} AcquireEvent
 * @typedef {{profile: string | TableAngles[], dip_deg: number, h_nt?: number, columns?: string, prefix?: string,
 *   window_s?: number, noise_g?: number, candidates?: 'profiles' | 'grid15', target?: number}} AcquireOptions
 * @typedef {{profile: string | TableAngles[], dip_deg: number, seed: number, dwell_s?: number, rate_hz?: number,
 *   wrong_every?: number, vibration?: number, noise?: number, asked?: Asked[]}} StreamOptions
 * The Demo device (worker.js): start() the text to send now; in adaptive mode (follows) its
 * operator then turns the table to each orientation go() is given (its text; "" when asked already).
 * @typedef {import('../types/Asked').Asked} Asked
 * @typedef {{start(): string, readonly follows: boolean, go(stations: number, ai: number, am: number, ao: number): string,
 *   asked(): Asked[], free(): void}} DemoDevice
 * push(text, arrival_s): a chunk as it came (arrival_s: when, in seconds; left out, a stream
 * without a `t` column is timed by its count); finish(): the stream's end (a line cut short).
 * @typedef {{push(text: string, arrival_s?: number): AcquireEvent[], finish(): AcquireEvent[],
 *   snapshot(): AcquireSnapshot, retake(index: number): AcquireSnapshot, export_csv(): string, raw_log(): string,
 *   free(): void}} AcquireSession
 * @typedef {'rev5' | object | string | null} ModelIn
 */

/**
 * The core's exports (src/wasm/*.rs), with what each takes and returns.
 * @typedef {object} Bindings
 * @property {() => {version: string, commit: string}} buildInfo
 * @property {(text: string) => number} parseDip
 * @property {(latDeg: number, lonDeg: number, heightM: number, date: string) => FieldAt} fieldAt
 * @property {() => Limits} limits
 * @property {(bytes: number) => void} checkSize
 * @property {(text: string, options?: CalibrationOptionsIn) => CalibrationReport} calibrateCsv
 * @property {new (size?: number) => CsvStream} CsvStream
 * @property {(sensor: 'g' | 'h', field: number, unit?: string) => FieldUnit} fieldUnit
 * @property {(options?: SimulateOptions) => SimulationResult} simulate
 * @property {(cal: CalibrationIn, csv: string, options?: Input<ApplyOptions> & {csv?: boolean}) => AppliedResult} applyCsv
 * @property {(old: CalibrationIn, next: CalibrationIn) => CalibrationChange} compareCalibrations
 * @property {(cal: CalibrationIn, surveyCsv?: string | null, applyOptions?: Input<ApplyOptions>, options?: Input<UnitOptions>) => Certificate} certificate
 * @property {(cal: CalibrationIn) => string} coefficientsCsv
 * @property {(seed: number) => CheckExample} checkExample
 * @property {(cal: CalibrationIn, lowC: number, highC: number) => string[]} temperatureCoverage
 * @property {(dip: number | string, timing: Input<Timing> | null | undefined, curvePoints: number) => ProfileResult} profile
 * @property {(n: number) => DipSweep} dilutionSweep
 * @property {(dip: number | string, options?: Input<AccuracyOptions>) => DualVersusCommon} accuracy
 * @property {(n: number, options?: Input<AccuracyOptions>) => RatioSweep} accuracySweep
 * @property {(dip: number, options: Input<AccuracyOptions> | undefined, first: number, count: number) => McSums} monteCarloChunk
 * @property {(dip: number, options: Input<AccuracyOptions> | undefined, sums: McSums) => MonteCarlo} monteCarloSummary
 * @property {(dip: number, options?: Input<OptimizeOptions>, timing?: Input<Timing>) => OptimizedVersusCandidates} optimize
 * @property {(dip: number, options?: Input<OptimizeOptions>) => [number | null, number | null, number | null]} optimizeWorstAt
 * @property {(a: McSums | null, b: McSums) => McSums} monteCarloMerge
 * @property {(csv: string, model?: ModelIn, options?: {header?: Input<HeaderOptions>, sigma?: number}) => Uncertainty} uncertaintyCsv
 * @property {(cal: CalibrationIn, previous?: CalibrationIn | null, options?: Input<UnitOptions>) => ModelText} errorModel
 * @property {() => ModelText} rev5Model
 * @property {() => string} exampleWell
 * @property {() => string[]} owsgModels
 * @property {(survey: string | AppliedSurvey, cal: CalibrationIn | null, previous: CalibrationIn | null, options?: WellOptions) => WellResult} wellSideBySide
 * @property {new (options: AcquireOptions) => AcquireSession} AcquireSession
 * @property {(options: StreamOptions) => string} simulate_stream
 * @property {new (options: StreamOptions) => DemoDevice} DemoDevice
 *
 * The object loadCore() gives the views.
 * @typedef {{wasm: Bindings, singleFile: boolean, startWorker: () => Worker}} Core
 */

/** The bindings, typed (the glue's own types say `any`). */
const bindings = /** @type {Bindings} */ (/** @type {unknown} */ (wasm));

function base64Bytes(b64) {
  const text = b64.replace(/\s+/g, '');
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text); // native: ~10× the loop below
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

/**
 * The core: `wasm` (the bindings), `startWorker()` (a worker.js ready to take tasks) and
 * `singleFile` (true in dist/drillcal.html). The fetch and the compilation start before the
 * first await, so they run on other threads while the caller goes on.
 * @returns {Promise<Core>}
 */
export async function loadCore() {
  const inline = document.getElementById('drillcal-wasm');
  if (!inline) {
    // named from the page, not from this module: www/app.js bundles it at another depth
    await wasm.default({ module_or_path: new URL('pkg/drillcal_bg.wasm', document.baseURI) });
    const url = new URL('worker.js', document.baseURI);
    return { wasm: bindings, singleFile: false, startWorker: () => new Worker(url, { type: 'module' }) };
  }
  const bytes = base64Bytes(inline.textContent);
  await wasm.default({ module_or_path: bytes });
  // a classic worker: file:// pages may not start module workers from blob: URLs
  const url = URL.createObjectURL(
    new Blob([document.getElementById('drillcal-worker').textContent], { type: 'text/javascript' }),
  );
  return {
    wasm: bindings,
    singleFile: true,
    startWorker() {
      const w = new Worker(url);
      w.postMessage({ type: 'init', wasm: bytes }); // the worker cannot fetch the wasm either
      return w;
    },
  };
}
