// The MuJoCo plant (lib/mujoco): the shipped models against aic's closed forms (M(q) and the bias
// C q̇ + g at random states), the environment's geometry at its surfaces (just inside, on and
// just outside), the contact force's direction and MuJoCo's soft-contact law that docs/mujoco.md
// states, the model checks, and the loop: the same run twice is the same bit for bit, RK4 over
// MuJoCo's forward dynamics converges at fourth order, and Test 1 agrees with the closed-form
// plant.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "aic/chain/serial_arm.hpp"
#include "aic/chain/urdf.hpp"
#include "aic/io/scenario.hpp"
#include "aic/model/physical.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/mujoco/plant.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/run.hpp"

namespace {

namespace fs = std::filesystem;
using aic::model::Planar2R;

fs::path source(const std::string& relative) {
  return fs::path(AIC_SOURCE_DIR) / relative;
}

// Reyes and Kelly's arm, as configs/mujoco/paper_2r.xml and the physical scenarios give it.
aic::model::Plant<Planar2R> paper_plant() {
  aic::model::PhysicalParameters a;
  a.link_lengths = {0.45, 0.45};
  a.link_masses = {23.902, 3.880};
  a.centers_of_mass = {0.091, 0.048};
  a.link_inertias = {1.266, 0.093};
  a.gravity = 9.81;
  aic::model::Plant<Planar2R> p;
  p.kinematic_parameters = aic::model::kinematic_parameters_of(a);
  p.dynamic_parameters = Planar2R::dynamic_parameters(a);
  p.torque_limits = {150.0, 15.0};
  p.saturate_torque = false;
  return p;
}

aic::mujoco::ModelOptions paper_options() {
  aic::mujoco::ModelOptions o;
  o.file = source("configs/mujoco/paper_2r.xml");
  o.gravity = {0.0, -9.81, 0.0};
  return o;
}

aic::mujoco::Plant<Planar2R> paper_mujoco(const aic::mujoco::Environment& env,
                                          aic::mujoco::ModelOptions options = paper_options()) {
  aic::environment::BasicEnvironment<2> planar = aic::environment::FreeSpace{};
  if (const auto* ring = std::get_if<aic::environment::Sphere<2>>(&env)) planar = *ring;
  if (const auto* wall = std::get_if<aic::environment::HalfSpace<2>>(&env)) planar = *wall;
  return {paper_plant(), planar, aic::mujoco::Model::load(options, 2, env)};
}

double relative_difference(const auto& a, const auto& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::fmax(1.0, b.cwiseAbs().maxCoeff());
}

TEST(MujocoPaperArm, InertiaAndBiasEqualTheClosedFormAtRandomStates) {
  const auto plant = paper_mujoco(aic::environment::FreeSpace{});
  const Planar2R arm;
  const auto& th = plant.plant().dynamic_parameters;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> speed(-5.0, 5.0);
  double worst_m = 0.0, worst_b = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d q(angle(rng), angle(rng)), qd(speed(rng), speed(rng));
    const auto k = arm.configure(q);
    worst_m = std::fmax(worst_m, relative_difference(plant.mujoco_inertia(q), arm.inertia(k, th)));
    const Eigen::Vector2d bias = arm.coriolis_times_velocity(k, qd, th) + arm.gravity(k, th);
    worst_b = std::fmax(worst_b, relative_difference(plant.mujoco_bias(q, qd), bias));
  }
  EXPECT_LT(worst_m, 1e-10);
  EXPECT_LT(worst_b, 1e-10);
}

