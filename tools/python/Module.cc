// The Python module e2esim._e2esim: the engine from Python (numpy arrays in
// and out). The package e2esim (e2esim/__init__.py) wraps it; see
// docs/python.md.
#include <fmt/format.h>
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <thread>

#include "engine/analysis/Budget.h"
#include "engine/analysis/Linearize.h"
#include "engine/analysis/Loop.h"
#include "engine/compile/Compile.h"
#include "engine/core/Error.h"
#include "engine/core/Machine.h"
#include "engine/model/Scheduler.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "engine/sweep/Sweep.h"
#include "primitives/Registry.h"

namespace py = pybind11;

namespace e2e {

namespace {

// The engine's name of a setting of the run ("set NAME", "rate", "probes
// X", …) as this module's arguments name it: set['NAME'], rate, probes 'X'.
std::string PythonSetting(const std::string& setting) {
  const size_t space = setting.find(' ');
  if (space == std::string::npos) return setting;
  const std::string arg = setting.substr(0, space), value = setting.substr(space + 1);
  if (arg == "set") return "set['" + value + "']";
  return arg + " '" + value + "'";
}

// Called without the GIL on the thread that released it: runs Python's
// signal handlers there and says whether one raised (Ctrl-C's
// KeyboardInterrupt), leaving the exception set for error_already_set.
bool PythonSignalled() {
  py::gil_scoped_acquire gil;
  return PyErr_CheckSignals() != 0;
}

// How a diagram is loaded: kept so that a run with another duration or
// other probes loads it again, exactly as the command line would.
struct Options {
  std::string file;
  std::map<std::string, std::string> sets;
  std::optional<double> rate, duration;
  std::uint64_t seed = 0;
  ModelOptions For(bool need_duration, std::optional<double> duration_override = {}) const {
    ModelOptions o;
    o.sets = sets;
    o.rate = rate;
    o.duration = duration_override ? duration_override : duration;
    o.seed = seed;
    o.need_duration = need_duration;
    return o;
  }
};

std::string UnitOf(const Model& m, const Probe& p) { return m.ProbeUnit(p); }

// A source whose output Python sets: it drives an input nothing else drives.
class External final : public Primitive<External> {
 public:
  explicit External(const double* value)
      : Primitive(Signature().Out("out", "", Through::None)), value_(value) {}
  void Output(const Frame& f, Tick) const override { f.out[0] = *value_; }

 private:
  const double* value_;
};

class PyModel;

// Step by step, with Python setting the inputs nothing drives.
class PySimulator {
 public:
  PySimulator(const Options& o) {
    model_ = LoadModel(o.file, StandardPrimitives(), o.For(false));
    // Every primitive input that nothing drives gets its own External
    // source, holding 0 (what an unconnected input reads) until set.
    const size_t n = model_.blocks.size();
    std::vector<std::pair<int, int>> free;
    // (Not one a continuous group drives inside itself: that one is coupled.)
    for (size_t b = 0; b < n; ++b)
      for (size_t i = 0; i < model_.blocks[b].drivers.size(); ++i)
        if (!model_.blocks[b].drivers[i].connected() &&
            !model_.blocks[b].block->inputs()[i].coupled)
          free.push_back({int(b), int(i)});
    values_.assign(free.size(), 0.0);  // never resized: the sources point into it
    for (size_t j = 0; j < free.size(); ++j) {
      const auto [b, i] = free[j];
      FlatBlock fb;
      fb.path = model_.blocks[b].path + "." + model_.blocks[b].block->inputs()[i].name + "@python";
      fb.type = "External";
      fb.block = std::make_unique<External>(&values_[j]);
      model_.blocks.push_back(std::move(fb));
      model_.blocks[b].drivers[i] = {static_cast<int>(model_.blocks.size() - 1), 0};
      free_input_[{b, i}] = j;
    }
    model_.order = ScheduleOrder(model_);
    sim_ = std::make_unique<Simulator>(model_);
    // The named states, by block, at their places in the simulator's array.
    for (size_t b = 0; b < model_.blocks.size(); ++b) {
      const auto& names = model_.blocks[b].block->state_names();
      for (size_t i = 0; i < names.size(); ++i) {
        state_names_.push_back(model_.blocks[b].path + "." + names[i]);
        state_index_.push_back(sim_->state_offset(static_cast<int>(b)) + static_cast<int>(i));
      }
    }
  }

