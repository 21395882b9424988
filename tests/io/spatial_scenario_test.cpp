// A spatial scenario: a chain of 3 joints (the PUMA 560's first three, configs/arms/) has a task
// of 3 coordinates, every task list has 3 entries, and its environment and path are the spatial
// ones (sphere, plane; lissajous3, circle3, line3, setpoint3). A planar key on a spatial arm and
// a spatial key on a planar arm are refused at their keys; a circle's axes must be orthogonal.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "scenario_text.hpp"

namespace aic::io {
namespace {

const std::string kArms = std::string(AIC_SOURCE_DIR) + "/configs/arms/";

const std::vector<std::string> kSpatial = {
    "arm:",                                              // 1
    "  model: serial",                                   // 2
    "  description:",                                    // 3
    "    urdf: " + kArms + "puma560_3dof.urdf",          // 4
    "    split_axes: true",                              // 5
    "  torque_limits: [1000.0, 1000.0, 1000.0]",         // 6
    "  saturate_torque: false",                          // 7
    "  initial:",                                        // 8
    "    joint_position: [0.4, -0.5, 0.8]",              // 9
    "environment:",                                      // 10
    "  type: plane",                                     // 11
    "  point: [0.3, 0.0, 0.2]",                          // 12
    "  normal: [0.0, 0.0, -2.0]",                        // 13
    "  stiffness: 5000.0",                               // 14
    "  law: unilateral",                                 // 15
    "path:",                                             // 16
    "  type: circle3",                                   // 17
    "  center: [0.25, 0.0, 0.17]",                       // 18
    "  axis_u: [2.0, 0.0, 0.0]",                         // 19
    "  axis_v: [0.0, 1.0, 0.0]",                         // 20
    "  radius: 0.05",                                    // 21
    "  angular_velocity: 1.0",                           // 22
    "controller:",                                       // 23
    "  potential: pd",                                   // 24
    "  proportional_gain: [15000.0, 15000.0, 15000.0]",  // 25
    "  derivative_gain: [2000.0, 2000.0, 2000.0]",       // 26
    "  impedance:",                                      // 27
    "    inertia: [2.0, 2.0, 2.0]",                      // 28
    "    damping: [50.0, 50.0, 50.0]",                   // 29
    "    stiffness: [150.0, 150.0, 150.0]",              // 30
    "  adaptation:",                                     // 31
    "    dynamic_gain: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, "
    "0.5, 0.5, 0.5]",                                    // 32
    "    kinematic_gain: [0.5, 0.5, 0.5, 0.5]",          // 33
    "    kinematic_filter_weight: [50.0, 50.0, 50.0]",   // 34
    "  kinematic_filter_cutoff: 10.0",                   // 35
    "  acceleration_source: exact",                      // 36
    "  initial_estimates:",                              // 37
    "    kinematic: [0.4318, 0.15005, 0.0203, 0.4318]",  // 38
    "    dynamic: [2.0, 0.6, -0.1, 0.0, 0.0, 0.0, -0.5, -0.1, 0.0, 1.7, 0.0, -0.3, 0.3, 30.0, "
    "-0.8, 0.2, -6.9]",     // 39
    "simulation:",          // 40
    "  duration: 1.0",      // 41
    "  time_step: 1.0e-4",  // 42
};

using Text = scenario_text::Text<kSpatial>;
using scenario_text::problems_of;

Scenario parse(const Text& text) {
  return parse_scenario(text.str(), "s.yaml");
}

TEST(SpatialScenario, AThreeJointChainHasATaskOfThreeAndItsNormalAndAxesAreNormalised) {
  const Scenario s = parse(Text{});
  ASSERT_TRUE(s.arm.description && s.arm.description->chain);
  EXPECT_EQ(s.arm.description->chain->joints.size(), 3u);
  EXPECT_EQ(s.arm.kinematic_parameters, (std::vector<double>{0.4318, 0.15005, 0.0203, 0.4318}));
  EXPECT_EQ(s.arm.dynamic_parameters.size(), 17u);
  EXPECT_EQ(task_dimension(s.environment), 3);
  EXPECT_EQ(task_dimension(s.path), 3);
  EXPECT_EQ(to_string(s.environment), "plane");
  EXPECT_EQ(to_string(s.path), "circle3");
  const auto& plane = std::get<environment::Plane>(s.environment);
  EXPECT_EQ(plane.normal, Eigen::Vector3d(0.0, 0.0, -1.0));
  EXPECT_EQ(plane.point, Eigen::Vector3d(0.3, 0.0, 0.2));
  const auto& circle = std::get<path::Circle3>(s.path);
  EXPECT_EQ(circle.axis_u, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(circle.axis_v, Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_EQ(parse_scenario(to_yaml(s), "resolved.yaml"), s);
}

TEST(SpatialScenario, TaskListsHaveThreeEntries) {
  EXPECT_EQ(problems_of(Text{}.replace(25, "  proportional_gain: [15000.0, 15000.0]")),
            (std::vector<std::string>{"s.yaml:25:22: controller.proportional_gain: expected a "
                                      "list of 3 numbers, got 2 values"}));
}

TEST(SpatialScenario, APlanarEnvironmentOrPathOnASpatialArmIsRefusedAtItsType) {
  EXPECT_EQ(problems_of(Text{}
                            .replace(11, "  type: wall")
                            .replace(12, "  point: [0.3, 0.0]")
                            .replace(13, "  normal: [0.0, -1.0]")),
            (std::vector<std::string>{
                "s.yaml:11:9: environment.type: wall is planar (m = 2), but the arm's task has 3 "
                "coordinates (arm.model serial, a chain of 3 joints): use free, sphere or plane"}));
  EXPECT_EQ(problems_of(Text{}
                            .replace(17, "  type: setpoint")
                            .replace(18, "  position: [0.25, 0.0]")
                            .remove(22)
                            .remove(21)
                            .remove(20)
                            .remove(19)),
            (std::vector<std::string>{
                "s.yaml:17:9: path.type: setpoint is planar (m = 2), but the arm's task has 3 "
                "coordinates (arm.model serial, a chain of 3 joints): use lissajous3, circle3, "
                "line3 or setpoint3"}));
}

TEST(SpatialScenario, ASpatialEnvironmentOnAPlanarArmIsRefusedAtItsType) {
  const std::vector<std::string> problems =
      problems_of(Text{}
                      .replace(4, "    urdf: " + kArms + "paper_2r.urdf")
                      .replace(5, "    gravity: [0.0, -9.81, 0.0]")
                      .replace(6, "  torque_limits: [150.0, 15.0]")
                      .replace(9, "    joint_position: [0.1, 0.5]")
                      .replace(17, "  type: setpoint")
                      .replace(18, "  position: [0.25, 0.0]")
                      .remove(22)
                      .remove(21)
                      .remove(20)
                      .remove(19));
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems.back(),
            "s.yaml:11:9: environment.type: plane is spatial (m = 3), but the arm's task has 2 "
            "coordinates (arm.model serial, a chain of 2 joints): use free, ring or wall");
}

// |uᵀv| ≤ 1e-9 |u| |v|: just inside, on and just outside the tolerance.
TEST(SpatialScenario, CircleAxesMustBeOrthogonalToWithinTheTolerance) {
  EXPECT_TRUE(problems_of(Text{}.replace(20, "  axis_v: [0.9e-9, 1.0, 0.0]")).empty());
  EXPECT_TRUE(problems_of(Text{}.replace(20, "  axis_v: [1.0e-9, 1.0, 0.0]")).empty());
  EXPECT_EQ(problems_of(Text{}.replace(20, "  axis_v: [1.1e-9, 1.0, 0.0]")),
            (std::vector<std::string>{
                "s.yaml:20:11: path.axis_v: must be orthogonal to path.axis_u (|uᵀv| ≤ 1e-9 |u| "
                "|v|), got uᵀv = 2.2e-09 for |u| = 2, |v| = 1"}));
}

TEST(SpatialScenario, ASphereIsPressedFromInsideUnlessItsFreeSideIsOutside) {
  Text sphere = Text{}
                    .replace(11, "  type: sphere")
                    .replace(12, "  center: [0.3, 0.0, 0.2]")
                    .replace(13, "  radius: 0.1");
  const Scenario inside = parse(sphere);
  EXPECT_EQ(std::get<environment::Ball>(inside.environment).free_side,
            environment::FreeSide::kInside);
  const Scenario outside = parse(sphere.insert_after(15, "  free_side: outside"));
  const auto& ball = std::get<environment::Ball>(outside.environment);
  EXPECT_EQ(ball.free_side, environment::FreeSide::kOutside);
  EXPECT_EQ(ball.radius, 0.1);
  EXPECT_EQ(parse_scenario(to_yaml(outside), "resolved.yaml"), outside);
}

TEST(SpatialScenario, EveryPathInSpaceReads) {
  const auto path_of = [](std::vector<std::string> lines) {
    Text text;
    for (std::size_t n = 22; n >= 17; --n) text.remove(n);
    for (std::size_t i = 0; i < lines.size(); ++i) text.insert_after(16 + i, lines[i]);
    return parse(text).path;
  };
  const auto lissajous = std::get<path::Lissajous3>(
      path_of({"  type: lissajous3", "  center: [0.3, 0.0, 0.2]", "  amplitudes: [0.05, 0.04, 0.0]",
               "  frequencies: [3.0, 2.0, 0.0]", "  phases: [0.0, 0.5, 0.0]"}));
  EXPECT_EQ(lissajous.amplitudes, Eigen::Vector3d(0.05, 0.04, 0.0));
  EXPECT_EQ(lissajous.phases, Eigen::Vector3d(0.0, 0.5, 0.0));
  const auto line = std::get<path::Line3>(path_of(
      {"  type: line3", "  start: [0.3, 0.0, 0.2]", "  end: [0.3, 0.1, 0.2]", "  duration: 2.0"}));
  EXPECT_EQ(line.end, Eigen::Vector3d(0.3, 0.1, 0.2));
  EXPECT_EQ(line.duration, 2.0);
  const auto set =
      std::get<path::SetPoint3>(path_of({"  type: setpoint3", "  position: [0.3, 0.0, 0.2]"}));
  EXPECT_EQ(set.position, Eigen::Vector3d(0.3, 0.0, 0.2));
}

// A chain of 4 joints: one more than a scenario runs.
TEST(SpatialScenario, AChainOfFourJointsIsRefusedWithTheReason) {
  const std::filesystem::path file =
      std::filesystem::path(AIC_TEST_OUTPUT_DIR) / "four_joints.urdf";
  {
    std::ofstream out(file);
    out << "<?xml version=\"1.0\"?>\n<robot name=\"four\">\n  <link name=\"l0\"/>\n";
    for (int i = 1; i <= 4; ++i) {
      out << "  <joint name=\"j" << i << "\" type=\"revolute\">\n    <parent link=\"l" << i - 1
          << "\"/>\n    <child link=\"l" << i << "\"/>\n    <origin xyz=\"0.3 0 0\"/>\n"
          << "    <axis xyz=\"0 0 1\"/>\n    <limit effort=\"10\" velocity=\"1\" lower=\"-3\" "
             "upper=\"3\"/>\n  </joint>\n  <link name=\"l"
          << i
          << "\">\n    <inertial>\n      <mass value=\"1\"/>\n      <inertia ixx=\"0.01\" "
             "ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\n    </inertial>\n  "
             "</link>\n";
    }
    out << "</robot>\n";
  }
  const std::vector<std::string> problems =
      problems_of(Text{}.replace(4, "    urdf: " + file.string()));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("s.yaml:4:11: arm.description.urdf: "), std::string::npos)
      << problems[0];
  EXPECT_NE(problems[0].find("the chain has 4 moving joints; a scenario runs a chain of 2 (a "
                             "planar task x = [x1, x2]) or 3 (a spatial task x = [x1, x2, x3])"),
            std::string::npos)
      << problems[0];
}

}  // namespace
}  // namespace aic::io
