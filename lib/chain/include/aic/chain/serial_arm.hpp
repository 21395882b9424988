#pragma once
// A serial arm of N revolute joints (N = 2 or 3, task m = N) derived from a Chain
// (aic/chain/chain.hpp): the object-model contract of the controller (the arm's M, C q̇, g, the
// regressors Y_d, Y_k, Y_e, kinematics and inverse kinematics). Constructed once (any cost: the
// derivation of docs/arm_derivation.md, aic/chain/derivation.hpp); every member function after
// that is const and allocates nothing.
//
// θd holds no length of the chain as a separate factor of Y_d: each θd_k is a polynomial of the
// inertial symbols, the lengths and g (dynamic_parameter_formula), and Y_d(q, q̇, q̈) depends on
// q, q̇, q̈ and the structure only. For the paper's arm it is Table 1's θd, in its order.
// θk: the lengths of joints 2..N and of the tip, x = x0 + W(q) θk (x0: the first joint's origin,
// known structure).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "aic/chain/chain.hpp"
#include "aic/chain/derivation.hpp"
#include "aic/model/arm_model.hpp"

namespace aic::chain {

// The bounds of θk and θd of any chain of up to 3 joints. θk: each of the three offsets that
// enter it (joints 2, 3 and the tip) spans at most the three directions of space. θd: the largest
// count the derivation gives, reached by a generic spatial 3-joint chain (random axes, rotations,
// three lengths in random directions per offset, every inertial parameter nonzero, gravity in a
// random direction): tests/chain/serial_arm_kdl_test.cpp states and checks it.
inline constexpr int kMaxChainKinematicParameters = 9;
inline constexpr int kMaxChainDynamicParameters = 25;
// The bounds of a planar 2-joint chain: two offsets (joint 2, the tip) of at most three lengths
// each; θd: M has four coefficients (M11's and M22's constants, the cos q2 and sin q2 terms of
// M12, of which M11's are twice) and g four (cos and sin of q1 + q2 in g2, of q1 in g1 besides),
// whatever the lengths, reached with every inertial parameter nonzero (serial_arm_kdl_test.cpp).
// Smaller bounds make the closed loop's state, sized by them, smaller.
inline constexpr int kMaxPlanarKinematicParameters = 6;
inline constexpr int kMaxPlanarDynamicParameters = 8;

template <int N>
class SerialArm {
  static_assert(N == 2 || N == 3, "SerialArm<N>: N = 2 or 3 joints");

 public:
  static constexpr int kJoints = N;
  static constexpr int kTask = N;
  static constexpr int kKinematicParameters = Eigen::Dynamic;
  static constexpr int kDynamicParameters = Eigen::Dynamic;
  static constexpr int kMaxKinematicParameters =
      N == 2 ? kMaxPlanarKinematicParameters : kMaxChainKinematicParameters;
  static constexpr int kMaxDynamicParameters =
      N == 2 ? kMaxPlanarDynamicParameters : kMaxChainDynamicParameters;
  // The basis functions a Configuration holds. N = 3: the model's own, products of one factor
  // per joint (1, cos, sin, cos 2q, sin 2q), numbered as Derivation::basis (at most 5^3). N = 2:
  // all nine products of 1, cos q_i, sin q_i, [1, c2, s2, c1, c1 c2, c1 s2, s1, s1 c2, s1 s2]
  // (a planar chain's terms have no double angle: the derivation refuses one otherwise), so
  // configure computes them in closed form.
  static constexpr int kBasis = N == 2 ? 9 : 125;

