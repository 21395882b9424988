// The MuJoCo plant through aic-sim (configs/mujoco/): a contact run logs MuJoCo's contacts and
// their forces, two runs of the same scenario give the same file's data, which aic-compare then
// passes at zero tolerance, and a warning of MuJoCo's ends the run with status plant_error and its
// message, the trace written up to there.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "e2e_support.hpp"

namespace {

using namespace e2e;

const std::string kBottom = "path.start_angle=-1.5707963267948966";

TEST(MujocoEndToEnd, ARingRunLogsMujocosContactsAndRepeatsBitForBit) {
  const auto dir = temp_dir("mujoco-ring");
  std::vector<std::string> outputs;
  for (const char* name : {"a.h5", "b.h5"}) {
    const std::string out = (dir / name).string();
    const auto r = run({config("configs/mujoco/test2_ring.yaml"), "-o", out, "-q", "--set", kBottom,
                        "--set", "simulation.duration=1.5"},
                       dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    outputs.push_back(out);
  }
  const aic::io::TraceFile f(outputs[0]);
  EXPECT_EQ(f.attribute("status"), "completed");
  const auto points = f.read("/contact/points");
  const auto normal = f.read("/contact/normal_force");
  ASSERT_EQ(points.values.size(), normal.values.size());
  double most = 0.0;
  for (std::size_t i = 0; i < points.values.size(); ++i) {
    most = std::fmax(most, points.values[i]);
    // A point in contact carries a normal force; none without.
    if (points.values[i] == 0.0) {
      EXPECT_EQ(normal.values[i], 0.0);
    }
  }
  EXPECT_GE(most, 1.0);
  EXPECT_GT(summary(f, "mean_contact_points"), 0.9);
  EXPECT_GT(summary(f, "contact_fraction"), 0.9);
  EXPECT_EQ(summary(f, "mean_friction_force"), 0.0);  // frictionless by default
  const auto compared =
      run_shell(quote(AIC_COMPARE), {outputs[0], outputs[1], "--atol", "0", "--rtol", "0"}, dir);
  EXPECT_EQ(compared.exit_code, 0) << compared.out << compared.err;
}

TEST(MujocoEndToEnd, AMujocoWarningEndsTheRunWithStatusPlantErrorAndItsMessage) {
  const auto dir = temp_dir("mujoco-full");
  // The paper arm's model with room for one contact: at a corner of the ring's polygon the tip
  // touches two capsules.
  std::ifstream in(config("configs/mujoco/paper_2r.xml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string anchor = "<compiler angle=\"radian\"/>";
  text.replace(text.find(anchor), anchor.size(), anchor + "\n  <size nconmax=\"1\"/>");
  const fs::path model = dir / "one_contact.xml";
  std::ofstream(model) << text;
  const std::string out = (dir / "run.h5").string();
  const auto r = run({config("configs/mujoco/test2_ring.yaml"), "-o", out, "-q", "--set", kBottom,
                      "--set", "plant.model=" + model.string(), "--set", "simulation.duration=1"},
                     dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("plant_error: MuJoCo warned of too many contacts"), std::string::npos)
      << r.err;
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "plant_error");
  EXPECT_LT(summary(f, "final_time"), 1.0);
}

TEST(MujocoEndToEnd, ABadModelFileIsALoadErrorNamingTheKeyAndWritesNothing) {
  const auto dir = temp_dir("mujoco-bad");
  const fs::path model = dir / "broken.xml";
  std::ofstream(model) << "<mujoco>\n<worldbody>\n<body>\n<geom type=\"sphere\" size=\"a\"/>\n"
                          "</body>\n</worldbody>\n</mujoco>\n";
  const std::string out = (dir / "run.h5").string();
  const auto r = run({config("configs/mujoco/test1_paper_arm.yaml"), "-o", out, "-q", "--set",
                      "plant.model=" + model.string()},
                     dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("plant.model: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Element 'geom', line 4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
