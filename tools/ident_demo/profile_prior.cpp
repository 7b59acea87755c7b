// The profile prior from a recorded run; see profile_prior.hpp for the rule.
#include "tools/ident_demo/profile_prior.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "ident/batch_arx.hpp"

namespace cmracd::tools {
namespace {

constexpr int kParameters = 4;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void check_scaling(const PriorScaling& s) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(s.output_min) || !finite(s.output_max) || !(s.output_max > s.output_min))
    throw std::invalid_argument("--output-range needs finite MIN < MAX");
  if (!finite(s.input_min) || !finite(s.input_max) || !(s.input_max > s.input_min))
    throw std::invalid_argument("--input-range needs finite MIN < MAX");
  // Per unit with a nonzero minimum adds an offset the model x has no entry
  // for (issue 10 (b)): the robust CMRAC-2 refuses such a range, so does this.
  if (s.output_min != 0.0 || s.input_min != 0.0)
    throw std::invalid_argument("--output-range and --input-range must start at 0: the second-order robust form's "
                                "per-unit model has no offset parameter");
}

}  // namespace

ProfilePrior identify_profile_prior(const std::vector<double>& t, const std::vector<double>& u,
                                    const std::vector<double>& y, const PriorOptions& o) {
  check_scaling(o.scaling);
  if (o.decimation < 1) throw std::invalid_argument("--decimation must be >= 1");
  if (t.empty()) throw std::invalid_argument("no samples");
  std::vector<double> up, yp;
  const double su = o.scaling.input_max - o.scaling.input_min, sy = o.scaling.output_max - o.scaling.output_min;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] - t.front() < o.skip_s) continue;
    up.push_back(u[i] / su);
    yp.push_back(y[i] / sy);
  }
  ProfilePrior p;
  p.samples_used = static_cast<long>(up.size());
  const ident::ArxOrders orders{2, 2, 1};
  const ident::ArxRegression r = ident::build_arx_regression(up, yp, orders, "profile prior");

  // Non-overlapping means of M consecutive rows: the online update's regression.
  const Eigen::Index m = o.decimation, blocks = r.x.rows() / m;
  if (blocks <= 2 * kParameters)
    throw std::invalid_argument("too few samples: " + std::to_string(r.x.rows()) + " regression rows give " +
                                std::to_string(blocks) + " blocks of " + std::to_string(m) + ", need more than " +
                                std::to_string(2 * kParameters));
  Eigen::MatrixXd x(blocks, kParameters);
  Eigen::VectorXd yb(blocks);
  for (Eigen::Index b = 0; b < blocks; ++b) {
    x.row(b) = r.x.middleRows(b * m, m).colwise().mean();
    yb(b) = r.y.segment(b * m, m).mean();
  }
  // Column-scaled SVD: the y columns are nearly collinear at 1 ms (batch_arx.hpp).
  const Eigen::Vector4d scale = x.colwise().norm().transpose();
  for (int c = 0; c < kParameters; ++c)
    if (!(scale(c) > 0.0)) throw std::invalid_argument("regressor column " + std::to_string(c) + " is all zero");
  const Eigen::MatrixXd xs = x * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(xs, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  p.reciprocal_condition = sv(kParameters - 1) / sv(0);
  if (!(p.reciprocal_condition >= ident::kMinReciprocalCondition))
    throw std::invalid_argument("the input does not excite the model: reciprocal condition " +
                                num(p.reciprocal_condition) + " of the block regression (need >= " +
                                num(ident::kMinReciprocalCondition) + ")");
  p.theta0 = scale.cwiseInverse().asDiagonal() * svd.solve(yb);
  const Eigen::VectorXd res = yb - x * p.theta0;
  p.residual_sigma = std::sqrt(res.squaredNorm() / static_cast<double>(blocks - kParameters));
  p.equation_noise_sigma = o.equation_noise_sigma > 0.0 ? o.equation_noise_sigma : p.residual_sigma;
  if (!(p.equation_noise_sigma > 0.0)) throw std::invalid_argument("the residual is exactly zero (noise-free data): give --equation-noise-sigma");
  const Eigen::Matrix4d vs2 = svd.matrixV() * sv.cwiseInverse().cwiseAbs2().asDiagonal() * svd.matrixV().transpose();
  const Eigen::Matrix4d inv_gram = scale.cwiseInverse().asDiagonal() * vs2 * scale.cwiseInverse().asDiagonal();
  p.c_data = p.residual_sigma * p.residual_sigma * inv_gram;
  p.blocks = static_cast<long>(blocks);

  const double disc = p.theta0(0) * p.theta0(0) + 4.0 * p.theta0(1);
  if (!(disc >= 0.0))
    throw std::invalid_argument("the estimate has complex poles (discriminant " + num(disc) +
                                "): the structured floor needs two real poles");
  const double ra = 0.5 * (p.theta0(0) + std::sqrt(disc)), rb = 0.5 * (p.theta0(0) - std::sqrt(disc));
  p.pole1 = std::fabs(ra) >= std::fabs(rb) ? ra : rb;
  p.pole2 = std::fabs(ra) >= std::fabs(rb) ? rb : ra;
  if (!(std::fabs(p.pole1) < 1.0))
    throw std::invalid_argument("the estimate is unstable (pole " + num(p.pole1) + "): not a prior to start a loop at");
  p.dc_gain = (p.theta0(2) + p.theta0(3)) / (1.0 - p.theta0(0) - p.theta0(1));

  const Eigen::Vector4d d_g(0.0, 0.0, p.theta0(2), p.theta0(3));
  const Eigen::Vector4d d_1(1.0, -p.pole2, 0.0, 0.0), d_2(1.0, -p.pole1, 0.0, 0.0);
  p.c_floor = o.gain_sigma_rel * o.gain_sigma_rel * d_g * d_g.transpose() +
              o.pole_sigma * o.pole_sigma * (d_1 * d_1.transpose() + d_2 * d_2.transpose()) +
              o.other_sigma * o.other_sigma * Eigen::Matrix4d::Identity();
  const Eigen::Matrix4d sum = p.c_data + p.c_floor;
  p.p0 = 0.5 * (sum + sum.transpose()) / (p.equation_noise_sigma * p.equation_noise_sigma);
  return p;
}

