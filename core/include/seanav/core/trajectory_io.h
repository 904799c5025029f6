// Writing estimator output (docs/estimators.md, "Output files"). Units in the column names,
// frames as in docs/conventions.md; q_nb scalar first.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "seanav/core/estimate.h"

namespace seanav {

/// The trajectory as seen at a point fixed in the body: l_b (m, FRD) from the IMU, e.g. the
/// vessel's reference point or a crane tip. Positions of the epochs, the dense and the online
/// output become p + C_nb l_b (exact on the ellipsoid: through the local NED frame at p), and
/// each epoch's covariance follows the first-order map dp' = dp - [(C_nb l_b) x] phi_n
/// (docs/conventions.md: C_nb = Exp(phi_n) C_nb,est). Velocity, attitude and biases are left
/// as they are: the velocity stays the IMU's (the point's differs by C_nb (w_nb x l_b)).
/// A trajectory of antenna positions (GNSS only) or without attitude is an
/// std::invalid_argument: the point cannot be reached without the attitude.
Trajectory AtBodyPoint(Trajectory t, const Eigen::Vector3d& l_b);

/// estimate.csv: the epochs with their 1-sigma (square roots of the covariance diagonal):
/// t_s, lat_deg, lon_deg, h_m, vn/ve/vd_m_s, qw..qz, bg_x..z_rad_s, ba_x..z_m_s2,
/// sigma_n/e/d_m, sigma_vn/ve/vd_m_s, sigma_phi_n/e/d_deg, sigma_bg_x..z_rad_s,
/// sigma_ba_x..z_m_s2. Absent parts (a GNSS-only solution has no attitude) are written as empty
/// fields. Throws DataError if the file cannot be written.
void WriteEstimateCsv(const std::string& path, const Trajectory& t);
/// The same columns for another list of epochs of t (a fixed-lag smoother's online estimates,
/// estimate_online.csv).
void WriteEstimateCsv(const std::string& path, const Trajectory& t,
                      const std::vector<EstimateEpoch>& epochs);
/// bound.csv: t_s, then for each bound (S smoothing, F filtering, L lag) the 15 sigmas in the
/// error-state order with estimate.csv's names and units: S_sigma_n_m ... S_sigma_ba_z_m_s2,
/// F_..., L_... (attitude in deg).
void WriteBoundCsv(const std::string& path, const Trajectory& t);
/// The column names of the calibration elements of `layout` (those after the 15), block then
/// element with the unit: gyro_scale_x, gyro_misalignment_xy_rad,
/// gyro_g_sensitivity_xx_rad_s_per_m_s2, lever_arm_forward_m, time_offset_dt_s.
std::vector<std::string> CalibrationColumns(const StateLayout& layout);
/// calibration.csv, for a trajectory whose layout has calibration blocks: t_s, each element's
/// estimate (CalibrationColumns) at each epoch, then its 1-sigma (sigma_ and the same name).
/// Throws std::invalid_argument for a trajectory without blocks, DataError if the file cannot
/// be written.
void WriteCalibrationCsv(const std::string& path, const Trajectory& t);
/// estimate_dense.csv: the dense output, same columns without the sigmas.
void WriteDenseCsv(const std::string& path, const Trajectory& t);
/// innovations.csv, one row per innovation component (any measurement kind):
/// t_s, kind, component (its name with unit, e.g. n_m), y (z (-) h, in that unit),
/// sigma (sqrt of the diagonal of S), nis (of the whole innovation), rejected (0|1).
/// Component names come from t.innovation_kinds, else from the registered kind; a kind found in
/// neither is an std::invalid_argument (nothing is written without its meaning).
void WriteInnovationsCsv(const std::string& path, const Trajectory& t);

}  // namespace seanav
