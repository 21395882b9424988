#pragma once
// The 2-DOF direct-drive arm of Section 5 (Reyes and Kelly 1997; Table 1 of the paper).
//
// q = 0 is the arm hanging straight down; the forward kinematics implied by the printed J(q)
// and g(q) is  x = [l1 sin q1 + l2 sin(q1+q2),  -l1 cos q1 - l2 cos(q1+q2)].
//
// An arm model is an object with the dimensions and the const member functions below; this one
// is an empty struct (nothing to hold: the closed forms are in the code). The controller and the
// closed loop are templates over the model type and hold a copy of the object (see
// aic/model/arm_model.hpp for the contract). Its scalar type S is a template parameter
// (scalar.hpp): Planar2R is BasicPlanar2R<double>; BasicPlanar2R<Lanes<W>> is the same arm for W
// points in lockstep.

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string_view>

#include "aic/model/arm_model.hpp"
#include "aic/model/physical.hpp"
#include "aic/model/scalar.hpp"

namespace aic::model {

template <class S = double>
struct BasicPlanar2R {
  using Scalar = S;
  // The same arm for another scalar type.
  template <class T>
  using WithScalar = BasicPlanar2R<T>;
  static constexpr int kJoints = 2;               // n
  static constexpr int kTask = 2;                 // m
  static constexpr int kKinematicParameters = 2;  // r: θk = [l1, l2] (m)
  static constexpr int kDynamicParameters = 5;    // p: θd of Table 1
  static constexpr int kMaxKinematicParameters = kKinematicParameters;
  static constexpr int kMaxDynamicParameters = kDynamicParameters;
  static constexpr const char* kName = "planar2r";
  static constexpr const char* kDynamicParameterUnits = "N m s^2/rad (1-3), N m (4-5)";

  using JointVector = Eigen::Matrix<S, kJoints, 1>;
  using TaskVector = Eigen::Matrix<S, kTask, 1>;
  using JointMatrix = Eigen::Matrix<S, kJoints, kJoints>;
  using Jacobian = Eigen::Matrix<S, kTask, kJoints>;
  using KinematicParameters = Eigen::Matrix<S, kKinematicParameters, 1>;
  using DynamicParameters = Eigen::Matrix<S, kDynamicParameters, 1>;
  using DynamicRegressor = Eigen::Matrix<S, kJoints, kDynamicParameters>;
  using ContactRegressor = Eigen::Matrix<S, kJoints, kKinematicParameters>;
  using KinematicRegressor = Eigen::Matrix<S, kTask, kKinematicParameters>;

  // The trigonometric terms of one joint configuration. Computed once per evaluation and shared
  // by every function below, since the plant and the controller use the same q many times.
  struct Configuration {
    S s1, c1;    // sin q1, cos q1
    S s2, c2;    // sin q2, cos q2
    S s12, c12;  // sin(q1+q2), cos(q1+q2)
  };

  // Lane j of a configuration of points in lockstep (simulation/lockstep.hpp): the point's own.
  static auto configuration_lane(const Configuration& k, int j) {
    return typename BasicPlanar2R<double>::Configuration{
        lane(k.s1, j), lane(k.c1, j), lane(k.s2, j), lane(k.c2, j), lane(k.s12, j), lane(k.c12, j)};
  }

  int kinematic_parameter_count() const { return kKinematicParameters; }
  int dynamic_parameter_count() const { return kDynamicParameters; }
  std::string_view name() const { return kName; }

  Configuration configure(const JointVector& q) const {
    Configuration k{};
    // The project's sine and cosine (scalar.hpp): the same bits for one point and in a lane.
    model::sincos(q[0], k.s1, k.c1);
    model::sincos(q[1], k.s2, k.c2);
    // Angle addition instead of two more trigonometric calls.
    k.s12 = k.s1 * k.c2 + k.c1 * k.s2;
    k.c12 = k.c1 * k.c2 - k.s1 * k.s2;
    return k;
  }