TEST(MujocoPuma, InertiaAndBiasEqualTheGenericModelOfTheUrdfWithMujocosLinkThreeInertia) {
  aic::chain::UrdfOptions options;
  options.split_axes = true;
  aic::chain::Chain chain =
      aic::chain::read_urdf(source("configs/arms/puma560_3dof.urdf"), options);
  // puma560_3dof.xml: link 3's Ixx 0.0735 kg m² instead of Corke's 0.066 (the triangle
  // inequality); its inertial frame's x axis is the joint frame's.
  chain.joints[2].inertial.inertia(0, 0) += 0.0075;
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  const aic::chain::SerialArm<3> arm(chain, gravity);
  aic::model::Plant<aic::chain::SerialArm<3>> truth{arm};
  truth.kinematic_parameters = arm.kinematic_parameters(chain);
  truth.dynamic_parameters = arm.dynamic_parameters(chain);
  aic::mujoco::ModelOptions o;
  o.file = source("configs/mujoco/puma560_3dof.xml");
  o.gravity = gravity;
  const aic::mujoco::Plant<aic::chain::SerialArm<3>> plant(
      truth, aic::environment::FreeSpace{},
      aic::mujoco::Model::load(o, 3, aic::environment::FreeSpace{}));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> speed(-3.0, 3.0);
  double worst_m = 0.0, worst_b = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    const Eigen::Vector3d qd(speed(rng), speed(rng), speed(rng));
    const auto k = arm.configure(q);
    const auto& th = truth.dynamic_parameters;
    worst_m = std::fmax(worst_m, relative_difference(plant.mujoco_inertia(q), arm.inertia(k, th)));
    const Eigen::Vector3d bias = arm.coriolis_times_velocity(k, qd, th) + arm.gravity(k, th);
    worst_b = std::fmax(worst_b, relative_difference(plant.mujoco_bias(q, qd), bias));
  }
  // The wrist's point mass has 1e-9 kg m² about each axis in MuJoCo, none in the URDF.
  EXPECT_LT(worst_m, 1e-8);
  EXPECT_LT(worst_b, 1e-8);
}

// The joint angles that put the paper arm's tip at x (elbow negative), and the contact there at
// rest under zero torque.
aic::environment::BasicContactForce<2> contact_at(const aic::mujoco::Plant<Planar2R>& plant,
                                                  const Eigen::Vector2d& x) {
  const auto q = Planar2R{}.inverse_kinematics(x, plant.plant().kinematic_parameters,
                                               aic::model::Elbow::kNegative);
  EXPECT_TRUE(q.has_value());
  Planar2R::Configuration k;
  Planar2R::Jacobian jac;
  Eigen::Vector2d tip, tip_rate;
  aic::environment::BasicContactForce<2> contact;
  plant.observe_under(*q, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), k, jac, tip, tip_rate,
                      contact);
  EXPECT_LT((tip - x).norm(), 1e-12);
  return contact;
}

TEST(MujocoGeometry, TheRingTouchesTheTipWhereTheSpringModelsSurfaceIsAtEachSidesMiddle) {
  aic::environment::Ring ring;
  ring.center = {0.5, -0.4};
  ring.radius = 0.24;
  ring.stiffness = 5000.0;
  const auto plant = paper_mujoco(ring);
  // The middle of the polygon's first side is at the angle π/N.
  const double a = std::numbers::pi / 180.0;
  const Eigen::Vector2d out(std::cos(a), std::sin(a));
  for (const auto& [offset, touching] : {std::pair{-1e-6, false}, std::pair{1e-6, true}}) {
    const auto c = contact_at(plant, ring.center + (ring.radius + offset) * out);
    EXPECT_EQ(c.points, touching ? 1 : 0) << offset;
    EXPECT_EQ(c.in_contact, touching) << offset;
  }
  // At a corner the polygon's inner surface lies further out: no contact 1e-6 m beyond ρ_e.
  EXPECT_EQ(
      contact_at(plant, ring.center + (ring.radius + 1e-6) * Eigen::Vector2d(1.0, 0.0)).points, 0);
}

