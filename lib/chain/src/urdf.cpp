#include "aic/chain/urdf.hpp"

#include <tinyxml.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "message_text.hpp"

namespace aic::chain {
namespace {

using detail::cat;
using detail::number_text;

constexpr const char* kAccepts =
    "aic reads a serial chain of revolute or continuous joints from the root link to the tip, "
    "with links attached by fixed joints merged into the link they are fixed to (docs/arms.md)";

// Lines of the <joint> and <link> elements, as TinyXML parses the text (urdfdom gives none).
struct Lines {
  std::map<std::string, int> joints;
  std::map<std::string, int> links;
};

Lines element_lines(const std::string& text, const std::string& source) {
  TiXmlDocument document;
  document.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (document.Error()) {
    throw std::invalid_argument(cat(source, ":", document.ErrorRow(), ":", document.ErrorCol(),
                                    ": malformed XML: ", document.ErrorDesc(),
                                    "; aic reads a URDF file (an XML <robot> element)"));
  }
  Lines lines;
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) {
    throw std::invalid_argument(source + ": no <robot> element; aic reads a URDF file");
  }
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    if (std::string(e->Value()) == "joint") lines.joints.emplace(name, e->Row());
    if (std::string(e->Value()) == "link") lines.links.emplace(name, e->Row());
  }
  return lines;
}

// Collects urdfdom's messages (console_bridge) instead of printing them.
class Collector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex console_mutex;  // console_bridge's output handler is global

urdf::ModelInterfaceSharedPtr parse(const std::string& text, std::vector<std::string>& messages) {
  const std::lock_guard lock(console_mutex);
  Collector collector;
  console_bridge::useOutputHandler(&collector);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  messages = std::move(collector.messages);
  return model;
}

Eigen::Vector3d vector(const urdf::Vector3& v) {
  return {v.x, v.y, v.z};
}

