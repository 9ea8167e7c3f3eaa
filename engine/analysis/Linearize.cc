#include "engine/analysis/Linearize.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "engine/core/Body.h"
#include "engine/core/Continuous.h"
#include "engine/run/Simulator.h"

namespace e2e {

namespace {

// One block's Jacobians at its operating point (x0, u0):
//   y = Cb·x + Db·u,   x⁺ = Ab·x + Bb·u   (about the operating point)
struct BlockJacobian {
  Eigen::MatrixXd A, B, C, D;
  std::vector<double> u0;  // the inputs about which
};

BlockJacobian Differentiate(const Block& block, const std::vector<double>& x0,
                            const std::vector<double>& u0, const std::vector<std::uint64_t>& w0,
                            Tick tick) {
  const int nx = static_cast<int>(x0.size()), nu = static_cast<int>(u0.size());
  const int ny = static_cast<int>(block.outputs().size());
  if (const BodyTable* body = block.body()) {
    // Written as a body: its exact Jacobians (engine/core/Body.h).
    const Jacobians d = body->jacobians(block, x0.data(), u0.data(), w0.data(), tick);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    return {Eigen::Map<const RowMajor>(d.a.data(), nx, nx),
            Eigen::Map<const RowMajor>(d.b.data(), nx, nu),
            Eigen::Map<const RowMajor>(d.c.data(), ny, nx),
            Eigen::Map<const RowMajor>(d.d.data(), ny, nu), u0};
  }
  BlockJacobian j{Eigen::MatrixXd::Zero(nx, nx), Eigen::MatrixXd::Zero(nx, nu),
                  Eigen::MatrixXd::Zero(ny, nx), Eigen::MatrixXd::Zero(ny, nu), u0};
  std::vector<double> x, u, y(ny), xn, scratch(block.signature().scratch + 1);
  std::vector<std::uint64_t> words;
  std::vector<const double*> in(nu);
  auto eval = [&](std::vector<double>& y_out, std::vector<double>& x_next) {
    for (int i = 0; i < nu; ++i) in[i] = &u[i];
    x_next = x;
    x_next.push_back(0);
    words = w0;
    words.push_back(0);
    const Frame f{in.data(), y_out.data(), x_next.data(), words.data(), scratch.data(), 0};
    block.Output(f, tick);
    block.Update(f, tick);
    x_next.pop_back();
  };
  const bool linear = block.linear();
  auto column = [&](bool is_state, int k) {
    double scale = is_state ? x0[k] : u0[k];
    const double own =
        is_state ? block.signature().state_steps[k] : block.inputs()[k].difference_step;
    const double h = linear ? 1.0 : own > 0 ? own : 1e-6 * std::max(1.0, std::fabs(scale));
    std::vector<double> yp(ny), ym(ny), xp, xm;
    x = x0, u = u0;
    (is_state ? x[k] : u[k]) += h;
    eval(yp, xp);
    x = x0, u = u0;
    (is_state ? x[k] : u[k]) -= h;
    eval(ym, xm);
    for (int r = 0; r < ny; ++r) (is_state ? j.C(r, k) : j.D(r, k)) = (yp[r] - ym[r]) / (2 * h);
    for (int r = 0; r < nx; ++r) (is_state ? j.A(r, k) : j.B(r, k)) = (xp[r] - xm[r]) / (2 * h);
  };
  for (int k = 0; k < nx; ++k) column(true, k);
  for (int k = 0; k < nu; ++k) column(false, k);
  return j;
}

// Every block's Jacobians about the operating point of step 0 (sources, which
// have no inputs, get none).
std::vector<BlockJacobian> OperatingJacobians(const Model& model) {
  Simulator sim(model);
  const RunState start = sim.Save();  // the initial state, before the outputs of step 0
  sim.ComputeOutputs();               // the operating point: step 0
  const Tick tick{0, 0.0};
  const int nb = static_cast<int>(model.blocks.size());
  std::vector<BlockJacobian> jac(nb);
  for (int b = 0; b < nb; ++b) {
    const FlatBlock& fb = model.blocks[b];
    const int nx = static_cast<int>(fb.block->state_names().size());
    const int nu = static_cast<int>(fb.block->inputs().size());
    if (nu == 0) continue;
    const int xo = sim.state_offset(b);
    std::vector<double> x0(start.x.begin() + xo, start.x.begin() + xo + nx);
    std::vector<double> u0(nu);
    for (int i = 0; i < nu; ++i)
      u0[i] = fb.drivers[i].connected() ? *sim.Signal(fb.drivers[i]) : 0.0;
    const auto wo = start.words.begin() + sim.word_offset(b);
    const Block& as = fb.block->SmallSignal() ? *fb.block->SmallSignal() : *fb.block;
    jac[b] = Differentiate(as, x0, u0, {wo, wo + as.signature().words}, tick);
  }
  return jac;
}

}  // namespace

namespace {

// A multi-rate diagram, step by step over its hyper-period (the least common
// multiple N of the blocks' periods): with the outputs of every block that
// runs slower than the diagram as states of their own (they hold between
// the block's steps), step k of the period is linear in the augmented state
// Z = (X, held outputs) and the excitations e:
//   Z_{k+1} = M_k·Z_k + N_k·e_k,   y_k = C_k·Z_k + D_k·e_k
// where a block off its step (k % P ≠ 0) keeps its state and outputs.
struct LiftedSteps {
  long period = 1;
  std::vector<std::string> names;  // of Z
  std::vector<Eigen::MatrixXd> M, N, C, D;
};

long Lcm(long a, long b) { return a / std::gcd(a, b) * b; }

// The rows of one step k of the lifted model: every signal, then the next
// Z, as rows over (Z, e).
struct StepRows {
  const Model& model;
  const std::vector<std::vector<std::pair<int, int>>>& inputs;
  const std::vector<int>&x_at, &h_at;
  const std::vector<BlockJacobian>& jac;
  int n, ne;
  std::vector<std::vector<Eigen::RowVectorXd>> sig;

