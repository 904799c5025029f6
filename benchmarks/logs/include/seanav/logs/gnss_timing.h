// The GNSS velocities' time of validity, from the GNSS file alone (docs/logs.md, "GNSS
// velocity latency").
//
// A receiver or a post-processor may give velocities that are not instantaneous: a velocity
// from consecutive epochs (position or carrier-phase differences, or the velocity state of a
// filter run at the epoch rate) is close to the mean over the interval before its stamp, valid
// about half an interval earlier than the position of the same epoch. The positions themselves
// tell: the displacement between two epochs is the integral of the velocity over the interval,
// so the velocities' latency L is the one for which
//
//   r_k(L) = (p_{k+1} - p_k) - int_{t_k}^{t_{k+1}} v(t) dt,   v(t) = the velocities, each taken
//                                                              at (its stamp - L), linearly
//                                                              interpolated between them,
//
// is smallest in the least-squares sense (horizontal components; the integral of the piecewise
// linear v is exact). No IMU, no filter and no model of the motion enter.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"

namespace seanav::logs {

struct VelocityLatencyOptions {
  double max_latency_s = 1.0;  ///< s: the search covers [0, min(this, 2 epoch intervals)]
  double min_speed_m_s = 1.0;  ///< m/s: epoch pairs slower than this carry no timing signal
  /// Pairs whose interval exceeds this many times the median interval (a gap) are left out.
  double max_interval_factor = 1.5;
  std::size_t min_pairs = 20;  ///< fewer usable pairs: no estimate (found = false)
};

struct VelocityLatencyEstimate {
  bool found = false;              ///< enough moving epoch pairs to tell
  double latency_s = 0.0;          ///< the velocities' latency relative to the positions (s)
  std::size_t pairs = 0;           ///< consecutive epoch pairs used
  double rms_at_zero_m = 0.0;      ///< horizontal RMS of r_k(0) (m)
  double rms_at_estimate_m = 0.0;  ///< horizontal RMS of r_k(latency_s) (m)
  /// One line for a report: the estimate with its RMS, or why there is none.
  std::string Describe() const;
};

/// Fixes in time order, each with a velocity (fixes without one are skipped), t on any common
/// time base. Never throws for short or stationary input: found is then false.
VelocityLatencyEstimate EstimateVelocityLatency(const std::vector<GnssFix>& fixes,
                                                const VelocityLatencyOptions& options = {});

}  // namespace seanav::logs
