// Two booms at once: the break locations (X_i, X_j) of a pair of booms from
// the MPA shift (one observation after the event) or from a sequence (the
// MPA after each of two events, boom i first).  The forward model is the
// full nested fixed point (solve()), or the tables' pair sections through
// the library (bt_pair_tilt): the interaction of two short booms is not
// additive.  For one observation on tables the library's own
// bt_locate_pair is this method in C (pair_library.hpp); a sequence's
// search runs here on the library's tilts (README, "Break location").
//
// Likelihood: residual r = s - d(X_i, X_j) with s the observed OCS tilt
// shifts, covariance C = C0 + fuel_sigma^2 g g^T (C0: MPA noise of the 2 or
// 3 observations, correlated through the shared "before", plus the model
// sigma; g = dd/dfuel from the model at fuel +- fuel_step), so the fuel is
// marginalised, not profiled.  -2 ln L = r^T C^-1 r + ln(det C / det C0),
// the same constant as bt_locate's, so evidences can be compared.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "locate/table_set.hpp"
#include "model/solver.hpp"

namespace boomtab {

using Eigen::Vector2d;

struct PairHypothesis {
  int first = 0, second = 1;  // 0-based booms; in a sequence `first` broke first
  BoomMode mode_first = BoomMode::Severed, mode_second = BoomMode::Severed;
};

// All (i, j, mode_i, mode_j): unordered pairs (i < j) for one observation,
// ordered pairs (i != j) for a sequence.  `only` (if >= 0 both) restricts to
// that pair of booms.
std::vector<PairHypothesis> pair_hypotheses(int n_booms, bool sequence, int only_i = -1,
                                            int only_j = -1);

struct TwoBoomObservation {
  Vector3d before = Vector3d::UnitZ();
  std::vector<Vector3d> after;  // 1: one event; 2: a sequence of two events
};

struct TwoBoomOptions {
  double sigma_rad = 1.7453292519943295e-5;  // MPA 1-sigma per axis per observation
  double model_sigma_rad = 0;                // extra 1-sigma per axis of each shift
  double fuel = 0.3, fuel_sigma = 0, fuel_step = 0.01;
  double dchi2 = 11.829158;             // 99.73 % likelihood-ratio level, 2 dof
  double identifiable_extent = 0.1;     // weak-axis 3-sigma half-extent / shorter boom length
  int main_cells = 24, part_cells = 4;  // coarse grid: cells per main wire / other part
  int curve_refine = 3;                 // curve samples per coarse cell
  int max_starts = 8;                   // grid minima refined by Ceres
  int threads = 0;                      // hypotheses in parallel (0: one per core, at most 8)
};

struct PairSolution {
  Vector2d x_m = Vector2d::Zero();
  double neg2ll = 0, chi2 = 0;
};

struct CurvePoint {
  double xi = 0, xj = 0, neg2ll = 0;
};

struct PairResult {
  PairHypothesis h;
  Vector2d x_m = Vector2d::Zero(), f_b = Vector2d::Zero();  // maximum likelihood
  double chi2_min = 0, neg2ll_min = 0;
  Eigen::Matrix2d fisher = Eigen::Matrix2d::Zero();  // J^T C^-1 J at x_m, 1/m^2
  Vector2d eigenvalues = Vector2d::Zero();           // ascending
  Eigen::Matrix2d eigenvectors = Eigen::Matrix2d::Identity();
  int rank = 0;
  double condition = 0;                 // largest / smallest eigenvalue (inf at rank < 2)
  Vector2d sigma_m = Vector2d::Zero();  // sqrt(diag F^-1) (inf at rank < 2)
  double correlation = 0;
  double weak_extent_m = 0;  // 3-sigma half-extent along the weak eigenvector
  Eigen::Matrix2d interval_m = Eigen::Matrix2d::Zero();  // rows i, j: [lo, hi], Fisher, clipped
  bool identifiable = false;
  std::vector<PairSolution> solutions;  // distinct minima inside the 3-sigma set, best first
  std::vector<CurvePoint> curve;        // the 3-sigma set sampled as the profile along the weak
                                        // axis (a curve when not identifiable), by u ascending
  bool curve_along_first = true;        // curve parameterised by X_i (else X_j)
  double log_evidence = 0;              // ln (1/(L_i L_j)) int int L dX_i dX_j
  double probability = 0;               // among the hypotheses of one call
  int evaluations = 0;                  // grid/profile likelihood evaluations (not Ceres')
};

// The forward model of one hypothesis: the predicted OCS tilt shifts d (2,
// or 4 for a sequence: after the first event, then after both) at (xi, xj)
// and their fuel slope g, with the fuel handled as the model or the tables
// do.  Two kinds: the full model (ModelForward) and the tables through the
// library's per-observation pieces (TableForward).
class PairForward {
 public:
  virtual ~PairForward() = default;
  // Throws if there is no prediction at (xi, xj) (the model does not converge).
  virtual void predict(double xi, double xj, Eigen::VectorXd& d, Eigen::VectorXd* g) const = 0;
  // Part boundaries of boom a (0: `first`, 1: `second`), 0 to its length.
  virtual const std::vector<double>& boundaries(int a) const = 0;
  double length(int a) const { return boundaries(a).back(); }
};

// -2 ln L for one hypothesis; immutable after construction.
class PairLikelihood {
 public:
  // On the full model of `sc` (fuel slope from the model at fuel +- fuel_step).
  PairLikelihood(const Spacecraft& sc, const TwoBoomObservation& obs, const TwoBoomOptions& opt,
                 const PairHypothesis& h);
  // On the tables: bt_pair_tilt (and, for a sequence's first event, the
  // single-break curves), fuel combined as bt_locate does (fuel_blend);
  // opt.fuel_step is not used.  Throws InputError if a table lacks the
  // pair's section.
  PairLikelihood(const Loaded& tables, const TwoBoomObservation& obs, const TwoBoomOptions& opt,
                 const PairHypothesis& h);
  int size() const { return static_cast<int>(s_.size()); }
  double length(int a) const { return fwd_->length(a); }
  const std::vector<double>& boundaries(int a) const { return fwd_->boundaries(a); }
  const Eigen::VectorXd& shift() const { return s_; }
  // Predicted shifts at the nominal fuel and their fuel slope (may be null).
  // False if there is no prediction there.
  bool predict(double xi, double xj, Eigen::VectorXd& d, Eigen::VectorXd* g) const;
  // Covariance at (xi, xj) from the fuel slope g.
  Eigen::MatrixXd covariance(const Eigen::VectorXd& g) const;
  // +inf if there is no prediction.
  double neg2ll(double xi, double xj, double* chi2 = nullptr) const;
  Eigen::MatrixXd jacobian(double xi, double xj) const;  // d d / d(xi, xj), central differences
  Eigen::Matrix2d fisher(double xi, double xj) const;