  // Input i of block b: its driver's row, plus the excitations added there.
  Eigen::RowVectorXd InputRow(int b, int i) const {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n + ne);
    const SignalRef d = model.blocks[b].drivers[i];
    if (d.connected() && !sig[d.block].empty()) row = sig[d.block][d.port];
    for (int e = 0; e < ne; ++e)
      for (const auto& [eb, ei] : inputs[e])
        if (eb == b && ei == i) row(n + e) += 1;
    return row;
  }

  // Every signal in execution order; a block off its step holds its outputs.
  // Twice: an output that no block or probe reads may come before the
  // drivers of the inputs it reads (engine/model/Scheduler.h), and is right
  // only once they are known; the outputs that are read are the same both
  // times.
  void Signals(long k) {
    sig.assign(model.blocks.size(), {});
    for (int pass = 0; pass < 2; ++pass) SignalsInOrder(k);
  }

  void SignalsInOrder(long k) {
    for (int b : model.order) {
      const FlatBlock& fb = model.blocks[b];
      const int nx = static_cast<int>(fb.block->state_names().size());
      const int nu = static_cast<int>(fb.block->inputs().size());
      const int ny = static_cast<int>(fb.block->outputs().size());
      sig[b].assign(ny, Eigen::RowVectorXd::Zero(n + ne));
      if (nu == 0) continue;
      if (k % fb.period != 0) {
        for (int r = 0; r < ny; ++r) sig[b][r](h_at[b] + r) = 1;
        continue;
      }
      for (int r = 0; r < ny; ++r) {
        for (int c = 0; c < nx; ++c) sig[b][r](x_at[b] + c) += jac[b].C(r, c);
        if (fb.block->HasFeedthrough())
          for (int i = 0; i < nu; ++i)
            if (jac[b].D(r, i) != 0) sig[b][r] += jac[b].D(r, i) * InputRow(b, i);
      }
    }
  }

  // The next Z: states stepped (or kept, off their step), outputs held.
  Eigen::MatrixXd Next(long k) const {
    Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n + ne);
    for (int b = 0; b < static_cast<int>(model.blocks.size()); ++b) {
      const FlatBlock& fb = model.blocks[b];
      const int nx = static_cast<int>(fb.block->state_names().size());
      const int nu = static_cast<int>(fb.block->inputs().size());
      if (nu == 0) continue;
      const bool on = k % fb.period == 0;
      for (int c = 0; c < nx; ++c) {
        if (!on) {
          next(x_at[b] + c, x_at[b] + c) = 1;
          continue;
        }
        for (int j = 0; j < nx; ++j) next(x_at[b] + c, x_at[b] + j) += jac[b].A(c, j);
        for (int i = 0; i < nu; ++i)
          if (jac[b].B(c, i) != 0) next.row(x_at[b] + c) += jac[b].B(c, i) * InputRow(b, i);
      }
      if (h_at[b] >= 0)
        for (size_t r = 0; r < fb.block->outputs().size(); ++r) next.row(h_at[b] + r) = sig[b][r];
    }
    return next;
  }
};

