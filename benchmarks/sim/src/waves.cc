#include "seanav/sim/waves.h"

#include <cmath>
#include <stdexcept>

#include "seanav/sim/random.h"

namespace seanav::sim {
namespace {

// Gravity in the deep-water dispersion relation k = omega^2 / g: standard gravity (the few
// 1e-3 of latitude variation shift the wave numbers by as much; irrelevant for the motion).
constexpr double kG = 9.80665;
constexpr double kTwoPi = 2.0 * M_PI;

bool Finite(double x) { return std::isfinite(x); }

// A scalar function of time to second order: value, first and second time derivative. The
// arithmetic is that of truncated Taylor series (forward-mode automatic differentiation), so
// every derivative below is exact up to rounding.
struct J {
  double v = 0.0, d = 0.0, dd = 0.0;
};
J Const(double x) { return {x, 0.0, 0.0}; }
J operator+(const J& a, const J& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
J operator-(const J& a, const J& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
J operator*(double s, const J& a) { return {s * a.v, s * a.d, s * a.dd}; }
J operator*(const J& a, const J& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
J Inv(const J& a) {
  const double i = 1.0 / a.v;
  return {i, -a.d * i * i, (2.0 * a.d * a.d * i - a.dd) * i * i};
}
// sin and cos of a jet together (one libm call each).
void SinCos(const J& a, J* s, J* c) {
  const double sv = std::sin(a.v), cv = std::cos(a.v);
  *s = {sv, cv * a.d, cv * a.dd - sv * a.d * a.d};
  *c = {cv, -sv * a.d, -sv * a.dd - cv * a.d * a.d};
}

// The two hull averages of cos(phi - kx x) over x in [-L/2, L/2], u = kx L / 2:
//  - the mean: sinc(u) = sin(u) / u (heave, surge, sway);
//  - the least-squares slope divided by the point slope: G(u) = 3 (sin u - u cos u) / u^3,
//    from int x e^{-j kx x} dx / int x^2 dx = -j kx G(u); G(0) = 1 (pitch, roll, yaw).
// Series near 0, where the closed forms cancel: sinc to u^6 (next term u^8/9! < 3e-15 for
// |u| < 0.1); G = 3 j1(u)/u = sum_n (-1)^n 6 (n+1) u^(2n) / (2n+3)! to u^8 (next < 5e-15 for
// |u| < 0.3).
void HullAverages(const J& u, J* sinc, J* g) {
  const double a = std::abs(u.v);
  const J u2 = u * u;
  if (a < 0.3) {
    *g = Const(1.0) +
         u2 * (Const(-1.0 / 10.0) +
               u2 * (Const(1.0 / 280.0) + u2 * (Const(-1.0 / 15120.0) + (1.0 / 1330560.0) * u2)));
  }
  if (a < 0.1) {
    *sinc =
        Const(1.0) + u2 * (Const(-1.0 / 6.0) + u2 * (Const(1.0 / 120.0) + (-1.0 / 5040.0) * u2));
    return;
  }
  J su, cu;
  SinCos(u, &su, &cu);
  const J inv_u = Inv(u);
  *sinc = su * inv_u;
  if (a >= 0.3) *g = 3.0 * ((su - u * cu) * (inv_u * inv_u * inv_u));
}

// Complex-valued jets.
struct C {
  J re, im;
};
C operator*(const C& a, const C& b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
C operator*(const J& s, const C& a) { return {s * a.re, s * a.im}; }
C operator/(const C& a, const C& b) {
  const J n = Inv(b.re * b.re + b.im * b.im);
  return {(a.re * b.re + a.im * b.im) * n, (a.im * b.re - a.re * b.im) * n};
}
// Re{ t e^{j phi} } given e = (cos phi, sin phi).
J RealPart(const C& t, const C& e) { return t.re * e.re - t.im * e.im; }

// Second-order response to a unit input at the (signed) encounter frequency w_e:
//   H(w_e) = wn^2 / (wn^2 - w_e^2 + 2 j zeta wn w_e),  H(0) = 1, H(-w) = conj(H(w)),
// so a negative encounter frequency (a following sea overtaken) gets the right phase lag.
C SecondOrder(const J& w_e, double wn, double zeta) {
  const C num{Const(wn * wn), Const(0.0)};
  const C den{Const(wn * wn) - w_e * w_e, (2.0 * zeta * wn) * w_e};
  return num / den;
}

WaveDof ToDof(const J& a) { return {a.v, a.d, a.dd}; }

std::string CheckPositive(double x, const char* name) {
  if (!(Finite(x) && x > 0.0)) return std::string(name) + " must be finite and > 0";
  return {};
}
std::string CheckNonNegative(double x, const char* name) {
  if (!(Finite(x) && x >= 0.0)) return std::string(name) + " must be finite and >= 0";
  return {};
}

}  // namespace

std::string WaveResponse::Validate() const {
  const double pos[] = {length, beam, roll_period, pitch_period, heave_period};
  const char* pos_names[] = {"length", "beam", "roll_period", "pitch_period", "heave_period"};
  for (int i = 0; i < 5; ++i) {
    std::string e = CheckPositive(pos[i], pos_names[i]);
    if (!e.empty()) return e;
  }
  const double damp[] = {roll_damping, pitch_damping, heave_damping};
  const char* damp_names[] = {"roll_damping", "pitch_damping", "heave_damping"};
  for (int i = 0; i < 3; ++i)
    if (!(Finite(damp[i]) && damp[i] > 0.0 && damp[i] <= 2.0))
      return std::string(damp_names[i]) + " must be in (0, 2]";
  const double gains[] = {roll_gain, surge_gain, sway_gain, yaw_gain};
  const char* gain_names[] = {"roll_gain", "surge_gain", "sway_gain", "yaw_gain"};
  for (int i = 0; i < 4; ++i) {
    std::string e = CheckNonNegative(gains[i], gain_names[i]);
    if (!e.empty()) return e;
  }
  return {};
}

std::string SeaState::Validate() const {
  std::string e = CheckNonNegative(significant_height, "significant_height");
  if (e.empty()) e = CheckPositive(peak_period, "peak_period");
  if (!e.empty()) return e;
  if (!(Finite(gamma) && gamma >= 1.0 && gamma <= 10.0)) return "gamma must be in [1, 10]";
  if (!Finite(direction)) return "direction must be finite";
  if (num_components < 1 || num_components > 10000) return "num_components must be in [1, 10000]";
  if (!(Finite(min_frequency_ratio) && Finite(max_frequency_ratio) && min_frequency_ratio > 0.0 &&
        max_frequency_ratio > min_frequency_ratio))
    return "frequency ratios must be finite with 0 < min_frequency_ratio < max_frequency_ratio";
  e = vessel.Validate();
  if (!e.empty()) return "vessel: " + e;
  return {};
}

SeaState SeaStatePreset(int n) {
  // Hs: middle of the WMO sea-state code's range (code table 3700; the Douglas sea scale).
  // Tp: most probable modal period, open-ocean North Atlantic (Lee & Bales 1984, as tabulated
  // in NATO STANAG 4194). docs/waves.md has the table.
  struct Row {
    int n;
    double hs, tp;
  };
  static const Row kRows[] = {{2, 0.30, 7.5}, {3, 0.875, 7.5}, {4, 1.875, 8.8}, {5, 3.25, 9.7},
                              {6, 5.0, 12.4}, {7, 7.5, 15.0},  {8, 11.5, 16.4}};
  for (const Row& r : kRows) {
    if (r.n != n) continue;
    SeaState s;
    s.significant_height = r.hs;
    s.peak_period = r.tp;
    s.spectrum = SeaState::Spectrum::kPiersonMoskowitz;
    return s;
  }
  throw std::invalid_argument("sea state preset " + std::to_string(n) +
                              " unknown: 2 to 8 are defined");
}

double WaveSpectrum(const SeaState& sea, double omega) {
  if (!(omega > 0.0)) return 0.0;
  const double hs = sea.significant_height;
  const double wp = kTwoPi / sea.peak_period;
  const double r = wp / omega;
  const double r4 = r * r * r * r;
  const double s_pm = 5.0 / 16.0 * hs * hs * r4 / omega * std::exp(-1.25 * r4);
  if (sea.spectrum == SeaState::Spectrum::kPiersonMoskowitz) return s_pm;
  const double sigma = omega <= wp ? 0.07 : 0.09;
  const double x = (omega - wp) / (sigma * wp);
  return (1.0 - 0.287 * std::log(sea.gamma)) * s_pm * std::pow(sea.gamma, std::exp(-0.5 * x * x));
}

WaveMotion::WaveMotion(const SeaState& sea, std::uint64_t seed) : sea_(sea) {
  const std::string err = sea.Validate();
  if (!err.empty()) throw std::invalid_argument("sea state: " + err);
  const int n = sea.num_components;
  const double wp = kTwoPi / sea.peak_period;
  const double w_lo = sea.min_frequency_ratio * wp;
  d_omega_ = (sea.max_frequency_ratio - sea.min_frequency_ratio) * wp / n;
  Rng rng(seed);
  comps_.resize(static_cast<std::size_t>(n));
  double m0 = 0.0;
  for (int i = 0; i < n; ++i) {
    // Both draws always happen, so a uniform grid has the same phases as the jittered one.
    const double u = rng.Uniform();
    const double eps = kTwoPi * rng.Uniform();
    WaveComponent& c = comps_[static_cast<std::size_t>(i)];
    c.omega = w_lo + (i + (sea.jitter_frequencies ? u : 0.5)) * d_omega_;
    c.k = c.omega * c.omega / kG;
    c.amplitude = std::sqrt(2.0 * WaveSpectrum(sea, c.omega) * d_omega_);
    c.phase = eps;
    m0 += 0.5 * c.amplitude * c.amplitude;
  }
  // Normalize to the exact m0 = Hs^2 / 16 (corrects the truncated range, the jitter and the
  // approximate JONSWAP normalization factor).
  const double target = sea.significant_height * sea.significant_height / 16.0;
  const double scale = m0 > 0.0 ? std::sqrt(target / m0) : 0.0;
  for (WaveComponent& c : comps_) c.amplitude *= scale;
}

WaveTrack WaveMotion::Track(const TrackPoint& p, double s_along) const {
  const double b = sea_.direction - p.heading;
  const double cb = std::cos(b), sb = std::sin(b);
  const double u = p.speed, u1 = p.speed_dot, u2 = p.speed_ddot;
  const double r = p.yaw_rate, r1 = p.yaw_accel;
  WaveTrack w;
  w.s_along = s_along;
  w.s_along_rate = u * cb;
  w.s_along_accel = u1 * cb + u * r * sb;
  w.s_along_jerk = (u2 - u * r * r) * cb + (2.0 * u1 * r + u * r1) * sb;
  w.heading = p.heading;
  w.heading_rate = r;
  w.heading_accel = r1;
  return w;
}

WaveState WaveMotion::At(double t, const WaveTrack& tr) const {
  const WaveResponse& v = sea_.vessel;
  const J beta{sea_.direction - tr.heading, -tr.heading_rate, -tr.heading_accel};
  J cb, sb;
  SinCos(beta, &sb, &cb);
  const double wr = kTwoPi / v.roll_period, wq = kTwoPi / v.pitch_period,
               wh = kTwoPi / v.heave_period;
  const C minus_j{Const(0.0), Const(-1.0)};

  J elev, heave, pitch, roll, surge, sway, yaw;
  for (const WaveComponent& c : comps_) {
    if (c.amplitude == 0.0) continue;
    // Phase and encounter frequency: phi = w t - k s + eps, w_e = dphi/dt = w - k s'.
    const J phi{c.omega * t - c.k * tr.s_along + c.phase, c.omega - c.k * tr.s_along_rate,
                -c.k * tr.s_along_accel};
    const J w_e{phi.d, phi.dd, -c.k * tr.s_along_jerk};
    C e;
    SinCos(phi, &e.im, &e.re);
    const J kx = c.k * cb, ky = c.k * sb;  // wave-number components along x_b and y_b
    const J u_len = (0.5 * v.length) * kx, u_beam = (0.5 * v.beam) * ky;
    J s_len, g_len, s_beam, g_beam;
    HullAverages(u_len, &s_len, &g_len);
    HullAverages(u_beam, &s_beam, &g_beam);
    const double a = c.amplitude;

    elev = elev + a * e.re;
    // Heave (down): minus the elevation averaged over the waterplane, through the heave response.
    heave = heave + RealPart((-a * (s_len * s_beam)) * SecondOrder(w_e, wh, v.heave_damping), e);
    // Pitch (bow up): the wave slope along x_b, -j kx, averaged over the length.
    pitch =
        pitch + RealPart((a * (kx * g_len)) * (minus_j * SecondOrder(w_e, wq, v.pitch_damping)), e);
    // Roll (starboard down): minus the slope along y_b (starboard up when the surface rises
    // to starboard), averaged over the beam, times the effective-slope factor.
    roll = roll + RealPart((-a * v.roll_gain * (ky * g_beam)) *
                               (minus_j * SecondOrder(w_e, wr, v.roll_damping)),
                           e);
    // Surge, sway: the horizontal orbital displacement Re{-j a e^{j phi}} along the wave
    // direction, projected on x_b and y_b and averaged over the length.
    const J orbital = a * s_len;
    surge = surge + RealPart((v.surge_gain * (cb * orbital)) * minus_j, e);
    sway = sway + RealPart((v.sway_gain * (sb * orbital)) * minus_j, e);
    // Yaw (bow to starboard): the least-squares slope along the hull of the sway displacement
    // field, sin(b) Re{-j a (-j kx) G e^{j phi}} = -a sin(b) kx G cos(phi).
    yaw = yaw + (-a * v.yaw_gain) * ((sb * (kx * g_len)) * e.re);
  }
  WaveState w;
  w.elevation = ToDof(elev);
  w.heave = ToDof(heave);
  w.pitch = ToDof(pitch);
  w.roll = ToDof(roll);
  w.surge = ToDof(surge);
  w.sway = ToDof(sway);
  w.yaw = ToDof(yaw);
  return w;
}

void WaveMotion::OffsetN(const WaveState& w, double heading, double heading_rate,
                         double heading_accel, double p_n[3], double v_n[3], double a_n[3]) const {
  const J psi{heading, heading_rate, heading_accel};
  J c, s;
  SinCos(psi, &s, &c);
  const J x{w.surge.value, w.surge.rate, w.surge.accel};
  const J y{w.sway.value, w.sway.rate, w.sway.accel};
  const J n = c * x - s * y;
  const J e = s * x + c * y;
  p_n[0] = n.v, p_n[1] = e.v, p_n[2] = w.heave.value;
  v_n[0] = n.d, v_n[1] = e.d, v_n[2] = w.heave.rate;
  a_n[0] = n.dd, a_n[1] = e.dd, a_n[2] = w.heave.accel;
}

}  // namespace seanav::sim