Eigen::Matrix3d rotation(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// A link's place in the rigid group it belongs to: its rotation and the lengths from the group's
// frame (the frame of the joint that moves the group, or the root link's) to its origin.
struct Place {
  std::size_t group = 0;  // 0: the base; i: moved by chain joint i
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::vector<Length> lengths;
};

// Mass, first moment and inertia about the group frame's origin, in its axes.
struct Accumulated {
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

Eigen::Matrix3d point_inertia(double mass, const Eigen::Vector3d& c) {
  return mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

class Reader {
 public:
  Reader(const std::string& text, std::string source, const UrdfOptions& options)
      : source_(std::move(source)), options_(options), lines_(element_lines(text, source_)) {
    std::vector<std::string> messages;
    model_ = parse(text, messages);
    if (!model_) {
      std::string what = source_;
      // Name the element urdfdom's message names in brackets, if it is one.
      for (const std::string& m : messages) {
        const auto open = m.find('[');
        const auto close = m.find(']', open);
        if (open == std::string::npos || close == std::string::npos) continue;
        const std::string name = m.substr(open + 1, close - open - 1);
        if (auto j = lines_.joints.find(name); j != lines_.joints.end()) {
          what += cat(":", j->second, ": joint '", name, "'");
          break;
        }
        if (auto l = lines_.links.find(name); l != lines_.links.end()) {
          what += cat(":", l->second, ": link '", name, "'");
          break;
        }
      }
      std::string joined;
      for (const std::string& m : messages) joined += (joined.empty() ? "" : "; ") + m;
      throw std::invalid_argument(what + ": urdfdom cannot read the file: " +
                                  (joined.empty() ? "no message" : joined) + "; " + kAccepts);
    }
  }

  Chain read() {
    chain_.source = source_;
    const urdf::LinkConstSharedPtr root = model_->getRoot();
    chain_.base = root->name;
    accumulated_.emplace_back();
    walk(root, Place{});
    if (chain_.joints.empty()) {
      throw std::invalid_argument(at_link(root->name) +
                                  "no revolute or continuous joint from the root link '" +
                                  root->name + "'; " + kAccepts);
    }
    for (std::size_t i = 0; i < chain_.joints.size(); ++i) finish_inertial(i);
    place_tip();
    return std::move(chain_);
  }

 private:
  std::string at_joint(const std::string& name) const {
    const auto j = lines_.joints.find(name);
    return j == lines_.joints.end() ? cat(source_, ": ") : cat(source_, ":", j->second, ": ");
  }
  std::string at_link(const std::string& name) const {
    const auto l = lines_.links.find(name);
    return l == lines_.links.end() ? cat(source_, ": ") : cat(source_, ":", l->second, ": ");
  }
  int joint_line(const std::string& name) const {
    const auto j = lines_.joints.find(name);
    return j == lines_.joints.end() ? 0 : j->second;
  }

  // The translation `p` (in the frame rotated by `r` from the group's frame) as Lengths.
  void add_lengths(std::vector<Length>& lengths, const std::string& name, const Eigen::Vector3d& p,
                   const Eigen::Matrix3d& r) const {
    if (options_.split_axes) {
      static constexpr const char* kAxes[] = {".x", ".y", ".z"};
      for (int k = 0; k < 3; ++k) {
        if (p[k] == 0.0) continue;
        const Eigen::Vector3d unit = r.col(k) * (p[k] > 0.0 ? 1.0 : -1.0);
        lengths.push_back(Length{name + kAxes[k], std::abs(p[k]), unit});
      }
    } else if (p.squaredNorm() > 0.0) {
      lengths.push_back(Length{name, p.norm(), r * p.normalized()});
    }
  }

  void add_inertial(const urdf::Link& link, const Place& place) {
    places_.emplace(link.name, place);
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    if (!(in.mass >= 0.0)) {
      throw std::invalid_argument(at_link(link.name) + "link '" + link.name +
                                  "': the mass must be >= 0 kg, got " + number_text(in.mass));
    }
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    for (const Length& l : place.lengths) position += l.value * l.direction;
    const Eigen::Matrix3d r_inertial = place.rotation * rotation(in.origin.rotation);
    const Eigen::Vector3d c = position + place.rotation * vector(in.origin.position);
    Accumulated& a = accumulated_[place.group];
    a.mass += in.mass;
    a.moment += in.mass * c;
    a.inertia += r_inertial * inertia * r_inertial.transpose() + point_inertia(in.mass, c);
  }

  void walk(const urdf::LinkConstSharedPtr& link, const Place& place) {
    add_inertial(*link, place);
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      const urdf::Pose& origin = joint->parent_to_joint_origin_transform;
      const Eigen::Vector3d p = vector(origin.position);
      const Eigen::Matrix3d r = rotation(origin.rotation);
      const urdf::LinkConstSharedPtr child = model_->getLink(joint->child_link_name);
      if (joint->mimic) {
        throw std::invalid_argument(at_joint(joint->name) + "joint '" + joint->name +
                                    "' is a mimic joint (of '" + joint->mimic->joint_name +
                                    "'); aic reads independent joints only: " + kAccepts);
      }
      if (joint->type == urdf::Joint::FIXED) {
        Place next{place.group, place.rotation * r, place.lengths};
        add_lengths(next.lengths, joint->name, p, place.rotation);
        walk(child, next);
        continue;
      }
      if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
        throw std::invalid_argument(at_joint(joint->name) + "joint '" + joint->name + "' is " +
                                    type_name(joint->type) + "; " + kAccepts);
      }
      // One moving joint per rigid group: the chain is serial.
      if (auto other = moving_child_.find(place.group); other != moving_child_.end()) {
        const auto& [other_joint, other_parent] = other->second;
        throw std::invalid_argument(
            cat(at_joint(joint->name), "joint '", joint->name,
                "' branches the chain: its parent link '", link->name, "' and the parent link '",
                other_parent, "' of the moving joint '", other_joint, "' (line ",
                joint_line(other_joint), ") are one rigid link; ", kAccepts));
      }
      moving_child_.emplace(place.group, std::pair(joint->name, link->name));
      Eigen::Vector3d axis = vector(joint->axis);
      if (!(axis.norm() > 0.0)) {
        throw std::invalid_argument(at_joint(joint->name) + "joint '" + joint->name +
                                    "': the axis has zero length; " + kAccepts);
      }
      Joint out;
      out.name = joint->name;
      out.link = child->name;
      out.offset = place.lengths;
      add_lengths(out.offset, joint->name, p, place.rotation);
      out.rotation = place.rotation * r;
      out.axis = axis.normalized();
      if (joint->limits && joint->limits->effort > 0.0) out.effort_limit = joint->limits->effort;
      if (joint->dynamics) {
        out.damping = joint->dynamics->damping;
        out.friction = joint->dynamics->friction;
      }
      out.where = cat(source_, ":", joint_line(joint->name));
      chain_.joints.push_back(std::move(out));
      accumulated_.emplace_back();
      walk(child, Place{chain_.joints.size(), Eigen::Matrix3d::Identity(), {}});
    }
  }

  void finish_inertial(std::size_t i) {
    const Accumulated& a = accumulated_[i + 1];
    Inertial& in = chain_.joints[i].inertial;
    in.mass = a.mass;
    in.center_of_mass = a.mass > 0.0 ? Eigen::Vector3d(a.moment / a.mass) : Eigen::Vector3d::Zero();
    in.inertia = a.inertia - point_inertia(a.mass, in.center_of_mass);
  }

  void place_tip() {
    const std::size_t last = chain_.joints.size();
    const std::string& last_joint = chain_.joints.back().name;
    std::string tip = options_.tip;
    if (tip.empty()) {
      std::vector<std::string> leaves;
      for (const auto& [name, place] : places_) {
        if (place.group == last && model_->getLink(name)->child_joints.empty()) {
          leaves.push_back(name);
        }
      }
      if (leaves.size() != 1) {
        std::string list;
        for (const std::string& l : leaves) list += (list.empty() ? "'" : ", '") + l + "'";
        throw std::invalid_argument(at_joint(last_joint) + "the link moved by the last joint '" +
                                    last_joint + "' ends in " + cat(leaves.size()) +
                                    " leaf links (" + list +
                                    "): name the tip link (the tip option)");
      }
      tip = leaves.front();
    }
    const auto found = places_.find(tip);
    if (found == places_.end()) {
      throw std::invalid_argument(source_ + ": tip link '" + tip +
                                  "': no link of that name in the file; the tip must be the link "
                                  "moved by the last joint '" +
                                  last_joint + "' or a link fixed to it");
    }
    if (found->second.group != last) {
      const std::string on =
          found->second.group == 0
              ? std::string("it is fixed to the base")
              : "it moves with joint '" + chain_.joints[found->second.group - 1].name + "'";
      throw std::invalid_argument(at_link(tip) + "tip link '" + tip +
                                  "' is not on the chain's last link: " + on +
                                  "; the tip must be the link moved by the last joint '" +
                                  last_joint + "' or a link fixed to it");
    }
    chain_.tip = found->second.lengths;
    chain_.tip_link = tip;
  }

  std::string source_;
  UrdfOptions options_;
  Lines lines_;
  urdf::ModelInterfaceSharedPtr model_;
  Chain chain_;
  std::vector<Accumulated> accumulated_;  // per group: 0 the base, i joint i
  std::map<std::string, Place> places_;   // every link reached
  std::map<std::size_t, std::pair<std::string, std::string>> moving_child_;  // group -> the
  // moving joint it carries and that joint's parent link
};

}  // namespace

Chain read_urdf_string(const std::string& text, const std::string& source,
                       const UrdfOptions& options) {
  return Reader(text, source, options).read();
}

Chain read_urdf(const std::filesystem::path& file, const UrdfOptions& options) {
  // Not a device or a pipe, which would be read to an end that may not come.
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    throw std::invalid_argument(file.string() + ": not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(file.string() +
                                ": cannot open the URDF file (missing or unreadable)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw std::invalid_argument(file.string() + ": cannot read the URDF file");
  }
  return read_urdf_string(text.str(), file.string(), options);
}

}  // namespace aic::chain