  void SetInput(const std::string& name, py::object value) {
    std::vector<std::pair<int, int>> targets;
    try {
      targets = RequireInput(model_, name);
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, std::string("set_input: ") + e.what());
    }
    std::vector<size_t> slots;
    for (const auto& t : targets) {
      auto it = free_input_.find(t);
      if (it == free_input_.end())
        throw DiagramError({}, "set_input: '" + name +
                                   "' is driven by the diagram; only an input that nothing "
                                   "drives can be set");
      slots.push_back(it->second);
    }
    for (size_t s : slots) series_.erase(s);
    if (py::isinstance<py::array>(value) || py::isinstance<py::list>(value)) {
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
      if (!a) PyErr_Clear();
      if (!a || a.ndim() != 1)
        throw DiagramError({},
                           "set_input: '" + name + "': give a number or a 1-D array of numbers");
      std::vector<double> v(a.data(), a.data() + a.size());
      for (double x : v)
        if (!std::isfinite(x))
          throw DiagramError({}, "set_input: '" + name +
                                     "': the array holds a value that is "
                                     "not finite");
      for (size_t s : slots) series_[s] = {v, 0};
    } else {
      if (value.is_none() || py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) ||
          !py::hasattr(value, "__float__"))
        throw DiagramError({}, "set_input: '" + name + "': give a number or a 1-D array, not " +
                                   std::string(py::str(value.get_type().attr("__name__"))));
      const double x = value.cast<double>();
      if (!std::isfinite(x))
        throw DiagramError({}, "set_input: '" + name + "': the value is not finite");
      for (size_t s : slots) values_[s] = x;
    }
  }

  void Step(py::object count) {
    // A whole number: an int, a numpy integer (anything with __index__).
    if (py::isinstance<py::bool_>(count) || !PyIndex_Check(count.ptr()))
      throw DiagramError({}, "step: n must be a whole number of steps, not " +
                                 std::string(py::str(count.get_type().attr("__name__"))));
    const py::int_ whole = py::reinterpret_steal<py::int_>(PyNumber_Index(count.ptr()));
    long n = -2;
    try {
      n = whole.cast<long>();
    } catch (const py::cast_error&) {
    }
    if (n < 0 || n > (1L << 53))
      throw DiagramError(
          {}, "step: n must be a whole number from 0 to 2^53, not " + std::string(py::str(count)));
    for (long j = 0; j < n; ++j) {
      for (auto& [slot, s] : series_) {
        if (s.next >= s.values.size())
          throw RunError(
              fmt::format("step {}: the array given to set_input has run out "
                          "({} samples)",
                          sim_->step(), s.values.size()));
        values_[slot] = s.values[s.next++];
      }
      // The diagram's events, at their steps, as `run` applies them.
      while (next_event_ < model_.events.size() && model_.events[next_event_].step <= sim_->step())
        sim_->Apply(model_.events[next_event_++]);
      sim_->Step();
      // Ctrl-C (or any Python signal handler that raises) stops a long step().
      if ((j & 0xFFFF) == 0xFFFF && PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    if (!sim_->AllFinite()) sim_->CheckFinite();
  }

  double Output(const std::string& name) const {
    SignalRef s;
    try {
      s = RequireOutput(model_, name);
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, std::string("output: ") + e.what());
    }
    return *sim_->Signal(s);
  }

  py::array_t<double> State() const {
    const auto& x = sim_->states();
    std::vector<double> v;
    for (int i : state_index_) v.push_back(x[i]);
    return py::array_t<double>(v.size(), v.data());
  }
  void SetState(py::object value) {
    auto& states = sim_->states();
    auto x = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!x) {
      PyErr_Clear();
      throw DiagramError({}, fmt::format("set_state: give a 1-D array of {} numbers (state_names)",
                                         state_index_.size()));
    }
    if (x.ndim() != 1) {
      std::string shape;
      for (py::ssize_t d = 0; d < x.ndim(); ++d)
        shape += (d ? ", " : "") + std::to_string(x.shape(d));
      throw DiagramError({}, fmt::format("set_state: give a 1-D array of {} numbers "
                                         "(state_names), not an array of shape ({})",
                                         state_index_.size(), shape));
    }
    if (static_cast<size_t>(x.size()) != state_index_.size())
      throw DiagramError({}, fmt::format("set_state: give {} values (state_names), not {}",
                                         state_index_.size(), x.size()));
    for (py::ssize_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x.data()[i]))
        throw DiagramError({}, "set_state: " + state_names_[i] + " is not finite");
    for (py::ssize_t i = 0; i < x.size(); ++i) states[state_index_[i]] = x.data()[i];
  }
  void Reset() {
    sim_->Reset();
    next_event_ = 0;
    for (auto& [slot, s] : series_) s.next = 0;
  }
  long StepIndex() const { return sim_->step(); }
  double Time() const { return sim_->step() / model_.rate; }
  double Rate() const { return model_.rate; }
  const std::vector<std::string>& StateNames() const { return state_names_; }
  std::vector<std::string> Inputs() const {
    std::vector<std::string> names;
    for (const auto& [bi, slot] : free_input_)
      names.push_back(model_.blocks[bi.first].path + "." +
                      model_.blocks[bi.first].block->inputs()[bi.second].name);
    return names;
  }

 private:
  struct Series {
    std::vector<double> values;
    size_t next = 0;
  };
  Model model_;
  std::vector<double> values_;
  std::map<std::pair<int, int>, size_t> free_input_;
  std::map<size_t, Series> series_;
  size_t next_event_ = 0;  // the first of model_.events not applied yet
  std::unique_ptr<Simulator> sim_;
  std::vector<std::string> state_names_;
  std::vector<int> state_index_;
};

