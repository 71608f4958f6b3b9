// The page's side of worker.js: runs a task of its TASKS by name, relays progress, cancels.
// Chunked tasks stop at a cancel message between chunks; a task that is one long call into
// the core (calibration) cannot be interrupted, so its cancel restarts the worker and sends
// the other tasks still running there to the new one.

/**
 * @template T
 * @typedef {import('./core.js').Input<T>} Input
 */
/**
 * What each task of worker.js takes (besides its name) and gives as `result`, in the core's
 * types (lib/core.js, generated from the Rust types).
 * @typedef {import('./core.js').Core} Core
 * @typedef {import('./core.js').CalibrationIn} CalibrationIn
 * @typedef {import('./core.js').ApplyOptions} ApplyOptions
 * @typedef {import('./core.js').UnitOptions} UnitOptions
 * @typedef {Input<import('./core.js').AccuracyOptions>} AccuracyOptions
 * @typedef {Input<import('./core.js').OptimizeOptions>} OptimizeOptions
 * @typedef {{file?: File, text?: string | null}} SurveyIn a survey: a File (read in the worker) or its text
 * @typedef {{
 *   accuracy: {args: {dip: number | string, options?: AccuracyOptions}, result: import('./core.js').DualVersusCommon},
 *   accuracySweep: {args: {n: number, options?: AccuracyOptions}, result: import('./core.js').RatioSweep},
 *   optimize: {args: {dip: number, options?: OptimizeOptions, timing?: Input<import('./core.js').Timing>}, result: import('./core.js').OptimizedVersusCandidates},
 *   monteCarlo: {args: {dip: number, options?: AccuracyOptions, runs: number, chunk: number}, result: import('./core.js').MonteCarlo},
 *   worstSweep: {args: {dips: number[], options?: OptimizeOptions}, result: {dip_deg: number[], optimized: (number | null)[], dual: (number | null)[], common: (number | null)[]}},
 *   calibrate: {args: {file?: File, text?: string, simulate?: import('./core.js').SimulateOptions, options?: import('./core.js').CalibrationOptionsIn}, result: {report: import('./core.js').CalibrationReport, csv?: string}},
 *   checkExample: {args: {seed: number}, result: import('./core.js').CheckExample},
 *   apply: {args: SurveyIn & {calibration: CalibrationIn, options?: Input<ApplyOptions> & {csv?: boolean}}, result: import('./core.js').ApplyReport & {csv?: string}},
 *   compare: {args: {previous: CalibrationIn, calibration: CalibrationIn}, result: import('./core.js').CalibrationChange},
 *   certificate: {args: SurveyIn & {calibration: CalibrationIn, options?: Input<ApplyOptions>, certificate?: Input<UnitOptions>}, result: import('./core.js').Certificate},
 * }} Tasks
 */
/**
 * A running task: its result and how long it took, and cancel().
 * @template R
 * @typedef {Promise<{result: R, ms: number}> & {cancel?: () => void}} Task
 */

const cancelledError = () => Object.assign(new Error('Cancelled.'), { cancelled: true });

export class WorkerClient {
  #core;
  #name;
  #worker = null;
  #seq = 0;
  #pending = new Map(); // id → { msg, resolve, reject, progress, cancel }

  /**
   * `name` is how error messages call the worker ("calibration worker").
   * @param {Core} core
   * @param {string} [name]
   */
  constructor(core, name = 'background worker') {
    this.#core = core;
    this.#name = name;
  }

  /**
   * Runs TASKS[task](args) in the worker: a promise of { result, ms } with a cancel()
   * method. progress(fraction, stage) follows the task; cancel: 'message' (between chunks)
   * or 'terminate' (at once, by restarting the worker). A cancelled task rejects with an
   * error whose `cancelled` is true.
   * @template {keyof Tasks} K
   * @param {K} task
   * @param {Tasks[K]['args']} [args]
   * @param {{progress?: (fraction: number | undefined, stage?: string) => void, cancel?: 'message' | 'terminate'}} [how]
   * @returns {Task<Tasks[K]['result']>}
   */
  run(task, args = {}, { progress, cancel = 'message' } = {}) {
    const id = ++this.#seq;
    /** @type {Task<Tasks[K]['result']>} */
    const promise = new Promise((resolve, reject) => {
      const t = { msg: { ...args, type: 'task', task, id }, resolve, reject, progress, cancel };
      this.#pending.set(id, t);
      try {
        this.#ensure().postMessage(t.msg);
      } catch (err) {
        this.#pending.delete(id);
        reject(err);
      }
    });
    promise.cancel = () => {
      const t = this.#pending.get(id);
      if (!t) return;
      this.#pending.delete(id);
      if (t.cancel === 'terminate') this.#restart();
      else this.#worker?.postMessage({ type: 'cancel', id });
      t.reject(cancelledError());
    };
    return promise;
  }

  #ensure() {
    if (this.#worker) return this.#worker;
    const w = this.#core.startWorker();
    w.onmessage = ({ data: m }) => this.#receive(m);
    w.onerror = (e) => {
      e.preventDefault();
      this.#failAll(`The ${this.#name} failed${e.message ? `: ${e.message}` : ' to start'}.`);
    };
    this.#worker = w;
    return w;
  }

  #receive(m) {
    const t = this.#pending.get(m.id);
    if (!t) return; // cancelled or replaced
    if (m.type === 'progress') return t.progress?.(m.fraction, m.stage);
    this.#pending.delete(m.id);
    if (m.type === 'result') return t.resolve({ result: m.result, ms: m.ms });
    if (m.type === 'cancelled') return t.reject(cancelledError());
    if (m.fatal) this.#restart(); // a trap leaves the wasm instance unusable
    t.reject(Object.assign(new Error(m.message), { detail: m.detail })); // the core's data, as it threw it
  }

  // a fresh worker for the tasks still pending (they start over)
  #restart() {
    this.#worker?.terminate();
    this.#worker = null;
    for (const [id, t] of this.#pending) {
      try {
        this.#ensure().postMessage(t.msg);
      } catch (err) {
        this.#pending.delete(id);
        t.reject(err);
      }
    }
  }

  #failAll(message) {
    this.#worker?.terminate();
    this.#worker = null;
    const failed = [...this.#pending.values()];
    this.#pending.clear();
    for (const t of failed) t.reject(new Error(message));
  }
}