  using JointVector = Eigen::Matrix<double, kJoints, 1>;
  using TaskVector = Eigen::Matrix<double, kTask, 1>;
  using JointMatrix = Eigen::Matrix<double, kJoints, kJoints>;
  using Jacobian = Eigen::Matrix<double, kTask, kJoints>;
  using KinematicParameters =
      Eigen::Matrix<double, kKinematicParameters, 1, 0, kMaxKinematicParameters, 1>;
  using DynamicParameters =
      Eigen::Matrix<double, kDynamicParameters, 1, 0, kMaxDynamicParameters, 1>;
  using DynamicRegressor =
      Eigen::Matrix<double, kJoints, kDynamicParameters, 0, kJoints, kMaxDynamicParameters>;
  using ContactRegressor =
      Eigen::Matrix<double, kJoints, kKinematicParameters, 0, kJoints, kMaxKinematicParameters>;
  using KinematicRegressor =
      Eigen::Matrix<double, kTask, kKinematicParameters, 0, kTask, kMaxKinematicParameters>;

  // The per-q data: the basis functions the model's terms use, the base-frame joint axes and the
  // columns of W(q) (each length's direction in the base frame).
  // A planar chain (N = 2) turns every length's direction by φ_f = Σ_{i ≤ f} σ_i q_i about the
  // plane's normal (σ_i = ±1: joint i's axis along or against it), so its W(q) columns are kept
  // in the task's two coordinates and the axes are not needed (an empty matrix).
  struct Configuration {
    std::array<double, kBasis> phi;
    Eigen::Matrix<double, 3, N == 3 ? 3 : 0> axes;            // z_i, base frame (N = 3)
    Eigen::Matrix<double, kTask, kMaxKinematicParameters> w;  // W(q) columns, task coordinates
  };