LiftedSteps Lift(const Model& model, const std::vector<std::vector<std::pair<int, int>>>& inputs,
                 const std::vector<SignalRef>& outputs) {
  const int nb = static_cast<int>(model.blocks.size());
  LiftedSteps l;
  for (const FlatBlock& fb : model.blocks) {
    l.period = Lcm(l.period, fb.period);
    if (l.period > 1000000)
      throw std::invalid_argument("the blocks' rates have a common period of more than 10^6 steps");
  }
  std::vector<int> x_at(nb, 0), h_at(nb, -1);
  int n = 0;
  for (int b = 0; b < nb; ++b) {
    const FlatBlock& fb = model.blocks[b];
    x_at[b] = n;
    if (fb.block->inputs().empty()) continue;
    for (const auto& s : fb.block->state_names()) l.names.push_back(Dotted(fb.path, s)), ++n;
  }
  // Every matrix of the linearization is dense: bounded before any is
  // made (light held on a long loop's grid is millions of states).
  constexpr int kMaxStates = 10000;
  if (n > kMaxStates)
    throw std::invalid_argument(fmt::format(
        "the diagram has {} states, more than the {} a linearization holds (its matrices are "
        "dense: {:.3g} GB each)",
        n, kMaxStates, 8e-9 * static_cast<double>(n) * static_cast<double>(n)));
  for (int b = 0; b < nb; ++b) {
    const FlatBlock& fb = model.blocks[b];
    if (fb.period == 1 || fb.block->inputs().empty()) continue;
    h_at[b] = n;
    for (const auto& o : fb.block->outputs())
      l.names.push_back(Dotted(fb.path, o.name) + "(held)"), ++n;
  }
  const int ne = static_cast<int>(inputs.size());
  std::vector<BlockJacobian> jac = OperatingJacobians(model);
  for (long k = 0; k < l.period; ++k) {
    // An Upsample's zero padding depends on its step: its Jacobians at this one.
    for (int b = 0; b < nb; ++b) {
      const FlatBlock& fb = model.blocks[b];
      if (fb.block->signature().upsamples == 0 || k % fb.period != 0) continue;
      const std::vector<double> x0(fb.block->state_names().size(), 0.0),
          u0(fb.block->inputs().size(), 0.0);
      jac[b] = Differentiate(*fb.block, x0, u0, {}, {k / fb.period, k / model.rate});
    }
    StepRows rows{model, inputs, x_at, h_at, jac, n, ne, {}};
    rows.Signals(k);
    const Eigen::MatrixXd next = rows.Next(k);
    l.M.push_back(next.leftCols(n));
    l.N.push_back(next.rightCols(ne));
    Eigen::MatrixXd cy(outputs.size(), n), dy(outputs.size(), ne);
    for (size_t o = 0; o < outputs.size(); ++o) {
      const Eigen::RowVectorXd& row = rows.sig[outputs[o].block][outputs[o].port];
      cy.row(o) = row.leftCols(n);
      dy.row(o) = row.rightCols(ne);
    }
    l.C.push_back(cy);
    l.D.push_back(dy);
  }
  return l;
}

bool Multirate(const Model& model) {
  for (const FlatBlock& fb : model.blocks)
    if (fb.period != 1 || fb.block->signature().upsamples > 0) return true;
  return false;
}

// The lifted model over one period, at rate/N: A = M_{N−1}⋯M_0, the
// excitation held over the period, y sampled at its first step.
LinearModel LiftedModel(const Model& model, const LiftedSteps& l) {
  LinearModel lin;
  lin.rate = model.rate / static_cast<double>(l.period);
  lin.state_names = l.names;
  lin.A = l.M[0];
  lin.B = l.N[0];
  for (long k = 1; k < l.period; ++k) {
    lin.A = l.M[k] * lin.A;
    lin.B = l.M[k] * lin.B + l.N[k];
  }
  lin.C = l.C[0];
  lin.D = l.D[0];
  return lin;
}

}  // namespace