TEST(MujocoGeometry, AWallTouchesTheTipJustBeyondItsSurfaceAndPushesAlongItsNormal) {
  aic::environment::Wall wall;
  wall.point = {0.0, -0.7};
  wall.normal = {0.0, -1.0};  // free space above y = -0.7
  wall.stiffness = 5000.0;
  const auto plant = paper_mujoco(wall);
  for (const auto& [offset, touching] : {std::pair{1e-6, false}, std::pair{-1e-6, true}}) {
    const auto c = contact_at(plant, Eigen::Vector2d(0.3, -0.7 + offset));
    EXPECT_EQ(c.points, touching ? 1 : 0) << offset;
  }
  // 1 mm in at rest, under gravity alone: the force the tip exerts points into the wall.
  const auto c = contact_at(plant, Eigen::Vector2d(0.3, -0.701));
  ASSERT_EQ(c.points, 1);
  EXPECT_GT(c.force.dot(wall.normal), 0.0);
  EXPECT_LT(std::fabs(c.force.x()), 1e-9 * c.force.norm());  // frictionless: no tangential part
  EXPECT_DOUBLE_EQ(c.normal, c.force.norm());
  EXPECT_EQ(c.friction, 0.0);
}

// MuJoCo's friction is soft: it resists the tangential acceleration that gravity gives the arm
// at zero torque, and the sliding velocity through solref's damping b (its reference is −b v_t:
// with no damping, no velocity part). Between the same state sliding one way and the other, the
// difference is the velocity's part: the tip drags the wall along.
TEST(MujocoGeometry, WithFrictionTheTipDragsTheWallAlongItsSlidingVelocity) {
  aic::environment::Wall wall;
  wall.point = {0.0, -0.7};
  wall.normal = {0.0, -1.0};
  wall.stiffness = 5000.0;
  wall.damping = 30.0;
  auto options = paper_options();
  options.contact.friction = 0.5;
  const auto plant = paper_mujoco(wall, options);
  const Planar2R arm;
  const auto& th = plant.plant().kinematic_parameters;
  const Eigen::Vector2d q =
      *arm.inverse_kinematics({0.3, -0.701}, th, aic::model::Elbow::kNegative);
  Eigen::Vector2d tangential;
  for (int i = 0; i < 2; ++i) {
    const double direction = i == 0 ? 1.0 : -1.0;
    // A joint velocity that slides the tip along the wall at 0.1 m/s.
    const Eigen::Vector2d qd =
        arm.jacobian(arm.configure(q), th).inverse() * Eigen::Vector2d(0.1 * direction, 0.0);
    Planar2R::Configuration k;
    Planar2R::Jacobian jac;
    Eigen::Vector2d x, xd;
    aic::environment::BasicContactForce<2> c;
    plant.observe_under(q, qd, Eigen::Vector2d::Zero(), k, jac, x, xd, c);
    ASSERT_GE(c.points, 1);
    EXPECT_GT(c.friction, 0.0);
    // Within MuJoCo's pyramidal cone: each tangent's force at most μ f_n.
    EXPECT_LE(c.friction, std::sqrt(2.0) * 0.5 * c.normal);
    tangential[i] = c.force.x();
  }
  EXPECT_GT(tangential[0] - tangential[1], 0.0);
  // Frictionless, neither has a tangential part.
  const auto frictionless = paper_mujoco(wall);
  const auto c = contact_at(frictionless, Eigen::Vector2d(0.3, -0.701));
  EXPECT_EQ(c.friction, 0.0);
}