class PyModel {
 public:
  PyModel(std::string file, std::map<std::string, std::string> sets, std::optional<double> rate,
          std::optional<double> duration, std::uint64_t seed) {
    o_.file = std::move(file);
    o_.sets = std::move(sets);
    o_.rate = rate;
    o_.duration = duration;
    o_.seed = seed;
    model_ = LoadModel(o_.file, StandardPrimitives(), o_.For(false));
  }

  // As `e2esim run` does it: loaded with the duration, probes added, linear
  // chains fused, run; every probe's samples (steps 0, every, 2·every, …).
  py::dict Run(std::optional<double> duration, std::vector<std::string> probes, bool only,
               const std::string& batch, int threads) {
    CompileOptions compile;
    compile.batching = ParseBatching(batch);
    if (threads < 1) throw std::invalid_argument("threads must be at least 1");
    Model m = LoadModel(o_.file, StandardPrimitives(), o_.For(true, duration));
    if (only) m.probes.clear();
    compile.probes = probes;
    compile.probe_setting = "probes";
    const Program program = Compile(std::move(m), compile);  // as `e2esim run`
    const Model& pm = program.model();
    double samples = 0;  // what the arrays will hold, checked before a byte is taken
    for (const Probe& p : pm.probes)
      samples += std::floor(static_cast<double>(pm.steps) / p.every) + 1;
    if (samples * sizeof(double) > MachineMemoryBytes())
      throw DiagramError(
          {}, fmt::format("duration: {:g} s at {:g} Hz records {:.3g} samples of {} probes "
                          "({:.3g} GB), more than this machine's memory ({:.3g} GB); record "
                          "every N steps (a probe's every=\"N\") or write the run to a file "
                          "with `e2esim run -o FILE`",
                          pm.duration, pm.rate, samples, pm.probes.size(),
                          samples * sizeof(double) * 1e-9, MachineMemoryBytes() * 1e-9));
    Simulator sim(program, threads);
    MemorySink memory(program);
    RunControl control;
    control.stop = PythonSignalled;
    bool stopped = false;
    {
      py::gil_scoped_release free;
      stopped = e2e::Run(program, sim, {&memory}, control).stopped;
    }
    if (stopped) throw py::error_already_set();  // KeyboardInterrupt, as Python raised it
    const std::vector<std::vector<double>>& data = memory.series();
    py::dict out, series, units, channels, every;
    for (size_t i = 0; i < pm.probes.size(); ++i) {
      const Probe& p = pm.probes[i];
      series[py::str(p.name)] = py::array_t<double>(data[i].size(), data[i].data());
      units[py::str(p.name)] = UnitOf(pm, p);
      channels[py::str(p.name)] = pm.ProbeTarget(p);
      every[py::str(p.name)] = p.every;
    }
    out["series"] = series;
    out["units"] = units;
    out["channels"] = channels;
    out["every"] = every;
    out["rate"] = pm.rate;
    out["steps"] = pm.steps;
    out["names"] = [&] {
      py::list l;
      for (const Probe& p : pm.probes) l.append(p.name);
      return l;
    }();
    return out;
  }

