#include "engine/model/Continuous.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <numeric>

#include "engine/core/Body.h"
#include "engine/core/Continuous.h"
#include "engine/core/Error.h"
#include "engine/model/Replace.h"

namespace e2e {

namespace {

enum class Kind { kDiscrete, kContinuous, kAlgebraic };

Kind KindOf(const Block& b) {
  if (b.Continuous()) return Kind::kContinuous;
  const Signature& s = b.signature();
  if (s.states.empty() && s.words == 0 && s.scratch == 0 && !s.noise && !s.samples &&
      s.decimates == 0 && s.upsamples == 0 && !s.inputs.empty())
    return Kind::kAlgebraic;
  return Kind::kDiscrete;
}

// One member of a group as the group steps it.
struct Member {
  std::shared_ptr<const Block> block;
  bool continuous = false;
  int x = 0, nx = 0;  // its states in the group's x
  int u = 0, nu = 0;  // its inputs in the group's w and u
  int y = 0, ny = 0;  // its outputs in the group's y
  // Member input i: the group output that drives it, or -1 (from outside).
  std::vector<int> driver;
};

// What a group is made of: its signature and members, as Grouper::Make
// assembles them.
struct Assembly {
  Signature signature;
  std::vector<Member> members;  // in an order that evaluates a nonlinear group
  int nx = 0, nu = 0, ny = 0;
  bool linear = true;
};

constexpr int kMaxPorts = 256;  // inputs of one member

void InitializeMembers(const std::vector<Member>& members, const Frame& f) {
  for (const Member& m : members) {
    if (!m.continuous) continue;
    Frame own = f;
    own.x = f.x + m.x;
    m.block->Initialize(own);
  }
}

std::string DescribeGroup(const std::vector<Member>& members, int nx, const std::string& how) {
  int continuous = 0;
  for (const Member& m : members) continuous += m.continuous;
  return fmt::format("continuous group of {} blocks ({} with state, {} states), {}", members.size(),
                     continuous, nx, how);
}

// A linear group as one system before the hold:
//   dx/dt = a·x + b·w + e,   y = c·x + d·w + y0.
struct LinearAssembly {
  Eigen::MatrixXd a, b, c, d;
  Eigen::VectorXd e, y0;
};

// The members' matrices joined through the couplings u = w + G·y inside the
// group; a linear algebraic loop among them is solved.
LinearAssembly AssembleLinear(const std::vector<Member>& members, int nx, int nu, int ny) {
  Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(nx, nx), bc = Eigen::MatrixXd::Zero(nx, nu);
  Eigen::MatrixXd cc = Eigen::MatrixXd::Zero(ny, nx), dc = Eigen::MatrixXd::Zero(ny, nu);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(nu, ny);
  Eigen::VectorXd c0 = Eigen::VectorXd::Zero(ny);
  for (const Member& m : members) {
    for (int i = 0; i < m.nu; ++i)
      if (m.driver[i] >= 0) g(m.u + i, m.driver[i]) = 1;
    if (m.continuous) {
      const ContinuousForm& c = *m.block->Continuous();
      ac.block(m.x, m.x, m.nx, m.nx) = c.a;
      bc.block(m.x, m.u, m.nx, m.nu) = c.b;
      cc.block(m.y, m.x, m.ny, m.nx) = c.c;
      if (c.d.size()) dc.block(m.y, m.u, m.ny, m.nu) = c.d;
      continue;
    }
    // A linear block without state: its affine map from unit differences.
    std::vector<double> in(m.nu, 0.0), out(m.ny, 0.0);
    std::array<const double*, kMaxPorts> ptr;
    for (int i = 0; i < m.nu; ++i) ptr[i] = &in[i];
    Frame own{ptr.data(), out.data(), nullptr, nullptr, nullptr, 0};
    m.block->Output(own, {0, 0.0});
    for (int r = 0; r < m.ny; ++r) c0(m.y + r) = out[r];
    for (int i = 0; i < m.nu; ++i) {
      in[i] = 1;
      m.block->Output(own, {0, 0.0});
      for (int r = 0; r < m.ny; ++r) dc(m.y + r, m.u + i) = out[r] - c0(m.y + r);
      in[i] = 0;
    }
  }
  // u = w + G·y, y = Cc·x + Dc·u + c0  →  (I − G·Dc)·u = w + G·Cc·x + G·c0.
  const Eigen::MatrixXd l = Eigen::MatrixXd::Identity(nu, nu) - g * dc;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(l);
  if (nu > 0 && !lu.isInvertible())
    throw std::runtime_error(
        "the couplings inside it are a singular algebraic loop (no unique solution)");
  const Eigen::MatrixXd k = nu > 0 ? Eigen::MatrixXd(lu.inverse()) : Eigen::MatrixXd(0, 0);
  const Eigen::MatrixXd kg = k * g;
  LinearAssembly s;
  s.a = ac + bc * kg * cc;
  s.b = bc * k;
  s.e = bc * kg * c0;
  s.c = cc + dc * kg * cc;
  s.d = dc * k;
  s.y0 = c0 + dc * kg * c0;
  return s;
}

// A matrix's entries that are not zero, by rows, and their values appended
// to the constants: entries row[r] … row[r + 1] of col.
struct Pattern {
  std::vector<int> row, col;
  int first = 0;  // where its values start among the constants
};

Pattern PatternOf(const Eigen::MatrixXd& m, std::vector<double>* k) {
  Pattern p;
  p.first = static_cast<int>(k->size());
  p.row.push_back(0);
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (m(r, j) != 0) p.col.push_back(static_cast<int>(j)), k->push_back(m(r, j));
    p.row.push_back(static_cast<int>(p.col.size()));
  }
  return p;
}

// A linear group (see engine/model/Continuous.h): the exact hold of the
// whole, x⁺ = Ad·x + Bd·w + ed, y = C·x + D·w + y0, as a body. Its matrices
// are constants, only their entries that are not zero, so that instances of
// one box (the same couplings, other masses and lengths) batch as lanes;
// an input nothing drives (a coupling inside the group, an open port) adds
// nothing.
class LinearGroup final : public Bodied<LinearGroup> {
 public:
  LinearGroup(Assembly a, double dt)
      : Bodied(std::move(a.signature)),
        members_(std::move(a.members)),
        nx_(a.nx),
        nu_(a.nu),
        ny_(a.ny) {
    LinearAssembly s = AssembleLinear(members_, nx_, nu_, ny_);
    // Only the dependences the structure has (no rounding residue where an
    // output does not read an input).
    for (int r = 0; r < ny_; ++r)
      for (int j = 0; j < nu_; ++j)
        if (std::find(outputs()[r].reads.begin(), outputs()[r].reads.end(), j) ==
            outputs()[r].reads.end())
          s.d(r, j) = 0;
    const HeldStep held = ZeroOrderHold(s.a, s.b, dt, s.e, s.c);
    std::vector<double> k;
    SplitRows(held.ad, &k);
    bd_ = PatternOf(held.bd.transpose(), &k);  // by columns
    c_ = PatternOf(s.c, &k);
    d_ = PatternOf(s.d, &k);
    ed_ = static_cast<int>(k.size());
    k.insert(k.end(), held.ed.data(), held.ed.data() + nx_);
    y0_ = static_cast<int>(k.size());
    k.insert(k.end(), s.y0.data(), s.y0.data() + ny_);
    SetConstants(k);
  }

