// SeismicNoise: Gaussian noise whose amplitude spectral density follows a
// target: points (asd), a CSV file (asd_file) or a named model (NLNM, NHNM).
//
//   out_k = H(w)_k,  w_k independent standard normal, H the shaping filter
//
// so that ASD(out) = target(f) from fmin (below: held flat) to rate/4
// (NoiseShaping.h). The filter starts in a draw from its stationary state,
// so the output is stationary from the first step. No inputs, no
// feedthrough; memory and cost per step are fixed.
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <mutex>

#include "engine/Csv.h"
#include "engine/Registry.h"
#include "engine/Scope.h"
#include "primitives/AsdTarget.h"
#include "primitives/Filter.h"
#include "primitives/NoiseShaping.h"
#include "primitives/Primitives.h"
#include "primitives/Random.h"

namespace e2e {

namespace {

class SeismicNoise : public Block {
 public:
  E2E_CLONEABLE(SeismicNoise)
  SeismicNoise(ShapingFilter filter, std::uint64_t seed) : filter_(std::move(filter)), seed_(seed) {
    AddOutput("out", "m", false);
    root_ = StationaryStateRoot(filter_.cascade);
    x_.resize(2 * filter_.cascade.sections.size());
    draw_.resize(x_.size());
  }
  void Start() override {
    rng_.Seed(seed_);
    const size_t n = x_.size();
    for (double& d : draw_) d = rng_.Next();
    for (size_t r = 0; r < n; ++r) {
      double v = 0;
      for (size_t c = 0; c < n; ++c) v += root_[c * n + r] * draw_[c];
      x_[r] = v;
    }
  }
  void Output(const double* const*, double* out, const double*, Tick) override {
    out[0] = FilterBlock::Step(filter_.cascade.sections.data(),
                               static_cast<int>(filter_.cascade.sections.size()), x_.data(),
                               rng_.Next());
  }

 private:
  ShapingFilter filter_;
  std::uint64_t seed_;
  GaussianSource rng_;
  std::vector<double> root_, x_, draw_;
};

AsdTarget TargetFromParams(const Params& p, const BuildContext& c) {
  const int ways = p.Given("asd") + p.Given("asd_file") + p.Given("model");
  if (ways == 0) throw ParamError("asd", "give asd=\"f1:a1 f2:a2 …\", asd_file or model");
  if (ways > 1)
    throw ParamError(p.Given("asd_file") ? "asd_file" : "model",
                     "give only one of asd, asd_file and model");
  try {
    if (p.Given("model")) return AsdTarget::Peterson(p.Text("model"));
    std::vector<std::pair<double, double>> points;
    if (p.Given("asd")) {
      for (const std::string& w : SplitWords(p.Text("asd"))) {
        const auto colon = w.find(':');
        if (colon == std::string::npos) throw ParamError("asd", "'" + w + "' is not a point f:asd");
        points.push_back(
            {p.Evaluate(w.substr(0, colon), "asd"), p.Evaluate(w.substr(colon + 1), "asd")});
      }
      return AsdTarget::FromPoints(points);
    }
    namespace fs = std::filesystem;
    const fs::path path = c.Resolve(p.Text("asd_file"));
    if (!fs::is_regular_file(path))
      throw ParamError("asd_file", "ASD file '" + path.string() + "' not found");
    const CsvTable t = ReadCsv(path.string());
    int fcol = t.Find("f"), acol = t.Find("asd");
    if (fcol < 0 || acol < 0) fcol = 0, acol = 1;
    if (t.names.size() < 2 || t.rows() == 0)
      throw DiagramError({path.string(), 1},
                         "an ASD file needs columns f, asd and at least one row");
    for (size_t r = 0; r < t.rows(); ++r)
      points.push_back({t.columns[fcol][r], t.columns[acol][r]});
    try {
      return AsdTarget::FromPoints(points);
    } catch (const std::invalid_argument& e) {
      throw ParamError("asd_file", "'" + path.string() + "': " + e.what());
    }
  } catch (const std::invalid_argument& e) {
    throw ParamError(p.Given("model") ? "model" : "asd", e.what());
  }
}

}  // namespace

std::unique_ptr<Block> MakeSeismicNoise(const Params& p, const BuildContext& c) {
  AsdTarget target = TargetFromParams(p, c);
  target.scale = p.Number("scale");
  if (!(target.scale > 0)) throw ParamError("scale", "scale must be positive");
  const double fmin = p.Number("fmin");
  if (!(fmin > 0) || fmin >= c.rate / 8)
    throw ParamError("fmin",
                     fmt::format("fmin must be between 0 and rate/8 ({:g} Hz)", c.rate / 8));
  const long seed = p.Integer("seed");
  if (seed < 0) throw ParamError("seed", "seed must not be negative");
  // Designs take up to a second; a diagram often uses one target many times.
  static std::mutex mutex;
  static std::map<std::string, ShapingFilter> cache;
  std::string key =
      fmt::format("{}|{}|{}|{}|{:.17g}|{:.17g}|{:.17g}", p.Text("model"), p.Text("asd"),
                  p.Text("asd_file"), c.dir, c.rate, fmin, target.scale);
  ShapingFilter filter;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it == cache.end())
      it =
          cache.emplace(key, DesignShapingFilter([&](double f) { return target(f); }, c.rate, fmin))
              .first;
    filter = it->second;
  }
  return std::make_unique<SeismicNoise>(std::move(filter),
                                        static_cast<std::uint64_t>(seed) + c.seed_offset);
}

}  // namespace e2e
