#include "adcs/control/sliding_mode.h"

#include <algorithm>

namespace adcs::control {

Eigen::Vector3d SwitchingFunction::operator()(const Eigen::Vector3d& S) const {
  if (kind == SwitchingKind::kSign) {
    return S.unaryExpr([](double s) { return static_cast<double>((s > 0.0) - (s < 0.0)); });
  }
  const double phi = boundary_layer;
  return S.unaryExpr([phi](double s) { return std::clamp(s / phi, -1.0, 1.0); });
}

LawTerms ComputeLawTerms(const ControlInput& in, const Reference& ref, const Eigen::Matrix3d& J_B,
                         SignConvention convention) {
  LawTerms t;
  if (convention == SignConvention::kConsistent) {
    const AttitudeError e = ComputeAttitudeError(in.q_IB, in.w_IB_B, ref.q_IR, ref.w_IR_B);
    t.q_e = e.q_e;
    t.w_e = e.w_e_radps;
    t.Q_e = ErrorKinematicsMatrix(e.q_e, e.q_e4);
    t.gyroscopic_nm = in.w_IB_B.cross(J_B * in.w_IB_B + in.h_w_B);
  } else {
    // Eq. (10): q_er = q_s⁻¹ ⊗ q_r; eq. (11): ω_e = ω_r − ω_s; eq. (17) as printed.
    const Eigen::Quaterniond q_er = ToEigen(in.q_IB).conjugate() * ToEigen(ref.q_IR);
    t.q_e = q_er.vec();
    t.w_e = ref.w_IR_B - in.w_IB_B;
    t.Q_e = ErrorKinematicsMatrix(t.q_e, q_er.w());
    t.gyroscopic_nm = t.w_e.cross(J_B * t.w_e + in.h_w_B);
  }
  return t;
}

Eigen::Vector3d WheelCommandFor(const Eigen::Vector3d& body_torque_demand_nm,
                                SignConvention convention) {
  return convention == SignConvention::kConsistent ? Eigen::Vector3d(-body_torque_demand_nm)
                                                   : body_torque_demand_nm;
}

Eigen::Vector3d PowerRateTerm(const Eigen::Vector3d& S, double alpha,
                              const SwitchingFunction& switching) {
  return S.array().abs().pow(alpha).matrix().cwiseProduct(switching(S));
}

}  // namespace adcs::control