  void Initialize(const Frame& f) const override { InitializeMembers(members_, f); }

  template <class E>
  E2E_INLINE void Out(E& e) const {
    for (int r = 0; r < ny_; ++r) {
      if (!e.read(r)) continue;
      typename E::T v = e.k(y0_ + r);
      for (int i = c_.row[r]; i < c_.row[r + 1]; ++i) v = v + e.k(c_.first + i) * e.x(c_.col[i]);
      for (int i = d_.row[r]; i < d_.row[r + 1]; ++i)
        if (!e.open(d_.col[i])) v = v + e.k(d_.first + i) * e.in(d_.col[i]);
      e.out(r, v);
    }
  }
  // x⁺ formed in scratch (one value per state), then kept. Rows of Ad
  // with the same entries are taken four at a time (each state read once
  // for four sums); a row left over is summed in four interleaved parts, so
  // that its additions do not wait on one another. Bd is taken by columns,
  // only those of inputs that something drives.
  template <class E>
  E2E_INLINE void Next(E& e) const {
    using T = typename E::T;
    for (const Rows& q : quads_) {
      T a0{}, a1{}, a2{}, a3{};
      for (int i = q.begin, c = q.first; i < q.end; ++i, c += 4) {
        const T x = e.x(cols_[i]);
        a0 = a0 + e.k(c) * x;
        a1 = a1 + e.k(c + 1) * x;
        a2 = a2 + e.k(c + 2) * x;
        a3 = a3 + e.k(c + 3) * x;
      }
      e.set_scratch(q.row[0], e.k(ed_ + q.row[0]) + a0);
      e.set_scratch(q.row[1], e.k(ed_ + q.row[1]) + a1);
      e.set_scratch(q.row[2], e.k(ed_ + q.row[2]) + a2);
      e.set_scratch(q.row[3], e.k(ed_ + q.row[3]) + a3);
    }
    for (const Rows& q : singles_) {
      T part[4] = {T{}, T{}, T{}, T{}};
      int i = q.begin, c = q.first;
      for (; i + 4 <= q.end; i += 4, c += 4)
        for (int p = 0; p < 4; ++p) part[p] = part[p] + e.k(c + p) * e.x(cols_[i + p]);
      for (int p = 0; i < q.end; ++i, ++c, ++p) part[p] = part[p] + e.k(c) * e.x(cols_[i]);
      e.set_scratch(q.row[0], e.k(ed_ + q.row[0]) + ((part[0] + part[1]) + (part[2] + part[3])));
    }
    for (int j = 0; j < nu_; ++j) {
      if (e.open(j)) continue;
      const T w = e.in(j);
      for (int i = bd_.row[j]; i < bd_.row[j + 1]; ++i)
        e.set_scratch(bd_.col[i], e.scratch(bd_.col[i]) + e.k(bd_.first + i) * w);
    }
    for (int r = 0; r < nx_; ++r) e.set_x(r, e.scratch(r));
  }