  py::dict Linearized(const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs) const {
    std::vector<std::vector<std::pair<int, int>>> in;
    std::vector<SignalRef> out;
    for (const auto& n : inputs) {
      try {
        in.push_back(RequireInput(model_, n));
      } catch (const std::invalid_argument& e) {
        throw DiagramError({}, std::string("inputs: ") + e.what());
      }
    }
    for (const auto& n : outputs) {
      try {
        out.push_back(RequireOutput(model_, n));
      } catch (const std::invalid_argument& e) {
        throw DiagramError({}, std::string("outputs: ") + e.what());
      }
    }
    const LinearModel lin = Linearize(model_, in, out);
    py::dict d;
    d["A"] = lin.A;
    d["B"] = lin.B;
    d["C"] = lin.C;
    d["D"] = lin.D;
    d["dt"] = 1 / lin.rate;
    d["states"] = lin.state_names;
    d["inputs"] = inputs;
    d["outputs"] = outputs;
    return d;
  }

  py::dict Modes() const {
    const LinearModel lin = Linearize(model_, {}, {});
    py::list modes;
    for (const Mode& md : OscillatingModes(lin)) {
      py::dict d;
      d["f_hz"] = md.f_hz;
      d["q"] = md.q;
      d["gamma"] = md.gamma;
      d["stability"] = md.gamma > 0 ? "stable" : md.gamma == 0 ? "marginal" : "unstable";
      d["uncertainty"] = md.uncertainty;  // relative, as `e2esim modes` says it
      py::dict v;
      for (size_t k = 0; k < md.vector.size(); ++k) v[py::str(lin.state_names[k])] = md.vector[k];
      d["vector"] = v;
      modes.append(d);
    }
    const auto eig = Eigenvalues(lin);
    std::vector<std::complex<double>> z, s;
    std::vector<std::string> stab;
    for (const Eigenvalue& e : eig) {
      z.push_back(e.z);
      s.push_back(e.s);
      stab.push_back(StabilityName(e.stability));
    }
    py::dict out;
    out["modes"] = modes;
    out["z"] = py::array_t<std::complex<double>>(z.size(), z.data());
    out["s"] = py::array_t<std::complex<double>>(s.size(), s.data());
    out["eigenvalue_stability"] = stab;
    out["stability"] = StabilityName(Stability(eig));
    out["states"] = lin.state_names;
    return out;
  }

