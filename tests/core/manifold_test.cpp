// SO(3)/S² identities and the state ⊞/⊟ against their definitions and finite differences.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "core/nav_state.hpp"
#include "core/s2.hpp"
#include "core/so3.hpp"

namespace frlio::core {
namespace {

Eigen::Vector3d random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Eigen::Vector3d(u(rng), u(rng), u(rng)) * scale;
}

TEST(So3, HatVeeAndCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_TRUE(so3::hat(a).isApprox(-so3::hat(a).transpose()));
  EXPECT_TRUE((so3::hat(a) * b).isApprox(a.cross(b)));
  EXPECT_TRUE(so3::vee(so3::hat(a)).isApprox(a));
}

TEST(So3, ExpOfKnownRotation) {
  // Exp(π/2 ẑ) maps x̂ to ŷ.
  const Eigen::Matrix3d R = so3::exp(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(So3, ExpLogRoundTripIncludingSmallAndNearPi) {
  std::mt19937 rng(7);
  for (double scale : {1e-12, 1e-7, 1e-3, 0.5, 2.0, 3.0}) {
    for (int i = 0; i < 50; ++i) {
      Eigen::Vector3d th = random_vec(rng, scale);
      if (th.norm() > M_PI - 1e-6) th *= (M_PI - 1e-6) / th.norm();
      const Eigen::Vector3d back = so3::log(so3::exp(th));
      EXPECT_LT((back - th).norm(), 1e-12 + 1e-11 * th.norm()) << "scale " << scale;
    }
  }
  // Exactly π about an axis: log returns an angle of π (sign of the axis is free).
  const Eigen::Vector3d pi_axis = Eigen::Vector3d(1, 2, -2).normalized() * M_PI;
  const Eigen::Vector3d l = so3::log(so3::exp(pi_axis));
  EXPECT_NEAR(l.norm(), M_PI, 1e-9);
  EXPECT_NEAR(std::abs(l.normalized().dot(pi_axis.normalized())), 1.0, 1e-9);
}

// Reference for the Rodrigues coefficients: their Taylor series summed in long double to
// θ²⁰ (closed forms in any precision lose digits to the 1 − cos cancellation at small angles).
so3::ExpCoefficients reference_coefficients(double angle2) {
  long double a = 0, b = 0, term_a = 1, term_b = 0.5L;  // x^k/(2k+1)!, x^k/(2k+2)!
  const long double x = angle2;
  for (int k = 0; k <= 10; ++k) {
    a += term_a;
    b += term_b;
    term_a *= -x / ((2.0L * k + 2) * (2.0L * k + 3));
    term_b *= -x / ((2.0L * k + 3) * (2.0L * k + 4));
  }
  return {static_cast<double>(a), static_cast<double>(b)};
}

TEST(So3, SeriesCoefficientsExactToRoundOffBelowThreshold) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, so3::kExpSeriesAngle);
  std::vector<double> angles = {
      0.0, 1e-300, 1e-9, 1e-5, 1e-3, 0.01, std::nextafter(so3::kExpSeriesAngle, 0.0)};
  for (int i = 0; i < 2000; ++i) angles.push_back(u(rng));
  for (double th : angles) {
    const so3::ExpCoefficients c = so3::exp_coefficients(th * th);
    const so3::ExpCoefficients ref = reference_coefficients(th * th);
    EXPECT_LE(std::abs(c.a - ref.a), 2e-16 * ref.a) << th;
    EXPECT_LE(std::abs(c.b - ref.b), 2e-16 * ref.b) << th;
  }
  // Above the threshold the closed form; continuous across it (to the closed form's rounding).
  const double t = so3::kExpSeriesAngle;
  const so3::ExpCoefficients below = so3::exp_coefficients(std::nextafter(t * t, 0.0));
  const so3::ExpCoefficients above = so3::exp_coefficients(t * t);
  EXPECT_NEAR(below.a, above.a, 1e-15);
  EXPECT_NEAR(below.b, above.b, 1e-13);
  EXPECT_DOUBLE_EQ(so3::exp_coefficients(1.0).a, std::sin(1.0));
  EXPECT_DOUBLE_EQ(so3::exp_coefficients(1.0).b, 1.0 - std::cos(1.0));
}

TEST(So3, ExpApplyEqualsExpMatrixTimesVector) {
  std::mt19937 rng(5);
  for (double scale : {0.0, 1e-12, 1e-6, 1e-3, 5e-3, 0.02, 0.05, 0.3, 3.0}) {
    for (int i = 0; i < 200; ++i) {
      Eigen::Vector3d th = random_vec(rng, scale);
      const Eigen::Vector3d v = random_vec(rng, 1.0).normalized();
      const Eigen::Vector3d direct = so3::exp(th) * v;
      EXPECT_LT((so3::exp_apply(th, v) - direct).norm(), 1e-15) << "scale " << scale;
    }
  }
  const Eigen::Vector3d v(0.3, -2.0, 7.0);
  EXPECT_EQ(so3::exp_apply(Eigen::Vector3d::Zero(), v), v);  // the identity is exact
}

TEST(So3, RightAndLeftJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(3);
  constexpr double h = 1e-6;
  for (double scale : {1e-8, 0.1, 1.0, 2.5}) {
    const Eigen::Vector3d th = random_vec(rng, scale);
    Eigen::Matrix3d Jr_num, Jl_num, Jri_num;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      // Exp(θ + δ) = Exp(θ) Exp(Jr δ)  and  = Exp(Jl δ) Exp(θ)
      Jr_num.col(k) = (so3::log(so3::exp(th).transpose() * so3::exp(th + e)) -
                       so3::log(so3::exp(th).transpose() * so3::exp(th - e))) /
                      (2 * h);
      Jl_num.col(k) = (so3::log(so3::exp(th + e) * so3::exp(th).transpose()) -
                       so3::log(so3::exp(th - e) * so3::exp(th).transpose())) /
                      (2 * h);
      // Log(Exp(θ) Exp(δ)) = θ + Jr⁻¹ δ
      Jri_num.col(k) =
          (so3::log(so3::exp(th) * so3::exp(e)) - so3::log(so3::exp(th) * so3::exp(-e))) / (2 * h);
    }
    EXPECT_LT((so3::right_jacobian(th) - Jr_num).norm(), 1e-8) << scale;
    EXPECT_LT((so3::left_jacobian(th) - Jl_num).norm(), 1e-8) << scale;
    EXPECT_LT((so3::right_jacobian_inverse(th) - Jri_num).norm(), 1e-8) << scale;
    EXPECT_LT(
        (so3::right_jacobian(th) * so3::right_jacobian_inverse(th) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-12);
    EXPECT_LT(
        (so3::left_jacobian(th) * so3::left_jacobian_inverse(th) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-12);
  }
}

TEST(S2, BasisIsOrthonormalTangentAndRightHanded) {
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d g = random_vec(rng, 1.0);
    if (i == 0) g = -Eigen::Vector3d::UnitX();                  // FAST-LIO's singular point
    if (i == 1) g = Eigen::Vector3d(-1, 1e-9, 0);               // next to it
    if (i == 2) g = Eigen::Vector3d(-0.5, std::sqrt(0.75), 0);  // on the branch switch
    g = g.normalized() * 9.8;
    const Eigen::Matrix<double, 3, 2> B = s2::tangent_basis(g);
    EXPECT_LT((B.transpose() * B - Eigen::Matrix2d::Identity()).norm(), 1e-12);
    EXPECT_LT((B.transpose() * g).norm(), 1e-11);
    EXPECT_GT(B.col(0).cross(B.col(1)).dot(g), 0.0);
  }
}

TEST(S2, BoxplusBoxminusInverseAtRegularAndSingularPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (const Eigen::Vector3d& g0 :
       {Eigen::Vector3d(0, 0, -9.81), Eigen::Vector3d(-9.81, 0, 0), Eigen::Vector3d(-9.81, 1e-7, 0),
        Eigen::Vector3d(9.81, 0, 0),
        Eigen::Vector3d(Eigen::Vector3d(1, -2, 3).normalized() * 9.81)}) {
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d d(u(rng), u(rng));
      const Eigen::Vector3d g1 = s2::boxplus(g0, d);
      EXPECT_NEAR(g1.norm(), g0.norm(), 1e-12);
      EXPECT_LT((s2::boxminus(g1, g0) - d).norm(), 1e-11);
      EXPECT_LT((s2::boxplus(g0, s2::boxminus(g1, g0)) - g1).norm(), 1e-10);
    }
    // ∂(g ⊞ δ)/∂δ
    Eigen::Matrix<double, 3, 2> Jn;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d e = Eigen::Vector2d::Unit(k) * 1e-6;
      Jn.col(k) = (s2::boxplus(g0, e) - s2::boxplus(g0, -e)) / 2e-6;
    }
    EXPECT_LT((s2::boxplus_jacobian(g0) - Jn).norm(), 1e-7);
  }
}

