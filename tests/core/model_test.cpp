// Invariants of every arm model: regressor identities, Jacobians against finite differences,
// inverse kinematics round trips and a positive definite inertia matrix. Typed over the models,
// so a new model runs the same suite by being added to ArmModels.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"

namespace {

using aic::model::Elbow;

template <class Arm>
class ArmModelTest : public ::testing::Test {
 protected:
  using JV = typename Arm::JointVector;
  using TV = typename Arm::TaskVector;
  std::mt19937 rng{12345};
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  JV random_joints(double span) {
    JV v;
    for (int i = 0; i < Arm::kJoints; ++i) v[i] = uniform(-span, span);
    return v;
  }
  TV random_task(double span) {
    TV v;
    for (int i = 0; i < Arm::kTask; ++i) v[i] = uniform(-span, span);
    return v;
  }
  typename Arm::KinematicParameters random_kinematics() {
    typename Arm::KinematicParameters k;
    for (int i = 0; i < Arm::kKinematicParameters; ++i) k[i] = uniform(0.2, 0.8);
    return k;
  }
  typename Arm::DynamicParameters random_dynamics() {
    typename Arm::DynamicParameters d;
    for (int i = 0; i < Arm::kDynamicParameters; ++i) d[i] = uniform(-5.0, 5.0);
    return d;
  }
  static constexpr int kSamples = 500;
};

using ArmModels = ::testing::Types<aic::model::Planar2R, aic::model::Planar2RHorizontal>;
TYPED_TEST_SUITE(ArmModelTest, ArmModels);

TYPED_TEST(ArmModelTest, DynamicRegressorTimesParametersEqualsInverseDynamics) {
  using Arm = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const auto q = this->random_joints(3.2), qd = this->random_joints(5.0),
               qdd = this->random_joints(20.0);
    const auto th = this->random_dynamics();
    const auto k = Arm{}.configure(q);
    const typename Arm::JointVector lhs = Arm{}.dynamic_regressor(k, qd, qdd) * th;
    const typename Arm::JointVector rhs = Arm{}.inertia(k, th) * qdd +
                                          Arm{}.coriolis_times_velocity(k, qd, th) +
                                          Arm{}.gravity(k, th);
    EXPECT_LT((lhs - rhs).norm(), 1e-11 * (1.0 + rhs.norm())) << "sample " << s;
  }
}

TYPED_TEST(ArmModelTest, ContactRegressorTimesKinematicParametersEqualsJacobianTransposeForce) {
  using Arm = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const auto q = this->random_joints(3.2);
    const auto f = this->random_task(100.0);
    const auto th = this->random_kinematics();
    const auto k = Arm{}.configure(q);
    const typename Arm::JointVector lhs = Arm{}.contact_regressor(k, f) * th;
    const typename Arm::JointVector rhs = Arm{}.jacobian(k, th).transpose() * f;
    EXPECT_LT((lhs - rhs).norm(), 1e-12 * (1.0 + rhs.norm())) << "sample " << s;
  }
}

TYPED_TEST(ArmModelTest, KinematicRegressorTimesKinematicParametersEqualsTaskVelocity) {
  using Arm = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const auto q = this->random_joints(3.2), qd = this->random_joints(5.0);
    const auto th = this->random_kinematics();
    const auto k = Arm{}.configure(q);
    const typename Arm::TaskVector lhs = Arm{}.kinematic_regressor(k, qd) * th;
    const typename Arm::TaskVector rhs = Arm{}.jacobian(k, th) * qd;
    EXPECT_LT((lhs - rhs).norm(), 1e-12 * (1.0 + rhs.norm())) << "sample " << s;
  }
}

