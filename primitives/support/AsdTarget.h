// Target amplitude spectral densities for SeismicNoise: points interpolated
// log-log and held flat beyond the ends, or one of Peterson's (1993) models
// of ground acceleration converted to displacement.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace e2e {

class AsdTarget {
 public:
  // Points (f in Hz, ASD in units/√Hz); f strictly increasing and > 0, ASD > 0.
  // Throws std::invalid_argument.
  static AsdTarget FromPoints(std::vector<std::pair<double, double>> points);
  // "NLNM" or "NHNM": Peterson's New Low/High Noise Model, m/√Hz.
  static AsdTarget Peterson(const std::string& model);

  double operator()(double f) const;  // units/√Hz
  double scale = 1;
  // Everything the target's values follow from, as text (the model's name
  // or every point to the bit, and the scale): equal keys, equal targets.
  std::string Key() const;

 private:
  std::vector<std::pair<double, double>> points_;  // log10 f, log10 asd
  std::string model_;
};

}  // namespace e2e
