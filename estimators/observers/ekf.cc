#include "estimators/observers/ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

namespace mubench {

bool EkfObserver::Predict(const FilterInputs& u, std::string*) {
  const FMat F = model_->F(x_, u);
  x_ = model_->f(x_, u);
  // lazyProduct: coefficient-based 9x9 products (Eigen's blocked GEMM costs
  // more than it saves at this size).
  const FMat FP = F.lazyProduct(p_);
  p_ = FP.lazyProduct(F.transpose()) + ProcessNoise(u.dt);
  return true;
}

bool EkfObserver::Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) {
  const MVec zh = model_->h(x_, u);
  const HMat Hf = model_->H(x_, u);
  const MVec rv = MeasurementVariance();
  if (mask[0] && mask[1] && mask[2]) {
    // Every measurement present (the usual case): fixed sizes, no allocation.
    const Eigen::Matrix3d R = rv.asDiagonal();
    const Eigen::Matrix3d S = Hf * p_ * Hf.transpose() + R;
    Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
      *message = "innovation covariance not positive definite";
      return false;
    }
    const Eigen::Matrix<double, fx::kM, fx::kN> HP = Hf.lazyProduct(p_);
    Eigen::Matrix<double, fx::kN, fx::kM> K = ldlt.solve(HP).transpose();
    GateBiasGain(K);
    const MVec y = z - zh;
    nis_ = y.dot(ldlt.solve(y));
    nis_dof_ = fx::kM;
    x_ += K * y;
    // Joseph form (I - KH) P (I - KH)' + K R K', expanded as
    // P - K HP - (K HP)' + K S K': the same for any gain, at a third of the cost.
    const FMat KHP = K.lazyProduct(HP);
    p_ += (K * S).lazyProduct(K.transpose()) - KHP - KHP.transpose();
    p_ = 0.5 * (p_ + p_.transpose());
    return true;
  }
  // Keep only the measurements this sample has.
  int m = 0;
  Eigen::Matrix<double, fx::kM, fx::kN> H;
  Eigen::Matrix<double, fx::kM, 1> y, r;
  for (int i = 0; i < fx::kM; ++i)
    if (mask[i]) {
      H.row(m) = Hf.row(i);
      y(m) = z(i) - zh(i);
      r(m) = rv(i);
      ++m;
    }
  if (m == 0) return true;
  const Eigen::MatrixXd Hm = H.topRows(m);
  const Eigen::MatrixXd R = r.head(m).asDiagonal();
  const Eigen::MatrixXd S = Hm * p_ * Hm.transpose() + R;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    *message = "innovation covariance not positive definite";
    return false;
  }
  Eigen::MatrixXd K = ldlt.solve(Hm * p_).transpose();  // P H' S^-1 (S symmetric)
  GateBiasGain(K);
  const Eigen::VectorXd ym = y.head(m);
  nis_ = ym.dot(ldlt.solve(ym));
  nis_dof_ = m;
  x_ += K * ym;
  const FMat I_KH = FMat::Identity() - K * Hm;
  p_ = I_KH * p_ * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  return true;
}

}  // namespace mubench
