// Overlapping Allan deviation of an inertial sensor's rate series and the read-off of its noise
// parameters (docs/allan.md).
//
// Input: rate samples y_k, k = 0..M-1, each the MEAN rate over its interval of length dt (as an
// imu.csv row: rad/s for a gyro, m/s^2 for an accelerometer). With the integrated signal
// theta_0 = 0, theta_k = dt (y_0 + ... + y_{k-1}) (angle, or velocity), the overlapping Allan
// variance at cluster size m, tau = m dt, is (IEEE Std 952-1997, Annex C; El-Sheimy, Hou, Niu,
// "Analysis and modeling of inertial sensors using Allan variance", IEEE TIM 57(1) 2008, Sec. II):
//
//   sigma^2(tau) = 1 / (2 tau^2 (M - 2m + 1)) * sum_{k=0}^{M-2m} (theta_{k+2m} - 2 theta_{k+m} +
//   theta_k)^2
//
// computed in O(M) per tau from the cumulative sum. The read-off rules (El-Sheimy et al. 2008,
// Sec. III; IEEE 952 Annex C):
//   white noise (ARW / VRW)  sigma = N / sqrt(tau)        N: the -1/2 line at tau = 1 s
//   bias instability         sigma = sqrt(2 ln 2 / pi) B  B: the flat minimum / 0.664
//   rate random walk         sigma = K sqrt(tau / 3)      K: the +1/2 line at tau = 3 s
// Units: N in rate*sqrt(s) = rate/sqrt(Hz) (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)); K in rate/sqrt(s)
// (rad/s/sqrt(s), m/s^2/sqrt(s)); B in rate (rad/s, m/s^2): exactly the units of
// ImuNoiseParams (core/noise.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace seanav::eval {

struct AllanOptions {
  /// Cluster sizes per decade of tau, log-spaced (repeated sizes after rounding are dropped).
  int points_per_decade = 10;
  /// The longest tau keeps at least this many non-overlapping clusters: m <= M / min_clusters.
  /// 9 keeps the relative error of the longest point near 1/sqrt(2 (9 - 1)) = 25%.
  double min_clusters = 9.0;
  /// A point belongs to the white-noise (rate random walk) region when its local log-log slope
  /// is within this of -1/2 (+1/2).
  double slope_tolerance = 0.1;
  /// Half width, in decades of tau, of the window the local slope is fitted over.
  double slope_window_decades = 0.25;
  /// Fewest points a -1/2 or +1/2 region must have to count as identified.
  int min_region_points = 2;

  std::string Validate() const;  ///< empty if valid
};

/// The overlapping Allan deviation at log-spaced cluster sizes.
struct AllanCurve {
  double dt = 0.0;               ///< sample interval (s)
  std::int64_t samples = 0;      ///< M, the number of rate samples
  std::vector<std::int64_t> m;   ///< cluster size (samples)
  std::vector<double> tau;       ///< m dt (s)
  std::vector<double> adev;      ///< Allan deviation (units of the rate)
  std::vector<double> clusters;  ///< M / m, the number of non-overlapping clusters

  /// Approximate 1-sigma relative error of adev[i]: 1 / sqrt(2 (M/m - 1)) (El-Sheimy et al.
  /// 2008, Sec. II; the non-overlapping estimate, so conservative for the overlapping one).
  double RelativeError(std::size_t i) const;
};

/// The overlapping Allan deviation of `rate` (mean rate per interval) sampled at `dt` seconds.
/// Throws std::invalid_argument for dt <= 0, a non-finite sample (its index is named), invalid
/// options, or a series too short for two cluster sizes (fewer than 2 * min_clusters samples).
AllanCurve OverlappingAllanDeviation(const std::vector<double>& rate, double dt,
                                     const AllanOptions& options = {});

/// The noise parameters read off an Allan deviation curve. A parameter whose region is not in
/// the curve is not "identified"; its value is then the upper bound the curve gives (every noise
/// term adds to the Allan variance, so each read-off line lies below the curve at every tau).
struct AllanParameters {
  double white = 0.0;  ///< N: white noise density, rate/sqrt(Hz) (rad/s/sqrt(Hz), m/s^2/sqrt(Hz))
  bool white_identified = false;
  double white_tau_min = 0.0, white_tau_max = 0.0;  ///< tau range of the -1/2 fit (s)
  int white_points = 0;

  double rate_rw =
      0.0;  ///< K: rate random walk density, rate/sqrt(s) (rad/s/sqrt(s), m/s^2/sqrt(s))
  bool rate_rw_identified = false;
  double rate_rw_tau_min = 0.0, rate_rw_tau_max = 0.0;  ///< tau range of the +1/2 fit (s)
  int rate_rw_points = 0;

  double bias_instability = 0.0;  ///< B = min(adev) / 0.664, rate (rad/s, m/s^2)
  double adev_min = 0.0;          ///< the minimum of the curve (rate)
  double tau_min = 0.0;           ///< where it is (s)
  /// False if the minimum is at either end of the curve or not above the white-noise line by
  /// more than twice its sampling error: no flat region is seen and B is only an upper bound.
  bool bias_identified = false;
  bool constant = false;  ///< the series is constant (every adev is 0): all parameters are 0
};

/// sqrt(2 ln 2 / pi) = 0.6643: the flat level of the Allan deviation of a bias instability B
/// (flicker noise), IEEE 952 Annex C; El-Sheimy et al. 2008, Sec. III.
double BiasInstabilityFactor();

/// Reads N, K and B off a curve. Method (docs/allan.md): the local log-log slope over a window
/// of +-slope_window_decades; N is the line of slope -1/2 fitted (weighted by 1/relative
/// variance, in log space) to the points left of the minimum whose slope is within
/// slope_tolerance of -1/2, evaluated at 1 s; K likewise with +1/2 right of the minimum,
/// evaluated at 3 s; B = min(adev) / 0.664.
AllanParameters ReadAllanParameters(const AllanCurve& curve, const AllanOptions& options = {});

}  // namespace seanav::eval