// docs/mujoco.md, "Contact": with a negative solref [−k, −b] and a constant impedance d, MuJoCo's
// contact force is f = (k δ + b δ̇ − d a₁) / ((1 − d) Â), a₁ = −nᵀ J q̈ the tip's acceleration away
// from the surface as MuJoCo's constraint takes it (without J̇ q̇), Â the model's
// contact_inverse_weight.
TEST(MujocoContactLaw, TheNormalForceIsTheSpringDamperLessTheImpedanceTimesTheAcceleration) {
  aic::environment::Wall wall;
  wall.point = {0.0, -0.7};
  wall.normal = {0.0, -1.0};
  wall.stiffness = 5000.0;
  wall.damping = 30.0;
  for (double d : {0.05, 0.5, 0.9}) {
    auto options = paper_options();
    options.contact.solimp = {d, d, 0.001, 0.5, 2.0};
    const auto plant = paper_mujoco(wall, options);
    const auto& model = plant.mujoco_model();
    const double a_hat = model.contact_inverse_weight();
    const double k = -model.solref()[0], b = -model.solref()[1];
    EXPECT_NEAR(k, 5000.0 * (1.0 - d) * a_hat, 1e-9 * k);
    const Eigen::Vector2d q = *Planar2R{}.inverse_kinematics(
        {0.3, -0.7015}, plant.plant().kinematic_parameters, aic::model::Elbow::kNegative);
    const Eigen::Vector2d qd(0.05, -0.2), torque(3.0, -1.0);
    Planar2R::Configuration cfg;
    Planar2R::Jacobian jac;
    Eigen::Vector2d x, xd;
    aic::environment::BasicContactForce<2> c;
    plant.observe_under(q, qd, torque, cfg, jac, x, xd, c);
    ASSERT_EQ(c.points, 1);
    const double depth = -0.7 - x.y();  // δ, below the wall's surface y = -0.7
    const double depth_rate = -xd.y();
    const Eigen::Vector2d qdd = plant.joint_acceleration(q, qd, cfg, jac, c, torque);
    // a₁ = −nᵀ J q̈: MuJoCo's constraint acceleration is J q̈, without J̇ q̇ (the tip sphere's
    // contact point moves normal to the surface as its centre does).
    const double away = (jac * qdd).y();
    const double expected = (k * depth + b * depth_rate - d * away) / ((1.0 - d) * a_hat);
    EXPECT_NEAR(c.force.dot(wall.normal), expected, 1e-6 * std::fabs(expected)) << "d = " << d;
  }
}

