// Wave-induced motion: spectrum statistics of simulated records, encounter frequency, signs in
// the long-wave limit, derivatives against finite differences, sea-state-4 amplitudes, the
// jittered bins, determinism. "[figure]" lines print the measured numbers (docs/waves.md).
#include "seanav/sim/waves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <vector>

#include "seanav/sim/voyage.h"

namespace seanav::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kG = 9.80665;

// A vessel at constant speed U and heading psi: s(t) = U cos(chi - psi) t.
WaveTrack Straight(const SeaState& sea, double speed, double heading, double t) {
  WaveTrack w;
  w.heading = heading;
  w.s_along_rate = speed * std::cos(sea.direction - heading);
  w.s_along = w.s_along_rate * t;
  return w;
}

std::vector<double> Record(double duration, double dt, const std::function<double(double)>& f) {
  std::vector<double> x;
  const int n = static_cast<int>(duration / dt);
  x.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x.push_back(f(i * dt));
  return x;
}

double Variance(const std::vector<double>& x) {
  double m = 0.0, s = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size());
}

// One-sided periodogram at the Fourier frequencies 2 pi j / T up to w_max: energy per line
// (sum over all lines = variance, Parseval), and a smoothed spectral density (m^2 s/rad) by a
// sliding band of half-width `half_band` (rad/s).
struct Periodogram {
  std::vector<double> omega, energy, smooth;
  double m0() const {
    double s = 0.0;
    for (double e : energy) s += e;
    return s;
  }
  double m1() const {
    double s = 0.0;
    for (std::size_t j = 0; j < energy.size(); ++j) s += omega[j] * energy[j];
    return s;
  }
  double PeakOmega() const {
    const auto it = std::max_element(smooth.begin(), smooth.end());
    return omega[static_cast<std::size_t>(it - smooth.begin())];
  }
};

Periodogram MakePeriodogram(const std::vector<double>& x, double dt, double w_max,
                            double half_band) {
  const std::size_t n = x.size();
  const double t_len = static_cast<double>(n) * dt;
  Periodogram p;
  for (std::size_t j = 1; 2 * j < n; ++j) {
    const double w = 2.0 * M_PI * static_cast<double>(j) / t_len;
    if (w > w_max) break;
    const std::complex<double> step = std::polar(1.0, -w * dt);
    std::complex<double> z = 1.0, sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sum += x[i] * z;
      z *= step;
    }
    p.omega.push_back(w);
    p.energy.push_back(2.0 * std::norm(sum) / (static_cast<double>(n) * static_cast<double>(n)));
  }
  const double dw = 2.0 * M_PI / t_len;
  const int half = static_cast<int>(half_band / dw);
  const int m = static_cast<int>(p.energy.size());
  p.smooth.assign(p.energy.size(), 0.0);
  for (int j = 0; j < m; ++j) {
    double s = 0.0;
    for (int l = std::max(0, j - half); l <= std::min(m - 1, j + half); ++l)
      s += p.energy[static_cast<std::size_t>(l)];
    p.smooth[static_cast<std::size_t>(j)] = s / ((2 * half + 1) * dw);
  }
  return p;
}

TEST(Waves, StationaryRecordRecoversHsAndTp) {
  for (const auto spec : {SeaState::Spectrum::kPiersonMoskowitz, SeaState::Spectrum::kJonswap}) {
    SeaState sea = SeaStatePreset(4);
    sea.spectrum = spec;
    const WaveMotion waves(sea, 42);
    const double dt = 0.5;
    const std::vector<double> zeta = Record(3 * 3600.0, dt, [&](double t) {
      return waves.At(t, Straight(sea, 0.0, 0.0, t)).elevation.value;
    });
    const std::vector<double> heave = Record(3 * 3600.0, dt, [&](double t) {
      return waves.At(t, Straight(sea, 0.0, 0.0, t)).heave.value;
    });
    const Periodogram p = MakePeriodogram(zeta, dt, 4.0, 0.05);
    const double hs = 4.0 * std::sqrt(p.m0());
    const double tp = 2.0 * M_PI / p.PeakOmega();
    const double hs_heave = 4.0 * std::sqrt(Variance(heave));
    const char* name = spec == SeaState::Spectrum::kJonswap ? "JONSWAP 3.3" : "PM";
    std::printf(
        "[figure] %s Hs %.3f m Tp %.1f s, 3 h record at rest: elevation Hs %.3f m (%.1f %%), "
        "spectral peak %.2f s; heave Hs %.3f m\n",
        name, sea.significant_height, sea.peak_period, hs,
        100.0 * (hs / sea.significant_height - 1.0), tp, hs_heave);
    EXPECT_NEAR(hs, sea.significant_height, 0.03 * sea.significant_height) << name;
    EXPECT_NEAR(tp, sea.peak_period, 0.1 * sea.peak_period) << name;
    // The record's variance and the periodogram agree (Parseval): checks the estimator itself.
    EXPECT_NEAR(p.m0(), Variance(zeta), 0.01 * Variance(zeta));
    // Heave at rest follows the long waves and filters the short ones.
    EXPECT_LT(hs_heave, hs);
    EXPECT_GT(hs_heave, 0.4 * hs);
  }
}