  py::array_t<std::complex<double>> Tf(
      const std::string& input, const std::string& output,
      py::array_t<double, py::array::c_style | py::array::forcecast> f) const {
    std::vector<std::pair<int, int>> in;
    SignalRef out;
    try {
      in = RequireInput(model_, input);
      out = RequireOutput(model_, output);
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, std::string("tf: ") + e.what());
    }
    std::vector<double> freqs(f.data(), f.data() + f.size());
    for (double x : freqs)
      if (!(x > 0) || x > model_.rate / 2)
        throw DiagramError({}, fmt::format("tf: every frequency must be in (0, {:g}] Hz (Nyquist)",
                                           model_.rate / 2));
    const auto h = FrequencyResponse(model_, in, out, freqs);
    return py::array_t<std::complex<double>>(h.size(), h.data());
  }

  // As `e2esim loop`: the loop opened at `open`, L at f, and the margins
  // found on `points` log-spaced frequencies from fmin to fmax.
  py::dict Loop(const std::string& open,
                py::array_t<double, py::array::c_style | py::array::forcecast> f, double fmin,
                std::optional<double> fmax, int points) const {
    Model m = LoadModel(o_.file, StandardPrimitives(), o_.For(false));
    LoopPoint p;
    try {
      p = OpenLoopAt(m, open);
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, std::string("loop: ") + e.what());
    }
    const double top = fmax.value_or(m.rate / 2);
    if (!(fmin > 0) || !(top > fmin) || top > m.rate / 2)
      throw DiagramError(
          {}, fmt::format("loop: need 0 < fmin < fmax <= {:g} Hz (Nyquist)", m.rate / 2));
    if (points < kMinLoopPoints || points > kMaxLoopPoints)
      throw DiagramError(
          {}, fmt::format("loop: points must be from {} to {}", kMinLoopPoints, kMaxLoopPoints));
    std::vector<double> freqs(f.data(), f.data() + f.size());
    for (double x : freqs)
      if (!(x > 0) || x > m.rate / 2)
        throw DiagramError({}, fmt::format("loop: every frequency must be in (0, {:g}] Hz "
                                           "(Nyquist)",
                                           m.rate / 2));
    const auto l = LoopGain(m, p, freqs);
    const LoopMargins margins = Margins(m, p, fmin, top, points);
    auto rows = [](const std::vector<LoopCrossing>& v, const char* what) {
      py::list out;
      for (const LoopCrossing& c : v) {
        py::dict d;
        d["f_hz"] = c.f_hz;
        d[what] = c.margin;
        if (std::string(what) == "phase_margin_deg") d["phase_deg"] = c.phase_deg;
        out.append(d);
      }
      return out;
    };
    py::dict out;
    out["driver"] = m.SignalName(p.driver);
    out["L"] = py::array_t<std::complex<double>>(l.size(), l.data());
    out["unity_gain"] = rows(margins.unity_gain, "phase_margin_deg");
    out["phase_crossover"] = rows(margins.phase_crossover, "gain_margin_db");
    // As `e2esim loop` says it: from the diagram as written (not opened).
    out["closed_loop"] = StabilityName(Stability(Eigenvalues(Linearize(model_, {}, {}))));
    return out;
  }

  // As `e2esim budget`: each noise source's ASD at `output`, and the total.
  py::dict Budget(const std::string& output,
                  py::array_t<double, py::array::c_style | py::array::forcecast> f) const {
    SignalRef out;
    try {
      out = RequireOutput(model_, output);
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, std::string("budget: ") + e.what());
    }
    std::vector<double> freqs(f.data(), f.data() + f.size());
    for (double x : freqs)
      if (!(x > 0) || x > model_.rate / 2)
        throw DiagramError({}, fmt::format("budget: every frequency must be in (0, {:g}] Hz "
                                           "(Nyquist)",
                                           model_.rate / 2));
    NoiseBudgetResult b;
    try {
      b = NoiseBudget(model_, out, freqs);
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, std::string("budget: ") + e.what());
    }
    py::dict terms;
    for (const BudgetTerm& t : b.terms)
      terms[py::str(t.name)] = py::array_t<double>(t.asd.size(), t.asd.data());
    py::dict d;
    d["terms"] = terms;
    d["total"] = py::array_t<double>(b.total.size(), b.total.data());
    return d;
  }

  PySimulator* MakeSimulator() const { return new PySimulator(o_); }

  double rate() const { return model_.rate; }
  double duration() const { return model_.duration; }
  const std::string& name() const { return model_.name; }
  const std::string& file() const { return o_.file; }
  std::vector<std::string> blocks() const {
    std::vector<std::string> b;
    for (const FlatBlock& fb : model_.blocks) b.push_back(fb.path);
    return b;
  }
  std::vector<std::string> probes() const {
    std::vector<std::string> p;
    for (const Probe& q : model_.probes) p.push_back(q.name);
    return p;
  }
  // Each as "FILE:LINE: warning: …", a setting named as this module's
  // arguments name it.
  std::vector<std::string> warnings() const {
    std::vector<std::string> out;
    for (const Warning& w : model_.warnings)
      out.push_back(w.where.setting.empty()
                        ? WarningText(w)
                        : PythonSetting(w.where.setting) + ": warning: " + Printable(w.message));
    return out;
  }

 private:
  Options o_;
  Model model_;
};

