#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aic/environment/contact.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/summary.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;
using L = Loop::ControllerLayout;

const std::vector<double>& metric(const std::vector<simulation::Metric>& ms,
                                  const std::string& name) {
  for (const auto& m : ms)
    if (m.name == name) return m.values;
  ADD_FAILURE() << "no metric " << name;
  static const std::vector<double> none;
  return none;
}

// Steps of h = 0.1 s with the contact state, the estimates and the torques chosen per step.
struct Feed {
  Loop loop = simulation::paper::test2();
  simulation::SummaryAccumulator<Arm> acc{1.0, loop.plant()};
  Loop::State s = Loop::State::Zero();
  Loop::Signals sig;
  double t = 0;
  Feed() {
    s.segment<2>(Loop::kController + L::kKinematicEstimate) = loop.plant().kinematic_parameters;
    sig.torque_command.setZero();
    sig.torque.setZero();
    sig.x.setZero();
    sig.desired.position.setZero();
    sig.law.impedance_error.setZero();
    sig.contact.force = Eigen::Vector2d(1.0, 0.0);
  }
  void step(bool inside) {
    sig.time = t;
    sig.contact.inside = inside;
    sig.contact.in_contact = true;  // the bilateral law: a force almost everywhere
    acc.add_step(s, sig, 0.1);
    t += 0.1;
  }
  std::vector<simulation::Metric> metrics() const { return acc.metrics(s, loop, t, 10, 1); }
};

TEST(Summary, ContactIsPenetrationAndItsLongestIntervalAndLastLossAreTimed) {
  Feed f;
  // outside 0-0.1, inside 0.1-0.3, outside 0.3-0.4, inside 0.4-0.7, outside from 0.7
  for (bool in : {false, true, true, false, true, true, true, false, false, false}) f.step(in);
  const auto m = f.metrics();
  EXPECT_NEAR(metric(m, "contact_fraction")[0], 0.5, 1e-12);
  EXPECT_NEAR(metric(m, "longest_contact_interval")[0], 0.3, 1e-12);
  EXPECT_NEAR(metric(m, "contact_last_lost_time")[0], 0.7, 1e-12);
}

TEST(Summary, ContactNeverLostHasNoLossTimeAndNeverTouchedHasNoInterval) {
  Feed held;
  for (int i = 0; i < 10; ++i) held.step(i > 0);
  EXPECT_TRUE(std::isnan(metric(held.metrics(), "contact_last_lost_time")[0]));
  EXPECT_NEAR(metric(held.metrics(), "longest_contact_interval")[0], 0.9, 1e-12);
  Feed free;
  for (int i = 0; i < 10; ++i) free.step(false);
  EXPECT_TRUE(std::isnan(metric(free.metrics(), "longest_contact_interval")[0]));
  EXPECT_TRUE(std::isnan(metric(free.metrics(), "contact_last_lost_time")[0]));
  EXPECT_EQ(metric(free.metrics(), "contact_fraction")[0], 0.0);
}

TEST(Summary, LargestEstimateExcursionsAndPeakTorquesAreKeptWithTheirFirstTime) {
  Feed f;
  const Eigen::Vector2d th = f.loop.plant().kinematic_parameters;
  for (int i = 0; i < 10; ++i) {
    const double bump = (i == 3 || i == 6) ? 0.05 : 0.01;  // the same peak twice: first kept
    f.s.segment<2>(Loop::kController + L::kKinematicEstimate) = th + Eigen::Vector2d(bump, 0);
    f.s[Loop::kController + L::kDynamicEstimate + 0] = i == 5 ? -1450.0 : 2.0;
    f.s[Loop::kController + L::kDynamicEstimate + 4] = 1.0 + i;
    f.sig.torque_command = Arm::JointVector(i == 2 ? -90.0 : 1.0, 0.5);
    f.sig.torque = Arm::JointVector(i == 2 ? -40.0 : 1.0, 0.5);
    f.step(false);
  }
  const auto m = f.metrics();
  EXPECT_NEAR(metric(m, "max_kinematic_estimate_error_norm")[0], 0.05, 1e-12);
  EXPECT_NEAR(metric(m, "max_kinematic_estimate_error_time")[0], 0.3, 1e-12);
  const auto& d = metric(m, "max_abs_dynamic_estimate");
  const auto& dt = metric(m, "max_abs_dynamic_estimate_time");
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0], 1450.0);
  EXPECT_NEAR(dt[0], 0.5, 1e-12);
  EXPECT_EQ(d[4], 10.0);
  EXPECT_NEAR(dt[4], 0.9, 1e-12);
  EXPECT_EQ(metric(m, "max_torque_command"), (std::vector<double>{90.0, 0.5}));
  EXPECT_EQ(metric(m, "max_torque"), (std::vector<double>{40.0, 0.5}));
}

TEST(Summary, DynamicEstimateUnitsFollowTheArmModel) {
  auto units = [](const auto& ms, const std::string& name) {
    for (const auto& m : ms)
      if (m.name == name) return m.units;
    return std::string();
  };
  Feed f;
  f.step(false);
  EXPECT_EQ(units(f.metrics(), "final_dynamic_estimate"), "N m s^2/rad (1-3), N m (4-5)");
  EXPECT_EQ(units(f.metrics(), "max_abs_dynamic_estimate"), "N m s^2/rad (1-3), N m (4-5)");
  EXPECT_STREQ(model::Planar2RHorizontal::kDynamicParameterUnits, "N m s^2/rad");
}

}  // namespace
