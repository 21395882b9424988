// Loading a MuJoCo plant (model.hpp): the arm's file checked alone first (MuJoCo's message then
// names the file's own line), then compiled again with the environment's geometry, included from
// a generated MJCF held in MuJoCo's virtual file system.

#include "aic/mujoco/model.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <sstream>
#include <system_error>
#include <utility>

namespace aic::mujoco {

namespace {

constexpr const char* kSurfacePrefix = "aic_surface";
constexpr const char* kScenarioFile = "aic_scenario.xml";

// MuJoCo's default warning handler writes MUJOCO_LOG.TXT into the working folder; the plant
// reads its warnings from mjData's counters instead (physics.hpp), so a process that has not
// chosen a handler of its own gets a silent one.
void silent_warning(const char*) {}
void quiet_warnings() {
  if (mju_user_warning == nullptr) mju_user_warning = silent_warning;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string triple(double x, double y, double z) {
  return number(x) + " " + number(y) + " " + number(z);
}

std::string trimmed(const char* error) {
  std::string s(error);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (auto& c : s)
    if (c == '\n') c = ' ';
  return s;
}

struct Deleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

std::shared_ptr<mjModel> compile(const std::string& file, const mjVFS* vfs,
                                 const std::string& what) {
  char error[2048] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs, error, sizeof error);
  if (m == nullptr) throw ModelError(what + ": MuJoCo: " + trimmed(error));
  return std::shared_ptr<mjModel>(m, Deleter{});
}

std::string name_of(const mjModel* m, int type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name != nullptr ? std::string("'") + name + "'" : "#" + std::to_string(id);
}

// The arm's file as the plant needs it (model.hpp).
void check_arm(const mjModel* m, const std::string& file, int joints) {
  if (m->njnt != joints || m->nv != joints || m->nq != joints) {
    throw ModelError(file + ": the model has " + std::to_string(m->njnt) + " joints (" +
                     std::to_string(m->nv) + " degrees of freedom); the scenario's arm has " +
                     std::to_string(joints) + " revolute joints");
  }
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) {
      throw ModelError(file + ": joint " + name_of(m, mjOBJ_JOINT, j) +
                       " is not a hinge; the arm's joints are revolute");
    }
    if (m->jnt_stiffness[j] != 0.0) {
      throw ModelError(file + ": joint " + name_of(m, mjOBJ_JOINT, j) +
                       " has a stiffness; the plant has none (remove it)");
    }
    const int dof = m->jnt_dofadr[j];
    const char* what = m->dof_damping[dof] != 0.0        ? "damping"
                       : m->dof_frictionloss[dof] != 0.0 ? "frictionloss"
                       : m->dof_armature[dof] != 0.0     ? "armature"
                                                         : nullptr;
    if (what != nullptr) {
      throw ModelError(file + ": joint " + name_of(m, mjOBJ_JOINT, j) + " has " + what +
                       "; the plant's friction is arm.friction, applied as a joint torque as in "
                       "the closed-form plant, and aic's models have no armature: set it to 0");
    }
  }
}

}  // namespace