TYPED_TEST(ArmModelTest, JacobianMatchesCentralDifferencesOfForwardKinematics) {
  using Arm = TypeParam;
  constexpr double h = 1e-6;
  for (int s = 0; s < this->kSamples; ++s) {
    const auto q = this->random_joints(3.2);
    const auto th = this->random_kinematics();
    typename Arm::Jacobian fd;
    for (int j = 0; j < Arm::kJoints; ++j) {
      auto qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      fd.col(j) = (Arm{}.forward_kinematics(Arm{}.configure(qp), th) -
                   Arm{}.forward_kinematics(Arm{}.configure(qm), th)) /
                  (2 * h);
    }
    EXPECT_LT((fd - Arm{}.jacobian(Arm{}.configure(q), th)).norm(), 1e-8) << "sample " << s;
  }
}

TYPED_TEST(ArmModelTest, JacobianDerivativeTimesVelocityMatchesFiniteDifferenceAlongVelocity) {
  using Arm = TypeParam;
  constexpr double h = 1e-6;
  for (int s = 0; s < this->kSamples; ++s) {
    const auto q = this->random_joints(3.2), qd = this->random_joints(5.0);
    const auto th = this->random_kinematics();
    // d/dt J(q(t)) q̇ with q(t) = q + t q̇ and q̇ held.
    const typename Arm::TaskVector fd =
        (Arm{}.jacobian(Arm{}.configure(typename Arm::JointVector(q + h * qd)), th) -
         Arm{}.jacobian(Arm{}.configure(typename Arm::JointVector(q - h * qd)), th)) *
        qd / (2 * h);
    const auto exact = Arm{}.jacobian_derivative_times_velocity(Arm{}.configure(q), qd, th);
    EXPECT_LT((fd - exact).norm(), 1e-6 * (1.0 + exact.norm())) << "sample " << s;
  }
}

TYPED_TEST(ArmModelTest, InverseKinematicsRoundTripsForBothElbows) {
  using Arm = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const auto th = this->random_kinematics();
    for (Elbow elbow : {Elbow::kPositive, Elbow::kNegative}) {
      auto q = this->random_joints(3.0);
      q[Arm::kJoints - 1] = (elbow == Elbow::kPositive ? 1.0 : -1.0) * this->uniform(0.05, 3.0);
      const auto x = Arm{}.forward_kinematics(Arm{}.configure(q), th);
      const auto solved = Arm{}.inverse_kinematics(x, th, elbow);
      ASSERT_TRUE(solved.has_value()) << "sample " << s;
      const auto x2 = Arm{}.forward_kinematics(Arm{}.configure(*solved), th);
      EXPECT_LT((x2 - x).norm(), 1e-10) << "sample " << s;
      const double q_last = (*solved)[Arm::kJoints - 1];
      EXPECT_EQ(q_last > 0.0, elbow == Elbow::kPositive) << "sample " << s;
    }
  }
}

TYPED_TEST(ArmModelTest, InverseKinematicsRejectsUnreachablePoints) {
  using Arm = TypeParam;
  const auto th = this->random_kinematics();
  typename Arm::TaskVector far = Arm::TaskVector::Zero();
  far[0] = 2.0 * th.sum();
  EXPECT_FALSE(Arm{}.inverse_kinematics(far, th, Elbow::kPositive).has_value());
}