  std::vector<long> Structure() const {
    std::vector<long> s{nx_, nu_, ny_};
    for (const std::vector<Rows>* list : {&quads_, &singles_})
      for (const Rows& q : *list)
        s.insert(s.end(), {q.row[0], q.row[1], q.row[2], q.row[3], q.begin, q.end});
    s.insert(s.end(), cols_.begin(), cols_.end());
    for (const Pattern* p : {&bd_, &c_, &d_}) {
      s.push_back(static_cast<long>(p->col.size()));
      s.insert(s.end(), p->row.begin(), p->row.end());
      s.insert(s.end(), p->col.begin(), p->col.end());
    }
    return s;
  }

  std::string Describe() const override {
    return DescribeGroup(members_, nx_, "linear: the exact zero-order hold of the whole");
  }

 private:
  std::vector<Member> members_;
  int nx_, nu_, ny_;
  // Ad's rows: four of one pattern (their entries' columns cols_[begin …
  // end), their values interleaved from constant `first` on; or one.
  struct Rows {
    int row[4] = {0, 0, 0, 0};
    int begin = 0, end = 0, first = 0;
  };

  void SplitRows(const Eigen::MatrixXd& ad, std::vector<double>* k) {
    std::map<std::vector<int>, std::vector<int>> by_pattern;
    for (int r = 0; r < nx_; ++r) {
      std::vector<int> cols;
      for (int j = 0; j < nx_; ++j)
        if (ad(r, j) != 0) cols.push_back(j);
      by_pattern[cols].push_back(r);
    }
    for (const auto& [cols, rows] : by_pattern)
      for (size_t at = 0; at < rows.size();) {
        const int n = rows.size() - at >= 4 ? 4 : 1;
        Rows q;
        for (int p = 0; p < n; ++p) q.row[p] = rows[at + p];
        q.begin = static_cast<int>(cols_.size());
        cols_.insert(cols_.end(), cols.begin(), cols.end());
        q.end = static_cast<int>(cols_.size());
        q.first = static_cast<int>(k->size());
        for (int j : cols)
          for (int p = 0; p < n; ++p) k->push_back(ad(q.row[p], j));
        (n == 4 ? quads_ : singles_).push_back(q);
        at += n;
      }
  }

