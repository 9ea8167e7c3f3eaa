#include "engine/analysis/Measure.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>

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
          Dotted(model.blocks[b].path, model.blocks[b].block->inputs()[i].name) + ".excitation";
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
  // A slow output is read at its own steps, as its own real-time model reads it.
  const long every = model.blocks[output.block].period;
  constexpr int kSegments = 8;
  std::vector<Measured> out;
  for (double f : frequencies) {
    sim.Reset();
    const double w = 2 * M_PI * f / model.rate;
    const long settle = std::lround(std::max(o.settle, 5 / f) * model.rate);
    const double periods = kSegments * std::ceil(std::max(o.cycles, 10 * f) / kSegments);
    const long measure = std::lround(periods * model.rate / f);
    // Per segment, the least-squares fit of a line and the sinusoid,
    // a + b·u + c·cos(wk) + s·sin(wk) (u the time within the segment), of
    // the output and of the excitation: the phasor (N/2)(c − i·s) without
    // what a drift (a slow ground motion, a transient) leaks into it.
    Eigen::Matrix4d gram[kSegments];
    Eigen::Vector4d fy[kSegments], fe[kSegments];
    long count[kSegments] = {};
    for (int i = 0; i < kSegments; ++i) {
      gram[i].setZero();
      fy[i].setZero();
      fe[i].setZero();
    }
    const double length = static_cast<double>(measure) / kSegments;
    for (long k = 0; k < settle + measure; ++k) {
      excitation = o.amplitude * std::sin(w * k);
      sim.Step();
      if (k >= settle && k % every == 0) {
        const long j = k - settle;
        const int seg = static_cast<int>(j * kSegments / measure);
        const double u = (j - (seg + 0.5) * length) / length;
        const Eigen::Vector4d basis(1.0, u, std::cos(w * k), std::sin(w * k));
        gram[seg].noalias() += basis * basis.transpose();
        fy[seg] += *y * basis;
        fe[seg] += excitation * basis;
        ++count[seg];
      }
      if ((k & 4095) == 4095) sim.CheckFinite();
    }
    std::complex<double> ys[kSegments], es[kSegments];
    for (int i = 0; i < kSegments; ++i) {
      const Eigen::LDLT<Eigen::Matrix4d> fit(gram[i]);
      const Eigen::Vector4d cy = fit.solve(fy[i]), ce = fit.solve(fe[i]);
      const double half = count[i] / 2.0;
      ys[i] = half * std::complex<double>(cy[2], -cy[3]);
      es[i] = half * std::complex<double>(ce[2], -ce[3]);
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
