#include "engine/analysis/Measure.h"

#include <cmath>

#include "engine/model/Scheduler.h"
#include "engine/run/Simulator.h"

namespace e2e {

namespace {

// out = in + *value: an excitation summed into a connection.
class Excitation final : public Primitive<Excitation> {
 public:
  explicit Excitation(const double* value)
      : Primitive(Signature().In("in").Out("out", "", Through::All).Linear()), value_(value) {}
  void Output(const Frame& f, Tick) const override { f.out[0] = *f.in[0] + *value_; }

 private:
  const double* value_;
};

}  // namespace

void AddExcitation(Model& model, const std::vector<std::pair<int, int>>& targets,
                   const double* value) {
  // One adder per distinct driver (a box input's targets share theirs).
  std::vector<std::pair<SignalRef, int>> adders;
  for (const auto& [b, i] : targets) {
    const SignalRef driver = model.blocks[b].drivers[i];
    int adder = -1;
    for (const auto& [d, a] : adders)
      if (d.block == driver.block && d.port == driver.port) adder = a;
    if (adder < 0) {
      FlatBlock fb;
      fb.path =
          model.blocks[b].path + "." + model.blocks[b].block->inputs()[i].name + ".excitation";
      fb.type = "Excitation";
      fb.block = std::make_unique<Excitation>(value);
      fb.drivers = {driver};
      fb.driver_where = {model.blocks[b].driver_where[i]};
      model.blocks.push_back(std::move(fb));
      adder = static_cast<int>(model.blocks.size() - 1);
      adders.push_back({driver, adder});
    }
    model.blocks[b].drivers[i] = {adder, 0};
  }
  model.order = ScheduleOrder(model);
}

std::vector<double> LogSpaced(double from, double to, int points) {
  std::vector<double> f;
  for (int j = 0; j < points; ++j)
    f.push_back(points == 1 ? from : from * std::pow(to / from, double(j) / (points - 1)));
  return f;
}

std::vector<Measured> MeasureTransferFunction(Model& model,
                                              const std::vector<std::pair<int, int>>& input,
                                              SignalRef output,
                                              const std::vector<double>& frequencies,
                                              const MeasureOptions& o) {
  if (!o.noise)
    for (FlatBlock& fb : model.blocks)
      for (SignalRef& d : fb.drivers)
        if (d.connected() && model.blocks[d.block].block->signature().noise) d = SignalRef{};
  double excitation = 0;
  AddExcitation(model, input, &excitation);
  Simulator sim(model);
  const FlushSubnormals flush;
  const double* y = sim.Signal(output);
  constexpr int kSegments = 8;
  std::vector<Measured> out;
  for (double f : frequencies) {
    sim.Reset();
    const double w = 2 * M_PI * f / model.rate;
    const long settle = std::lround(std::max(o.settle, 5 / f) * model.rate);
    const double periods = kSegments * std::ceil(std::max(o.cycles, 10 * f) / kSegments);
    const long measure = std::lround(periods * model.rate / f);
    std::complex<double> ys[kSegments] = {}, es[kSegments] = {};
    for (long k = 0; k < settle + measure; ++k) {
      excitation = o.amplitude * std::sin(w * k);
      sim.Step();
      if (k >= settle) {
        const int seg = static_cast<int>((k - settle) * kSegments / measure);
        const std::complex<double> phasor = std::polar(1.0, -w * k);
        ys[seg] += *y * phasor;
        es[seg] += excitation * phasor;
      }
      if ((k & 4095) == 4095) sim.CheckFinite();
    }
    sim.CheckFinite();
    std::complex<double> sy = 0, se = 0, cross = 0;
    double py = 0, pe = 0;
    for (int i = 0; i < kSegments; ++i) {
      sy += ys[i];
      se += es[i];
      cross += ys[i] * std::conj(es[i]);
      py += std::norm(ys[i]);
      pe += std::norm(es[i]);
    }
    out.push_back({sy / se, py > 0 ? std::norm(cross) / (py * pe) : 1.0});
  }
  return out;
}

}  // namespace e2e
