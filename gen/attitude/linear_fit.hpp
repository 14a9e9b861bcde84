// The estimator's model (estimate.hpp) with the nonlinear parameters
// (each nutation's lambda, tau, kappa) held fixed: weighted linear least
// squares in the MPA of each segment, the correction of H (and its drift)
// of each block and the coefficients of each nutation, solved from normal
// equations accumulated sample by sample (Eigen LDLT), with H relinearised
// (Gauss-Newton) until its correction is below 1e-11 rad.
#pragma once
#include <vector>

#include "attitude/geometry.hpp"
#include "attitude/prepare.hpp"

namespace boomtab::att {

// A nutation lives in its own block: the next disturbance starts a new free
// motion whose own term takes over what is left of this one (the same mode
// after a thruster pulse, the new body's mode after an event).
struct NutationTerm {
  double onset = 0, tau = 1, lambda = 0, kappa = 0;
  size_t i_start = 0;                      // first sample at or after the onset
  size_t i_end = static_cast<size_t>(-1);  // first sample of the next block
  bool enabled = true;
  bool active(size_t i) const { return enabled && i >= i_start && i < i_end; }
};

struct Block {            // samples between two disturbances, one H
  size_t i0 = 0, i1 = 0;  // [i0, i1)
  int mu = 0;             // index of the MPA parameter it uses (segments share one)
  // Tangent frame of the spin-axis track, centred on the MPA estimate
  // (blocks sharing an MPA share it).  Centred, because the gnomonic image
  // of a nutation cone about a point u away from the centre is off-centre
  // by about u theta^2 / 2 (7 arcsec for u = 3 deg, theta = 2 deg).
  TangentFrame frame;
  Eigen::Vector3d H = Eigen::Vector3d::UnitZ();    // inertial, current linearisation point
  Eigen::Vector2d Hdot = Eigen::Vector2d::Zero();  // drift in H's tangent basis, rad/s
  double t_ref = 0;
  // h_basis(H), kept for the H it was made from (sample_track needs it for
  // every sample; H changes only between passes).
  mutable Eigen::Vector3d basis_of = Eigen::Vector3d::Constant(NAN), f1, f2;
};

struct ModelSpec {
  std::vector<Block> blocks;  // cover [0, n) in order
  int n_mu = 1;
  std::vector<NutationTerm> nut;
  bool drift = true;
};

struct LinearFit {
  // [mu (2 each) | per block dH (2), drift (2) | per nutation a (2), b (2)];
  // dH and the drift are the errors left in H at the last linearisation.
  Eigen::VectorXd theta;
  Eigen::MatrixXd cov;  // covariance of theta at the noise used (scaled when sigma given, below)
  Eigen::MatrixXd N;    // normal matrix and right-hand side of the last pass
  Eigen::VectorXd rhs;
  double yWy = 0;                                 // y^T W y of the last pass
  Eigen::Vector2d rss = Eigen::Vector2d::Zero();  // per axis, unweighted, rad^2
  double chi2 = 0;                                // weighted
  long n = 0;
  int n_par = 0;
  int iterations = 0;
  int mu_index(int k) const { return 2 * k; }
  int block_index(const ModelSpec& s, int b) const { return 2 * s.n_mu + 4 * b; }
  int nut_index(const ModelSpec& s, int j) const {
    return 2 * s.n_mu + 4 * static_cast<int>(s.blocks.size()) + 4 * j;
  }
};

// Per-sample noise: `sigma_axis` (rad, per tangent axis) unless the file's
// sigma_arcsec is used (p.sigma_given and use_given).
struct NoiseModel {
  Eigen::Vector2d sigma_axis = Eigen::Vector2d::Constant(1e-5);
  bool use_given = false;
};

// Weights (1 / sigma^2 per tangent axis) of sample i.
Eigen::Vector2d sample_weights(const Prepared& p, const NoiseModel& nm, size_t i);

// Updates spec.blocks[].H, Hdot and frame in place: H by Gauss-Newton until
// its step is below 1e-11 rad, then every MPA's frame is re-centred on its
// estimate and the fit repeated while a centre moves more than 1e-7 rad.
LinearFit fit_linear(const Prepared& p, ModelSpec& spec, const NoiseModel& noise,
                     int max_iterations = 6);

// MPA parameter b minus MPA parameter a, in a's frame, with its covariance
// (b's coordinates carried over through the Jacobian of the change of frame).
void mu_difference(const ModelSpec& s, const LinearFit& f, int a, int b, Eigen::Vector2d* d,
                   Eigen::Matrix2d* C);

// The frame of MPA parameter m (of its first block).
const TangentFrame& mu_frame(const ModelSpec& s, int m);

// Fisher information of every parameter the estimator fits, at the fitted
// values and noise `nm`: the linear ones of LinearFit::theta (in its order)
// and then, per nutation term, its nonlinear lambda tau, ln tau and kappa
// (scaled so that the matrix is well conditioned; the MPA block of the
// inverse does not depend on the scaling).  The nutation onset is left out:
// its effect is the coefficients' (free a, b).
Eigen::MatrixXd fisher_information(const Prepared& p, const ModelSpec& s, const LinearFit& f,
                                   const NoiseModel& nm);
// F's pseudo-inverse: the Cramer-Rao bound of all the parameters (the MPA
// blocks are those of LinearFit::mu_index).
Eigen::MatrixXd bound_covariance(const Eigen::MatrixXd& F);

// Residuals y - model (rad, 2 per sample) and the nutation part of the
// model, for a fitted spec (no relinearisation).
struct Residuals {
  std::vector<Eigen::Vector2d> r, nut;
};
Residuals residuals(const Prepared& p, const ModelSpec& spec, const LinearFit& f);

// Nutation value of term n at sample i (time t) with coefficients a, b.
Eigen::Vector2d nutation_value(const NutationTerm& n, size_t i, double t, const Eigen::Vector2d& a,
                               const Eigen::Vector2d& b);

// Basis (f1, f2) of the plane perpendicular to H in which dH and the drift live.
void h_basis(const Eigen::Vector3d& H, Eigen::Vector3d* f1, Eigen::Vector3d* f2);

// y (gnomonic coordinates of R^T H(t)) and G = dy/d(dH) of sample i in block b.
void sample_track(const Prepared& p, const Block& b, size_t i, Eigen::Vector2d* y,
                  Eigen::Matrix2d* G);

}  // namespace boomtab::att
