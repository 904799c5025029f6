#include "seanav/sim/waves.h"

#include <algorithm>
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
// Each as f, f', f'' in u, with f' = (cos u - sinc) / u, sinc'' = -sinc - 2 sinc' / u (from
// (u sinc)'' = -sin u), G' = 3 (sinc - G) / u and G'' = (3 sinc' - 4 G') / u (from G = 3 j1(u)/u
// and j1' = j0 - 2 j1 / u). Series near 0, where the closed forms cancel: sinc to u^10 (next
// term u^12/13! < 2e-22 for |u| < 0.1); G = 3 j1(u)/u = sum_n (-1)^n 6 (n+1) u^(2n) / (2n+3)!
// to u^12 (next < 3e-19 for |u| < 0.3); the derivatives are those of the series.
void HullAverages(double u, double sinc[3], double g[3]) {
  const double a = std::abs(u), u2 = u * u;
  double su = 0.0, cu = 0.0;
  if (a >= 0.1) {
    su = std::sin(u);
    cu = std::cos(u);
  }
  if (a < 0.1) {
    constexpr double c1 = -1.0 / 6.0, c2 = 1.0 / 120.0, c3 = -1.0 / 5040.0, c4 = 1.0 / 362880.0,
                     c5 = -1.0 / 39916800.0;
    sinc[0] = 1.0 + u2 * (c1 + u2 * (c2 + u2 * (c3 + u2 * (c4 + u2 * c5))));
    sinc[1] = u * (2.0 * c1 + u2 * (4.0 * c2 + u2 * (6.0 * c3 + u2 * (8.0 * c4 + u2 * 10.0 * c5))));
    sinc[2] = 2.0 * c1 + u2 * (12.0 * c2 + u2 * (30.0 * c3 + u2 * (56.0 * c4 + u2 * 90.0 * c5)));
  } else {
    sinc[0] = su / u;
    sinc[1] = (cu - sinc[0]) / u;
    sinc[2] = -sinc[0] - 2.0 * sinc[1] / u;
  }
  if (a < 0.3) {
    constexpr double c1 = -1.0 / 10.0, c2 = 1.0 / 280.0, c3 = -1.0 / 15120.0, c4 = 1.0 / 1330560.0,
                     c5 = -36.0 / 6227020800.0, c6 = 42.0 / 1307674368000.0;
    g[0] = 1.0 + u2 * (c1 + u2 * (c2 + u2 * (c3 + u2 * (c4 + u2 * (c5 + u2 * c6)))));
    g[1] =
        u *
        (2.0 * c1 +
         u2 * (4.0 * c2 + u2 * (6.0 * c3 + u2 * (8.0 * c4 + u2 * (10.0 * c5 + u2 * 12.0 * c6)))));
    g[2] =
        2.0 * c1 +
        u2 * (12.0 * c2 + u2 * (30.0 * c3 + u2 * (56.0 * c4 + u2 * (90.0 * c5 + u2 * 132.0 * c6))));
  } else {
    g[0] = 3.0 * (su - u * cu) / (u * u2);
    g[1] = 3.0 * (sinc[0] - g[0]) / u;
    g[2] = (3.0 * sinc[1] - 4.0 * g[1]) / u;
  }
}

// f(u(t)) as a jet, from f, f', f'' at u and the jet of u.
J Chain(const double f[3], const J& u) {
  return {f[0], f[1] * u.d, f[2] * u.d * u.d + f[1] * u.dd};
}

// Complex-valued jets.
struct C {
  J re, im;
};
C operator*(const J& s, const C& a) { return {s * a.re, s * a.im}; }
J operator-(const J& a) { return {-a.v, -a.d, -a.dd}; }
C MinusJ(const C& a) { return {a.im, -a.re}; }  // -j a

