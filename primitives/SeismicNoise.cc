// SeismicNoise: Gaussian noise whose amplitude spectral density follows a
// target: points (asd), a CSV file (asd_file) or a named model (NLNM, NHNM).
//
//   out_k = H(w)_k,  w_k independent standard normal, H the shaping filter
//
// so that ASD(out) = target(f) from fmin (below: held flat) to rate/4
// (support/NoiseShaping.h). The filter starts in a draw from its stationary
// state, so the output is stationary from the first step. No inputs, no
// feedthrough; memory and cost per step are fixed. The shaping filter's
// state is the block's state (sec1.x1, …), the generator its words; being a
// source, it is not part of a linearization.
//
// origin="start" gives the motion from where the ground is at t = 0 (out − out(0),
// the state `origin` holding out(0)): what a suspension hung at rest at t = 0
// sees. The default, "mean", is the motion about the ground's mean position,
// whose value at t = 0 is of the order of the whole record's rms (micrometres
// for NLNM with fmin = 1e-3 Hz) — a step no lock survives.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/ParamScope.h"
#include "engine/core/Streams.h"
#include "engine/io/Csv.h"
#include "engine/io/ReadFile.h"
#include "primitives/support/AsdTarget.h"
#include "primitives/support/DesignCache.h"
#include "primitives/support/NoiseShaping.h"
#include "primitives/support/Random.h"

namespace e2e {

namespace {

Signature NoiseSignature(size_t sections, bool from_start) {
  Signature s;
  s.Out("out", "m", Through::None);
  for (size_t j = 0; j < sections; ++j)
    s.State("sec" + std::to_string(j + 1) + ".x1").State("sec" + std::to_string(j + 1) + ".x2");
  if (from_start) s.State("origin");
  return s.Words(kGaussianWords).Scratch(static_cast<int>(sections)).Noise();
}

std::vector<double> SectionConstants(const Cascade& c) {
  std::vector<double> k;
  for (const Section& s : c.sections) k.insert(k.end(), {s.b0, s.c0, s.c1, s.d0, s.d1});
  return k;
}

// Constants: the shaping filter's sections.
class SeismicNoise final : public Bodied<SeismicNoise> {
 public:
  SeismicNoise(const ShapingFilter& filter, std::uint64_t seed, bool from_start)
      : Bodied(NoiseSignature(filter.cascade.sections.size(), from_start),
               SectionConstants(filter.cascade)),
        cascade_(filter.cascade),
        count_(static_cast<int>(filter.cascade.sections.size())),
        from_start_(from_start),
        seed_(seed),
        root_(std::make_shared<const std::vector<double>>(StationaryStateRoot(filter.cascade))) {}
  // The generator seeded, and the filter's state drawn from its stationary
  // distribution: x = root·n, n standard normal.
  void Initialize(const Frame& f) const override {
    SeedGaussian(f.words, GeneratorSeed(f.stream, seed_));
    const size_t n = 2 * count_;
    std::vector<double> draw(n);
    for (double& d : draw) d = NextGaussian(f.words);
    for (size_t r = 0; r < n; ++r) {
      double v = 0;
      for (size_t c = 0; c < n; ++c) v += (*root_)[c * n + r] * draw[c];
      f.x[r] = v;
    }
    if (!from_start_) return;
    // out(0): the first step's white sample drawn from a copy of the generator.
    std::uint64_t words[kGaussianWords];
    std::copy(f.words, f.words + kGaussianWords, words);
    const double first = NextGaussian(words);
    std::vector<double> x(f.x, f.x + n), noted(count_);
    f.x[n] = RunSections(cascade_.sections.data(), count_, first, x.data(), noted.data());
  }
  // Output draws the step's white sample; Update advances the filter by it.
  template <class E>
  E2E_INLINE void Out(E& e) const {
    const auto n = NextGaussianOf<typename E::T, typename E::U>(WordsOf<E>{e, 0});
    const auto y = CascadeOf<kOutput>(e, 0, 0, 0, count_, n);
    e.out(0, from_start_ ? y - e.x(2 * count_) : y);
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    CascadeOf<kCommit>(e, 0, 0, 0, count_, typename E::T{});
    if (from_start_) e.set_x(2 * count_, e.x(2 * count_));
  }
  std::vector<long> Structure() const { return {count_, from_start_}; }
  // The shaping filter driven by unit white samples: |H(f)|·√(2/rate).
  bool NoiseAsd(int, double f, double rate, double* asd) const override {
    *asd = std::abs(cascade_.Response(f, rate)) * std::sqrt(2 / rate);
    return true;
  }

 private:
  Cascade cascade_;
  int count_;
  bool from_start_;
  std::uint64_t seed_;
  std::shared_ptr<const std::vector<double>> root_;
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
    if (!IsRegularFile(path))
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

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  AsdTarget target = TargetFromParams(p, c);
  target.scale = p.Number("scale");
  const double fmin = p.Number("fmin");
  if (fmin >= c.rate / 8)  // the range that depends on the rate
    throw ParamError("fmin", fmt::format("fmin must lie below rate/8 ({:g} Hz)", c.rate / 8));
  const long seed = p.Integer("seed");
  const std::string& origin = p.Text("origin");
  // Designs take up to a second; a diagram often uses one target many times.
  static std::mutex mutex;
  static std::map<std::string, ShapingFilter> cache;
  // The key: what the design follows from — the target, the rate and fmin —
  // and the design's version (kShapingDesignVersion, raised whenever the
  // fit changes): kept in memory for this run and, between runs, in the
  // user's cache folder (primitives/support/DesignCache.h).
  const std::string key = fmt::format("shaping design {} | {} | rate {:.17g} | fmin {:.17g}",
                                      kShapingDesignVersion, target.Key(), c.rate, fmin);
  ShapingFilter filter;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it == cache.end()) {
      try {
        std::optional<ShapingFilter> kept = CachedShapingFilter(key);
        if (!kept) {
          kept = DesignShapingFilter([&](double f) { return target(f); }, c.rate, fmin);
          CacheShapingFilter(key, *kept);
        }
        it = cache.emplace(key, *kept).first;
      } catch (const std::invalid_argument& e) {
        throw ParamError(p.Given("model") ? "model"
                         : p.Given("asd") ? "asd"
                                          : "asd_file",
                         e.what());
      }
    }
    filter = it->second;
  }
  return std::make_unique<SeismicNoise>(filter, static_cast<std::uint64_t>(seed),
                                        origin == "start");
}

}  // namespace

extern const PrimitiveType kSeismicNoise{
    "SeismicNoise",
    "Gaussian ground motion whose ASD follows a target, from fmin to rate/4",
    {Text("asd", "", "points \"f1:a1 f2:a2 …\" (Hz:units/√Hz), log-log, flat beyond the ends"),
     Text("asd_file", "", "CSV with columns f, asd"),
     Text("model", "", "NLNM or NHNM: Peterson's low/high noise models, in displacement")
         .OneOf({"NLNM", "NHNM"}),
     Num("scale", "1", "", "multiplies the target ASD").In("(0, inf)"),
     Int("seed", "0", "mixed with the run's seed and the block's path into its stream")
         .In("[0, inf)"),
     Num("fmin", "1e-3", "Hz", "below fmin the target is held flat (and below rate/8)")
         .In("(0, inf)"),
     Text("origin", "mean",
          "mean (motion about the mean position) or start (from the position at t = 0: out(0) = "
          "0)")
         .OneOf({"mean", "start"})},
    Build,
    {{"model", "NLNM"}}};

}  // namespace e2e