std::complex<double> LinearModel::Response(double f, int output, int input) const {
  using Cx = std::complex<double>;
  const Cx z = std::exp(Cx(0, 2 * M_PI * f / rate));
  const int n = static_cast<int>(A.rows());
  if (n == 0) return D(output, input);
  Eigen::MatrixXcd m = -A.cast<Cx>();
  m.diagonal().array() += z;
  const Eigen::VectorXcd v = m.partialPivLu().solve(B.col(input).cast<Cx>());
  return (C.row(output).cast<Cx>() * v)(0) + D(output, input);
}

// A diagram at one rate is the lifted model of one step (period 1).
LinearModel Linearize(const Model& model,
                      const std::vector<std::vector<std::pair<int, int>>>& inputs,
                      const std::vector<SignalRef>& outputs) {
  return LiftedModel(model, Lift(model, inputs, outputs));
}

std::vector<Mode> OscillatingModes(const LinearModel& lin, int* other) {
  std::vector<Mode> modes;
  int rest = 0;
  if (lin.A.rows() == 0) {
    if (other) *other = 0;
    return modes;
  }
  Eigen::MatrixXd balanced = lin.A;
  const Eigen::VectorXd scale = Balance(balanced);
  Eigen::EigenSolver<Eigen::MatrixXd> es(balanced);
  // How far rounding moves each eigenvalue, measured: the eigenvalues again
  // after a random perturbation the size of the solver's own rounding
  // (ε·‖A‖, fixed seed), each matched to its nearest. (The first-order
  // bound through the left eigenvectors would refuse every diagram of
  // identical suspensions: their repeated modes have no well-defined
  // eigenvectors, though the eigenvalues are well defined.)
  const Eigen::Index n = balanced.rows();
  Eigen::MatrixXd moved = balanced;
  {
    std::mt19937_64 random(20261225);
    std::normal_distribution<double> normal;
    const double size = std::numeric_limits<double>::epsilon() * balanced.norm() /
                        std::sqrt(static_cast<double>(n));
    for (Eigen::Index c = 0; c < n; ++c)
      for (Eigen::Index r = 0; r < n; ++r) moved(r, c) += size * normal(random);
  }
  const Eigen::VectorXcd shifted = Eigen::EigenSolver<Eigen::MatrixXd>(moved, false).eigenvalues();
  for (int j = 0; j < lin.A.rows(); ++j) {
    const std::complex<double> z = es.eigenvalues()(j);
    // A pair shows up twice; keep the upper half. Roots at z = 0 (delays,
    // padding) or on the negative real axis have no continuous meaning.
    const double tiny = 1e-14 * std::max(1.0, std::abs(z));
    if (z.imag() < -tiny) continue;  // the conjugate of a mode kept below
    if (z.imag() <= tiny) {
      ++rest;
      continue;
    }
    Mode m;
    m.s = std::log(z) * lin.rate;
    // A double real pole (critical damping, Q = ½) comes out of the
    // eigen-solver as a pair split by rounding (by ~√ε): not an oscillation.
    if (m.s.imag() <= 1e-4 * std::abs(m.s)) {
      rest += 2;
      continue;
    }
    m.f_hz = std::abs(m.s) / (2 * M_PI);
    m.gamma = -m.s.real();
    // A damping rate within the rounding of the eigenvalues (|z| = 1 to
    // about 1e-11 relative) is none: the mode is undamped, Q infinite, not
    // a huge Q of either sign.
    if (std::fabs(m.gamma) < 1e-11 * lin.rate) m.gamma = 0;
    m.q = m.gamma != 0 ? std::abs(m.s) / (2 * m.gamma) : INFINITY;
    const double shift = (shifted.array() - z).abs().minCoeff();
    m.uncertainty = shift / std::abs(z - std::complex<double>(1));
    if (!std::isfinite(m.uncertainty)) m.uncertainty = INFINITY;
    const Eigen::VectorXcd v =
        scale.cast<std::complex<double>>().asDiagonal() * es.eigenvectors().col(j);
    int big = 0;
    v.cwiseAbs().maxCoeff(&big);
    for (int k = 0; k < v.size(); ++k) m.vector.push_back(v(k) / v(big));
    modes.push_back(std::move(m));
  }
  std::sort(modes.begin(), modes.end(),
            [](const Mode& a, const Mode& b) { return a.f_hz < b.f_hz; });
  if (other) *other = rest;
  return modes;
}

}  // namespace e2e