// Second-order response to a unit input at the (signed) encounter frequency w_e:
//   H(w) = wn^2 / D(w),  D = wn^2 - w^2 + 2 j zeta wn w,  H(0) = 1, H(-w) = conj(H(w)),
// so a negative encounter frequency (a following sea overtaken) gets the right phase lag.
// From H D = wn^2: H_w = -H D_w / D and H_ww = 2 (H - H_w D_w) / D (D_w = -2 w + 2 j zeta wn,
// D_ww = -2); then H' = H_w w', H'' = H_ww w'^2 + H_w w''.
C SecondOrder(const J& w_e, double wn, double zeta) {
  // Complex arithmetic written out (std::complex's multiplication checks for NaN and infinity).
  struct Z {
    double re, im;
  };
  const auto mul = [](Z a, Z b) { return Z{a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; };
  const double w = w_e.v;
  const double d_re = wn * wn - w * w, d_im = 2.0 * zeta * wn * w;
  const double d_norm = d_re * d_re + d_im * d_im;  // > 0: zeta > 0, and wn^2 - w^2 = 0 -> w != 0
  const Z inv_d{d_re / d_norm, -d_im / d_norm};
  const Z d_w{-2.0 * w, 2.0 * zeta * wn};
  const Z h{wn * wn * inv_d.re, wn * wn * inv_d.im};
  const Z hq = mul(h, mul(d_w, inv_d));
  const Z h_w{-hq.re, -hq.im};
  const Z hd = mul(h_w, d_w);
  const Z h_ww = mul(Z{2.0 * (h.re - hd.re), 2.0 * (h.im - hd.im)}, inv_d);
  const double w1 = w_e.d, w11 = w_e.d * w_e.d, w2 = w_e.dd;
  return {{h.re, h_w.re * w1, h_ww.re * w11 + h_w.re * w2},
          {h.im, h_w.im * w1, h_ww.im * w11 + h_w.im * w2}};
}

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

bool WaveCoefficients::Matches(const WaveTrack& tr) const {
  return valid_ && key_[0] == tr.heading && key_[1] == tr.heading_rate &&
         key_[2] == tr.heading_accel && key_[3] == tr.s_along_rate && key_[4] == tr.s_along_accel &&
         key_[5] == tr.s_along_jerk;
}

void WaveMotion::Coefficients(const WaveTrack& tr, WaveCoefficients* out) const {
  const WaveResponse& v = sea_.vessel;
  const J beta{sea_.direction - tr.heading, -tr.heading_rate, -tr.heading_accel};
  J cb, sb;
  SinCos(beta, &sb, &cb);
  const double wr = kTwoPi / v.roll_period, wq = kTwoPi / v.pitch_period,
               wh = kTwoPi / v.heave_period;
  out->b_.resize(comps_.size() * WaveCoefficients::kStride);
  const bool same_heading = out->valid_ && out->owner_ == this && out->key_[0] == tr.heading &&
                            out->key_[1] == tr.heading_rate && out->key_[2] == tr.heading_accel;
  if (!same_heading) out->hull_.assign(comps_.size() * 12, 0.0);
  for (std::size_t i = 0; i < comps_.size(); ++i) {
    const WaveComponent& c = comps_[i];
    double* re = &out->b_[i * WaveCoefficients::kStride];
    double* im = re + WaveCoefficients::kTerms;
    if (c.amplitude == 0.0) {
      std::fill(re, re + WaveCoefficients::kStride, 0.0);
      continue;
    }
    // Encounter frequency w_e = dphi/dt = w - k s' with its two time derivatives.
    const J w_e{c.omega - c.k * tr.s_along_rate, -c.k * tr.s_along_accel, -c.k * tr.s_along_jerk};
    const J kx = c.k * cb, ky = c.k * sb;  // wave-number components along x_b and y_b
    // The hull averages depend on the heading alone: kept while it does not change (a speed
    // change on a straight leg).
    double* h = &out->hull_[i * 12];
    if (!same_heading) {
      const J u_len = (0.5 * v.length) * kx, u_beam = (0.5 * v.beam) * ky;
      double f_len[2][3], f_beam[2][3];
      HullAverages(u_len.v, f_len[0], f_len[1]);
      HullAverages(u_beam.v, f_beam[0], f_beam[1]);
      const J jets[4] = {Chain(f_len[0], u_len), Chain(f_len[1], u_len), Chain(f_beam[0], u_beam),
                         Chain(f_beam[1], u_beam)};
      for (int m = 0; m < 4; ++m) {
        h[3 * m] = jets[m].v;
        h[3 * m + 1] = jets[m].d;
        h[3 * m + 2] = jets[m].dd;
      }
    }
    const J s_len{h[0], h[1], h[2]}, g_len{h[3], h[4], h[5]};
    const J s_beam{h[6], h[7], h[8]}, g_beam{h[9], h[10], h[11]};
    const double a = c.amplitude;
    // Each degree of freedom is Re{T e^{j phi}} with T (a complex jet in time) as follows.
    C t[WaveCoefficients::kDofs];
    t[0] = {Const(a), Const(0.0)};  // elevation (up)
    // Heave (down): minus the elevation averaged over the waterplane, through the heave response.
    t[1] = (-a * (s_len * s_beam)) * SecondOrder(w_e, wh, v.heave_damping);
    // Pitch (bow up): the wave slope along x_b, -j kx, averaged over the length.
    t[2] = (a * (kx * g_len)) * MinusJ(SecondOrder(w_e, wq, v.pitch_damping));
    // Roll (starboard down): minus the slope along y_b (starboard up when the surface rises
    // to starboard), averaged over the beam, times the effective-slope factor.
    t[3] = (-a * v.roll_gain * (ky * g_beam)) * MinusJ(SecondOrder(w_e, wr, v.roll_damping));
    // Surge, sway: the horizontal orbital displacement Re{-j a e^{j phi}} along the wave
    // direction, projected on x_b and y_b and averaged over the length.
    const J orbital = a * s_len;
    t[4] = {Const(0.0), -(v.surge_gain * (cb * orbital))};
    t[5] = {Const(0.0), -(v.sway_gain * (sb * orbital))};
    // Yaw (bow to starboard): the least-squares slope along the hull of the sway displacement
    // field, sin(b) Re{-j a (-j kx) G e^{j phi}} = -a sin(b) kx G cos(phi).
    t[6] = {(-a * v.yaw_gain) * (sb * (kx * g_len)), Const(0.0)};
    // d/dt Re{T e^{j phi}} = Re{(T' + j phi' T) e^{j phi}}, and once more:
    //   B0 = T,  B1 = T' + j phi' T,  B2 = T'' + 2 j phi' T' + (j phi'' - phi'^2) T.
    const double p1 = w_e.v, p2 = w_e.d;
    for (int d = 0; d < WaveCoefficients::kDofs; ++d) {
      const J& r = t[d].re;
      const J& m = t[d].im;
      re[3 * d] = r.v;
      im[3 * d] = m.v;
      re[3 * d + 1] = r.d - p1 * m.v;
      im[3 * d + 1] = m.d + p1 * r.v;
      re[3 * d + 2] = r.dd - 2.0 * p1 * m.d - p2 * m.v - p1 * p1 * r.v;
      im[3 * d + 2] = m.dd + 2.0 * p1 * r.d + p2 * r.v - p1 * p1 * m.v;
    }
  }
  out->key_ = {tr.heading,      tr.heading_rate,  tr.heading_accel,
               tr.s_along_rate, tr.s_along_accel, tr.s_along_jerk};
  out->valid_ = true;
  out->owner_ = this;
}

WaveState WaveMotion::At(double t, const WaveTrack& tr) const {
  WaveCoefficients coefficients;
  return At(t, tr, &coefficients);
}

void WaveMotion::Phases(double t, double s_along, WavePhases* out) const {
  out->t = t;
  out->s_along = s_along;
  out->cos.resize(comps_.size());
  out->sin.resize(comps_.size());
  for (std::size_t i = 0; i < comps_.size(); ++i) {
    const WaveComponent& c = comps_[i];
    const double phi = c.omega * t - c.k * s_along + c.phase;
    out->sin[i] = std::sin(phi);
    out->cos[i] = std::cos(phi);
  }
}

WaveState WaveMotion::At(double t, const WaveTrack& tr, WaveCoefficients* cache) const {
  return At(t, tr, cache, nullptr);
}

WaveState WaveMotion::At(double t, const WaveTrack& tr, WaveCoefficients* cache,
                         const WavePhases* anchor) const {
  if (cache->owner_ != this || !cache->Matches(tr)) Coefficients(tr, cache);
  const std::size_t n = comps_.size();
  std::vector<double>& cs = cache->cos_;
  std::vector<double>& sn = cache->sin_;
  cs.resize(n);
  sn.resize(n);
  bool rotated = false;
  if (anchor != nullptr && anchor->cos.size() == n) {
    // e^{j phi(t)} = e^{j phi(t_a)} e^{j d}, d = w (t - t_a) - k (s - s_a): for |d| <= 0.1 the
    // Taylor series below are exact to rounding (the first terms left out are d^12 / 12! <
    // 3e-21 and d^11 / 11! < 3e-19), and cheaper than the sine and cosine of phi.
    const double dt = t - anchor->t, ds = tr.s_along - anchor->s_along;
    double max_d = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = comps_[i].omega * dt - comps_[i].k * ds;
      max_d = std::max(max_d, std::abs(d));
      const double d2 = d * d;
      const double cd =
          1.0 +
          d2 * (-1.0 / 2 +
                d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320 - d2 * (1.0 / 3628800)))));
      const double sd =
          d * (1.0 + d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040 + d2 / 362880.0))));
      cs[i] = anchor->cos[i] * cd - anchor->sin[i] * sd;
      sn[i] = anchor->sin[i] * cd + anchor->cos[i] * sd;
    }
    rotated = max_d <= 0.1;
  }
  if (!rotated) {
    for (std::size_t i = 0; i < n; ++i) {
      const WaveComponent& c = comps_[i];
      // Phase phi = w t - k s + eps.
      const double phi = c.omega * t - c.k * tr.s_along + c.phase;
      sn[i] = std::sin(phi);
      cs[i] = std::cos(phi);
    }
  }
  // Every degree of freedom and derivative is Re{B e^{j phi}} summed over the components.
  constexpr int kTerms = WaveCoefficients::kTerms;
  double acc[kTerms] = {};
  const double* b = cache->b_.data();
  for (std::size_t i = 0; i < n; ++i, b += WaveCoefficients::kStride)
    for (int j = 0; j < kTerms; ++j) acc[j] += b[j] * cs[i] - b[kTerms + j] * sn[i];
  const auto dof = [&](int d) { return WaveDof{acc[3 * d], acc[3 * d + 1], acc[3 * d + 2]}; };
  WaveState w;
  w.elevation = dof(0);
  w.heave = dof(1);
  w.pitch = dof(2);
  w.roll = dof(3);
  w.surge = dof(4);
  w.sway = dof(5);
  w.yaw = dof(6);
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
