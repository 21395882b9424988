#pragma once
// Reading a serial chain of revolute joints from a URDF file (docs/arms.md, "URDF").
//
// What aic reads: the chain of revolute and continuous joints from the root link to the tip.
// Links attached by fixed joints are merged rigidly into the link they are fixed to (mass, centre
// of mass and inertia combined); a fixed joint between two moving joints composes into the next
// joint's offset (its translation is one more Length, its direction rotated into the frame the
// offset is expressed in); the fixed joints after the last moving joint place the tip. Each nonzero
// joint-origin translation gives one Length named after the joint (value: its norm, direction: its
// unit vector), or, with `split_axes`, one per nonzero component (JOINT.x, JOINT.y, JOINT.z, the
// direction ±the axis of the joint's parent frame rotated into the offset's frame).
//
// Errors. Everything aic does not accept is a std::invalid_argument whose message starts with
// "FILE:LINE: " (the line of the joint or link element concerned; "FILE: " when no element is),
// names the element and says what aic accepts: a missing or unreadable file, malformed XML (the
// line and column TinyXML reports), a file urdfdom refuses (its messages), a prismatic, floating
// or planar joint, a mimic joint, two moving joints on one link (a branch), no moving joint, a
// tip link that does not exist or is not on the last moving link, a last link that ends in
// several leaf links when no tip is given, a joint axis of zero length, a negative mass.
// urdfdom reports no line numbers: the lines are those of the elements as TinyXML (the XML
// parser urdfdom itself uses) parses the same text.

#include <filesystem>
#include <string>

#include "aic/chain/chain.hpp"

namespace aic::chain {

struct UrdfOptions {
  // The link the tip is on: the moving link of the last joint or a link fixed to it. Empty: the
  // end of the chain, the one leaf link of the last moving link's rigid group.
  std::string tip;
  // One Length per nonzero component of each joint-origin translation instead of one per joint.
  bool split_axes = false;
};

// Reads FILE. Chain::source is the file as given; every Joint::where is "FILE:LINE".
Chain read_urdf(const std::filesystem::path& file, const UrdfOptions& options = {});

// Reads URDF text; `source` names it in messages and in Chain::source and Joint::where
// ("SOURCE:LINE").
Chain read_urdf_string(const std::string& text, const std::string& source,
                       const UrdfOptions& options = {});

}  // namespace aic::chain