NavState random_state(std::mt19937& rng) {
  NavState x;
  x.t_ns = 123;
  x.p_w_i = random_vec(rng, 5);
  x.R_w_i = so3::exp(random_vec(rng, 2));
  x.R_i_l = so3::exp(random_vec(rng, 0.2));
  x.t_i_l = random_vec(rng, 0.1);
  x.v_w = random_vec(rng, 2);
  x.b_g = random_vec(rng, 0.01);
  x.b_a = random_vec(rng, 0.1);
  x.g_w = s2::boxplus(Eigen::Vector3d(0, 0, -9.81), Eigen::Vector2d(0.1, -0.2));
  return x;
}

TEST(NavStateManifold, BoxplusBoxminusInverse) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 50; ++i) {
    const NavState x = random_state(rng);
    StateVector d;
    for (int k = 0; k < kStateDim; ++k) d[k] = u(rng);
    const NavState y = boxplus(x, d);
    EXPECT_EQ(y.t_ns, x.t_ns);
    EXPECT_LT((boxminus(y, x) - d).norm(), 1e-11);
    EXPECT_LT(boxminus(x, x).norm(), 1e-15);
  }
}

TEST(NavStateManifold, ErrorJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const NavState ref = random_state(rng);
  StateVector d;
  for (int k = 0; k < kStateDim; ++k) d[k] = u(rng);
  const NavState x = boxplus(ref, d);
  const StateMatrix J = boxplus_error_jacobian(ref, x);
  StateMatrix Jn;
  for (int k = 0; k < kStateDim; ++k) {
    const StateVector e = StateVector::Unit(k) * 1e-6;
    Jn.col(k) = (boxminus(boxplus(x, e), ref) - boxminus(boxplus(x, -e), ref)) / 2e-6;
  }
  EXPECT_LT((J - Jn).norm(), 1e-7);
}

}  // namespace
}  // namespace frlio::core
