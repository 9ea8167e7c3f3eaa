#include "primitives/support/AsdTarget.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace e2e {

namespace {

// Peterson (1993), USGS Open-File Report 93-322: ground acceleration power
// in dB re 1 (m/s²)²/Hz is A + B·log10(P) for periods P from P_i to P_{i+1} s.
struct Segment {
  double period, a, b;
};
const Segment kNLNM[] = {
    {0.10, -162.36, 5.64},    {0.17, -166.70, 0.00},    {0.40, -170.00, -8.30},
    {0.80, -166.40, 28.90},   {1.24, -168.60, 52.48},   {2.40, -159.98, 29.81},
    {4.30, -141.10, 0.00},    {5.00, -71.36, -99.77},   {6.00, -97.26, -66.49},
    {10.00, -132.18, -31.57}, {12.00, -205.27, 36.16},  {15.60, -37.65, -104.33},
    {21.90, -114.37, -47.10}, {31.60, -160.58, -16.28}, {45.00, -187.50, 0.00},
    {70.00, -216.47, 15.70},  {101.00, -185.00, 0.00},  {154.00, -168.34, -7.61},
    {328.00, -217.43, 11.90}, {600.00, -258.28, 26.60}, {10000.00, -346.88, 48.75}};
const Segment kNHNM[] = {{0.10, -108.73, -17.23}, {0.22, -150.34, -80.50}, {0.32, -122.31, -23.87},
                         {0.80, -116.85, 32.51},  {3.80, -108.48, 18.08},  {4.60, -74.66, -32.95},
                         {6.30, 0.66, -127.18},   {7.90, -93.37, -22.42},  {15.40, 73.54, -162.98},
                         {20.00, -151.52, 10.01}, {354.80, -206.66, 31.63}};

template <size_t N>
double PetersonDisplacement(const Segment (&model)[N], double f) {
  // Beyond the shortest period the acceleration is held (displacement ∝ f⁻²);
  // beyond 1e5 s the model is held at its last value.
  const double period = std::clamp(1.0 / f, 0.0, 1e5);
  const double p_acc = std::max(period, model[0].period);
  size_t i = 0;
  while (i + 1 < N && p_acc >= model[i + 1].period) ++i;
  const double db = model[i].a + model[i].b * std::log10(p_acc);
  const double accel = std::pow(10.0, db / 20);
  const double w = 2 * M_PI / std::max(period, 1e-12);
  return accel / (w * w);
}

}  // namespace

AsdTarget AsdTarget::FromPoints(std::vector<std::pair<double, double>> points) {
  if (points.empty()) throw std::invalid_argument("the ASD needs at least one point f:asd");
  for (size_t i = 0; i < points.size(); ++i) {
    if (!(points[i].first > 0) || !std::isfinite(points[i].first))
      throw std::invalid_argument("ASD frequencies must be positive");
    if (i > 0 && !(points[i].first > points[i - 1].first))
      throw std::invalid_argument("ASD frequencies must increase strictly");
    if (!(points[i].second > 0) || !std::isfinite(points[i].second))
      throw std::invalid_argument(points[i].second < 0
                                      ? "ASD values must not be negative"
                                      : "ASD values must be positive (interpolated log-log)");
  }
  AsdTarget t;
  for (const auto& [f, a] : points) t.points_.push_back({std::log10(f), std::log10(a)});
  return t;
}

AsdTarget AsdTarget::Peterson(const std::string& model) {
  if (model != "NLNM" && model != "NHNM")
    throw std::invalid_argument("unknown model '" + model + "' (NLNM or NHNM)");
  AsdTarget t;
  t.model_ = model;
  return t;
}

std::string AsdTarget::Key() const {
  std::string k = fmt::format("model={} scale={:.17g} points=", model_, scale);
  for (const auto& [f, a] : points_) k += fmt::format("{:.17g}:{:.17g} ", f, a);
  return k;
}

double AsdTarget::operator()(double f) const {
  if (model_ == "NLNM") return scale * PetersonDisplacement(kNLNM, f);
  if (model_ == "NHNM") return scale * PetersonDisplacement(kNHNM, f);
  const double u = std::log10(f);
  if (u <= points_.front().first) return scale * std::pow(10.0, points_.front().second);
  if (u >= points_.back().first) return scale * std::pow(10.0, points_.back().second);
  auto hi = std::lower_bound(points_.begin(), points_.end(), u,
                             [](const auto& p, double v) { return p.first < v; });
  auto lo = hi - 1;
  const double w = (u - lo->first) / (hi->first - lo->first);
  return scale * std::pow(10.0, lo->second + w * (hi->second - lo->second));
}

}  // namespace e2e