// e2esim.sweep: the members of a sweep as `e2esim sweep` computes them
// (engine/sweep/Sweep.h), returned instead of written.
py::array_t<double> Array(const std::vector<double>& v) {
  return py::array_t<double>(v.size(), v.data());
}

// Each member's setting, seed, status, time and message; the settings; the
// definition and the probes.
py::dict MembersAndProbes(const SweepDefinition& d, const SweepRunner& runner,
                          const std::vector<MemberResult>& results) {
  const long members = d.members();
  py::dict out, member;
  std::vector<std::int64_t> setting(members), status(members);
  std::vector<std::uint64_t> seed_of(members);
  std::vector<double> seconds(members);
  py::list messages;
  for (long m = 0; m < members; ++m) {
    setting[m] = d.SettingOf(m);
    seed_of[m] = d.SeedOf(m);
    status[m] = results[m].ok ? 1 : 2;
    seconds[m] = results[m].seconds;
    messages.append(results[m].message);
  }
  member["setting"] = py::array_t<std::int64_t>(members, setting.data());
  member["seed"] = py::array_t<std::uint64_t>(members, seed_of.data());
  member["status"] = py::array_t<std::int64_t>(members, status.data());
  member["seconds"] = Array(seconds);
  member["message"] = messages;
  py::dict settings;
  for (size_t a = 0; a < d.axes.size(); ++a) {
    py::list values;
    for (long s = 0; s < d.settings(); ++s) values.append(d.Setting(s)[a]);
    settings[py::str(d.axes[a].name)] = values;
  }
  out["members"] = member;
  out["settings"] = settings;
  out["definition"] = d.Describe();
  py::list names, dx, units;
  for (const SweepProbe& p : runner.probes()) {
    names.append(p.name);
    dx.append(p.dx);
    units.append(p.unit);
  }
  out["probes"] = names;
  out["dx"] = dx;
  out["units"] = units;
  return out;
}

// The spectra of an ASD sweep: per member, and the median and 5 and 95 %
// quantiles over the seeds of each setting.
void AsdResults(const SweepDefinition& d, const SweepRunner& runner,
                const std::vector<MemberResult>& results, py::dict& out) {
  const long members = d.members();
  const size_t n = runner.probes().size();
  const double nan = NAN;
  py::dict asd, median, p05, p95, f_of;
  std::vector<double> first;  // the first probe's grid
  bool one_grid = true;
  for (size_t i = 0; i < n; ++i) {
    std::vector<double> f;  // this probe's grid
    for (const auto& r : results)
      if (r.ok) f = r.frequencies[i];
    const size_t nf = f.size();
    if (i == 0) first = f;
    one_grid = one_grid && f == first;
    std::vector<double> rows(members * nf, nan), q50(d.settings() * nf), q05(q50.size()),
        q95(q50.size());
    for (long m = 0; m < members; ++m)
      if (results[m].ok)
        std::copy(results[m].data[i].begin(), results[m].data[i].end(), rows.begin() + m * nf);
    for (long s = 0; s < d.settings(); ++s)
      for (size_t j = 0; j < nf; ++j) {
        std::vector<double> column;
        for (long r = 0; r < d.seeds; ++r)
          if (results[s * d.seeds + r].ok) column.push_back(rows[(s * d.seeds + r) * nf + j]);
        q50[s * nf + j] = Quantile(column, 0.5);
        q05[s * nf + j] = Quantile(column, 0.05);
        q95[s * nf + j] = Quantile(column, 0.95);
      }
    const py::str name(runner.probes()[i].name);
    auto matrix = [&](const std::vector<double>& v, long rows_n) {
      return py::array_t<double>({static_cast<py::ssize_t>(rows_n), static_cast<py::ssize_t>(nf)},
                                 v.data());
    };
    asd[name] = matrix(rows, members);
    median[name] = matrix(q50, d.settings());
    p05[name] = matrix(q05, d.settings());
    p95[name] = matrix(q95, d.settings());
    f_of[name] = Array(f);
  }
  // "f": the grid all probes share; probes at other intervals have their
  // own, in "f_of" only (one "f" would be wrong for some of them).
  if (one_grid) out["f"] = Array(first);
  out["f_of"] = f_of;
  out["asd"] = asd;
  out["median"] = median;
  out["p05"] = p05;
  out["p95"] = p95;
}