TEST(Waves, EncounterFrequencyShiftsUpInHeadSeasAndDownInFollowingSeas) {
  const SeaState sea = SeaStatePreset(4);
  const WaveMotion waves(sea, 7);
  const double wp = 2.0 * M_PI / sea.peak_period;
  const double dt = 0.25;
  struct Case {
    const char* name;
    double speed, heading;  // heading: beta = chi - psi, chi = 0
  };
  const Case cases[] = {
      {"at rest", 0.0, 0.0}, {"head seas 5 m/s", 5.0, M_PI}, {"following seas 3 m/s", 3.0, 0.0}};
  for (const Case& c : cases) {
    const std::vector<double> zeta = Record(2 * 3600.0, dt, [&](double t) {
      return waves.At(t, Straight(sea, c.speed, c.heading, t)).elevation.value;
    });
    const Periodogram p = MakePeriodogram(zeta, dt, 8.0, 0.05);
    const double ucb = c.speed * std::cos(sea.direction - c.heading);
    const double we_peak_expected = wp - wp * wp * ucb / kG;  // w + w^2 U / g in head seas
    // Expected mean |w_e| from the components, against the record's m1/m0.
    double num = 0.0, den = 0.0;
    for (const WaveComponent& w : waves.components()) {
      num += w.amplitude * w.amplitude * std::abs(w.omega - w.k * ucb);
      den += w.amplitude * w.amplitude;
    }
    const double mean_expected = num / den, mean_measured = p.m1() / p.m0();
    std::printf(
        "[figure] encounter, %s: spectral peak %.3f rad/s (w_p - w_p^2 U cos(b)/g = %.3f), "
        "mean |w_e| %.3f rad/s (components: %.3f)\n",
        c.name, p.PeakOmega(), we_peak_expected, mean_measured, mean_expected);
    EXPECT_NEAR(p.PeakOmega(), we_peak_expected, 0.1 * we_peak_expected) << c.name;
    EXPECT_NEAR(mean_measured, mean_expected, 0.02 * mean_expected) << c.name;
  }
}

// In waves much longer than the hull, slower than the natural periods, the vessel follows the
// surface: heave = -elevation, pitch = slope along x_b, roll = -roll_gain * slope along y_b
// (times the static overshoot of the second-order responses). Checks the signs.
TEST(Waves, LongWavesAreFollowedWithTheRightSigns) {
  SeaState sea;
  sea.significant_height = 2.0;
  sea.peak_period = 200.0;  // k L / 2 = 3e-3, w / w_n <= 0.05: static following, lags < 0.02 rad
  sea.num_components = 1;
  sea.min_frequency_ratio = 0.99;
  sea.max_frequency_ratio = 1.01;
  sea.direction = 30.0 * kDeg;
  const WaveMotion waves(sea, 3);
  const WaveComponent& c = waves.components()[0];
  const auto over = [&](double period, double zeta) {  // |H(w)| of a second-order response
    const double wn = 2.0 * M_PI / period, r = c.omega / wn;
    return 1.0 / std::sqrt((1 - r * r) * (1 - r * r) + 4 * zeta * zeta * r * r);
  };
  for (const double beta_deg : {0.0, 60.0, 180.0, -90.0, 90.0}) {
    const double heading = sea.direction - beta_deg * kDeg;
    for (const double t : {3.0, 11.0, 17.5}) {
      const WaveTrack tr = Straight(sea, 0.0, heading, t);
      const WaveState w = waves.At(t, tr);
      // Elevation at points displaced along x_b and y_b: s changes by dx cos b, dy sin b.
      const double delta = 1.0;
      const auto zeta_at = [&](double ds) {
        WaveTrack moved = tr;
        moved.s_along += ds;
        return waves.At(t, moved).elevation.value;
      };
      const double b = beta_deg * kDeg;
      const double slope_x =
          (zeta_at(delta * std::cos(b)) - zeta_at(-delta * std::cos(b))) / (2 * delta);
      const double slope_y =
          (zeta_at(delta * std::sin(b)) - zeta_at(-delta * std::sin(b))) / (2 * delta);
      const double slope_scale = c.amplitude * c.k;
      EXPECT_NEAR(w.heave.value, -w.elevation.value, 0.03 * c.amplitude) << beta_deg;
      EXPECT_NEAR(w.pitch.value, over(sea.vessel.pitch_period, sea.vessel.pitch_damping) * slope_x,
                  0.03 * slope_scale)
          << beta_deg;
      EXPECT_NEAR(
          w.roll.value,
          -sea.vessel.roll_gain * over(sea.vessel.roll_period, sea.vessel.roll_damping) * slope_y,
          0.03 * slope_scale)
          << beta_deg;
    }
  }
}

