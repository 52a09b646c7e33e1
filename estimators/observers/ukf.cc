#include "estimators/observers/ukf.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

namespace mubench {

UkfObserver::UkfObserver(const KalmanOptions& o) : FilterObserver(o) {
  const double n = fx::kN;
  lambda_ = o.ukf_alpha * o.ukf_alpha * (n + o.ukf_kappa) - n;
  wm_[0] = lambda_ / (n + lambda_);
  wc_[0] = wm_[0] + (1 - o.ukf_alpha * o.ukf_alpha + o.ukf_beta);
  for (int i = 1; i <= 2 * fx::kN; ++i) wm_[i] = wc_[i] = 0.5 / (n + lambda_);
}

bool UkfObserver::SigmaPoints(std::array<FVec, 2 * fx::kN + 1>* pts, std::string* message) const {
  Eigen::LLT<FMat> llt((fx::kN + lambda_) * p_);
  if (llt.info() != Eigen::Success) {
    *message = "Cholesky of the covariance failed";
    return false;
  }
  const FMat L = llt.matrixL();
  (*pts)[0] = x_;
  for (int i = 0; i < fx::kN; ++i) {
    (*pts)[1 + i] = x_ + L.col(i);
    (*pts)[1 + fx::kN + i] = x_ - L.col(i);
  }
  return true;
}

bool UkfObserver::Predict(const FilterInputs& u, std::string* message) {
  std::array<FVec, 2 * fx::kN + 1> pts;
  if (!SigmaPoints(&pts, message)) return false;
  FVec mean = FVec::Zero();
  for (int i = 0; i <= 2 * fx::kN; ++i) {
    pts[i] = model_->f(pts[i], u);
    mean += wm_[i] * pts[i];
  }
  FMat cov = ProcessNoise(u.dt);
  for (int i = 0; i <= 2 * fx::kN; ++i) cov += wc_[i] * (pts[i] - mean) * (pts[i] - mean).transpose();
  x_ = mean;
  p_ = 0.5 * (cov + cov.transpose());
  return true;
}

bool UkfObserver::Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) {
  std::array<FVec, 2 * fx::kN + 1> pts;
  if (!SigmaPoints(&pts, message)) return false;
  std::array<int, fx::kM> idx{};
  int m = 0;
  for (int i = 0; i < fx::kM; ++i)
    if (mask[i]) idx[m++] = i;
  if (m == 0) return true;
  const MVec rv = MeasurementVariance();
  if (m == fx::kM) {
    // Every measurement present (the usual case): fixed sizes, no allocation.
    Eigen::Matrix<double, fx::kM, 2 * fx::kN + 1> Zf;
    MVec zmean = MVec::Zero();
    for (int k = 0; k <= 2 * fx::kN; ++k) {
      Zf.col(k) = model_->h(pts[k], u);
      zmean += wm_[k] * Zf.col(k);
    }
    Eigen::Matrix3d S = rv.asDiagonal();
    Eigen::Matrix<double, fx::kN, fx::kM> C = Eigen::Matrix<double, fx::kN, fx::kM>::Zero();
    for (int k = 0; k <= 2 * fx::kN; ++k) {
      const MVec dz = Zf.col(k) - zmean;
      S += wc_[k] * dz * dz.transpose();
      C += wc_[k] * (pts[k] - x_) * dz.transpose();
    }
    Eigen::LLT<Eigen::Matrix3d> llt(S);
    if (llt.info() != Eigen::Success) {
      *message = "innovation covariance not positive definite";
      return false;
    }
    const MVec y = z - zmean;
    Eigen::Matrix<double, fx::kN, fx::kM> K = llt.solve(C.transpose()).transpose();
    GateBiasGain(K);
    nis_ = y.dot(llt.solve(y));
    nis_dof_ = fx::kM;
    x_ += K * y;
    // P - K C' - C K' + K S K': for any gain (the gated one too); P - K S K' for the optimal one.
    const FMat KC = K.lazyProduct(C.transpose());
    p_ += (K * S).lazyProduct(K.transpose()) - KC - KC.transpose();
    p_ = 0.5 * (p_ + p_.transpose());
    return true;
  }
  Eigen::MatrixXd Z(m, 2 * fx::kN + 1);
  for (int k = 0; k <= 2 * fx::kN; ++k) {
    const MVec zk = model_->h(pts[k], u);
    for (int j = 0; j < m; ++j) Z(j, k) = zk(idx[j]);
  }
  Eigen::VectorXd zmean = Eigen::VectorXd::Zero(m);
  for (int k = 0; k <= 2 * fx::kN; ++k) zmean += wm_[k] * Z.col(k);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(fx::kN, m);
  for (int k = 0; k <= 2 * fx::kN; ++k) {
    const Eigen::VectorXd dz = Z.col(k) - zmean;
    S += wc_[k] * dz * dz.transpose();
    C += wc_[k] * (pts[k] - x_) * dz.transpose();
  }
  Eigen::VectorXd y(m);
  for (int j = 0; j < m; ++j) {
    S(j, j) += rv(idx[j]);
    y(j) = z(idx[j]) - zmean(j);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    *message = "innovation covariance not positive definite";
    return false;
  }
  Eigen::MatrixXd K = llt.solve(C.transpose()).transpose();
  GateBiasGain(K);
  nis_ = y.dot(llt.solve(y));
  nis_dof_ = m;
  x_ += K * y;
  const Eigen::MatrixXd KC = K * C.transpose();
  p_ += K * S * K.transpose() - KC - KC.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  return true;
}

}  // namespace mubench