  // Derives the model from `chain` with gravity (m/s², base frame). Throws std::invalid_argument
  // (derivation.hpp says for what).
  SerialArm(const Chain& chain, const Eigen::Vector3d& gravity)
      : chain_(chain),
        d_(derive(chain, gravity, N, kMaxKinematicParameters, kMaxDynamicParameters)),
        name_(chain.source.empty() ? std::string("chain") : chain.source) {
    r_ = static_cast<int>(d_.lengths.size());
    p_ = static_cast<int>(d_.parameters.size());
    for (int i = 0; i < N; ++i) {
      axis_[static_cast<std::size_t>(i)] = d_.axes[static_cast<std::size_t>(i)];
      rotation_[static_cast<std::size_t>(i)] = d_.rotations[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < N; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      axis_in_previous_[iu] = rotation_[iu] * axis_[iu];
      rotation_is_identity_[iu] = rotation_[iu] == Eigen::Matrix3d::Identity();
      axis_code_[iu] = -1;
      for (int c = 0; c < 3; ++c) {
        if (axis_[iu] == Eigen::Vector3d::Unit(c)) axis_code_[iu] = c;
        if (axis_[iu] == -Eigen::Vector3d::Unit(c)) axis_code_[iu] = c + 3;
      }
      first_length_[iu] = r_;
      for (int m = r_ - 1; m >= 0; --m)
        if (d_.lengths[static_cast<std::size_t>(m)].frame >= i) first_length_[iu] = m;
    }
    for (int k = 0; k < r_; ++k) {
      frame_[static_cast<std::size_t>(k)] = d_.lengths[static_cast<std::size_t>(k)].frame;
      direction_[static_cast<std::size_t>(k)] = d_.lengths[static_cast<std::size_t>(k)].direction;
    }
    if constexpr (N == 2) {
      // σ_i and the directions at q = 0 in the task's coordinates (the chain is planar:
      // derivation.cpp refused it otherwise).
      const int normal = 3 - d_.task_axes[0] - d_.task_axes[1];
      Eigen::Matrix<double, 3, N> axes;
      Eigen::Matrix<double, 3, kMaxKinematicParameters> w;
      base_vectors({1.0, 1.0}, {0.0, 0.0}, axes, w);
      for (int i = 0; i < N; ++i)
        sigma_[static_cast<std::size_t>(i)] = axes(normal, i) > 0.0 ? 1.0 : -1.0;
      for (int m = 0; m < r_; ++m)
        planar_direction_[static_cast<std::size_t>(m)] = {w(d_.task_axes[0], m),
                                                          w(d_.task_axes[1], m)};
      base_offset_task_ = {d_.base_offset[d_.task_axes[0]], d_.base_offset[d_.task_axes[1]]};
    } else {
      base_offset_task_ = d_.base_offset;
    }
    for (int i = 0; i < kTask; ++i)
      task_[static_cast<std::size_t>(i)] = d_.task_axes[static_cast<std::size_t>(i)];
    for (const auto& f : d_.basis) {
      std::array<int, N> a{};
      for (int i = 0; i < N; ++i) a[static_cast<std::size_t>(i)] = f[static_cast<std::size_t>(i)];
      basis_.push_back(a);
    }
    programs_ = compile(d_);
    if constexpr (N == 2) {
      // The operations' slots become indices of the closed-form nine (Configuration).
      for (Program* program :
           {&programs_.inertia, &programs_.coriolis, &programs_.gravity, &programs_.regressor}) {
        for (Operation& op : program->operations) {
          const auto& f = basis_[op.slot];
          if (f[0] > 2 || f[1] > 2)
            throw std::logic_error("aic::chain: a planar chain's term with a double angle");
          op.slot = static_cast<std::uint8_t>(3 * f[0] + f[1]);
        }
      }
    }
    regressor_ = interleaved(programs_.regressor);
    for (int k = 0; k < p_; ++k) {
      units_.push_back(d_.parameter_is_gravity[static_cast<std::size_t>(k)] ? "N m" : "N m s²/rad");
      names_.push_back("θd" + std::to_string(k + 1));
    }
    for (const auto& l : d_.lengths) kinematic_names_.push_back(l.name);
    need_double_angle_ = false;
    for (const auto& f : basis_)
      for (int x : f) need_double_angle_ = need_double_angle_ || x >= 3;
  }

  int kinematic_parameter_count() const { return r_; }
  int dynamic_parameter_count() const { return p_; }
  std::string_view name() const { return name_; }
  const Chain& chain() const { return chain_; }
  const Derivation& derivation() const { return d_; }

  // θd and θk of a chain with this model's structure (the true plant, or a nominal description);
  // std::invalid_argument saying what differs otherwise.
  DynamicParameters dynamic_parameters(const Chain& c) const {
    const auto v = dynamic_parameter_values(d_, c);
    DynamicParameters th(p_);
    for (int k = 0; k < p_; ++k) th[k] = v[static_cast<std::size_t>(k)];
    return th;
  }
  KinematicParameters kinematic_parameters(const Chain& c) const {
    const auto v = kinematic_parameter_values(d_, c);
    KinematicParameters th(r_);
    for (int k = 0; k < r_; ++k) th[k] = v[static_cast<std::size_t>(k)];
    return th;
  }
  // "θd2", "θd2 = l_elbow·h2x" (h: first moment m c, J: inertia about the joint frame's origin,
  // both in the joint frame), "N m s²/rad" or "N m"; θk: the lengths' names, in m.
  const std::vector<std::string>& dynamic_parameter_names() const { return names_; }
  const std::string& dynamic_parameter_formula(int k) const {
    return d_.parameter_formulas[static_cast<std::size_t>(k)];
  }
  const std::vector<std::string>& dynamic_parameter_units() const { return units_; }
  const std::vector<std::string>& kinematic_parameter_names() const { return kinematic_names_; }
  // The base-frame coordinates of the tip that form the task x.
  std::array<int, kTask> task_axes() const { return task_; }

  Configuration configure(const JointVector& q) const {
    Configuration k;
    configure(q, k);
    return k;
  }
  // The same written into `k` (model::configure): a loop's configuration is overwritten in place,
  // not copied (for N = 3 it holds 125 basis values).
  void configure(const JointVector& q, Configuration& k) const {
    if constexpr (N == 2) {
      const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
      const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
      k.phi = {1.0, c2, s2, c1, c1 * c2, c1 * s2, s1, s1 * c2, s1 * s2};
      // cos, sin of φ_1 = σ_1 q_1 and φ_2 = φ_1 + σ_2 q_2 by angle addition.
      // The lengths of frame 0 (joint 2's offset) come first, then those of frame 1 (the tip's).
      const double sf1 = sigma_[0] * s1, sf2 = sigma_[1] * s2;
      const double cos1 = c1, sin1 = sf1;
      const double cos2 = c1 * c2 - sf1 * sf2, sin2 = sf1 * c2 + c1 * sf2;
      const int split = first_length_[1];
      for (int m = 0; m < split; ++m) {
        const auto& w0 = planar_direction_[static_cast<std::size_t>(m)];
        k.w(0, m) = cos1 * w0[0] - sin1 * w0[1];
        k.w(1, m) = sin1 * w0[0] + cos1 * w0[1];
      }
      for (int m = split; m < r_; ++m) {
        const auto& w0 = planar_direction_[static_cast<std::size_t>(m)];
        k.w(0, m) = cos2 * w0[0] - sin2 * w0[1];
        k.w(1, m) = sin2 * w0[0] + cos2 * w0[1];
      }
    } else {
      std::array<std::array<double, kFactors>, N> f;
      for (int i = 0; i < N; ++i) {
        auto& fi = f[static_cast<std::size_t>(i)];
        const double c = std::cos(q[i]), s = std::sin(q[i]);
        fi[0] = 1.0;
        fi[1] = c;
        fi[2] = s;
        if (need_double_angle_) {
          fi[3] = c * c - s * s;
          fi[4] = 2.0 * s * c;
        }
      }
      for (std::size_t b = 0; b < basis_.size(); ++b) {
        double v = f[0][static_cast<std::size_t>(basis_[b][0])];
        for (int i = 1; i < N; ++i)
          v *= f[static_cast<std::size_t>(i)]
                [static_cast<std::size_t>(basis_[b][static_cast<std::size_t>(i)])];
        k.phi[b] = v;
      }
      std::array<double, N> c, sn;
      for (int i = 0; i < N; ++i)
        c[static_cast<std::size_t>(i)] = f[static_cast<std::size_t>(i)][1],
        sn[static_cast<std::size_t>(i)] = f[static_cast<std::size_t>(i)][2];
      base_vectors(c, sn, k.axes, k.w);
    }
  }

  // Whether `other.configure(q)` equals this model's for every q (model::same_configuration):
  // it reads the same structure (joint axes and rotations, the lengths' frames and directions,
  // the basis functions).
  bool same_configuration(const SerialArm& other) const {
    if (r_ != other.r_ || basis_ != other.basis_ || first_length_ != other.first_length_ ||
        axis_code_ != other.axis_code_ || rotation_is_identity_ != other.rotation_is_identity_ ||
        sigma_ != other.sigma_ || need_double_angle_ != other.need_double_angle_)
      return false;
    for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
      if (axis_[i] != other.axis_[i] || rotation_[i] != other.rotation_[i] ||
          axis_in_previous_[i] != other.axis_in_previous_[i])
        return false;
    }
    for (std::size_t m = 0; m < static_cast<std::size_t>(r_); ++m) {
      if (direction_[m] != other.direction_[m] ||
          planar_direction_[m] != other.planar_direction_[m])
        return false;
    }
    return true;
  }