namespace e2e {

namespace {

// The response at the excitation's own frequency of the periodic steady
// state of a multi-rate diagram (what a stepped-sine measurement
// demodulates): with e_k = e^{iωk}, Z_k = e^{iωk}·ζ_k where
// ζ_{k+1} = e^{−iω}(M_k ζ_k + N_k) and ζ_N = ζ_0, and
// H = (1/N) Σ_k (C_k ζ_k + D_k) — over the output block's own steps only
// when it runs slower (P/N Σ_{k % P = 0}). The other harmonics (ω + 2πm/N, the images
// the slow rates make) are not part of H.
std::vector<std::complex<double>> HarmonicResponse(const Model& model,
                                                   const std::vector<std::pair<int, int>>& input,
                                                   SignalRef output,
                                                   const std::vector<double>& frequencies) {
  using Cx = std::complex<double>;
  const LiftedSteps l = Lift(model, {input}, {output});
  const long every = model.blocks[output.block].period;
  const int n = static_cast<int>(l.names.size());
  // Φ balanced (D⁻¹ΦD, powers of two): its states span counts to
  // nanometres, and the periodic solve below would lose digits to it.
  Eigen::MatrixXd real_phi = Eigen::MatrixXd::Identity(n, n);
  for (long k = 0; k < l.period; ++k) real_phi = l.M[k] * real_phi;
  const Eigen::VectorXd scale = n ? Balance(real_phi) : Eigen::VectorXd();
  const Eigen::MatrixXcd phi = real_phi.cast<Cx>();
  std::vector<Cx> h;
  for (const double f : frequencies) {
    const Cx turn = std::exp(Cx(0, -2 * M_PI * f / model.rate));
    Eigen::VectorXcd zeta = Eigen::VectorXcd::Zero(n);
    for (long k = 0; k < l.period; ++k)
      zeta = turn * (l.M[k].cast<Cx>() * zeta + l.N[k].col(0).cast<Cx>());
    const Cx all = std::pow(turn, static_cast<double>(l.period));
    Eigen::MatrixXcd lhs = -all * phi;
    lhs.diagonal().array() += 1.0;
    if (n) {
      const Eigen::VectorXcd scaled = zeta.cwiseQuotient(scale.cast<Cx>());
      zeta = Eigen::VectorXcd(lhs.partialPivLu().solve(scaled)).cwiseProduct(scale.cast<Cx>());
    }
    // A slow output is read at its own steps (as a measurement in its own
    // real-time model reads it), not as the held signal between them.
    Cx sum = 0;
    for (long k = 0; k < l.period; ++k) {
      if (k % every == 0) sum += (l.C[k].row(0).cast<Cx>() * zeta)(0) + l.D[k](0, 0);
      zeta = turn * (l.M[k].cast<Cx>() * zeta + l.N[k].col(0).cast<Cx>());
    }
    h.push_back(sum * static_cast<double>(every) / static_cast<double>(l.period));
  }
  return h;
}

}  // namespace

struct FrequencyResponder::Jacobians {
  std::vector<BlockJacobian> blocks;
};

FrequencyResponder::FrequencyResponder(const Model& model) : model_(model) {
  if (!Multirate(model))
    jac_ = std::make_unique<const Jacobians>(Jacobians{OperatingJacobians(model)});
}

FrequencyResponder::~FrequencyResponder() = default;

std::vector<std::complex<double>> FrequencyResponse(const Model& model,
                                                    const std::vector<std::pair<int, int>>& input,
                                                    SignalRef output,
                                                    const std::vector<double>& frequencies) {
  return FrequencyResponder(model)(input, output, frequencies);
}

std::vector<std::complex<double>> FrequencyResponder::operator()(
    const std::vector<std::pair<int, int>>& input, SignalRef output,
    const std::vector<double>& frequencies) const {
  using Cx = std::complex<double>;
  const Model& model = model_;
  if (!jac_) return HarmonicResponse(model, input, output, frequencies);
  const std::vector<BlockJacobian>& jac = jac_->blocks;
  const int nb = static_cast<int>(model.blocks.size());
  // One unknown per output port of every block: y = G(z)·u, u = wiring·y + excitation.
  std::vector<int> out_offset(nb);
  int n = 0;
  for (int b = 0; b < nb; ++b) {
    out_offset[b] = n;
    n += static_cast<int>(model.blocks[b].block->outputs().size());
  }
  std::vector<Cx> h;
  std::vector<Cx> exact;
  for (const double f : frequencies) {
    const Cx z = std::exp(Cx(0, 2 * M_PI * f / model.rate));
    Eigen::MatrixXcd m = Eigen::MatrixXcd::Identity(n, n);
    Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n);
    for (int b = 0; b < nb; ++b) {
      const FlatBlock& fb = model.blocks[b];
      const int nu = static_cast<int>(fb.block->inputs().size());
      const int ny = static_cast<int>(fb.block->outputs().size());
      if (nu == 0) continue;  // a source: its outputs do not move
      // The block's own transfer matrix at z: exact where the block gives it
      // (a filter's sections; a cavity's light, its delays exact, about its
      // steady state), else from its Jacobians.
      Eigen::MatrixXcd g(ny, nu);
      if (fb.block->ResponseAt(f, model.rate, jac[b].u0.data(), &exact)) {
        for (int r = 0; r < ny; ++r)
          for (int c = 0; c < nu; ++c) g(r, c) = exact[r * nu + c];
      } else {
        const BlockJacobian& j = jac[b];
        g = j.D.cast<Cx>();
        if (j.A.rows() > 0) {
          // Solved balanced (D⁻¹·A·D, C·D, D⁻¹·B): a companion form's
          // stop band keeps its digits.
          Eigen::MatrixXd a = j.A;
          const Eigen::VectorXd d = Balance(a, j.C.cwiseAbs().colwise().sum().transpose());
          Eigen::MatrixXcd zi = -a.cast<Cx>();
          zi.diagonal().array() += z;
          const Eigen::MatrixXd bb = d.cwiseInverse().asDiagonal() * j.B;
          const Eigen::MatrixXd cc = j.C * d.asDiagonal();
          g += cc.cast<Cx>() * zi.partialPivLu().solve(bb.cast<Cx>());
        }
      }
      for (int c = 0; c < nu; ++c) {
        const SignalRef d = fb.drivers[c];
        double excited = 0;
        for (const auto& [eb, ei] : input) excited += eb == b && ei == c;
        for (int r = 0; r < ny; ++r) {
          if (d.connected()) m(out_offset[b] + r, out_offset[d.block] + d.port) -= g(r, c);
          rhs(out_offset[b] + r) += g(r, c) * excited;
        }
      }
    }
    const Eigen::VectorXcd y = m.partialPivLu().solve(rhs);
    h.push_back(y(out_offset[output.block] + output.port));
  }
  return h;
}