// A smooth manoeuvring track with all the derivatives At needs; mean rate of s `drift` (m/s):
// negative into the waves, positive with them (8 m/s overtakes every component with omega > g/8,
// so encounter frequencies pass through zero).
WaveTrack Manoeuvre(double t, double drift = -4.0) {
  WaveTrack w;
  const double a = 25.0, ws = 0.05;
  w.s_along = drift * t + a * std::sin(ws * t);
  w.s_along_rate = drift + a * ws * std::cos(ws * t);
  w.s_along_accel = -a * ws * ws * std::sin(ws * t);
  w.s_along_jerk = -a * ws * ws * ws * std::cos(ws * t);
  const double b = 0.6, wh = 0.08;
  w.heading = 2.0 + b * std::sin(wh * t + 1.0);
  w.heading_rate = b * wh * std::cos(wh * t + 1.0);
  w.heading_accel = -b * wh * wh * std::sin(wh * t + 1.0);
  return w;
}

// 8th-order central difference of f at t with step h.
double Diff8(const std::function<double(double)>& f, double t, double h) {
  const double c[] = {4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0};
  double s = 0.0;
  for (int j = 1; j <= 4; ++j) s += c[j - 1] * (f(t + j * h) - f(t - j * h));
  return s / h;
}

TEST(Waves, DerivativesMatchFiniteDifferences) {
  SeaState sea = SeaStatePreset(5);
  sea.direction = 200.0 * kDeg;
  const WaveMotion waves(sea, 11);
  using Get = double (*)(const WaveDof&);
  const Get value = [](const WaveDof& d) { return d.value; };
  const Get rate = [](const WaveDof& d) { return d.rate; };
  const char* names[] = {"roll", "pitch", "yaw", "surge", "sway", "heave", "elevation"};
  const auto dof = [](const WaveState& w, int i) -> const WaveDof& {
    const WaveDof* all[] = {&w.roll, &w.pitch, &w.yaw, &w.surge, &w.sway, &w.heave, &w.elevation};
    return *all[i];
  };
  double worst_rate = 0.0, worst_accel = 0.0;
  for (const double drift : {-4.0, 8.0})
    for (const double t0 : {5.0, 123.4, 777.7, 1500.0}) {
      const WaveState w0 = waves.At(t0, Manoeuvre(t0, drift));
      for (int i = 0; i < 7; ++i) {
        const auto f = [&](Get g) {
          return [&, g](double t) { return g(dof(waves.At(t, Manoeuvre(t, drift)), i)); };
        };
        const double h = 0.02;
        const double fd_rate = Diff8(f(value), t0, h);
        const double fd_accel = Diff8(f(rate), t0, h);
        const double scale_rate = std::max(1e-3, std::abs(dof(w0, i).rate));
        const double scale_accel = std::max(1e-3, std::abs(dof(w0, i).accel));
        const double er = std::abs(fd_rate - dof(w0, i).rate) / scale_rate;
        const double ea = std::abs(fd_accel - dof(w0, i).accel) / scale_accel;
        worst_rate = std::max(worst_rate, er);
        worst_accel = std::max(worst_accel, ea);
        EXPECT_LT(er, 1e-7) << names[i] << " drift " << drift << " rate at " << t0 << ": "
                            << dof(w0, i).rate << " fd " << fd_rate;
        EXPECT_LT(ea, 1e-7) << names[i] << " drift " << drift << " accel at " << t0 << ": "
                            << dof(w0, i).accel << " fd " << fd_accel;
      }
    }
  std::printf(
      "[figure] derivatives vs 8th-order central differences (h = 0.02 s), manoeuvring tracks "
      "(s' ~ -4 and +8 m/s), worst relative error: rate %.1e, accel %.1e\n",
      worst_rate, worst_accel);
}