py::dict Sweep(const std::string& file, const std::vector<std::string>& axes, long seeds,
               std::uint64_t seed, int threads, const std::string& reduce,
               std::optional<double> duration, std::optional<double> rate,
               const std::vector<std::string>& probes, long segment) {
  SweepDefinition d;
  d.diagram = file;
  for (const auto& a : axes) d.axes.push_back(ParseSweepAxis(a));
  if (seeds < 1) throw DiagramError({"seeds", 0}, "give 1 or more seeds");
  if (segment < 0) throw DiagramError({"segment", 0}, "give a positive number of samples");
  d.seeds = seeds;
  d.base_seed = seed;
  d.duration = duration;
  d.rate = rate;
  d.probes = probes;
  d.reduce = ParseReduce(reduce);
  d.welch.segment = static_cast<size_t>(segment);
  try {
    d.Check();
  } catch (const DiagramError& e) {  // named as Python names the arguments
    if (e.where().setting.empty()) throw;
    throw DiagramError({PythonSetting(e.where().setting), 0}, e.message());
  }
  SweepRunner runner(d, StandardPrimitives());
  const long members = d.members();
  std::vector<long> all(members);
  for (long m = 0; m < members; ++m) all[m] = m;
  std::vector<MemberResult> results(members);
  bool signalled = false;
  {
    py::gil_scoped_release release;
    RunMembers(
        runner, all, threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency()),
        [&](MemberResult&& r) { results[r.member] = std::move(r); },
        [&] { return signalled = signalled || PythonSignalled(); });
  }
  if (signalled) throw py::error_already_set();  // KeyboardInterrupt, as Python raised it
  py::dict out = MembersAndProbes(d, runner, results);
  const size_t n = runner.probes().size();
  const double nan = NAN;
  auto per_member = [&](size_t i, size_t j) {
    std::vector<double> v(members, nan);
    for (long m = 0; m < members; ++m)
      if (results[m].ok) v[m] = results[m].data[i][j];
    return Array(v);
  };
  switch (d.reduce) {
    case Reduce::kNone: {
      py::list runs;
      for (long m = 0; m < members; ++m) {
        py::dict r;
        if (results[m].ok)
          for (size_t i = 0; i < n; ++i)
            r[py::str(runner.probes()[i].name)] = Array(results[m].data[i]);
        runs.append(r);
      }
      out["runs"] = runs;
      break;
    }
    case Reduce::kRms: {
      py::dict rms;
      for (size_t i = 0; i < n; ++i) rms[py::str(runner.probes()[i].name)] = per_member(i, 0);
      out["rms"] = rms;
      break;
    }
    case Reduce::kMinMax: {
      py::dict lo, hi;
      for (size_t i = 0; i < n; ++i) {
        lo[py::str(runner.probes()[i].name)] = per_member(i, 0);
        hi[py::str(runner.probes()[i].name)] = per_member(i, 1);
      }
      out["min"] = lo;
      out["max"] = hi;
      break;
    }
    case Reduce::kAsd:
      AsdResults(d, runner, results, out);
      break;
  }
  return out;
}

}  // namespace

}  // namespace e2e

