// What a calibration is on the page: the core's calibration report, as the Check view, the
// downloads and the core's quick calls on a report take it.

/** The calibration of report `r`: the report without its corrected CSV (no part of a calibration). */
export function calibrationOf(r) {
  const { corrected_csv, ...calibration } = r;
  return calibration;
}
