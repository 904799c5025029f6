// Reports: the printed tables and the CSV files of the evaluation (docs/metrics.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"

namespace seanav::eval {

/// A plain-text table, one row per summary: estimator, horizontal RMS / max / p95 (m), 3D RMS
/// (m), velocity RMS (m/s), roll / pitch / yaw RMS (deg), mean NEES pos / vel / att. Missing
/// values print as "-".
std::string FormatSummaryTable(const std::vector<Summary>& summaries);
void PrintSummaryTable(std::ostream& os, const std::vector<Summary>& summaries);

/// Column names of WriteErrorCsv (units in the names: _m, _m_s, _rad, _deg).
const std::vector<std::string>& ErrorCsvColumns();
/// Writes an ErrorSeries as CSV: t_s, interpolated, position (m), velocity (m/s), phi (rad),
/// Euler angle errors (deg), NEES. NaN is written as "nan". Throws DataError.
void WriteErrorCsv(const ErrorSeries& errors, const std::string& path);

/// One line per measurement kind: its NIS against its bounds, the share inside, the whiteness
/// of its whitened innovations and the gate's rejections, e.g.
///   NIS gnss_position  mean 2.96 (3 expected), 95.1% inside [0.22, 9.35], whiteness: 93% of
///   lags in band, 0 rejected by the gate
std::string FormatNisReport(const NisResult& nis);

}  // namespace seanav::eval
