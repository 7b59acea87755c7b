#pragma once
// cmracd-ident --profile-prior: the robust CMRAC-2 identifier's theta0 and p0
// for a profile, identified from a recorded run (docs/identification.md,
// "Commissioning a profile's prior").
//
// What the online identifier sees (control/second_order/cmrac.cpp): the ARX
// regression y(t) = phi(t)^T x + e(t), phi = [y(t-1), y(t-2), u(t-1), u(t-2)],
// in per unit (y / (output_max - output_min), u / (input_max - input_min)),
// averaged over blocks of M = adaptation_period_ticks ticks. The batch estimate
// is therefore taken on exactly that regression: the same x = [-a_p1, -a_p2,
// k_p, k_p b_p0] (averaging a linear equation keeps its coefficients), and the
// residual of one block is the equation error of one online update, so its
// variance s_e^2 is the noise scale RLS divides its prior by.
//
// P0 (RLS's P is covariance / s_e^2):
//   P0 = (C_data + C_floor) / s_e^2,  C_data = s_e^2 (Phi^T Phi)^-1
//   C_floor = s_g^2 d_g d_g^T + s_p^2 (d_1 d_1^T + d_2 d_2^T) + s_o^2 I
//   d_g = [0, 0, k_p, k_p b_p0]   (all of B scaled: a relative gain change)
//   d_1 = [1, -p_2, 0, 0], d_2 = [1, -p_1, 0, 0]  (pole p_1, resp. p_2, moved by 1)
// C_data alone is what the record proves; it is far tighter than the plant
// the profile will meet (another day, another brake, a gain that changes by
// x2 in a run), and a prior that tight is what latched the valve in issue 10.
// The floor is the mobility the identifier must keep: s_g = 1 (a gain x2 is
// one sigma, x0.5 half of one) and by default s_p = 0.01 per pole (a 1 % pole
// move is one sigma, 3 % three). The sum, not a max, keeps P0 positive
// definite and leaves the data's correlations in place. The water brake
// cannot use that s_p yet: its RLS then explains a gain doubling by the poles
// (measured in docs/identification.md); its profiles pass --pole-sigma 3e-5.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cmracd::tools {

struct PriorScaling {
  double output_min = 0.0, output_max = 1.0;  // engineering y range = per unit [0, 1]
  double input_min = 0.0, input_max = 1.0;    // engineering u range
};

struct PriorOptions {
  PriorScaling scaling;
  int decimation = 1;                // the robust form's adaptation_period_ticks M
  double gain_sigma_rel = 1.0;       // s_g
  double pole_sigma = 0.01;          // s_p, absolute per pole per loop period
  double other_sigma = 1e-7;         // s_o: keeps the floor positive definite
  double equation_noise_sigma = 0.0; // s_e override (per unit, one update); 0 = from the data's residual
  double skip_s = 0.0;               // samples with t - t_first < skip_s are left out (a start transient)
};

struct ProfilePrior {
  Eigen::Vector4d theta0;           // [-a_p1, -a_p2, k_p, k_p b_p0], per unit
  Eigen::Matrix4d c_data;           // s_e^2 (Phi^T Phi)^-1 (per unit)
  Eigen::Matrix4d c_floor;
  Eigen::Matrix4d p0;               // (c_data + c_floor) / s_e^2
  double residual_sigma = 0.0;      // per unit, of one block (from the data)
  double equation_noise_sigma = 0.0; // s_e used (the override or residual_sigma)
  double pole1 = 0.0, pole2 = 0.0;  // p_1 the dominant (larger |p|)
  double dc_gain = 0.0;             // per unit, B(1) / A(1)
  double reciprocal_condition = 0.0;
  long blocks = 0;                  // regression rows after averaging
  long samples_used = 0;
};

// Throws std::invalid_argument naming the rule (bad scaling, too few or
// non-exciting samples, complex or unstable poles: a structured floor needs
// two real poles inside the unit circle).
ProfilePrior identify_profile_prior(const std::vector<double>& t, const std::vector<double>& u,
                                    const std::vector<double>& y, const PriorOptions& o);

// The identifier's theta0 and p0 as profile YAML (controller.identifier keys,
// indented for the profile), preceded by comment lines saying what produced
// them; `command` is echoed in the comment.
std::string format_profile_prior(const ProfilePrior& p, const PriorOptions& o, const std::string& source,
                                 const std::string& command);

}  // namespace cmracd::tools