std::string environment_geometry(const Environment& environment, double r,
                                 const ContactSettings& contact) {
  using namespace aic::environment;
  std::ostringstream xml;
  auto law_check = [](ContactLaw law) {
    if (law == ContactLaw::kBilateral) {
      throw ModelError(
          "a bilateral contact law pulls the end effector back to the surface; MuJoCo's "
          "contacts only push: use law unilateral with the mujoco plant");
    }
  };
  auto plane = [&](const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
    // The plane's own z axis points into free space: −n. Its surface is r beyond the spring
    // model's, so the sphere touches it when the tip point reaches that one.
    const Eigen::Vector3d at = point + r * normal;
    xml << "<geom name=\"" << kSurfacePrefix << "\" type=\"plane\" size=\"0 0 1\" pos=\""
        << triple(at.x(), at.y(), at.z()) << "\" zaxis=\""
        << triple(-normal.x(), -normal.y(), -normal.z()) << "\"/>\n";
  };
  auto ball = [&](const Eigen::Vector3d& center, double radius, const char* what) {
    if (!(radius - r > 0.0)) {
      throw ModelError(std::string(what) + " of radius " + number(radius) +
                       " m is not larger than the tip sphere (" + number(r) + " m)");
    }
    xml << "<geom name=\"" << kSurfacePrefix << "\" type=\"sphere\" size=\"" << number(radius - r)
        << "\" pos=\"" << triple(center.x(), center.y(), center.z()) << "\"/>\n";
  };
  std::visit(
      [&](const auto& e) {
        using E = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<E, FreeSpace>) {
          return;
        } else if constexpr (std::is_same_v<E, HalfSpace<2>>) {
          law_check(e.law);
          plane({e.point.x(), e.point.y(), 0.0}, {e.normal.x(), e.normal.y(), 0.0});
        } else if constexpr (std::is_same_v<E, HalfSpace<3>>) {
          law_check(e.law);
          plane(e.point, e.normal);
        } else if constexpr (std::is_same_v<E, Sphere<3>>) {
          law_check(e.law);
          if (e.free_side == FreeSide::kInside) {
            throw ModelError(
                "a sphere with free space inside (a spherical cavity) has no MuJoCo primitive; "
                "the mujoco plant takes a sphere with free_side outside, or a plane");
          }
          ball(e.center, e.radius, "the sphere");
        } else {  // Sphere<2>: the ring of Test 2, or a disc
          law_check(e.law);
          const Eigen::Vector3d c(e.center.x(), e.center.y(), 0.0);
          if (e.free_side == FreeSide::kOutside) {
            if (!(e.radius - r > 0.0)) {
              throw ModelError("the disc of radius " + number(e.radius) +
                               " m is not larger than the tip sphere (" + number(r) + " m)");
            }
            xml << "<geom name=\"" << kSurfacePrefix << "\" type=\"cylinder\" size=\""
                << number(e.radius - r) << " 0.5\" pos=\"" << triple(c.x(), c.y(), c.z())
                << "\"/>\n";
            return;
          }
          // A polygon of capsules whose inner surface is at ρ_e + r at each side's midpoint (and
          // ρ_e + r + t (1/cos(π/N) − 1) further out at the corners, with t the polygon's radius:
          // the ripple of docs/mujoco.md).
          const int segments = contact.ring_segments;
          const double t = contact.ring_thickness;
          const double middle = e.radius + r + t;
          const double corner = middle / std::cos(std::numbers::pi / segments);
          for (int k = 0; k < segments; ++k) {
            const double a0 = 2.0 * std::numbers::pi * k / segments;
            const double a1 = 2.0 * std::numbers::pi * (k + 1) / segments;
            xml << "<geom name=\"" << kSurfacePrefix << k << "\" type=\"capsule\" size=\""
                << number(t) << "\" fromto=\""
                << triple(c.x() + corner * std::cos(a0), c.y() + corner * std::sin(a0), 0.0) << " "
                << triple(c.x() + corner * std::cos(a1), c.y() + corner * std::sin(a1), 0.0)
                << "\"/>\n";
          }
        }
      },
      environment);
  return xml.str();
}

std::array<double, 2> spring_solref(double stiffness, double damping, double d, double a) {
  const double scale = (1.0 - d) * a;
  return {-stiffness * scale, -damping * scale};
}

namespace {

// The spring model's k_e and c_e of a surface (none for free space).
std::pair<double, double> spring_of(const Environment& environment) {
  return std::visit(
      [](const auto& e) -> std::pair<double, double> {
        if constexpr (requires { e.stiffness; }) {
          return {e.stiffness, e.damping};
        } else {
          return {0.0, 0.0};
        }
      },
      environment);
}

}  // namespace