  // x = K(q; θk) = x0 + W(q) θk, eq. (1).
  TaskVector forward_kinematics(const Configuration& k, const KinematicParameters& th) const {
    TaskVector x = base_offset_task_;
    for (int j = 0; j < r_; ++j) x += th[j] * k.w.col(j);
    return x;
  }

  // The joints' origins in task coordinates, column i joint i + 1's: the base offset and the
  // lengths of the frames before joint i + 1's (for drawing the arm; the tip is
  // forward_kinematics, and x − origin_i is what joint i + 1 turns, as in the Jacobian below).
  Eigen::Matrix<double, kTask, N> joint_origins(const Configuration& k,
                                                const KinematicParameters& th) const {
    Eigen::Matrix<double, kTask, N> o;
    TaskVector at = base_offset_task_;
    int j = 0;
    for (int i = 0; i < N; ++i) {
      for (; j < r_ && frame_[static_cast<std::size_t>(j)] < i; ++j) at += th[j] * k.w.col(j);
      o.col(i) = at;
    }
    return o;
  }

  // J(q; θk) = ∂K/∂q: column i = Σ_{lengths j moved by joint i} θk_j z_i × w_j.
  Jacobian jacobian(const Configuration& k, const KinematicParameters& th) const {
    Jacobian jac;
    TaskVector beyond = TaskVector::Zero();  // Σ θk_j w_j over the lengths of frames ≥ i
    if constexpr (N == 2) {
      const int split = first_length_[1];
      for (int j = r_ - 1; j >= split; --j) beyond += th[j] * k.w.col(j);
      jac.col(1) = sigma_[1] * perp(beyond);
      for (int j = split - 1; j >= 0; --j) beyond += th[j] * k.w.col(j);
      jac.col(0) = sigma_[0] * perp(beyond);
      return jac;
    }
    int j = r_ - 1;
    for (int i = N - 1; i >= 0; --i) {
      for (; j >= 0 && frame_[static_cast<std::size_t>(j)] >= i; --j) beyond += th[j] * k.w.col(j);
      if constexpr (N == 2)
        jac.col(i) = sigma_[static_cast<std::size_t>(i)] * perp(beyond);
      else
        jac.col(i) = k.axes.col(i).cross(beyond);
    }
    return jac;
  }