  // x = K(q; θk), eq. (1).
  TaskVector forward_kinematics(const Configuration& k, const KinematicParameters& th) const {
    return {th[0] * k.s1 + th[1] * k.s12, -th[0] * k.c1 - th[1] * k.c12};
  }

  // The joints' origins in the task plane, column i joint i + 1's: the shoulder at the base, the
  // elbow at the end of link 1 (for drawing the arm; the tip is forward_kinematics).
  Eigen::Matrix<S, 2, 2> joint_origins(const Configuration& k,
                                       const KinematicParameters& th) const {
    Eigen::Matrix<S, 2, 2> o;
    o << 0.0, th[0] * k.s1,  //
        0.0, -th[0] * k.c1;
    return o;
  }

  // J(q; θk) = ∂K/∂q, as printed in Section 5.
  Jacobian jacobian(const Configuration& k, const KinematicParameters& th) const {
    Jacobian j;
    j << th[0] * k.c1 + th[1] * k.c12, th[1] * k.c12,  //
        th[0] * k.s1 + th[1] * k.s12, th[1] * k.s12;
    return j;
  }

  // J̇(q, q̇; θk) q̇: the time derivative of J along q̇ with θk held constant, eq. (3).
  TaskVector jacobian_derivative_times_velocity(const Configuration& k, const JointVector& qd,
                                                const KinematicParameters& th) const {
    const S w1 = qd[0] * qd[0];
    const S w12 = (qd[0] + qd[1]) * (qd[0] + qd[1]);
    return {-th[0] * k.s1 * w1 - th[1] * k.s12 * w12, th[0] * k.c1 * w1 + th[1] * k.c12 * w12};
  }

  // M(q; θd), Section 5.
  JointMatrix inertia(const Configuration& k, const DynamicParameters& th) const {
    JointMatrix m;
    const S off = th[2] + th[1] * k.c2;
    m << th[0] + 2.0 * th[1] * k.c2, off,  //
        off, th[2];
    return m;
  }

  // Positive definiteness of M(q; θd) for every q, exactly. det M = θd1 θd3 − θd3² − θd2² cos² q2
  // (the off-diagonal terms 2 θd2 θd3 cos q2 cancel) is smallest at cos² q2 = 1, which q2 = 0 or
  // π reaches. A symmetric 2×2 matrix is positive definite iff one diagonal entry and the
  // determinant are > 0 (Sylvester's criterion, taken on M22 = θd3, which does not depend on q),
  // so M(q; θd) is positive definite for every q iff
  //   θd3 > 0  and  θd1 θd3 − θd3² − θd2² > 0.
  // θd1 > 0 is not a third condition: it follows (θd1 > θd3 + θd2²/θd3 > 0), and so does
  // M11 = θd1 + 2 θd2 cos q2 > 0. For an arm in physical form (physical.hpp) the smallest
  // determinant is J2 (m1 lc1² + I1) + l1² [m2 m_p (l2 − lc2)² + (m2 + m_p)(I2 + I_p)], > 0 when
  // the link inertias are.
  // The two quantities of InertiaDefiniteness, as the loader's messages name them.
  static constexpr const char* kInertiaDiagonal = "θd3";
  static constexpr const char* kInertiaSmallestDeterminant = "θd1 θd3 − θd3² − θd2²";
  InertiaDefiniteness inertia_definiteness(const DynamicParameters& th) const {
    return {th[2], th[0] * th[2] - th[2] * th[2] - th[1] * th[1]};
  }

  // C(q, q̇; θd) q̇, Section 5.
  JointVector coriolis_times_velocity(const Configuration& k, const JointVector& qd,
                                      const DynamicParameters& th) const {
    return {-th[1] * k.s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), th[1] * k.s2 * qd[0] * qd[0]};
  }

