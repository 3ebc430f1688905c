#include "stairnet/geometry/plane_fit.hpp"
#include "stairnet/geometry/order_statistic.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Eigenvalues>

namespace stairnet {
namespace {

// Median absolute deviation to Gaussian sigma.
constexpr double kMadToSigma = 1.4826;

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int count = 0;
};

// A view of an index array, every step-th entry, so the fitter works on (thinned) slices of a
// larger buffer.
struct IndexView {
  const int* data;
  std::size_t count;
  std::size_t step = 1;
  std::size_t size() const { return (count + step - 1) / step; }
  int operator[](std::size_t i) const { return data[i * step]; }
};

template <typename Selected>
Moments moments(const std::vector<Eigen::Vector3f>& points, const IndexView& indices,
                Selected selected) {
  Moments m;
  if (indices.size() == 0) return m;
  // One pass, centred on a point of the surface so the sums stay small (no cancellation).
  const Eigen::Vector3f reference = points[indices[0]];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const Eigen::Vector3f& p = points[indices[i]];
    if (!selected(p)) continue;
    const Eigen::Vector3d d = (p - reference).cast<double>();
    sum += d;
    scatter.noalias() += d * d.transpose();
    ++m.count;
  }
  if (m.count == 0) return m;
  const Eigen::Vector3d mean = sum / m.count;
  m.mean = reference.cast<double>() + mean;
  m.covariance = scatter / m.count - mean * mean.transpose();
  return m;
}

// Plane of the smallest eigenvector; false when the points do not span a plane.
bool planeFromMoments(const Moments& m, PlaneFitResult& result) {
  if (m.count < 3) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(m.covariance);
  const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  if (!(eigenvalues(1) > 1e-12)) return false;
  result.plane.normal = solver.eigenvectors().col(0).normalized();
  result.plane.offset = -result.plane.normal.dot(m.mean);
  result.centroid = m.mean;
  result.inlier_count = m.count;
  result.residual_rms = std::sqrt(std::max(0.0, eigenvalues(0)));
  result.offset_stddev = result.residual_rms / std::sqrt(static_cast<double>(m.count));
  // Tilt about the in-plane axis with the least spread is the worst-determined one.
  result.normal_stddev =
      result.residual_rms / std::sqrt(static_cast<double>(m.count) * eigenvalues(1));
  result.valid = true;
  return true;
}

// Least-squares plane with its normal held to the prior (parallel: the normal is the
// direction; perpendicular: the smallest eigenvector of the covariance within the plane normal
// to the direction). Fills the free fit's tilt for the plausibility test.
bool constrainedPlaneFromMoments(const Moments& m, const NormalPrior& prior,
                                 PlaneFitResult& result) {
  PlaneFitResult free_fit;
  const bool have_free = planeFromMoments(m, free_fit);
  double free_flatness = 0.0;
  if (have_free) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(m.covariance, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d e = solver.eigenvalues();
    free_flatness = e(0) > 0.0 ? std::sqrt(e(1) / e(0)) : 1e9;
  }
  const auto set_free = [&](PlaneFitResult& r) {
    r.free_normal = have_free ? free_fit.plane.normal : Eigen::Vector3d::UnitZ();
    r.free_tilt_rad = have_free ? prior.tilt(free_fit.plane.normal) : 0.0;
    r.free_residual_rms = have_free ? free_fit.residual_rms : 0.0;
    r.free_flatness = free_flatness;
  };
  if (prior.kind == NormalPrior::Kind::kNone || !prior.constrained) {
    if (!have_free) return false;
    result = free_fit;
    set_free(result);
    return true;
  }
  if (m.count < 3) return false;
  const Eigen::Vector3d d = prior.direction.normalized();
  if (prior.kind == NormalPrior::Kind::kParallel) {
    result.plane.normal = d;
    result.residual_rms = std::sqrt(std::max(0.0, d.dot(m.covariance * d)));
    // Spread within the plane: the smaller of the two in-plane variances.
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - d * d.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(projector * m.covariance * projector);
    const double spread = solver.eigenvalues()(1);  // (0 is d's own)
    result.normal_stddev = spread > 1e-12 ? result.residual_rms / std::sqrt(m.count * spread) : 0.0;
  } else {
    // Basis of the plane normal to d; 2x2 covariance in it.
    const Eigen::Vector3d helper =
        std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = d.cross(helper).normalized();
    const Eigen::Vector3d e2 = d.cross(e1);
    Eigen::Matrix2d c;
    c << e1.dot(m.covariance * e1), e1.dot(m.covariance * e2), e2.dot(m.covariance * e1),
        e2.dot(m.covariance * e2);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(c);
    const Eigen::Vector2d v = solver.eigenvectors().col(0);
    result.plane.normal = (v.x() * e1 + v.y() * e2).normalized();
    result.residual_rms = std::sqrt(std::max(0.0, solver.eigenvalues()(0)));
    const double spread = solver.eigenvalues()(1);
    if (!(spread > 1e-12)) return false;
    result.normal_stddev = result.residual_rms / std::sqrt(m.count * spread);
  }
  result.plane.offset = -result.plane.normal.dot(m.mean);
  result.centroid = m.mean;
  result.inlier_count = m.count;
  result.offset_stddev = result.residual_rms / std::sqrt(static_cast<double>(m.count));
  set_free(result);
  result.valid = true;
  return true;
}

}  // namespace

