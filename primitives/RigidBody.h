// RigidBody: the suspended mirror of the seed document, linear and small-angle
// (eqs. 26–34 with the forces of eqs. 69–71).
//
//   inputs   x_sp [m], yaw_sp [rad]        suspension point
//            F_x [N], tau_pitch, tau_yaw [N·m]   applied forces and torques
//   outputs  x [m], pitch [rad], yaw [rad]  (no feedthrough)
//   states   x, pitch, yaw, x_dot, pitch_dot, yaw_dot
//
//   ẍ + γx·ẋ + ωx²·x = ωx²·(x_sp + b·θ) + F_x/m                     eq. (69)
//   θ̈ + γθ·θ̇ + ωθ²·θ = ωθ²/(l + b)·(x − x_sp) + τ_pitch/I_pitch     eq. (70)
//   φ̈ + γφ·φ̇ + ωφ²·φ = ωφ²·φ_sp + τ_yaw/I_yaw                       eq. (71)
//
//   ωx² = g/l,  ωθ² = m·g·b·(l + b)/(I_pitch·l),  ωφ² = m·g·R1·R2/(I_yaw·l)
//                                                           eqs. (29)–(31)
//
// Discretized exactly for inputs held over each step (zero-order hold):
// X_{k+1} = Ad·X_k + Bd·U_k with [Ad Bd; 0 I] = exp([A B; 0 0]·dt).
#pragma once

#include <Eigen/Dense>

#include "engine/core/Catalogue.h"

namespace e2e {

struct MirrorParameters {
  double m, R, H, l, b, R1, R2;  // kg, m (Table 1 notation)
  double I_pitch, I_yaw;         // kg·m²
  double g = 9.81;
  double gamma_x = 0, gamma_pitch = 0, gamma_yaw = 0;  // 1/s

  // Tables 1 and 2; the moments of inertia from eq. (2).
  static MirrorParameters Preset(const std::string& name);  // "SOS" or "LOS"
  double omega_x2() const { return g / l; }
  double omega_pitch2() const { return m * g * b * (l + b) / (I_pitch * l); }
  double omega_yaw2() const { return m * g * R1 * R2 / (I_yaw * l); }
  // The continuous model dX/dt = A·X + B·U.
  Eigen::Matrix<double, 6, 6> A() const;
  Eigen::Matrix<double, 6, 5> B() const;
};

class RigidBody final : public Primitive<RigidBody> {
 public:
  using StateVector = Eigen::Matrix<double, 6, 1>;
  RigidBody(const MirrorParameters& p, double rate, const StateVector& initial);
  void Initialize(const Frame& f) const override;
  void Output(const Frame& f, Tick) const override;
  void Update(const Frame& f, Tick) const override;
  std::string Describe() const override;
  std::shared_ptr<const LaneKernel> Lanes(const std::vector<const Block*>& lanes,
                                          const LaneOptions& options) const override;

  const MirrorParameters& parameters() const { return p_; }
  const Eigen::Matrix<double, 6, 6>& Ad() const { return ad_; }
  const Eigen::Matrix<double, 6, 5>& Bd() const { return bd_; }

 private:
  Eigen::Matrix<double, 6, 6> ad_;  // first: what Update reads every step
  Eigen::Matrix<double, 6, 5> bd_;
  MirrorParameters p_;
  StateVector initial_;
};

}  // namespace e2e