Model Model::load(const ModelOptions& options, int joints, const Environment& environment) {
  quiet_warnings();
  const std::string file = std::filesystem::absolute(options.file).lexically_normal().string();
  Model out;
  // Not a device or a pipe: MuJoCo would read it to its end, which may not come.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw ModelError(file + ": " +
                     (std::filesystem::exists(file, ec) ? "not a regular file" : "no such file"));
  }
  // The arm alone: MuJoCo's errors name the file's own lines.
  auto arm = compile(file, nullptr, file);
  check_arm(arm.get(), file, joints);
  out.tip_site_ = mj_name2id(arm.get(), mjOBJ_SITE, options.tip.c_str());
  if (out.tip_site_ < 0) {
    throw ModelError(file + ": no site named '" + options.tip +
                     "': the plant's tip is a site (at the point whose position is x)");
  }
  out.tip_body_ = arm->site_bodyid[out.tip_site_];
  out.has_surface_ = !std::holds_alternative<environment::FreeSpace>(environment);
  if (out.has_surface_) {
    out.tip_geom_ = mj_name2id(arm.get(), mjOBJ_GEOM, options.tip.c_str());
    if (out.tip_geom_ < 0 || arm->geom_type[out.tip_geom_] != mjGEOM_SPHERE ||
        arm->geom_bodyid[out.tip_geom_] != out.tip_body_) {
      throw ModelError(file + ": no sphere geom named '" + options.tip + "' on the body of site '" +
                       options.tip + "': the tip's contact with the environment is that sphere's");
    }
    out.tip_radius_ = arm->geom_size[3 * out.tip_geom_];
  }
  const std::string geometry = environment_geometry(environment, out.tip_radius_, options.contact);
  out.source_ = "<mujoco model=\"aic scenario\">\n<include file=\"" + file + "\"/>\n<worldbody>\n" +
                geometry + "</worldbody>\n</mujoco>\n";
  if (geometry.empty()) {
    out.model_ = std::move(arm);
  } else {
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    mj_makeEmptyFileVFS(&vfs, kScenarioFile, static_cast<int>(out.source_.size()));
    const int slot = mj_findFileVFS(&vfs, kScenarioFile);
    std::memcpy(vfs.filedata[slot], out.source_.data(), out.source_.size());
    try {
      out.model_ = compile(kScenarioFile, &vfs, file + " with the environment's geometry");
    } catch (...) {
      mj_deleteVFS(&vfs);
      throw;
    }
    mj_deleteVFS(&vfs);
  }
  mjModel* m = out.model_.get();
  // The environment's geoms are the world body's, and come first: the ids are the compiled model's.
  out.tip_site_ = mj_name2id(m, mjOBJ_SITE, options.tip.c_str());
  out.tip_body_ = m->site_bodyid[out.tip_site_];
  if (out.has_surface_) out.tip_geom_ = mj_name2id(m, mjOBJ_GEOM, options.tip.c_str());
  // The forward dynamics a pure function of the state: no warm start of the constraint solver
  // from the previous call (docs/mujoco.md, "Determinism").
  m->opt.disableflags |= mjDSBL_WARMSTART;
  for (int i = 0; i < 3; ++i) m->opt.gravity[i] = options.gravity[i];
  if (!out.has_surface_) {
    m->opt.disableflags |= mjDSBL_CONTACT;
    return out;
  }
  // Only the tip's sphere and the surface touch: every other pair is filtered out.
  const auto& c = options.contact;
  out.inverse_weight_ = m->body_invweight0[2 * out.tip_body_];
  if (c.solref) {
    out.solref_ = *c.solref;
  } else {
    if (c.solimp[0] != c.solimp[1]) {
      throw ModelError(
          "the contact's solref follows from the environment's stiffness and damping only for a "
          "constant impedance: give solimp with d0 = dwidth, or give solref");
    }
    const auto [stiffness, damping] = spring_of(environment);
    out.solref_ = spring_solref(stiffness, damping, c.solimp[0], out.inverse_weight_);
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    const bool surface =
        name != nullptr && std::strncmp(name, kSurfacePrefix, std::strlen(kSurfacePrefix)) == 0;
    const bool tip = g == out.tip_geom_;
    m->geom_contype[g] = tip ? 1 : 0;
    m->geom_conaffinity[g] = surface ? 1 : 0;
    if (surface || tip) {
      m->geom_condim[g] = c.friction > 0.0 ? 3 : 1;
      m->geom_friction[3 * g] = c.friction;
      for (int k = 0; k < mjNREF; ++k) m->geom_solref[mjNREF * g + k] = out.solref_[k];
      for (int k = 0; k < mjNIMP; ++k) m->geom_solimp[mjNIMP * g + k] = c.solimp[k];
      m->geom_margin[g] = 0.0;
      m->geom_gap[g] = 0.0;
    }
  }
  return out;
}

}  // namespace aic::mujoco