void expect_model_error(const aic::mujoco::ModelOptions& o, int joints,
                        const aic::mujoco::Environment& env, const std::string& part) {
  try {
    (void)aic::mujoco::Model::load(o, joints, env);
    ADD_FAILURE() << "expected a ModelError with '" << part << "'";
  } catch (const aic::mujoco::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

fs::path write_model(const std::string& name, const std::string& edit_from,
                     const std::string& edit_to) {
  std::ifstream in(source("configs/mujoco/paper_2r.xml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(edit_from);
  EXPECT_NE(at, std::string::npos) << edit_from;
  text.replace(at, edit_from.size(), edit_to);
  const fs::path dir = fs::temp_directory_path() / "aic-mujoco-test";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

TEST(MujocoModelChecks, ABadFileOrOneThatDoesNotFitTheScenarioIsRefusedSayingWhy) {
  auto o = paper_options();
  const aic::environment::FreeSpace free;
  o.file = write_model("bad_attribute.xml", "type=\"hinge\" axis=\"0 0 1\"/>\n      <inertial",
                       "type=\"hinge\" bogus=\"1\" axis=\"0 0 1\"/>\n      <inertial");
  expect_model_error(o, 2, free, "line 16");  // MuJoCo's message names the file's line
  o.file = write_model("damped.xml", "name=\"elbow\" type=\"hinge\"",
                       "name=\"elbow\" type=\"hinge\" damping=\"0.1\"");
  expect_model_error(o, 2, free, "joint 'elbow' has damping");
  o = paper_options();
  expect_model_error(o, 3, free, "the model has 2 joints");
  o.file = "/dev/zero";
  expect_model_error(o, 2, free, "/dev/zero: not a regular file");
  o.file = source("configs/mujoco/no_such_arm.xml");
  expect_model_error(o, 2, free, "no_such_arm.xml: no such file");
  o = paper_options();
  o.tip = "hand";
  expect_model_error(o, 2, free, "no site named 'hand'");
  o = paper_options();
  o.file = write_model("no_tip_geom.xml", "<geom name=\"tip\"", "<geom name=\"fingertip\"");
  aic::environment::Ring ring;
  ring.radius = 0.24;
  EXPECT_NO_THROW((void)aic::mujoco::Model::load(o, 2, free));  // free space needs no tip sphere
  expect_model_error(o, 2, ring, "no sphere geom named 'tip'");
  o = paper_options();
  ring.law = aic::environment::ContactLaw::kBilateral;
  expect_model_error(o, 2, ring, "MuJoCo's contacts only push");
}

// A scenario of the repository, loaded with overrides.
aic::io::Scenario scenario(const std::string& file, std::vector<std::string> overrides = {}) {
  return aic::io::load_scenario(source(file), overrides);
}

// The loop's final state after a run.
struct FinalState {
  Eigen::VectorXd state;
  void sample(const auto& s, const auto&) { state = s; }
  void progress(double) {}
};

template <class Loop>
Eigen::VectorXd run_to_end(Loop& loop, const aic::io::Scenario& s) {
  const Planar2R arm;
  aic::simulation::RunOptions options;
  options.duration = s.simulation.duration;
  options.time_step = s.simulation.time_step;
  options.decimation = 1 << 30;
  FinalState final_state;
  const auto q0 = aic::runner::initial_joint_position(arm, s);
  const auto result = aic::simulation::simulate(
      loop, loop.initial_state(q0, Eigen::Vector2d::Zero()), options, final_state);
  EXPECT_EQ(result.status, aic::simulation::RunStatus::kCompleted) << result.message;
  return final_state.state;
}

// Test 1 without friction or saturation (smooth dynamics), 1 s at h, h/2 and h/4.
TEST(MujocoIntegration, RungeKuttaOverMujocosForwardDynamicsConvergesAtFourthOrder) {
  std::vector<Eigen::VectorXd> ends;
  for (double h : {4e-4, 2e-4, 1e-4}) {
    const auto s =
        scenario("configs/mujoco/test1_paper_arm.yaml",
                 {"arm.friction.enabled=false", "arm.saturate_torque=false",
                  "simulation.duration=1.0", "simulation.time_step=" + std::to_string(h)});
    const auto loop = aic::runner::build_mujoco_loop(Planar2R{}, s);
    ends.push_back(run_to_end(loop, s));
  }
  const double coarse = (ends[0] - ends[1]).head<4>().norm();
  const double fine = (ends[1] - ends[2]).head<4>().norm();
  ASSERT_GT(fine, 0.0);
  EXPECT_GT(coarse / fine, 12.0);  // 2⁴ = 16 for a fourth-order method
  EXPECT_LT(coarse / fine, 20.0);
}

TEST(MujocoIntegration, TestOneOnMujocoIsTheClosedFormPlantsToRoundOff) {
  const std::vector<std::string> shorter{"simulation.duration=4.0"};
  const auto mj = scenario("configs/mujoco/test1_paper_arm.yaml", shorter);
  const auto cf = scenario("configs/paper/test1_physical_arm.yaml", shorter);
  const auto mujoco_loop = aic::runner::build_mujoco_loop(Planar2R{}, mj);
  const auto closed_loop = aic::runner::build_closed_loop(Planar2R{}, cf);
  const Eigen::VectorXd a = run_to_end(mujoco_loop, mj), b = run_to_end(closed_loop, cf);
  EXPECT_LT((a.head<4>() - b.head<4>()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(relative_difference(a, b), 1e-9);
}

TEST(MujocoIntegration, TheSameSampledRunTwiceAndOnACopyOfTheLoopIsTheSameBitForBit) {
  const auto s = scenario("configs/mujoco/test2_ring.yaml", {"simulation.duration=1.5"});
  auto loop = aic::runner::build_mujoco_loop(Planar2R{}, s);
  const auto period = std::llround(*s.controller.sample_period / s.simulation.time_step);
  aic::simulation::SampledLoop<Planar2R, aic::mujoco::Plant<Planar2R>> digital(
      loop, s.simulation.time_step, period, 0);
  const Eigen::VectorXd first = run_to_end(digital, s);
  const Eigen::VectorXd second = run_to_end(digital, s);
  auto copy = digital;
  const Eigen::VectorXd third = run_to_end(copy, s);
  EXPECT_EQ(std::memcmp(first.data(), second.data(), sizeof(double) * first.size()), 0);
  EXPECT_EQ(std::memcmp(first.data(), third.data(), sizeof(double) * first.size()), 0);
}

}  // namespace