  // J̇(q, q̇; θk) q̇ with θk held constant, eq. (3): Σ_j θk_j (ω̇_f × w_j + ω_f × (ω_f × w_j)),
  // ω_f = Σ_{i ≤ f} z_i q̇_i the angular velocity of frame f, ω̇_f = Σ_{i ≤ f} (ω_{i-1} × z_i) q̇_i
  // (zero for a planar chain, whose ω_f × (ω_f × w_j) is −ω_f² w_j).
  TaskVector jacobian_derivative_times_velocity(const Configuration& k, const JointVector& qd,
                                                const KinematicParameters& th) const {
    if constexpr (N == 2) {
      const double w1 = sigma_[0] * qd[0], w2 = w1 + sigma_[1] * qd[1];
      const double sq1 = w1 * w1, sq2 = w2 * w2;
      const int split = first_length_[1];
      TaskVector a = TaskVector::Zero();
      for (int j = 0; j < split; ++j) a -= (th[j] * sq1) * k.w.col(j);
      for (int j = split; j < r_; ++j) a -= (th[j] * sq2) * k.w.col(j);
      return a;
    } else {
      std::array<Eigen::Vector3d, N> omega, omega_dot;
      Eigen::Vector3d w = Eigen::Vector3d::Zero(), wd = Eigen::Vector3d::Zero();
      for (int i = 0; i < N; ++i) {
        wd += w.cross(k.axes.col(i)) * qd[i];
        w += k.axes.col(i) * qd[i];
        omega[static_cast<std::size_t>(i)] = w;
        omega_dot[static_cast<std::size_t>(i)] = wd;
      }
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      for (int j = 0; j < r_; ++j) {
        const auto f = static_cast<std::size_t>(frame_[static_cast<std::size_t>(j)]);
        const Eigen::Vector3d v = k.w.col(j);
        a += th[j] * (omega_dot[f].cross(v) + omega[f].cross(omega[f].cross(v)));
      }
      return a;
    }
  }

  // Y_k(q, q̇) with Y_k θk = J q̇ = ẋ, Property 1 / eq. (4): column j = ω_f × w_j.
  KinematicRegressor kinematic_regressor(const Configuration& k, const JointVector& qd) const {
    KinematicRegressor y(kTask, r_);
    if constexpr (N == 2) {
      const double w1 = sigma_[0] * qd[0], w2 = w1 + sigma_[1] * qd[1];
      const int split = first_length_[1];
      for (int j = 0; j < split; ++j) y.col(j) = w1 * perp(k.w.col(j));
      for (int j = split; j < r_; ++j) y.col(j) = w2 * perp(k.w.col(j));
    } else {
      std::array<Eigen::Vector3d, N> omega;
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      for (int i = 0; i < N; ++i) {
        w += k.axes.col(i) * qd[i];
        omega[static_cast<std::size_t>(i)] = w;
      }
      for (int j = 0; j < r_; ++j)
        y.col(j) = omega[static_cast<std::size_t>(frame_[static_cast<std::size_t>(j)])].cross(
            Eigen::Vector3d(k.w.col(j)));
    }
    return y;
  }