TEST(Waves, TrackFromVoyageHasConsistentDerivatives) {
  Segment turn;
  turn.type = Segment::Type::kTurn;
  turn.turn_angle = 120.0 * kDeg;
  turn.turn_rate = 2.0 * kDeg;
  turn.ramp = 10.0;
  Segment speed;
  speed.type = Segment::Type::kSpeed;
  speed.target_speed = 3.0;
  speed.duration = 40.0;
  const Voyage voyage(6.0, 0.2, {turn, speed});
  SeaState sea = SeaStatePreset(4);
  sea.direction = 75.0 * kDeg;
  const WaveMotion waves(sea, 1);
  const auto tr = [&](double t) { return waves.Track(voyage.At(t), 0.0); };
  double worst = 0.0;
  for (const double t : {8.0, 30.0, 80.0}) {  // ramp, plateau, speed change
    const WaveTrack w = tr(t);
    const double h = 0.01;
    const double e1 =
        std::abs(Diff8([&](double s) { return tr(s).s_along_rate; }, t, h) - w.s_along_accel);
    const double e2 =
        std::abs(Diff8([&](double s) { return tr(s).s_along_accel; }, t, h) - w.s_along_jerk);
    worst = std::max({worst, e1, e2});
    EXPECT_LT(e1, 1e-9) << t;
    EXPECT_LT(e2, 1e-9) << t;
  }
  std::printf("[figure] Track() from a Voyage: worst |fd - analytic| of s'' and s''' %.1e\n",
              worst);
}

// Along a real Voyage (speed change, turn with ramps) the motion is C2: the accelerations are
// continuous across the segment boundaries, where the voyage itself is only C1 in speed and
// yaw rate. s is integrated from the voyage (Gauss-Legendre, to rounding).
TEST(Waves, AccelerationsAreContinuousAlongAVoyage) {
  Segment speed;
  speed.type = Segment::Type::kSpeed;
  speed.target_speed = 7.0;
  speed.duration = 30.0;
  Segment turn;
  turn.type = Segment::Type::kTurn;
  turn.turn_angle = -90.0 * kDeg;
  turn.turn_rate = 3.0 * kDeg;
  turn.ramp = 6.0;
  Segment cruise;
  cruise.type = Segment::Type::kCruise;
  cruise.duration = 20.0;
  const Voyage voyage(2.0, 0.5, {cruise, speed, turn, cruise});
  SeaState sea = SeaStatePreset(5);
  sea.direction = 250.0 * kDeg;
  const WaveMotion waves(sea, 77);
  // s(t) = int_0^t U cos(chi - psi) dt, 5-point Gauss-Legendre on 0.1 s panels (exact to rounding
  // for these smooth profiles), panels ending at t.
  const auto s_at = [&](double t) {
    const double x[] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                        0.9061798459386640};
    const double wt[] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                         0.4786286704993665, 0.2369268850561891};
    const int n = static_cast<int>(std::ceil(t / 0.1));
    const double h = t / n;
    double s = 0.0;
    for (int k = 0; k < n; ++k) {
      for (int q = 0; q < 5; ++q) {
        const double tq = (k + 0.5) * h + 0.5 * h * x[q];
        const TrackPoint p = voyage.At(tq);
        s += 0.5 * h * wt[q] * p.speed * std::cos(sea.direction - p.heading);
      }
    }
    return s;
  };
  double worst = 0.0, scale = 0.0;
  for (const double b : voyage.boundaries()) {
    if (b <= 0.0 || b >= voyage.duration()) continue;
    const double eps = 1e-9;
    const WaveState l = waves.At(b - eps, waves.Track(voyage.At(b - eps), s_at(b - eps)));
    const WaveState r = waves.At(b + eps, waves.Track(voyage.At(b + eps), s_at(b + eps)));
    const double dl[] = {l.roll.accel,  l.pitch.accel, l.yaw.accel,
                         l.surge.accel, l.sway.accel,  l.heave.accel};
    const double dr[] = {r.roll.accel,  r.pitch.accel, r.yaw.accel,
                         r.surge.accel, r.sway.accel,  r.heave.accel};
    for (int i = 0; i < 6; ++i) {
      worst = std::max(worst, std::abs(dl[i] - dr[i]));
      scale = std::max(scale, std::abs(dl[i]));
      EXPECT_NEAR(dl[i], dr[i], 1e-6) << "dof " << i << " at boundary " << b;
    }
  }
  std::printf(
      "[figure] along a voyage: largest jump of an acceleration across a segment boundary "
      "(+-1e-9 s) %.1e, largest acceleration there %.1e\n",
      worst, scale);
  EXPECT_GT(scale, 1e-3);  // the check looks at something non-trivial
}

