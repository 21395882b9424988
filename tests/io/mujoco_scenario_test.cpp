// A scenario's plant section (plant.type mujoco, docs/mujoco.md): the model file resolved beside
// the scenario and loaded at load time, its keys only with type mujoco, and the rules of a MuJoCo
// plant (a sampled controller with a surface, the filtered acceleration), each at its key; the
// ring's polygon at its edge (7 sides refused, 8 taken).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"

namespace aic::io {
namespace {

namespace fs = std::filesystem;

fs::path config(const std::string& name) {
  return fs::path(AIC_SOURCE_DIR) / "configs/mujoco" / name;
}

std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The problems of loading `file` with `overrides`, joined; empty when it loads.
std::string problems(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  try {
    (void)load_scenario(file, overrides);
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  }
}

// The same for the file's text with one line replaced, written to the test's output folder with
// its relative files made absolute.
std::string problems_edited(const std::string& name, const std::string& from, const std::string& to,
                            const std::vector<std::string>& overrides = {}) {
  std::string text = text_of(config(name));
  auto replace = [&text](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    if (at != std::string::npos) text.replace(at, a.size(), b);
    return at != std::string::npos;
  };
  EXPECT_TRUE(replace(from, to)) << from;
  const std::string folder = config("").string();
  replace("model: paper_2r.xml", "model: " + folder + "paper_2r.xml");
  replace("model: puma560_3dof.xml", "model: " + folder + "puma560_3dof.xml");
  replace("urdf: ../arms/", "urdf: " + folder + "../arms/");
  const fs::path edited = fs::path(AIC_TEST_OUTPUT_DIR) / ("mujoco_edited_" + name);
  std::ofstream(edited) << text;
  return problems(edited, overrides);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(MujocoScenario, TheShippedScenariosLoadWithTheirModelFileMadeAbsolute) {
  for (const char* name : {"test1_paper_arm.yaml", "test2_ring.yaml", "puma_table_contact.yaml"}) {
    const Scenario s = load_scenario(config(name));
    EXPECT_EQ(s.plant.type, PlantType::mujoco) << name;
    EXPECT_TRUE(fs::path(s.plant.model).is_absolute()) << name;
    EXPECT_TRUE(fs::exists(s.plant.model)) << name;
    // The resolved scenario reads back as the same scenario.
    EXPECT_EQ(parse_scenario(to_yaml(s), "resolved"), s) << name;
  }
}

TEST(MujocoScenario, AMujocoKeyWithTheClosedFormOrAMisspeltKeyIsRefusedAtItsKey) {
  const std::string p = problems(config("test1_paper_arm.yaml"), {"plant.type=closed_form"});
  EXPECT_TRUE(has(p, "plant.model: only allowed with plant.type mujoco")) << p;
  const std::string q = problems(config("test1_paper_arm.yaml"), {"plant.modle=x.xml"});
  EXPECT_TRUE(has(q, "plant.modle")) << q;
  const std::string r = problems_edited("test1_paper_arm.yaml", "  model: paper_2r.xml", "");
  EXPECT_TRUE(has(r, "plant.model: missing required key (required with plant.type mujoco)")) << r;
}

TEST(MujocoScenario, AModelFileMujocoRefusesIsALoadErrorAtPlantModelWithMujocosMessage) {
  const std::string p =
      problems_edited("test1_paper_arm.yaml", "  model: paper_2r.xml", "  model: no_such_arm.xml");
  EXPECT_TRUE(has(p, ":27:10: plant.model: ")) << p;  // the key's line and column in the file
  EXPECT_TRUE(has(p, "no_such_arm.xml: no such file")) << p;
  // A file MuJoCo cannot read: its message, with the line.
  const fs::path broken = fs::path(AIC_TEST_OUTPUT_DIR) / "mujoco_broken.xml";
  std::ofstream(broken) << "<mujoco>\n<worldbody>\n<body>\n<geom type=\"sphere\" size=\"a\"/>\n"
                           "</body>\n</worldbody>\n</mujoco>\n";
  const std::string b =
      problems(config("test1_paper_arm.yaml"), {"plant.model=" + broken.string()});
  EXPECT_TRUE(has(b, "plant.model: ")) << b;
  EXPECT_TRUE(has(b, "MuJoCo: XML Error: problem reading attribute 'size'")) << b;
  EXPECT_TRUE(has(b, "Element 'geom', line 4")) << b;
  // A model of 2 joints for a chain of 3.
  const std::string q = problems(config("puma_table_contact.yaml"),
                                 {"plant.model=" + config("paper_2r.xml").string()});
  EXPECT_TRUE(has(q, "plant.model: ")) << q;
  EXPECT_TRUE(has(q, "the model has 2 joints")) << q;
}

TEST(MujocoScenario, WithASurfaceTheControllerIsSampledAndTheAccelerationFiltered) {
  const std::string p = problems_edited("test2_ring.yaml", "  sample_period: 5.0e-5", "");
  EXPECT_TRUE(has(p, "plant.type: a continuous controller reads f_e before it computes")) << p;
  // Free space takes the continuous controller.
  EXPECT_EQ(problems(config("test1_paper_arm.yaml")), "");
  const std::string q =
      problems(config("test1_paper_arm.yaml"), {"controller.acceleration_source=exact"});
  EXPECT_TRUE(has(q, "controller.acceleration_source: exact solves eq. (7)")) << q;
}

TEST(MujocoScenario, ARingOfSevenCapsulesIsRefusedAndOneOfEightTaken) {
  const std::string seven = problems(config("test2_ring.yaml"), {"plant.contact.ring_segments=7"});
  EXPECT_TRUE(has(seven, "plant.contact.ring_segments: must be at least 8")) << seven;
  EXPECT_EQ(problems(config("test2_ring.yaml"), {"plant.contact.ring_segments=8"}), "");
}

TEST(MujocoScenario, TheSpringsSolrefNeedsAConstantImpedanceOrAGivenSolref) {
  const std::string p =
      problems(config("test2_ring.yaml"), {"plant.contact.solimp=[0.05, 0.06, 0.001, 0.5, 2]"});
  EXPECT_TRUE(has(p, "give solimp with d0 = dwidth, or give solref")) << p;
  EXPECT_EQ(problems(config("test2_ring.yaml"), {"plant.contact.solimp=[0.05, 0.06, 0.001, 0.5, 2]",
                                                 "plant.contact.solref=[0.02, 1]"}),
            "");
  const std::string bilateral = problems(config("test2_ring.yaml"), {"environment.law=bilateral"});
  EXPECT_TRUE(has(bilateral, "MuJoCo's contacts only push")) << bilateral;
}

}  // namespace
}  // namespace aic::io