  // Y_e(q, f) with Y_e θk = Jᵀ f, Property 4 / eq. (9): entry (i, j) = f · (z_i × w_j) for the
  // joints i that move length j.
  ContactRegressor contact_regressor(const Configuration& k, const TaskVector& f) const {
    ContactRegressor y(kJoints, r_);
    if constexpr (N == 2) {
      const int split = first_length_[1];
      for (int j = 0; j < r_; ++j) {
        const double e = f.dot(perp(k.w.col(j)));
        y(0, j) = sigma_[0] * e;
        y(1, j) = j >= split ? sigma_[1] * e : 0.0;
      }
      return y;
    }
    for (int j = 0; j < r_; ++j) {
      if constexpr (N == 2) {
        const double e = f.dot(perp(k.w.col(j)));
        for (int i = 0; i < N; ++i)
          y(i, j) = i <= frame_[static_cast<std::size_t>(j)]
                        ? sigma_[static_cast<std::size_t>(i)] * e
                        : 0.0;
      } else {
        const Eigen::Vector3d fw =
            Eigen::Vector3d(k.w.col(j)).cross(f);  // z · (w × f) = f · (z × w)
        for (int i = 0; i < N; ++i)
          y(i, j) = i <= frame_[static_cast<std::size_t>(j)] ? k.axes.col(i).dot(fw) : 0.0;
      }
    }
    return y;
  }

  // M(q; θd) = Σ θd_k M̃_k(q).
  JointMatrix inertia(const Configuration& k, const DynamicParameters& th) const {
    std::array<double, N*(N + 1) / 2> upper;
    run_of_theta<N*(N + 1) / 2>(programs_.inertia, k, th, upper.data());
    JointMatrix m;
    int cell = 0;
    for (int r = 0; r < N; ++r)
      for (int c = r; c < N; ++c, ++cell) m(r, c) = m(c, r) = upper[static_cast<std::size_t>(cell)];
    return m;
  }

  // C(q, q̇; θd) q̇ from the Christoffel symbols of M: Ṁ q̇ − ½ [q̇ᵀ ∂M/∂q_i q̇]_i.
  JointVector coriolis_times_velocity(const Configuration& k, const JointVector& qd,
                                      const DynamicParameters& th) const {
    std::array<double, 1 + N> z;
    z[0] = 1.0;
    for (int i = 0; i < N; ++i) z[static_cast<std::size_t>(1 + i)] = qd[i];
    JointVector out;
    run_of_theta_and_velocity<N>(programs_.coriolis, k, th, z, out.data());
    return out;
  }

  // g(q; θd) = Σ θd_k g̃_k(q).
  JointVector gravity(const Configuration& k, const DynamicParameters& th) const {
    JointVector out;
    run_of_theta<N>(programs_.gravity, k, th, out.data());
    return out;
  }

  // Y_d(q, q̇, q̈) with Y_d θd = M q̈ + C q̇ + g, Property 3 / eq. (8): column k = M̃_k q̈ +
  // C̃_k q̇ + g̃_k.
  DynamicRegressor dynamic_regressor(const Configuration& k, const JointVector& qd,
                                     const JointVector& qdd) const {
    std::array<double, 1 + 2 * N> z;
    z[0] = 1.0;
    for (int i = 0; i < N; ++i) {
      z[static_cast<std::size_t>(1 + i)] = qd[i];
      z[static_cast<std::size_t>(1 + N + i)] = qdd[i];
    }
    DynamicRegressor y(kJoints, dynamic_parameter_count());
    double* out = y.data();  // column-major: cell row + N · column, every cell written
    const Program& program = programs_.regressor;
    const Operation* op = program.operations.data();
    const Operation* const first = op;
    const double* phi = k.phi.data();
    for (const std::uint16_t end : program.end) {
      double sum = 0.0;
      for (const Operation* last = first + end; op != last; ++op)
        sum += op->coefficient * phi[op->slot] * z[op->a] * z[op->b];
      *out++ = sum;
    }
    return y;
  }