// The coefficients kept across calls while the track is steady, and the phases rotated from a
// nearby anchor, give what a fresh evaluation gives (to rounding); a changed track, another
// WaveMotion or a far anchor is noticed.
TEST(Waves, CachedCoefficientsAndRotatedPhasesEqualAFreshEvaluation) {
  const SeaState sea = SeaStatePreset(5);
  const WaveMotion waves(sea, 9), other(sea, 10);
  const auto dofs = [](const WaveState& w) {
    return std::vector<double>{w.elevation.value, w.elevation.accel, w.heave.rate, w.heave.accel,
                               w.pitch.value,     w.pitch.accel,     w.roll.rate,  w.roll.accel,
                               w.surge.accel,     w.sway.accel,      w.yaw.value,  w.yaw.accel};
  };
  const auto max_diff = [&](const WaveState& a, const WaveState& b) {
    const std::vector<double> x = dofs(a), y = dofs(b);
    double m = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) m = std::max(m, std::abs(x[i] - y[i]));
    return m;
  };
  WaveCoefficients cache;
  WavePhases anchor;
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double t = 3.0 + 0.0037 * i;
    // Alternately a steady track (the coefficients reused) and a manoeuvring one.
    const WaveTrack tr = (i / 100) % 2 == 0 ? Straight(sea, 7.0, 0.4, t) : Manoeuvre(t);
    if (i % 3 == 0) waves.Phases(t + 0.002, tr.s_along + 0.01, &anchor);
    const WaveState fresh = waves.At(t, tr);
    worst = std::max(worst, max_diff(waves.At(t, tr, &cache), fresh));
    worst = std::max(worst, max_diff(waves.At(t, tr, &cache, &anchor), fresh));
    EXPECT_TRUE(cache.Matches(tr));
  }
  EXPECT_LT(worst, 1e-13);
  // Another motion's coefficients are not taken for this one's.
  const WaveTrack tr = Straight(sea, 7.0, 0.4, 5.0);
  (void)other.At(5.0, tr, &cache);
  EXPECT_LT(max_diff(waves.At(5.0, tr, &cache), waves.At(5.0, tr)), 1e-13);
  // An anchor 10 s away (phases moved by far more than 0.1 rad) is not rotated from.
  waves.Phases(15.0, tr.s_along + 70.0, &anchor);
  EXPECT_LT(max_diff(waves.At(5.0, tr, &cache, &anchor), waves.At(5.0, tr)), 1e-13);
  std::printf("[figure] cached and rotated vs fresh wave motion: %.2e (m, rad, per s, per s^2)\n",
              worst);
}

TEST(Waves, OffsetNDerivativesMatchFiniteDifferences) {
  const SeaState sea = SeaStatePreset(4);
  const WaveMotion waves(sea, 5);
  const auto pn = [&](double t, int k, int which) {
    const WaveTrack tr = Manoeuvre(t);
    double p[3], v[3], a[3];
    waves.OffsetN(waves.At(t, tr), tr.heading, tr.heading_rate, tr.heading_accel, p, v, a);
    return which == 0 ? p[k] : v[k];
  };
  for (const double t : {10.0, 400.0}) {
    const WaveTrack tr = Manoeuvre(t);
    double p[3], v[3], a[3];
    waves.OffsetN(waves.At(t, tr), tr.heading, tr.heading_rate, tr.heading_accel, p, v, a);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(Diff8([&](double s) { return pn(s, k, 0); }, t, 0.02), v[k], 1e-8);
      EXPECT_NEAR(Diff8([&](double s) { return pn(s, k, 1); }, t, 0.02), a[k], 1e-8);
    }
  }
}