// The exact check of M(q; θd) over every q: its smallest determinant is det M at q2 = 0 and π,
// the verdict agrees with M's eigenvalues over a grid of q2 away from the boundary, and the
// boundary θd1 θd3 − θd3² − θd2² = 0 is refused (just inside, on, just outside).
TYPED_TEST(ArmModelTest, InertiaDefinitenessIsExactOverEveryConfiguration) {
  using Arm = TypeParam;
  static_assert(aic::model::ExactInertiaCheck<Arm>);
  auto with = [](double a, double b, double c) {
    typename Arm::DynamicParameters th = Arm::DynamicParameters::Constant(1.0);
    th.template head<3>() << a, b, c;
    return th;
  };
  EXPECT_TRUE(Arm{}.inertia_definiteness(with(2.000000001, 1.0, 1.0)).everywhere());
  EXPECT_FALSE(Arm{}.inertia_definiteness(with(2.0, 1.0, 1.0)).everywhere());
  EXPECT_FALSE(Arm{}.inertia_definiteness(with(1.999999999, 1.0, 1.0)).everywhere());
  EXPECT_EQ(Arm{}.inertia_definiteness(with(2.0, 1.0, 1.0)).smallest_determinant, 0.0);
  // θd3 ≤ 0: negative definite with a positive determinant, and θd3 = 0 on its edge.
  EXPECT_FALSE(Arm{}.inertia_definiteness(with(-4.0, 1.0, -1.0)).everywhere());
  EXPECT_GT(Arm{}.inertia_definiteness(with(-4.0, 1.0, -1.0)).smallest_determinant, 0.0);
  EXPECT_FALSE(Arm{}.inertia_definiteness(with(1.0, 0.0, 0.0)).everywhere());
  EXPECT_TRUE(Arm{}.inertia_definiteness(with(1.0, 0.0, 1e-300)).everywhere());
  // The estimate: positive definite at cos q2 = 0, singular at |cos q2| = 2/3.
  const auto example = with(0.2, 0.15, 0.1);
  EXPECT_FALSE(Arm{}.inertia_definiteness(example).everywhere());
  EXPECT_NEAR(Arm{}.inertia(Arm{}.configure({0.3, 1.5707963267948966}), example).determinant(),
              0.01, 1e-15);
  EXPECT_NEAR(Arm{}.inertia(Arm{}.configure({0.3, std::acos(2.0 / 3.0)}), example).determinant(),
              0.0, 1e-16);
  for (int s = 0; s < this->kSamples; ++s) {
    const auto th = this->random_dynamics();
    const auto d = Arm{}.inertia_definiteness(th);
    EXPECT_EQ(d.diagonal, Arm{}.inertia(Arm{}.configure({0.3, 0.0}), th)(1, 1));
    for (double q2 : {0.0, 3.141592653589793}) {
      const double det = Arm{}.inertia(Arm{}.configure({0.3, q2}), th).determinant();
      EXPECT_NEAR(d.smallest_determinant, det, 1e-12 * (1.0 + std::fabs(det)));
    }
    if (std::fabs(d.smallest_determinant) < 1e-6 || std::fabs(d.diagonal) < 1e-6) continue;
    double smallest_eigenvalue = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 126; ++i) {
      const double q2 = -3.15 + 0.05 * i;
      const Eigen::SelfAdjointEigenSolver<typename Arm::JointMatrix> eig(
          Arm{}.inertia(Arm{}.configure({0.3, q2}), th));
      smallest_eigenvalue = std::fmin(smallest_eigenvalue, eig.eigenvalues().minCoeff());
    }
    // Where it is not positive definite, M22 = θd3 < 0 at every q or det M < 0 at q2 = 0, which
    // the grid holds (to 1e-15).
    EXPECT_EQ(d.everywhere(), smallest_eigenvalue > 0.0) << th.transpose();
  }
}

TEST(Planar2R, InertiaIsSymmetricPositiveDefiniteOverTheWorkspaceForTable1Parameters) {
  using Arm = aic::model::Planar2R;
  Arm::DynamicParameters th;
  th << 2.351, 0.084, 0.102, 38.465, 1.825;
  for (double q2 = -3.14159; q2 <= 3.14159; q2 += 0.01) {
    const auto m = Arm{}.inertia(Arm{}.configure({0.3, q2}), th);
    EXPECT_DOUBLE_EQ(m(0, 1), m(1, 0));
    const Eigen::SelfAdjointEigenSolver<Arm::JointMatrix> eig(m);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "q2 = " << q2;
  }
}

TEST(Planar2R, HangsStraightDownAtZeroConfiguration) {
  using Arm = aic::model::Planar2R;
  const auto x = Arm{}.forward_kinematics(Arm{}.configure({0.0, 0.0}), {0.45, 0.45});
  EXPECT_NEAR(x[0], 0.0, 1e-15);
  EXPECT_NEAR(x[1], -0.9, 1e-15);
}

}  // namespace