  // g(q; θd), Section 5.
  JointVector gravity(const Configuration& k, const DynamicParameters& th) const {
    return {th[3] * k.s1 + th[4] * k.s12, th[4] * k.s12};
  }

  // Y_d(q, q̇, q̈) with Y_d θd = M q̈ + C q̇ + g, Property 3 / eq. (8). The paper prints the (1,1)
  // entry as q̇1; the identity requires q̈1 (a misprint).
  DynamicRegressor dynamic_regressor(const Configuration& k, const JointVector& qd,
                                     const JointVector& qdd) const {
    DynamicRegressor y;
    const S y12 = (2.0 * qdd[0] + qdd[1]) * k.c2 - (2.0 * qd[0] + qd[1]) * qd[1] * k.s2;
    const S y22 = qdd[0] * k.c2 + qd[0] * qd[0] * k.s2;
    y << qdd[0], y12, qdd[1], k.s1, k.s12,  //
        0.0, y22, qdd[0] + qdd[1], 0.0, k.s12;
    return y;
  }

  // Y_e(q, f) with Y_e θk = Jᵀ f, Property 4 / eq. (9).
  ContactRegressor contact_regressor(const Configuration& k, const TaskVector& f) const {
    ContactRegressor y;
    const S e1 = f[0] * k.c1 + f[1] * k.s1;
    const S e12 = f[0] * k.c12 + f[1] * k.s12;
    y << e1, e12,  //
        0.0, e12;
    return y;
  }

  // Y_k(q, q̇) with Y_k θk = J q̇ = ẋ, Property 1 / eq. (4).
  KinematicRegressor kinematic_regressor(const Configuration& k, const JointVector& qd) const {
    KinematicRegressor y;
    const S w12 = qd[0] + qd[1];
    y << qd[0] * k.c1, w12 * k.c12,  //
        qd[0] * k.s1, w12 * k.s12;
    return y;
  }

  // The joint configuration reaching x with the given elbow sign (sign of q2), or nothing when x
  // is out of reach. At the boundary of the workspace both elbows give q2 = 0 (or π).
  std::optional<JointVector> inverse_kinematics(const TaskVector& x, const KinematicParameters& th,
                                                Elbow elbow) const {
    const double l1 = th[0];
    const double l2 = th[1];
    // In the frame (u, v) = (x1, -x2) the arm is a standard 2R arm with angles measured from v.
    const double u = x[0];
    const double v = -x[1];
    const double c2 = (u * u + v * v - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    constexpr double kSlack = 1e-12;
    if (!(c2 <= 1.0 + kSlack && c2 >= -1.0 - kSlack)) return std::nullopt;
    const double c2c = std::fmin(1.0, std::fmax(-1.0, c2));
    double s2 = std::sqrt(1.0 - c2c * c2c);
    if (elbow == Elbow::kNegative) s2 = -s2;
    const double q2 = std::atan2(s2, c2c);
    const double q1 = std::atan2(u, v) - std::atan2(l2 * s2, l1 + l2 * c2c);
    return JointVector{q1, q2};
  }

  // The distances from the base that the tip reaches: the annulus |l1 − l2| ≤ ‖x‖ ≤ l1 + l2,
  // where inverse_kinematics finds a configuration.
  struct Reach {
    double inner = 0.0;  // m
    double outer = 0.0;  // m
  };
  Reach reach(const KinematicParameters& th) const { return {std::fabs(th[0] - th[1]), th.sum()}; }

  // θd from the physical description (the formulas are in physical.hpp).
  static DynamicParameters dynamic_parameters(const PhysicalParameters& a) {
    return dynamic_parameters_of(a);
  }

  // det J = l1 l2 sin q2: the arm is singular (Assumption 1 fails) at q2 = 0 or π.
  S jacobian_determinant(const Configuration& k, const KinematicParameters& th) const {
    return th[0] * th[1] * k.s2;
  }
};

using Planar2R = BasicPlanar2R<double>;

}  // namespace aic::model