double NormalPrior::tilt(const Eigen::Vector3d& normal) const {
  const double cosine = std::min(1.0, std::abs(normal.normalized().dot(direction.normalized())));
  switch (kind) {
    case Kind::kParallel:
      return std::acos(cosine);
    case Kind::kPerpendicular:
      return std::asin(cosine);
    case Kind::kNone:
      break;
  }
  return 0.0;
}

bool NormalPrior::accepts(const Eigen::Vector3d& normal) const {
  const double cosine = std::abs(normal.dot(direction));
  switch (kind) {
    case Kind::kNone:
      return true;
    case Kind::kParallel:
      return cosine >= std::cos(max_angle_rad);
    case Kind::kPerpendicular:
      return cosine <= std::sin(max_angle_rad);
  }
  return true;
}

RobustPlaneFitter::RobustPlaneFitter(PlaneFitParams params) : params_(params), rng_(params.seed) {}

std::size_t RobustPlaneFitter::sampleResiduals(const Eigen::Vector3f& normal, float offset,
                                               float below) {
  const float nx = normal.x(), ny = normal.y(), nz = normal.z();
  const float* x = sample_x_.data();
  const float* y = sample_y_.data();
  const float* z = sample_z_.data();
  float* residuals = residuals_.data();
  const std::size_t n = residuals_.size();
  std::size_t count = 0, nan_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Eigen's order for a 3-vector's dot product: x + (y + z).
    const float residual = std::abs(nx * x[i] + (ny * y[i] + nz * z[i]) + offset);
    residuals[i] = residual;
    count += residual < below ? 1 : 0;
    nan_count += residual != residual ? 1 : 0;
  }
  residuals_nan_ = nan_count > 0;
  return count;
}

float RobustPlaneFitter::medianResidual(float bound) {
  const std::size_t median_index = residuals_.size() / 2;
  if (residuals_nan_) {
    // nth_element's order with NaNs is its own: keep it.
    std::nth_element(residuals_.begin(),
                     residuals_.begin() + static_cast<std::ptrdiff_t>(median_index),
                     residuals_.end());
    return residuals_[median_index];
  }
  // Only the values below a bound that more than half of them are below can be the median.
  const std::size_t candidates =
      bound < INFINITY ? keepBelow(residuals_.data(), residuals_.size(), bound) : residuals_.size();
  return kthSmallest(residuals_.data(), candidates, median_index, select_scratch_);
}