  std::vector<Rows> quads_, singles_;
  std::vector<int> cols_;
  Pattern bd_, c_, d_;   // bd_ by columns: Bd's column j is its row j
  int ed_ = 0, y0_ = 0;  // where ed and y0 start among the constants
};

// A nonlinear group: its members evaluated in order, integrated by the
// classical Runge–Kutta over equal sub-steps of each step, inputs held.
class NonlinearGroup final : public Primitive<NonlinearGroup> {
 public:
  NonlinearGroup(Assembly a, double dt, const IntegratorSettings& integrator)
      : Primitive(std::move(a.signature)),
        members_(std::move(a.members)),
        nx_(a.nx),
        nu_(a.nu),
        ny_(a.ny),
        dt_(dt),
        substeps_(integrator.substeps) {}

  void Initialize(const Frame& f) const override { InitializeMembers(members_, f); }

  void Output(const Frame& f, Tick tick) const override {
    double* w = f.scratch;
    Gather(f, w);
    Evaluate(f.x, w, f.scratch + nu_, f.out, tick);
  }

  void Update(const Frame& f, Tick tick) const override {
    double* w = f.scratch;
    Gather(f, w);
    Eigen::Map<Eigen::VectorXd> x(f.x, nx_);
    double* u = w + nu_;
    double* y = u + nu_;
    double* k1 = y + ny_;
    double* k2 = k1 + nx_;
    double* k3 = k2 + nx_;
    double* k4 = k3 + nx_;
    double* xs = k4 + nx_;
    const double h = dt_ / substeps_;
    Eigen::Map<Eigen::VectorXd> v1(k1, nx_), v2(k2, nx_), v3(k3, nx_), v4(k4, nx_), vs(xs, nx_);
    for (int s = 0; s < substeps_; ++s) {
      Derivative(f.x, w, u, y, k1, tick);
      vs = x + 0.5 * h * v1;
      Derivative(xs, w, u, y, k2, tick);
      vs = x + 0.5 * h * v2;
      Derivative(xs, w, u, y, k3, tick);
      vs = x + h * v3;
      Derivative(xs, w, u, y, k4, tick);
      x += (h / 6) * (v1 + 2 * v2 + 2 * v3 + v4);
    }
  }

  std::string Describe() const override {
    return DescribeGroup(members_, nx_, fmt::format("nonlinear: rk4 with {} sub-steps", substeps_));
  }

 private:
  void Gather(const Frame& f, double* w) const {
    for (int j = 0; j < nu_; ++j) w[j] = *f.in[j];
  }

  // The members' outputs y and inputs u for the state x and outer inputs w,
  // members in order (each after the members it reads directly).
  void Evaluate(const double* x, const double* w, double* u, double* y, Tick tick) const {
    for (const Member& m : members_) {
      for (int i = 0; i < m.nu; ++i)
        u[m.u + i] = w[m.u + i] + (m.driver[i] >= 0 ? y[m.driver[i]] : 0.0);
      if (m.continuous) {
        const ContinuousForm& c = *m.block->Continuous();
        Eigen::Map<Eigen::VectorXd> ym(y + m.y, m.ny);
        ym.noalias() = c.c * Eigen::Map<const Eigen::VectorXd>(x + m.x, m.nx);
        if (c.d.size()) ym.noalias() += c.d * Eigen::Map<const Eigen::VectorXd>(u + m.u, m.nu);
        continue;
      }
      std::array<const double*, kMaxPorts> in;
      for (int i = 0; i < m.nu; ++i) in[i] = u + m.u + i;
      Frame own{in.data(), y + m.y, nullptr, nullptr, nullptr, 0};
      m.block->Output(own, tick);
    }
    // The inputs again, now that every output is known: a member's input
    // that it does not read directly may come from a member after it.
    for (const Member& m : members_)
      for (int i = 0; i < m.nu; ++i)
        if (m.driver[i] >= 0) u[m.u + i] = w[m.u + i] + y[m.driver[i]];
  }