  // The configuration reaching x whose last joint angle has the elbow's sign (angles wrapped to
  // (−π, π]), by damped Newton iterations from several starting points; nothing when none
  // converges to such a configuration.
  std::optional<JointVector> inverse_kinematics(const TaskVector& x, const KinematicParameters& th,
                                                model::Elbow elbow) const {
    const double sign = elbow == model::Elbow::kPositive ? 1.0 : -1.0;
    const double scale = th.cwiseAbs().sum() + d_.base_offset.norm() + x.norm();
    const double tolerance = 1e-13 * scale;
    constexpr std::array<double, 3> kFirst{0.3, 2.4, -1.8};
    constexpr std::array<double, 3> kLast{1.2, 2.6, 0.4};
    const int seeds = N == 2 ? 9 : 27;
    for (int s = 0; s < seeds; ++s) {
      JointVector q;
      int code = s;
      for (int i = 0; i < N - 1; ++i) {
        q[i] = kFirst[static_cast<std::size_t>(code % 3)];
        code /= 3;
      }
      q[N - 1] = sign * kLast[static_cast<std::size_t>(code % 3)];
      bool converged = false;
      for (int it = 0; it < 100; ++it) {
        const Configuration k = configure(q);
        const TaskVector r = x - forward_kinematics(k, th);
        if (r.norm() <= tolerance) {
          converged = true;
          break;
        }
        const Jacobian j = jacobian(k, th);
        const double lambda2 = 1e-10 * scale * scale;
        const JointVector dq =
            j.transpose() *
            (j * j.transpose() + lambda2 * Eigen::Matrix<double, kTask, kTask>::Identity())
                .inverse() *
            r;
        const double step = dq.norm();
        q += step > 0.5 ? JointVector(dq * (0.5 / step)) : dq;
      }
      if (!converged) continue;
      for (int i = 0; i < N; ++i) q[i] = wrap(q[i]);
      if (sign * q[N - 1] >= -1e-9) return q;
    }
    return std::nullopt;
  }

 private:
  static double wrap(double a) {
    double w = std::remainder(a, 2.0 * std::numbers::pi);  // [−π, π]
    if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
    return w;
  }

  // The base-frame vectors: the direction u of a length of frame f is Q_f u with
  // Q_f = R_1 Rot(a_1, q_1) ⋯ R_f Rot(a_f, q_f), the axis z_i = Q_{i-1} R_i a_i; applied from
  // the last joint to the first, each vector only through the joints that move it.
  void base_vectors(const std::array<double, N>& c, const std::array<double, N>& s,
                    Eigen::Matrix<double, 3, N>& axes,
                    Eigen::Matrix<double, 3, kMaxKinematicParameters>& w) const {
    for (int m = 0; m < r_; ++m) w.col(m) = direction_[static_cast<std::size_t>(m)];
    for (int i = 0; i < N; ++i) axes.col(i) = axis_in_previous_[static_cast<std::size_t>(i)];
    for (int j = N - 1; j >= 0; --j) {
      const auto ju = static_cast<std::size_t>(j);
      for (int m = first_length_[ju]; m < r_; ++m) w.col(m) = rotate(j, c[ju], s[ju], w.col(m));
      for (int i = j + 1; i < N; ++i) axes.col(i) = rotate(j, c[ju], s[ju], axes.col(i));
    }
  }