 private:
  void observe(const TwoBoomObservation& obs, const PairHypothesis& h, int n_booms);
  TwoBoomOptions opt_;
  PairHypothesis h_;
  std::shared_ptr<const PairForward> fwd_;
  Eigen::VectorXd s_;
  Eigen::MatrixXd c0_;
  double ln_det_c0_ = 0;
};

// ln sum exp(v), without overflow; -inf for an empty v.  Evidences of
// hypotheses are combined with it (here and in `boomtab locate`).
double log_sum_exp(const std::vector<double>& v);

// The tilt (m_x/m_z, m_y/m_z) of an MPA; throws InputError if m_z <= 0.
Eigen::Vector2d ocs_tilt(const Vector3d& m, const char* what);

// Estimates every hypothesis, sorted by probability (descending).  Throws
// InputError for bad options or observations (naming the field).
std::vector<PairResult> locate_pairs(const Spacecraft& sc, const TwoBoomObservation& obs,
                                     const TwoBoomOptions& opt,
                                     const std::vector<PairHypothesis>& hyps);

// The same on the tables (PairLikelihood's second form): the generator's
// search on the library's tilts, for a sequence of two observations.
std::vector<PairResult> locate_pairs(const Loaded& tables, const TwoBoomObservation& obs,
                                     const TwoBoomOptions& opt,
                                     const std::vector<PairHypothesis>& hyps);

// One hypothesis (probability left 0).
PairResult locate_pair(const Spacecraft& sc, const TwoBoomObservation& obs,
                       const TwoBoomOptions& opt, const PairHypothesis& h);
PairResult locate_pair(const Loaded& tables, const TwoBoomObservation& obs,
                       const TwoBoomOptions& opt, const PairHypothesis& h);

}  // namespace boomtab
