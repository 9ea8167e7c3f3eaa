// FilterBank: a CDS filter module (Filter.h).
//
// With a foton file and `available`, the module keeps every listed section
// (FM) of the file, engaged or not, and switches them as the real-time
// module does when an event changes `sections`:
//
//   u_0 = in + offset;  for each available FM k in order:
//     y_k = F_k(u_{k−1})                      (while the FM runs)
//     u_k = α_k·y_k + (1 − α_k)·u_{k−1}       (α_k = 1: y_k; α_k = 0: u_{k−1})
//   out = clamp(gain·u_last, ±limit)
//
// α_k = n_k / R_k moves from the step of the change, by the FM's switching
// (the type, ramp and timeout of its line in the file, support/Foton.h; or
// `ramp` = T seconds for all: a linear ramp of R = round(T·rate) steps):
//   output 1: at once;  2: by 1/R each step, so the output has no step;
//   3: at once, at the first step with |y_k − u_{k−1}| ≤ ramp, or after
//   `timeout` steps;  4: at once, at the first zero crossing of u_{k−1}, or
//   after `timeout` steps.
//   input 1: the FM's history runs while it is off (its states follow its
//   input); 2: its states are zero while it is off and it starts from zero.
// With every FM settled, the output is the plain module's (the engaged
// cascade's) to the bit. α and the switching's counters are the run's
// discrete state (words: n, the steps waited, the last u), so a run saves
// and restores them and an event's new block carries on from them.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "primitives/Filter.h"

namespace e2e {

namespace {

std::vector<ParamSpec> BankParams() {
  std::vector<ParamSpec> p = {Num("offset", "0", "", "added to the input"),
                              Num("gain", "1", "", "output gain"),
                              Num("limit", "0", "", "output limit (0: none)").In("[0, inf)")};
  const auto rest = FilterParams(false);
  p.insert(p.end(), rest.begin(), rest.end());
  p.push_back(Text("available", "",
                   "foton: the sections the module keeps, engaged or not, so that an event "
                   "may switch them (\"all\" or FM numbers); \"\": only those engaged"));
  p.push_back(Text("ramp", "",
                   "with available: every section switched by a linear ramp of this many "
                   "seconds (0: at once); \"\": as the foton file says"));
  return p;
}

class SwitchedBank final : public Primitive<SwitchedBank> {
 public:
  struct Fm {
    int fm = 0;                // 1–10
    int first = 0, count = 0;  // its sections
    bool engaged = false, keep_history = true;
    int output = 1;        // 1 at once, 2 ramp, 3 input crossing, 4 zero crossing
    long steps = 1;        // R: n runs 0 … R
    double tolerance = 0;  // output 3
    long timeout = 0;      // outputs 3, 4 (0: none)
  };
  static constexpr int kWords = 3;  // per FM: n, steps waited, the last u (bits)

  SwitchedBank(std::vector<Fm> fms, const std::vector<Section>& sections, double offset,
               double gain, double limit, std::vector<Cascade> cascades)
      : Primitive(MakeSignature(fms, static_cast<int>(sections.size()), limit == 0)),
        offset_(offset),
        gain_(gain),
        limit_(limit),
        fms_(fms),
        sections_(sections),
        cascades_(std::move(cascades)) {}

  void Initialize(const Frame& f) const override {
    std::fill(f.x, f.x + 2 * sections_.size(), 0.0);
    for (size_t k = 0; k < fms_.size(); ++k) {
      std::uint64_t* w = f.words + kWords * k;
      w[0] = fms_[k].engaged ? static_cast<std::uint64_t>(fms_[k].steps) : 0;
      w[1] = 0;
      w[2] = 0;
    }
  }

  // The switching advances here (words may move in Output): a change at
  // step k shows in the output of step k.
  void Output(const Frame& f, Tick) const override {
    double u = *f.in[0] + offset_;
    double* running = f.scratch + sections_.size();
    for (size_t k = 0; k < fms_.size(); ++k) {
      const Fm& m = fms_[k];
      std::uint64_t* w = f.words + kWords * k;
      const long before = static_cast<long>(w[0]);
      const long target = m.engaged ? m.steps : 0;
      const bool runs = before > 0 || m.engaged || m.keep_history;
      running[k] = runs ? 1 : 0;
      const double y = runs ? RunSections(sections_.data() + m.first, m.count, u, f.x + 2 * m.first,
                                          f.scratch + m.first)
                            : u;
      long n = before;
      if (n != target) {
        switch (m.output) {
          case 2:
            n += target > n ? 1 : -1;
            break;
          case 3:
          case 4: {
            double last;
            std::memcpy(&last, &w[2], sizeof last);
            const bool now =
                m.output == 3 ? std::fabs(y - u) <= m.tolerance : (last <= 0) != (u <= 0);
            ++w[1];
            if (now || (m.timeout > 0 && static_cast<long>(w[1]) >= m.timeout)) n = target;
            break;
          }
          default:
            n = target;
        }
        if (n == target) w[1] = 0;
      }
      std::memcpy(&w[2], &u, sizeof u);
      w[0] = static_cast<std::uint64_t>(n);
      if (n == m.steps) {
        u = y;
      } else if (n > 0) {
        const double a = static_cast<double>(n) / static_cast<double>(m.steps);
        u = a * y + (1 - a) * u;
      }
    }
    f.out[0] = ApplyLimit(gain_ * u, limit_);
  }