  // dx/dt at x for w held.
  void Derivative(const double* x, const double* w, double* u, double* y, double* dx,
                  Tick tick) const {
    Evaluate(x, w, u, y, tick);
    for (const Member& m : members_) {
      if (!m.continuous) continue;
      const ContinuousForm& c = *m.block->Continuous();
      Eigen::Map<Eigen::VectorXd> d(dx + m.x, m.nx);
      d.noalias() = c.a * Eigen::Map<const Eigen::VectorXd>(x + m.x, m.nx);
      d.noalias() += c.b * Eigen::Map<const Eigen::VectorXd>(u + m.u, m.nu);
    }
  }

  std::vector<Member> members_;
  int nx_, nu_, ny_;
  double dt_;
  int substeps_;
};

class Grouper {
 public:
  explicit Grouper(Model& m) : m_(m), n_(static_cast<int>(m.blocks.size())) {}

  void Run() {
    Classify();
    std::vector<int> group = Components();
    std::map<int, std::vector<int>> members;
    for (int b = 0; b < n_; ++b)
      if (group[b] >= 0) members[group[b]].push_back(b);
    std::vector<Group> groups;
    for (auto& [root, list] : members) {
      bool internal = list.size() > 1;
      for (int b : list)
        for (const SignalRef& d : m_.blocks[b].drivers) internal |= d.connected() && d.block == b;
      if (!internal) continue;
      // A nonlinear group is evaluated member by member: an algebraic loop
      // in it is left to the scheduler, which names the cycle.
      bool linear = true;
      for (int b : list) linear &= kind_[b] == Kind::kContinuous || m_.blocks[b].block->linear();
      std::vector<int> order = linear ? list : EvaluationOrder(list);
      if (!order.empty()) groups.push_back({std::move(order), linear});
    }
    if (groups.empty()) return;
    Replace(groups);
  }

 private:
  void Classify() {
    kind_.resize(n_);
    for (int b = 0; b < n_; ++b) kind_[b] = KindOf(*m_.blocks[b].block);
    readers_.assign(n_, {});
    for (int v = 0; v < n_; ++v)
      for (const SignalRef& d : m_.blocks[v].drivers)
        if (d.connected() && m_.blocks[d.block].period == m_.blocks[v].period)
          readers_[d.block].push_back(v);
  }