std::vector<Eigenvalue> Eigenvalues(const LinearModel& lin) {
  std::vector<Eigenvalue> out;
  if (lin.A.rows() == 0) return out;
  Eigen::MatrixXd balanced = lin.A;
  Balance(balanced);
  const Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(balanced, false).eigenvalues();
  for (int i = 0; i < z.size(); ++i) {
    Eigenvalue e;
    e.z = z(i);
    e.s = std::abs(e.z) > 0 ? lin.rate * std::log(e.z)
                            : std::complex<double>(-std::numeric_limits<double>::infinity(), 0);
    const double r = std::abs(e.z);
    e.stability = r < 1 - 1e-12    ? Eigenvalue::kStable
                  : r <= 1 + 1e-12 ? Eigenvalue::kMarginal
                                   : Eigenvalue::kUnstable;
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const Eigenvalue& a, const Eigenvalue& b) {
    return std::abs(a.s) < std::abs(b.s);
  });
  return out;
}

Eigenvalue::Stability Stability(const std::vector<Eigenvalue>& eigenvalues) {
  Eigenvalue::Stability worst = Eigenvalue::kStable;
  for (const Eigenvalue& e : eigenvalues) worst = std::max(worst, e.stability);
  return worst;
}

const char* StabilityName(Eigenvalue::Stability s) {
  return s == Eigenvalue::kStable ? "stable" : s == Eigenvalue::kMarginal ? "marginal" : "unstable";
}

}  // namespace e2e