  // R_j Rot(a_j, q_j) v (Rodrigues; a plane rotation when a_j is a coordinate axis).
  Eigen::Vector3d rotate(int j, double c, double s, const Eigen::Vector3d& v) const {
    const auto ju = static_cast<std::size_t>(j);
    Eigen::Vector3d r;
    const int code = axis_code_[ju];
    if (code >= 0) {
      const int a = code % 3, b = (a + 1) % 3, e = (a + 2) % 3;
      const double ss = code < 3 ? s : -s;
      r[a] = v[a];
      r[b] = c * v[b] - ss * v[e];
      r[e] = ss * v[b] + c * v[e];
    } else {
      const Eigen::Vector3d& ax = axis_[ju];
      r = c * v + s * ax.cross(v) + ((1.0 - c) * ax.dot(v)) * ax;
    }
    if (rotation_is_identity_[ju]) return r;
    return rotation_[ju] * r;
  }

  // e_normal × v in the plane's right-handed coordinates (N = 2): (a, b) → (−b, a).
  template <class V>
  static TaskVector perp(const V& v) {
    return TaskVector(-v[1], v[0]);
  }

  // A function of θd: every cell of `out` is the sum of its operations' coefficient · φ_slot ·
  // θd_parameter (z_a = z_b = 1: the inertia and gravity).
  template <int Cells>
  static void run_of_theta(const Program& program, const Configuration& k,
                           const DynamicParameters& th, double* out) {
    const Operation* op = program.operations.data();
    const Operation* const first = op;
    const std::uint16_t* end = program.end.data();
    const double* phi = k.phi.data();
    const double* theta = th.data();
#pragma GCC unroll 6
    for (int c = 0; c < Cells; ++c) {
      double sum = 0.0;
      for (const Operation* last = first + end[c]; op != last; ++op)
        sum += op->coefficient * phi[op->slot] * theta[op->parameter];
      out[c] = sum;
    }
  }
  // The same with the factors z_a z_b of z = [1, q̇] (the Coriolis terms).
  template <int Cells, std::size_t Z>
  static void run_of_theta_and_velocity(const Program& program, const Configuration& k,
                                        const DynamicParameters& th, const std::array<double, Z>& z,
                                        double* out) {
    const Operation* op = program.operations.data();
    const Operation* const first = op;
    const std::uint16_t* end = program.end.data();
    const double* phi = k.phi.data();
    const double* theta = th.data();
#pragma GCC unroll 3
    for (int c = 0; c < Cells; ++c) {
      double sum = 0.0;
      for (const Operation* last = first + end[c]; op != last; ++op)
        sum += op->coefficient * phi[op->slot] * theta[op->parameter] * z[op->a] * z[op->b];
      out[c] = sum;
    }
  }

  Chain chain_;
  Derivation d_;
  Programs programs_;
  std::vector<Operation> regressor_;  // programs_.regressor, interleaved
  std::string name_;
  int r_ = 0;
  int p_ = 0;
  std::array<Eigen::Vector3d, N> axis_;
  std::array<Eigen::Matrix3d, N> rotation_;
  std::array<Eigen::Vector3d, N> axis_in_previous_;  // R_i a_i
  std::array<bool, N> rotation_is_identity_{};
  std::array<int, N> axis_code_{};     // c for a = e_c, c + 3 for a = −e_c, −1 otherwise
  std::array<int, N> first_length_{};  // the first length whose frame is ≥ i (lengths ascend)
  std::array<double, N> sigma_{};      // N = 2: ±1, joint i's axis along or against the normal
  std::array<std::array<double, 2>, kMaxKinematicParameters> planar_direction_{};  // N = 2
  TaskVector base_offset_task_ = TaskVector::Zero();
  std::array<int, kMaxKinematicParameters> frame_{};
  std::array<Eigen::Vector3d, kMaxKinematicParameters> direction_;
  std::array<int, kTask> task_{};
  std::vector<std::array<int, N>> basis_;
  std::vector<std::string> names_, units_, kinematic_names_;
  bool need_double_angle_ = false;
};

extern template class SerialArm<2>;
extern template class SerialArm<3>;

}  // namespace aic::chain