PYBIND11_MODULE(_e2esim, m) {
  using namespace e2e;
  m.doc() = "e2esim: block-diagram simulation of suspended optics (engine bindings)";
  m.attr("loop_points") = py::make_tuple(kMinLoopPoints, kMaxLoopPoints);
  // Errors become e2esim.Error (diagram and argument mistakes, with file and
  // line) and e2esim.RunError (a failure while running), defined in Python.
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    auto raise = [](const char* cls, const std::string& message, const std::string& file,
                    int line) {
      py::object type = py::module_::import("e2esim").attr(cls);
      py::object err = type(message, file.empty() ? py::none() : py::object(py::str(file)),
                            line > 0 ? py::object(py::int_(line)) : py::none());
      PyErr_SetObject(type.ptr(), err.ptr());
    };
    try {
      std::rethrow_exception(p);
    } catch (const DiagramError& e) {
      if (!e.where().setting.empty())  // an argument: worded as Python names it
        raise("Error", PythonSetting(e.where().setting) + ": " + e.message(), "", 0);
      else
        raise("Error", e.message(), e.where().file, e.where().line);
    } catch (const ParamError& e) {
      raise("Error", e.param() + ": " + e.what(), "", 0);
    } catch (const RunError& e) {
      raise("RunError", e.what(), "", 0);
    }
  });
  m.def("_sweep", &Sweep, py::arg("file"), py::arg("axes"), py::arg("seeds"), py::arg("seed"),
        py::arg("threads"), py::arg("reduce"), py::arg("duration"), py::arg("rate"),
        py::arg("probes"), py::arg("segment"));
  py::class_<PySimulator>(m, "Simulator")
      .def("set_input", &PySimulator::SetInput, py::arg("name"), py::arg("value"))
      .def("step", &PySimulator::Step, py::arg("n") = 1)
      .def("output", &PySimulator::Output, py::arg("name"))
      .def("state", &PySimulator::State)
      .def("set_state", &PySimulator::SetState, py::arg("x"))
      .def("reset", &PySimulator::Reset)
      .def_property_readonly("step_index", &PySimulator::StepIndex)
      .def_property_readonly("time", &PySimulator::Time)
      .def_property_readonly("rate", &PySimulator::Rate)
      .def_property_readonly("state_names", &PySimulator::StateNames)
      .def_property_readonly("free_inputs", &PySimulator::Inputs);
  py::class_<PyModel>(m, "Model")
      .def(py::init<std::string, std::map<std::string, std::string>, std::optional<double>,
                    std::optional<double>, std::uint64_t>(),
           py::arg("file"), py::arg("sets"), py::arg("rate"), py::arg("duration"), py::arg("seed"))
      .def("_run", &PyModel::Run, py::arg("duration"), py::arg("probes"), py::arg("only"),
           py::arg("batch"), py::arg("threads"))
      .def("_linearize", &PyModel::Linearized, py::arg("inputs"), py::arg("outputs"))
      .def("_modes", &PyModel::Modes)
      .def("_tf", &PyModel::Tf, py::arg("input"), py::arg("output"), py::arg("f"))
      .def("_budget", &PyModel::Budget, py::arg("output"), py::arg("f"))
      .def("_loop", &PyModel::Loop, py::arg("open"), py::arg("f"), py::arg("fmin"), py::arg("fmax"),
           py::arg("points"))
      .def("simulator", &PyModel::MakeSimulator, py::return_value_policy::take_ownership)
      .def_property_readonly("rate", &PyModel::rate)
      .def_property_readonly("duration", &PyModel::duration)
      .def_property_readonly("name", &PyModel::name)
      .def_property_readonly("file", &PyModel::file)
      .def_property_readonly("blocks", &PyModel::blocks)
      .def_property_readonly("probes", &PyModel::probes)
      .def_property_readonly("warnings", &PyModel::warnings);
}
