// Linearization of a whole flattened diagram about its initial operating
// point (the initial state and the inputs of step 0) into a discrete-time
// state space over the named states of all blocks:
//
//   X_{k+1} = A·X_k + B·e_k,   y_k = C·X_k + D·e_k
//
// where e are excitations added at chosen inputs and y chosen outputs. Each
// block's Jacobians are taken from its own Output and Update: by unit
// differences for blocks that declare themselves linear (exact up to
// rounding), by small central differences otherwise. Sources (blocks without
// inputs) contribute their outputs' operating-point values only; their
// states are not part of X.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "engine/model/Model.h"

namespace e2e {

struct LinearModel {
  Eigen::MatrixXd A, B, C, D;
  std::vector<std::string> state_names;  // "BLOCK.STATE"
  double rate = 0;

  // H(f) = C (zI − A)⁻¹ B + D at z = e^{i2πf/rate}, for input j and output i.
  std::complex<double> Response(double f, int output = 0, int input = 0) const;
};

// `inputs`: each excitation is added at every primitive input of its list
// (a box input may feed several). `outputs`: signals to observe.
LinearModel Linearize(const Model& model,
                      const std::vector<std::vector<std::pair<int, int>>>& inputs,
                      const std::vector<SignalRef>& outputs);

// The transfer function from an excitation added at every primitive input of
// `input` to `output`, at each frequency (Hz), about the same operating point
// as Linearize. Not through (zI − A)⁻¹ of the whole diagram, whose dense
// solve loses digits for long cascades of sections near z = 1: each block's
// own transfer matrix is evaluated at z — exactly for blocks that give it (a
// filter's product of sections; a cavity's light about its steady state,
// its delays exact: Block::ResponseAt), from the block's small
// Jacobians otherwise —
// and the interconnection y = G(z)·(W·y + e) is solved for the signals y.
std::vector<std::complex<double>> FrequencyResponse(const Model& model,
                                                    const std::vector<std::pair<int, int>>& input,
                                                    SignalRef output,
                                                    const std::vector<double>& frequencies);

// FrequencyResponse for many calls on one model (a loop's crossings refined
// by bisection, a budget's noise sources): the operating point's Jacobians
// are taken once, when it is made. `model` must outlive it, unchanged.
class FrequencyResponder {
 public:
  explicit FrequencyResponder(const Model& model);
  ~FrequencyResponder();
  FrequencyResponder(const FrequencyResponder&) = delete;
  FrequencyResponder& operator=(const FrequencyResponder&) = delete;
  std::vector<std::complex<double>> operator()(const std::vector<std::pair<int, int>>& input,
                                               SignalRef output,
                                               const std::vector<double>& frequencies) const;

 private:
  struct Jacobians;
  const Model& model_;
  std::unique_ptr<const Jacobians> jac_;  // none for a multi-rate model (lifted per call)
};

// Every eigenvalue of A: z, the continuous-time s = rate·ln(z) (principal
// branch), and whether it is stable (|z| < 1 − 1e-12), marginal (|z| within
// 1e-12 of 1: an integrator, an undamped mode) or unstable. Sorted by |s|.
struct Eigenvalue {
  std::complex<double> z, s;
  enum Stability { kStable, kMarginal, kUnstable } stability;
};
std::vector<Eigenvalue> Eigenvalues(const LinearModel& lin);
// The worst: kUnstable if any is, else kMarginal if any is, else kStable.
Eigenvalue::Stability Stability(const std::vector<Eigenvalue>& eigenvalues);
const char* StabilityName(Eigenvalue::Stability s);

struct Mode {
  std::complex<double> s;  // continuous-time eigenvalue rate·ln(z), Im s > 0
  double f_hz, q, gamma;
  std::vector<std::complex<double>> vector;  // on state_names, largest component 1
  // How well s is known, relative: how far a perturbation of A the size of
  // rounding moves z, over |z − 1| — large where the rate puts a slow mode
  // within rounding of z = 1.
  double uncertainty = 0;
};

// The oscillating modes (one per conjugate pair), sorted by frequency; and
// the count of the other (real or fast) eigenvalues.
std::vector<Mode> OscillatingModes(const LinearModel& lin, int* other = nullptr);

}  // namespace e2e