  // Members: continuous blocks, and blocks without state on a path between
  // continuous blocks through blocks without state (one rate throughout);
  // joined by the connections between members. Returns a root per member
  // block, -1 for the others.
  std::vector<int> Components() {
    std::vector<char> from(n_, 0), to(n_, 0);
    std::vector<int> stack;
    for (int b = 0; b < n_; ++b)
      if (kind_[b] == Kind::kContinuous)
        for (int r : readers_[b])
          if (kind_[r] == Kind::kAlgebraic && !from[r]) from[r] = 1, stack.push_back(r);
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      for (int r : readers_[b])
        if (kind_[r] == Kind::kAlgebraic && !from[r]) from[r] = 1, stack.push_back(r);
    }
    auto drivers_of = [&](int v, auto visit) {
      for (const SignalRef& d : m_.blocks[v].drivers)
        if (d.connected() && m_.blocks[d.block].period == m_.blocks[v].period) visit(d.block);
    };
    for (int b = 0; b < n_; ++b)
      if (kind_[b] == Kind::kContinuous)
        drivers_of(b, [&](int d) {
          if (kind_[d] == Kind::kAlgebraic && !to[d]) to[d] = 1, stack.push_back(d);
        });
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      drivers_of(b, [&](int d) {
        if (kind_[d] == Kind::kAlgebraic && !to[d]) to[d] = 1, stack.push_back(d);
      });
    }
    member_.assign(n_, 0);
    for (int b = 0; b < n_; ++b) member_[b] = kind_[b] == Kind::kContinuous || (from[b] && to[b]);
    std::vector<int> parent(n_);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (int v = 0; v < n_; ++v) {
      if (!member_[v]) continue;
      for (const SignalRef& d : m_.blocks[v].drivers)
        if (d.connected() && member_[d.block] && m_.blocks[d.block].period == m_.blocks[v].period)
          parent[find(d.block)] = find(v);
    }
    std::vector<int> root(n_, -1);
    for (int b = 0; b < n_; ++b)
      if (member_[b]) root[b] = find(b);
    return root;
  }

  // Members in an order that evaluates them (each after the members whose
  // outputs it reads directly); empty when there is an algebraic loop.
  std::vector<int> EvaluationOrder(const std::vector<int>& list) const {
    std::map<int, int> at;
    for (size_t i = 0; i < list.size(); ++i) at[list[i]] = static_cast<int>(i);
    std::vector<int> pending(list.size(), 0);
    std::vector<std::vector<int>> next(list.size());
    for (size_t i = 0; i < list.size(); ++i) {
      const FlatBlock& fb = m_.blocks[list[i]];
      for (size_t k = 0; k < fb.drivers.size(); ++k) {
        const SignalRef d = fb.drivers[k];
        if (!d.connected() || !at.count(d.block) || !fb.block->ReadsDirectly(static_cast<int>(k)))
          continue;
        ++pending[i];
        next[at[d.block]].push_back(static_cast<int>(i));
      }
    }
    std::vector<int> order, ready;
    for (size_t i = 0; i < list.size(); ++i)
      if (!pending[i]) ready.push_back(static_cast<int>(i));
    while (!ready.empty()) {
      const int i = ready.front();
      ready.erase(ready.begin());
      order.push_back(list[i]);
      for (int j : next[i])
        if (--pending[j] == 0) ready.push_back(j);
    }
    if (order.size() != list.size()) order.clear();
    return order;
  }

  struct Group {
    std::vector<int> order;  // the members, in evaluation order
    bool linear;
  };

  void Replace(const std::vector<Group>& groups) {
    place_.assign(n_, Placement{});
    std::vector<FlatBlock> made;
    std::vector<ContinuousGroupInfo> infos;
    for (const Group& group : groups) {
      infos.emplace_back();
      made.push_back(Make(group, static_cast<int>(made.size()), &infos.back()));
    }
    ReplaceBlocks(m_, place_, std::move(made));
    m_.groups = std::move(infos);
  }

  // The block of one group, its members moved into it.
  FlatBlock Make(const Group& group, int gi, ContinuousGroupInfo* info) {
    const std::vector<int>& order = group.order;
    std::string prefix = CommonBox(m_.blocks[order[0]].path, m_.blocks[order[0]].path);
    for (int b : order) prefix = CommonBox(prefix + ".", m_.blocks[b].path);
    Assembly a;
    a.linear = group.linear;
    for (int b : order) {
      const Block& blk = *m_.blocks[b].block;
      place_[b] = {gi, a.ny, a.nu, a.nx};
      a.nx += static_cast<int>(blk.state_names().size());
      a.nu += static_cast<int>(blk.inputs().size());
      a.ny += static_cast<int>(blk.outputs().size());
    }
    FlatBlock fb;
    fb.path = prefix;
    fb.type = "ContinuousGroup";
    fb.where = m_.blocks[order[0]].where;
    fb.period = m_.blocks[order[0]].period;
    {
      std::vector<const FlatBlock*> members;
      for (int b : order) members.push_back(&m_.blocks[b]);
      fb.digest = JoinedDigest(members);
    }
    info->path = prefix;
    info->linear = group.linear;
    info->states = a.nx;
    for (int b : order) {
      info->members.push_back(m_.blocks[b].path);
      a.members.push_back(DeclareMember(b, gi, prefix, &a.signature, &fb));
    }
    DeclareOutputs(order, prefix, &a);
    for (size_t i = 0; i < order.size(); ++i)
      a.members[i].block = std::shared_ptr<const Block>(m_.blocks[order[i]].block.release());
    a.signature.Scratch(group.linear ? a.nx : 2 * a.nu + a.ny + 5 * a.nx);
    a.signature.Linear(group.linear);
    const double dt = static_cast<double>(fb.period) / m_.rate;
    try {
      if (group.linear)
        fb.block = std::make_unique<LinearGroup>(std::move(a), dt);
      else
        fb.block = std::make_unique<NonlinearGroup>(std::move(a), dt, m_.integrator);
    } catch (const std::runtime_error& e) {
      throw DiagramError(fb.where,
                         "the continuous group of " + Joined(info->members) + ": " + e.what());
    }
    return fb;
  }

  std::string Relative(int b, const std::string& prefix) const {
    const std::string& p = m_.blocks[b].path;
    return prefix.empty() ? p : p.substr(prefix.size() + 1);
  }

  // Member b of group gi: its inputs and states declared on the group (its
  // inputs driven from outside wired to the group block), and where it is.
  Member DeclareMember(int b, int gi, const std::string& prefix, Signature* s, FlatBlock* fb) {
    const FlatBlock& mb = m_.blocks[b];
    const Block& blk = *mb.block;
    const std::string rel = Relative(b, prefix);
    Member mem;
    mem.continuous = kind_[b] == Kind::kContinuous;
    mem.x = place_[b].x, mem.nx = static_cast<int>(blk.state_names().size());
    mem.u = place_[b].u, mem.nu = static_cast<int>(blk.inputs().size());
    mem.y = place_[b].y, mem.ny = static_cast<int>(blk.outputs().size());
    if (mem.nu > kMaxPorts)
      throw DiagramError(mb.where, fmt::format("'{}' has {} inputs; a member of a continuous "
                                               "group may have at most {}",
                                               mb.path, mem.nu, kMaxPorts));
    for (size_t i = 0; i < blk.inputs().size(); ++i) {
      const SignalRef d = mb.drivers[i];
      const bool inside = d.connected() && member_[d.block] && place_[d.block].group == gi;
      mem.driver.push_back(inside ? place_[d.block].y + d.port : -1);
      const PortSpec& in = blk.inputs()[i];
      s->In(rel + "." + in.name, in.unit, in.difference_step);
      s->inputs.back().optional = in.optional;
      s->inputs.back().coupled = inside;
      fb->drivers.push_back(inside ? SignalRef{} : d);
      fb->driver_where.push_back(mb.driver_where[i]);
    }
    for (size_t k = 0; k < blk.state_names().size(); ++k)
      s->State(rel + "." + blk.state_names()[k], blk.signature().state_steps[k]);
    return mem;
  }

  // The group's outputs, each reading directly the group inputs that reach
  // it through feedthrough inside the group.
  void DeclareOutputs(const std::vector<int>& order, const std::string& prefix, Assembly* a) const {
    std::vector<std::vector<char>> reads(a->ny, std::vector<char>(a->nu, 0));
    for (bool changed = true; changed;) {
      changed = false;
      for (size_t n = 0; n < order.size(); ++n) {
        const Block& blk = *m_.blocks[order[n]].block;
        const Member& mem = a->members[n];
        for (int o = 0; o < mem.ny; ++o)
          for (int i : blk.outputs()[o].reads) {
            std::vector<char>& row = reads[mem.y + o];
            auto mark = [&](int j) {
              if (!row[j]) row[j] = 1, changed = true;
            };
            mark(mem.u + i);
            if (mem.driver[i] >= 0)
              for (int j = 0; j < a->nu; ++j)
                if (reads[mem.driver[i]][j]) mark(j);
          }
      }
    }
    for (size_t n = 0; n < order.size(); ++n) {
      const Block& blk = *m_.blocks[order[n]].block;
      const Member& mem = a->members[n];
      for (int o = 0; o < mem.ny; ++o) {
        std::vector<int> list;
        for (int j = 0; j < a->nu; ++j)
          if (reads[mem.y + o][j]) list.push_back(j);
        a->signature.Out(Relative(order[n], prefix) + "." + blk.outputs()[o].name,
                         blk.outputs()[o].unit, std::move(list));
      }
    }
  }

  static std::string Joined(const std::vector<std::string>& items) {
    std::string s;
    for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
    return s;
  }

  Model& m_;
  const int n_;
  std::vector<Kind> kind_;
  std::vector<std::vector<int>> readers_;
  std::vector<char> member_;
  std::vector<Placement> place_;
};

}  // namespace

void FormContinuousGroups(Model& model) { Grouper(model).Run(); }

}  // namespace e2e