struct Stats {
  double sig_amp, tz;  // significant amplitude 2 sigma; zero-crossing period 2 pi sigma / sigma'
};
Stats StatsOf(const std::vector<double>& x, const std::vector<double>& xdot) {
  const double s = std::sqrt(Variance(x)), sd = std::sqrt(Variance(xdot));
  return {2.0 * s, sd > 0.0 ? 2.0 * M_PI * s / sd : 0.0};
}

TEST(Waves, SeaState4GivesDegreesOfRollAndPitch) {
  const SeaState sea = SeaStatePreset(4);
  const WaveMotion waves(sea, 2026);
  struct Case {
    double beta_deg, speed;
  };
  const Case cases[] = {{180, 5}, {135, 5}, {90, 5}, {45, 5}, {0, 5}, {180, 0}, {135, 0}, {90, 0}};
  for (const Case& c : cases) {
    const double heading = sea.direction - c.beta_deg * kDeg;
    std::vector<double> roll, roll_d, pitch, pitch_d, heave, heave_d, yaw, yaw_d;
    for (double t = 0.0; t < 3600.0; t += 0.25) {
      const WaveState w = waves.At(t, Straight(sea, c.speed, heading, t));
      roll.push_back(w.roll.value), roll_d.push_back(w.roll.rate);
      pitch.push_back(w.pitch.value), pitch_d.push_back(w.pitch.rate);
      heave.push_back(w.heave.value), heave_d.push_back(w.heave.rate);
      yaw.push_back(w.yaw.value), yaw_d.push_back(w.yaw.rate);
    }
    const Stats r = StatsOf(roll, roll_d), p = StatsOf(pitch, pitch_d), h = StatsOf(heave, heave_d),
                y = StatsOf(yaw, yaw_d);
    std::printf(
        "[figure] SS4 (Hs 1.875 m, Tp 8.8 s) beta %4.0f deg, U %.0f m/s: significant amplitude "
        "(2 sigma) roll %.2f deg (Tz %.1f s), pitch %.2f deg (Tz %.1f s), heave %.2f m (Tz %.1f "
        "s), "
        "yaw %.2f deg\n",
        c.beta_deg, c.speed, r.sig_amp / kDeg, r.tz, p.sig_amp / kDeg, p.tz, h.sig_amp, h.tz,
        y.sig_amp / kDeg);
    // At rest the periods are the waves' and the roll resonance's: 6-15 s. Underway in bow
    // seas the encounter frequency is higher (pitch Tz ~ 5.8 s at 5 m/s): 4-15 s there.
    const double tz_min = c.speed == 0.0 ? 6.0 : 4.0;
    if (c.beta_deg == 135 || c.beta_deg == 90) {
      EXPECT_GT(r.sig_amp, 1.0 * kDeg);
      EXPECT_LT(r.sig_amp, 10.0 * kDeg);
      EXPECT_GT(r.tz, tz_min);
      EXPECT_LT(r.tz, 15.0);
    }
    if (c.beta_deg == 135 || c.beta_deg == 180) {
      EXPECT_GT(p.sig_amp, 0.5 * kDeg);
      EXPECT_LT(p.sig_amp, 6.0 * kDeg);
      EXPECT_GT(p.tz, tz_min);
      EXPECT_LT(p.tz, 15.0);
    }
    if (c.beta_deg == 180 || c.beta_deg == 0) {
      EXPECT_LT(r.sig_amp, 1e-9);  // no roll in head or following seas
    }
  }
}

// Max |autocorrelation| of the elevation at rest for lags within +-15 s of 2 pi / d_omega.
double MaxAutocorrelationAtRepeat(const WaveMotion& waves, double* repeat) {
  const double dt = 0.5;
  const std::vector<double> x = Record(4 * 3600.0, dt, [&](double t) {
    WaveTrack tr;
    return waves.At(t, tr).elevation.value;
  });
  const double var = Variance(x);
  *repeat = 2.0 * M_PI / waves.bin_width();
  double worst = 0.0;
  for (double tau = *repeat - 15.0; tau <= *repeat + 15.0; tau += dt) {
    const std::size_t m = static_cast<std::size_t>(std::lround(tau / dt));
    double s = 0.0;
    for (std::size_t i = 0; i + m < x.size(); ++i) s += x[i] * x[i + m];
    worst = std::max(worst, std::abs(s / static_cast<double>(x.size() - m) / var));
  }
  return worst;
}