  void Update(const Frame& f, Tick) const override {
    const double* running = f.scratch + sections_.size();
    for (size_t k = 0; k < fms_.size(); ++k) {
      const Fm& m = fms_[k];
      double* x = f.x + 2 * m.first;
      if (running[k] != 0)
        CommitSections(sections_.data() + m.first, m.count, f.scratch + m.first, x);
      // Off and settled with its history zeroed: it starts again from zero.
      if (!m.keep_history && f.words[kWords * k] == 0) std::fill(x, x + 2 * m.count, 0.0);
    }
  }

  // The settled module: the engaged FMs' product.
  bool ResponseAt(double f, double rate, const double*, std::vector<Complex>* g) const override {
    if (!linear()) return false;  // a limit: the step's Jacobian (0 where it clips)
    Complex h = gain_;
    for (size_t k = 0; k < fms_.size(); ++k)
      if (fms_[k].engaged) h *= cascades_[k].Response(f, rate);
    *g = {h};
    return true;
  }

 private:
  // Linear for the linearization: affine in input and states for the
  // switching's state of the moment (settled at the operating point).
  static Signature MakeSignature(const std::vector<Fm>& fms, int sections, bool linear) {
    Signature s;
    s.In("in").Out("out", "", Through::All);
    for (const Fm& m : fms)
      for (int j = 0; j < m.count; ++j) {
        const std::string name = fmt::format("FM{}.sec{}", m.fm, j + 1);
        s.State(name + ".x1").State(name + ".x2");
      }
    return s.Words(kWords * static_cast<int>(fms.size()))
        .Scratch(sections + static_cast<int>(fms.size()))
        .Linear(linear);
  }

  double offset_, gain_, limit_;
  ArenaArray<Fm> fms_;
  ArenaArray<Section> sections_;
  std::vector<Cascade> cascades_;
};

std::unique_ptr<Block> Switched(const Params& p, const BuildContext& c) {
  if (!p.Given("foton"))
    throw ParamError("available",
                     "available= switches the sections of a foton module: give foton=, "
                     "module= and sections=");
  const FotonModule module = ReadFotonModule(p, c);
  std::vector<int> available;
  if (p.Text("available") == "all") {
    for (int fm = 1; fm <= 10; ++fm)
      if (module.fms[fm - 1].defined) available.push_back(fm);
  } else {
    available = module.Parse(p, "available");
    std::sort(available.begin(), available.end());
  }
  for (const int fm : module.engaged)
    if (std::find(available.begin(), available.end(), fm) == available.end())
      throw ParamError("sections", fmt::format("FM{} is engaged but not in available=\"{}\"", fm,
                                               p.Text("available")));
  std::optional<long> ramp_steps;
  if (p.Given("ramp") && !p.Text("ramp").empty()) {
    const double t = p.Evaluate(p.Text("ramp"), "ramp");
    if (!std::isfinite(t) || t < 0)
      throw ParamError("ramp", fmt::format("the ramp time {:g} s must not be negative", t));
    if (t * c.rate > 1e9)
      throw ParamError("ramp", fmt::format("the ramp time {:g} s is over 1e9 samples", t));
    ramp_steps = std::max(1L, std::lround(t * c.rate));
  }
  std::vector<SwitchedBank::Fm> fms;
  std::vector<Section> sections;
  std::vector<Cascade> cascades;
  for (const int fm : available) {
    const FotonSection& s = module.fms[fm - 1];
    SwitchedBank::Fm m;
    m.fm = fm;
    m.first = static_cast<int>(sections.size());
    cascades.push_back(s.ToCascade());
    m.count = static_cast<int>(cascades.back().sections.size());
    sections.insert(sections.end(), cascades.back().sections.begin(),
                    cascades.back().sections.end());
    m.engaged = std::find(module.engaged.begin(), module.engaged.end(), fm) != module.engaged.end();
    const int input = s.type / 10, output = s.type % 10;
    if (input < 1 || input > 2 || output < 1 || output > 4)
      throw ParamError("available",
                       fmt::format("FM{} of '{}' (line {}) has switching type {}: this reads "
                                   "10·input (1 history kept, 2 zeroed) + output (1 at once, "
                                   "2 ramp, 3 input crossing, 4 zero crossing)",
                                   fm, module.path, s.line, s.type));
    m.keep_history = input == 1;
    if (ramp_steps) {
      m.output = 2;
      m.steps = *ramp_steps;
    } else {
      m.output = output;
      if (output == 2 && s.ramp > 1e9)
        throw ParamError("available",
                         fmt::format("FM{} of '{}' (line {}) ramps over {:g} samples: at most 1e9",
                                     fm, module.path, s.line, s.ramp));
      if (output == 2) m.steps = std::max(1L, std::lround(s.ramp));
      if (output == 3) m.tolerance = s.ramp;
      if (output >= 3) m.timeout = std::lround(s.timeout);
    }
    fms.push_back(m);
  }
  return std::make_unique<SwitchedBank>(std::move(fms), sections, p.Number("offset"),
                                        p.Number("gain"), p.Number("limit"), std::move(cascades));
}

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  if (p.Given("available") && !p.Text("available").empty()) return Switched(p, c);
  if (p.Given("ramp") && !p.Text("ramp").empty())
    throw ParamError("ramp", "ramp= applies to a module with available= (sections that switch)");
  return std::make_unique<Filter>(CascadeFromParams(p, c, false), p.Number("offset"),
                                  p.Number("gain"), p.Number("limit"));
}

}  // namespace

extern const PrimitiveType kFilterBank{
    "FilterBank", "CDS filter module: out = clamp(gain·F(in + offset), ±limit)", BankParams(),
    Build};

}  // namespace e2e
