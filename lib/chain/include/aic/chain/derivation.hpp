#pragma once
// What SerialArm<N> (aic/chain/serial_arm.hpp) derives from a Chain at construction, independent
// of N: the base dynamic parameters θd as polynomials of the chain's physical symbols, M(q; θd) and
// g(q; θd) as sparse sums of θd times products of cos/sin of the joint angles, and the kinematic
// structure (joint axes, rotations, the lengths θk and the frames they belong to). The method is
// in docs/arm_derivation.md.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "aic/chain/chain.hpp"

namespace aic::chain {

// Per joint the five functions of its angle the dynamics is a sum of products of:
// 1, cos q, sin q, cos 2q, sin 2q (factor codes 0..4). A basis function of an n-joint chain is
// one factor per joint, numbered b = Σ_i d_i 5^(n-1-i) (joint 1's factor most significant).
inline constexpr int kFactors = 5;

// One term θd_k · coefficient · φ_b(q) of an entry of M (row ≤ col) or g (col = -1), or of the
// derivative ∂M(row, col)/∂q_joint (joint ≥ 0). `slot` numbers the basis function among those the
// model evaluates (Derivation::basis).
struct Term {
  int row = 0;
  int col = 0;
  int joint = -1;
  int slot = 0;
  int parameter = 0;
  double coefficient = 0.0;
};

// A physical symbol of the chain: a link's mass m_i, first moment h_i = m_i c_i (x, y, z) or
// inertia about its joint frame's origin J_i (xx, yy, zz, xy, xz, yz), a length, or the gravity
// magnitude g.
struct Symbol {
  enum class Kind { kMass, kFirstMoment, kInertia, kLength, kGravity };
  Kind kind = Kind::kMass;
  int joint = 0;      // 0-based joint (link) index; for a length the joint whose offset holds it
  int component = 0;  // x/y/z (first moment) or xx, yy, zz, xy, xz, yz (inertia); for a length
                      // its index in the offset (or the tip)
  std::string name;   // "m2", "h2x", "J2zz", "l_elbow", "g"
};

// One length of θk: its direction in the frame it belongs to (frame f: the base is -1, joint i's
// frame is i; joint i+1's offset belongs to frame i, the tip's to the last joint's frame).
struct KinematicLength {
  std::string name;
  int frame = 0;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

struct Derivation {
  int joints = 0;
  // Structure (axes unit, in the joint frame; rotations of joint i's frame in the previous one).
  std::vector<Eigen::Vector3d> axes;
  std::vector<Eigen::Matrix3d> rotations;
  Eigen::Vector3d base_offset = Eigen::Vector3d::Zero();  // the first joint's origin (base frame)
  std::vector<KinematicLength> lengths;                   // θk, in this order
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();      // base frame (m/s²)
  // Task: the base-frame coordinates of the tip that form x (2 for a planar chain, 3 otherwise).
  std::vector<int> task_axes;

  // θd: p functionals of the monomials of the symbols. parameter_monomials[k] lists (exponents of
  // each symbol, coefficient) pairs: θd_k = Σ coefficient · Π symbol^exponent.
  std::vector<Symbol> symbols;
  // Per link the symbol index of m, h (x, y, z), J (xx, yy, zz, xy, xz, yz), or -1 where the
  // chain's value is zero: a zero of the description is structure (a centre of mass on the link's
  // line, a product of inertia that vanishes), so the paper's arm keeps the paper's five θd.
  std::vector<std::array<int, 10>> inertial_symbols;
  struct Monomial {
    std::vector<int> symbols;  // symbol indices with repetition, sorted
    double coefficient = 0.0;
  };
  std::vector<std::vector<Monomial>> parameters;
  std::vector<std::string> parameter_formulas;  // "θd2 = l_elbow·h2x"
  std::vector<bool> parameter_is_gravity;       // N m (gravity) or N m s²/rad (inertia)

  // The basis functions the terms use, as factor codes per joint (basis[slot][joint]).
  std::vector<std::vector<int>> basis;
  std::vector<Term> inertia_terms;             // entries of M, row ≤ col
  std::vector<Term> inertia_derivative_terms;  // entries of ∂M/∂q_joint, row ≤ col
  std::vector<Term> gravity_terms;             // entries of g
};

// The terms compiled for evaluation: per function one program, a sum per output cell of
// operations, each coefficient · φ_slot(q) · [θd_parameter] · z_a · z_b. z = [1, q̇_1..q̇_n] for
// the functions of θd, z = [1, q̇_1..q̇_n, q̈_1..q̈_n] for the regressor (which has no θd factor).
// Operations of one cell with the same slot, parameter and factors are merged. A cell's
// operations are consecutive, so that its sum is kept in a register, and every cell is written
// (a cell without operations is 0). `interleaved` gives the same operations with the cells taken
// in turn (the first operation of every cell, then the second, ...), for a program with many
// sparse cells: consecutive additions go to different cells and do not wait for each other.
struct Operation {
  double coefficient = 0.0;
  std::uint8_t cell = 0;
  std::uint8_t slot = 0;
  std::uint8_t parameter = 0;  // 0 in the regressor
  std::uint8_t a = 0;
  std::uint8_t b = 0;
};
struct Program {
  std::vector<Operation> operations;  // cell by cell, each cell's in the order of its sum
  std::vector<std::uint16_t> end;     // per cell: one past its last operation
};
struct Programs {
  Program inertia;    // cells: M's upper triangle, row-major
  Program coriolis;   // cells: the joints; C q̇ = Ṁ q̇ − ½ [q̇ᵀ ∂M/∂q_i q̇]_i
  Program gravity;    // cells: the joints
  Program regressor;  // cells: row + n · column of Y_d = [M̃_k q̈ + C̃_k q̇ + g̃_k]_k
};
Programs compile(const Derivation& d);
std::vector<Operation> interleaved(const Program& program);

// Derives everything above from `chain` with the gravity vector `gravity` (base frame, m/s²),
// for a model of `joints` joints. Throws std::invalid_argument (naming the joint and where it was
// described) when the chain does not have that many joints, has a zero axis or length direction,
// a rotation that is not one, is not planar (joints = 2) or is planar (joints = 3), or exceeds
// max_kinematic / max_dynamic parameters.
Derivation derive(const Chain& chain, const Eigen::Vector3d& gravity, int joints, int max_kinematic,
                  int max_dynamic);

// The values of the symbols (Derivation::symbols) of a chain with the same structure as the one
// `d` was derived from; throws std::invalid_argument saying what differs otherwise.
std::vector<double> symbol_values(const Derivation& d, const Chain& chain);

// θd of a chain with the same structure (symbol_values, then the polynomials).
std::vector<double> dynamic_parameter_values(const Derivation& d, const Chain& chain);
// θk of a chain with the same structure.
std::vector<double> kinematic_parameter_values(const Derivation& d, const Chain& chain);

}  // namespace aic::chain