TEST(Waves, JitteredBinsDoNotRepeat) {
  SeaState sea = SeaStatePreset(4);
  double repeat = 0.0;
  const double jittered = MaxAutocorrelationAtRepeat(WaveMotion(sea, 9), &repeat);
  sea.jitter_frequencies = false;
  const double uniform = MaxAutocorrelationAtRepeat(WaveMotion(sea, 9), &repeat);
  std::printf(
      "[figure] max |autocorrelation| of the elevation within 15 s of 2 pi / d_omega = %.1f s: "
      "jittered %.2f, uniform grid %.2f\n",
      repeat, jittered, uniform);
  EXPECT_GT(uniform, 0.9);  // the check can fail: a uniform grid repeats
  EXPECT_LT(jittered, 0.5);
}

TEST(Waves, DeterministicBySeed) {
  const SeaState sea = SeaStatePreset(5);
  const WaveMotion a(sea, 123), b(sea, 123), c(sea, 124);
  ASSERT_EQ(a.components().size(), 60u);
  bool differ = false;
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    EXPECT_EQ(a.components()[i].omega, b.components()[i].omega);
    EXPECT_EQ(a.components()[i].phase, b.components()[i].phase);
    EXPECT_EQ(a.components()[i].amplitude, b.components()[i].amplitude);
    differ = differ || a.components()[i].phase != c.components()[i].phase;
  }
  EXPECT_TRUE(differ);
  const WaveTrack tr = Manoeuvre(321.0);
  const WaveState wa = a.At(321.0, tr), wb = b.At(321.0, tr), wc = c.At(321.0, tr);
  EXPECT_EQ(wa.roll.value, wb.roll.value);
  EXPECT_EQ(wa.heave.accel, wb.heave.accel);
  EXPECT_NE(wa.roll.value, wc.roll.value);
  // The value at a time does not depend on the order of queries (no state).
  const WaveState again = a.At(321.0, tr);
  EXPECT_EQ(again.pitch.rate, wa.pitch.rate);
  // Pinned values: the components of seed 123 must not change silently across platforms.
  std::printf("[figure] seed 123, SS5: omega_0 %.17g, phase_0 %.17g\n", a.components()[0].omega,
              a.components()[0].phase);
}

TEST(Waves, ValidationAndPresets) {
  SeaState s;
  EXPECT_EQ(s.Validate(), "");
  s.significant_height = -1.0;
  EXPECT_NE(s.Validate(), "");
  s = SeaState();
  s.gamma = 0.5;
  EXPECT_NE(s.Validate(), "");
  s = SeaState();
  s.max_frequency_ratio = 0.4;
  EXPECT_NE(s.Validate(), "");
  s = SeaState();
  s.vessel.roll_damping = 0.0;
  EXPECT_NE(s.Validate(), "");
  EXPECT_THROW(WaveMotion(s, 1), std::invalid_argument);
  EXPECT_THROW(SeaStatePreset(9), std::invalid_argument);
  EXPECT_NEAR(SeaStatePreset(3).significant_height, 0.875, 1e-12);
  EXPECT_NEAR(SeaStatePreset(5).peak_period, 9.7, 1e-12);
  // Calm sea: no motion at all.
  s = SeaState();
  s.significant_height = 0.0;
  const WaveState w = WaveMotion(s, 1).At(10.0, Manoeuvre(10.0));
  EXPECT_EQ(w.roll.value, 0.0);
  EXPECT_EQ(w.heave.accel, 0.0);
  // JONSWAP: the spectrum peaks at omega_p, gamma times higher than PM there (before A_gamma).
  SeaState j = SeaStatePreset(4);
  j.spectrum = SeaState::Spectrum::kJonswap;
  const double wp = 2.0 * M_PI / j.peak_period;
  EXPECT_GT(WaveSpectrum(j, wp), WaveSpectrum(j, 0.95 * wp));
  EXPECT_GT(WaveSpectrum(j, wp), WaveSpectrum(j, 1.05 * wp));
  EXPECT_NEAR(WaveSpectrum(j, wp) / WaveSpectrum(SeaStatePreset(4), wp),
              (1 - 0.287 * std::log(3.3)) * 3.3, 1e-12);
}

}  // namespace
}  // namespace seanav::sim