PlaneFitResult RobustPlaneFitter::fit(const std::vector<Eigen::Vector3f>& points,
                                      const int* index_data, std::size_t count,
                                      const NormalPrior& prior,
                                      std::vector<std::uint8_t>* inlier_flags) {
  const IndexView all{index_data, count, 1};
  // Large surfaces are fitted on an even thinning (indices are in image order): a few thousand
  // points pin a plane down far below the sensor's noise.
  const auto max_points = static_cast<std::size_t>(std::max(params_.max_fit_points, 3));
  const std::size_t step = std::max<std::size_t>(1, (count + max_points - 1) / max_points);
  const IndexView indices{index_data, count, step};
  PlaneFitResult result;
  const int n = static_cast<int>(indices.size());
  result.point_count = static_cast<int>(count);
  if (inlier_flags) inlier_flags->assign(count, 0);
  if (n < 3) return result;

  // Score sample: an even spread over the surface (indices are in image order).
  sample_.clear();
  const int sample_size = std::min(n, std::max(params_.score_sample, 3));
  for (int i = 0; i < sample_size; ++i) {
    sample_.push_back(indices[static_cast<std::size_t>((static_cast<long>(i) * n) / sample_size)]);
  }
  residuals_.resize(sample_.size());
  // The sample's coordinates side by side, so that each hypothesis' residuals are one
  // contiguous loop the compiler vectorizes.
  sample_x_.resize(sample_.size());
  sample_y_.resize(sample_.size());
  sample_z_.resize(sample_.size());
  for (std::size_t i = 0; i < sample_.size(); ++i) {
    const Eigen::Vector3f& p = points[sample_[i]];
    sample_x_[i] = p.x();
    sample_y_[i] = p.y();
    sample_z_[i] = p.z();
  }
  const auto median_index = static_cast<std::ptrdiff_t>(sample_.size() / 2);

  rng_.seed(params_.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  bool have_best = false;
  Plane best;
  float best_median = 0.0f;
  int hypotheses = params_.hypotheses;
  if (prior.constrained && prior.kind == NormalPrior::Kind::kParallel) {
    // A plane of known normal is one offset: least median of squares is exact in 1-D, the
    // midpoint of the shortest interval that holds half the sample.
    const Eigen::Vector3f d = prior.direction.normalized().cast<float>();
    for (std::size_t i = 0; i < sample_.size(); ++i) residuals_[i] = d.dot(points[sample_[i]]);
    std::sort(residuals_.begin(), residuals_.end());
    const std::size_t half = residuals_.size() / 2;
    std::size_t best_start = 0;
    for (std::size_t i = 1; i + half < residuals_.size(); ++i) {
      if (residuals_[i + half] - residuals_[i] <
          residuals_[best_start + half] - residuals_[best_start]) {
        best_start = i;
      }
    }
    best.normal = d.cast<double>();
    best.offset = -0.5 * (static_cast<double>(residuals_[best_start]) +
                          static_cast<double>(residuals_[best_start + half]));
    have_best = true;
    hypotheses = 0;
  } else if (prior.constrained) {
    // Two-point hypotheses find a clean riser in far fewer draws than three-point ones.
    hypotheses = std::min(hypotheses, 24);
  }
  for (int h = 0; h < hypotheses; ++h) {
    const Eigen::Vector3d a = points[indices[pick(rng_)]].cast<double>();
    const Eigen::Vector3d b = points[indices[pick(rng_)]].cast<double>();
    const Eigen::Vector3d c = points[indices[pick(rng_)]].cast<double>();
    Plane candidate;
    if (prior.constrained && prior.kind == NormalPrior::Kind::kParallel) {
      // One point fixes a plane of known normal.
      candidate.normal = prior.direction.normalized();
    } else if (prior.constrained && prior.kind == NormalPrior::Kind::kPerpendicular) {
      // Two points fix a plane that contains the direction.
      const Eigen::Vector3d normal = prior.direction.cross(b - a);
      const double norm = normal.norm();
      if (norm < 1e-9) continue;
      candidate.normal = normal / norm;
    } else {
      const Eigen::Vector3d cross = (b - a).cross(c - a);
      const double norm = cross.norm();
      // Nearly collinear triples give arbitrary normals.
      if (norm < 1e-3 * (b - a).norm() * (c - a).norm() || norm == 0.0) continue;
      candidate.normal = cross / norm;
      if (!prior.accepts(candidate.normal)) continue;
    }
    candidate.offset = -candidate.normal.dot(a);
    const Eigen::Vector3f normal_f = candidate.normal.cast<float>();
    const auto offset_f = static_cast<float>(candidate.offset);
    // The median is below the best one only if more than median_index residuals are: count
    // first (cheap), select only for a hypothesis that wins. Same result, far fewer selects.
    const std::size_t below_best = sampleResiduals(normal_f, offset_f, best_median);
    if (have_best && static_cast<std::ptrdiff_t>(below_best) <= median_index) continue;
    const float median = medianResidual(have_best ? best_median : INFINITY);
    if (!have_best || median < best_median) {
      have_best = true;
      best = candidate;
      best_median = median;
    }
  }
  if (!have_best) {
    // Every hypothesis broke the prior (or was degenerate): start from the plain least squares.
    PlaneFitResult ls;
    if (!constrainedPlaneFromMoments(
            moments(points, indices, [](const Eigen::Vector3f&) { return true; }), prior, ls)) {
      return result;
    }
    best = ls.plane;
  }

  // Refits: the inlier threshold follows the median residual of the score sample, so it adapts
  // to the sensor noise at this surface's distance.
  Plane current = best;
  PlaneFitResult refit;
  float threshold = 0.0f;
  const auto select_inliers = [&](const Plane& plane) {
    const Eigen::Vector3f normal_f = plane.normal.cast<float>();
    const auto offset_f = static_cast<float>(plane.offset);
    sampleResiduals(normal_f, offset_f, 0.0f);
    threshold = static_cast<float>(
        std::clamp(params_.inlier_sigmas * kMadToSigma * static_cast<double>(medianResidual()),
                   params_.min_inlier_distance,
                   std::max(params_.min_inlier_distance, params_.max_inlier_distance)));
    return [normal_f, offset_f, limit = threshold](const Eigen::Vector3f& p) {
      return std::abs(normal_f.dot(p) + offset_f) <= limit;
    };
  };
  for (int iteration = 0; iteration <= std::max(params_.refits, 0); ++iteration) {
    PlaneFitResult candidate;
    if (!constrainedPlaneFromMoments(moments(points, indices, select_inliers(current)), prior,
                                     candidate)) {
      break;
    }
    refit = candidate;
    current = candidate.plane;
  }
  if (!refit.valid) return result;
  // Counts in terms of all the surface's points.
  refit.point_count = static_cast<int>(count);
  refit.inlier_count = static_cast<int>(
      std::lround(static_cast<double>(refit.inlier_count) * static_cast<double>(count) / n));
  if (inlier_flags) {
    const auto inlier = select_inliers(refit.plane);
    for (std::size_t i = 0; i < count; ++i) (*inlier_flags)[i] = inlier(points[all[i]]) ? 1 : 0;
  }
  return refit;
}

PlaneFitResult fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points,
                                    const std::vector<int>& indices) {
  return fitPlaneLeastSquares(points, indices.data(), indices.size());
}

PlaneFitResult fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points, const int* indices,
                                    std::size_t count) {
  PlaneFitResult result;
  planeFromMoments(
      moments(points, IndexView{indices, count, 1}, [](const Eigen::Vector3f&) { return true; }),
      result);
  result.point_count = static_cast<int>(count);
  return result;
}

}  // namespace stairnet