std::string format_profile_prior(const ProfilePrior& p, const PriorOptions& o, const std::string& source,
                                 const std::string& command) {
  std::ostringstream os;
  const auto sd = [](const Eigen::Matrix4d& c, int i) { return num(std::sqrt(c(i, i))); };
  os << "    # From " << source << " by\n    #   " << command << "\n";
  os << "    # Batch LS on " << p.blocks << " means of " << o.decimation << " ticks (" << p.samples_used
     << " samples), per unit y / " << num(o.scaling.output_max) << ", u / " << num(o.scaling.input_max)
     << ": poles " << num(p.pole1) << ", " << num(p.pole2) << ", DC gain " << num(p.dc_gain)
     << " (per unit); residual of one update " << num(p.residual_sigma) << ".\n";
  os << "    # sd from the data: " << sd(p.c_data, 0) << ", " << sd(p.c_data, 1) << ", " << sd(p.c_data, 2) << ", "
     << sd(p.c_data, 3) << "; floor (docs/identification.md): gain x(1 +- " << num(o.gain_sigma_rel)
     << "), each pole +- " << num(o.pole_sigma) << ".\n";
  os << "    # P0 = (C_data + C_floor) / s_e^2, s_e = " << num(p.equation_noise_sigma)
     << (o.equation_noise_sigma > 0.0 ? " (given)" : " (the residual)") << ".\n";
  os << "    theta0: [" << num(p.theta0(0)) << ", " << num(p.theta0(1)) << ", " << num(p.theta0(2)) << ", "
     << num(p.theta0(3)) << "]\n";
  // What the profile will hold is the printed (rounded) matrix: it must still
  // be the symmetric positive definite P0 config/identifier_section.cpp accepts.
  Eigen::Matrix4d printed;
  for (int r = 0; r < kParameters; ++r)
    for (int c = 0; c < kParameters; ++c) printed(r, c) = std::stod(num(p.p0(r, c)));
  if (Eigen::LLT<Eigen::Matrix4d>(printed).info() != Eigen::Success)
    throw std::invalid_argument("P0 rounded to 10 digits is not positive definite: raise --other-sigma");
  os << "    p0:\n      matrix: [";
  for (int r = 0; r < kParameters; ++r) {
    if (r > 0) os << ",\n               ";
    for (int c = 0; c < kParameters; ++c) os << (c > 0 ? ", " : "") << num(p.p0(r, c));
  }
  os << "]\n";
  return os.str();
}

}  // namespace cmracd::tools
