// The diagnosis' linear engine: every row's residual linearised at one point
// of parameter space in every parameter of the vocabulary (central
// differences), and the switch of every parameter-free effect as a column
// of its own. From per-fold Gram matrices of [J | r* | C], any subset of
// the vocabulary is fitted and cross-validated at a cost independent of the
// number of rows: r(u) ~ r* + J (u - u*) + C t.
//
// Fold fits are the least-squares solutions of minimum norm in u (in units
// of the effect scales, measured from zero): a direction the training rows
// do not constrain stays at zero instead of keeping what the held-out rows
// taught the all-rows fit.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "diagnose/residuals.hpp"

namespace boomtab::diag {

// A point of parameter space: the effects switched on and their free parameters.
struct Point {
  std::vector<std::string> model;
  std::vector<double> u;
};

struct Linearization {
  const FitData* d = nullptr;
  std::vector<std::string> vocab;  // the effects covered, in order (a mask bit each)
  Point at;                        // where the derivatives are taken
  std::vector<int> col0, ncol;     // per vocab effect: first column and count (0: a toggle)
  std::vector<int> toggle;         // per vocab effect: toggle column among C, or -1
  std::vector<bool> in_base;       // per vocab effect: switched on at the point
  int P = 0, F = 0;                // parameter columns, toggle columns
  Eigen::VectorXd ustar;           // P: each parameter's value at the point
  Eigen::MatrixXd X;               // 2n x (P + 1 + F), sigma units: [J | r* | C]
  std::vector<Vector2d> rstar;     // residuals (rad) at the point
  std::vector<std::vector<int>> folds;
  std::vector<int> fold_of;         // per row
  std::vector<Eigen::MatrixXd> Qf;  // per fold: X_f^T X_f
  Eigen::MatrixXd Q;                // all rows
  int dim() const { return P + 1 + F; }
};

// Residuals at `at` are computed unless `rstar` is given. Throws
// ConvergenceError if the model cannot be solved at the point.
Linearization linearize(const FitData& d, const Point& at, const std::vector<std::string>& vocab,
                        const std::vector<std::vector<int>>& folds,
                        const std::vector<Vector2d>* rstar = nullptr);

// One subset of the vocabulary (a bit per vocab effect) fitted by the linear model.
struct LinFit {
  unsigned mask = 0;
  std::vector<std::string> model;  // vocab order
  std::vector<double> u;           // free parameters, model order
  int k = 0;
  bool ok = false;  // physical (bounded parameters above -0.9)
  double chi2 = 0, bic = 0;
  bool with_cv = false;
  double ho_chi2 = 0;                       // sum over folds of held-out chi2 (fold fits)
  std::vector<std::vector<double>> fold_u;  // fold fits, model order
  Eigen::MatrixXd cov;   // k x k covariance of u (pseudo-inverse of the Gram matrix)
  Eigen::MatrixXd null;  // k x m: directions the rows do not constrain (cov has none there)
};

LinFit lin_fit(const Linearization& L, unsigned mask, bool with_cv = true);

// The full coefficient vector z (r = X z) of `mask` with free parameters u
// (model order).
Eigen::VectorXd lin_coeffs(const Linearization& L, unsigned mask, const std::vector<double>& u);

// Columns of the free parameters of `mask`, in model order.
std::vector<int> lin_columns(const Linearization& L, unsigned mask);

unsigned mask_of(const Linearization& L, const std::vector<std::string>& model);
std::vector<std::string> model_of(const Linearization& L, unsigned mask);

// Held-out residual of each row under the fold fit of `f` (sigma units,
// linear prediction) and its predictive covariance I + J C_fold J^T, with
// directions the training rows leave unconstrained removed from the test.
struct RowPrediction {
  Vector2d r = Vector2d::Zero();  // linear held-out residual, sigma units
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();  // weight: inverse of P on the tested part
  int dof = 2;
};
std::vector<RowPrediction> row_predictions(const Linearization& L, const LinFit& f);

// Symmetric pseudo-inverse with the null-space directions (eigenvalues below
// max(1e-6, 1e-12 x the largest)) returned apart.
void pinv_sym(const Eigen::MatrixXd& G, Eigen::MatrixXd& inv, Eigen::MatrixXd& null);

}  // namespace boomtab::diag
