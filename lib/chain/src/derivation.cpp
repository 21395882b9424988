// The derivation of a serial arm's model from its Chain (docs/arm_derivation.md):
//  1. M(q) and g(q) at numeric q as polynomials of the physical symbols (recursive Newton–Euler
//     with polynomial scalars; q̇ = 0, so its columns are M q̈ for q̈ = e_j, and g);
//  2. their exact discrete Fourier coefficients on a 5-point grid per joint (every entry is a
//     trigonometric polynomial of frequency ≤ 2 in each angle);
//  3. θd: a maximal independent set of these coefficients, chosen greedily;
//  4. every coefficient as a combination of θd: the sparse terms of M(q; θd) and g(q; θd).
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>

#include "aic/chain/derivation.hpp"

namespace aic::chain {
namespace {

// ---- Polynomials of the symbols: monomial (up to 4 symbols) → coefficient. -------------------
// A monomial is packed into 32 bits: the symbol indices + 1, sorted in decreasing order from the
// most significant byte, zero bytes unused (the constant monomial is 0).
using Key = std::uint32_t;
constexpr int kMaxDegree = 4;

std::vector<int> unpack(Key k) {
  std::vector<int> v;
  for (int s = 24; s >= 0; s -= 8) {
    const int x = static_cast<int>((k >> s) & 255u);
    if (x != 0) v.push_back(x - 1);
  }
  return v;
}

Key pack(std::vector<int> v) {
  if (v.size() > static_cast<std::size_t>(kMaxDegree))
    throw std::logic_error("aic::chain: a monomial of degree > 4");
  std::sort(v.begin(), v.end(), std::greater<>());
  Key k = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    k |= static_cast<Key>(v[i] + 1) << (24 - 8 * static_cast<int>(i));
  return k;
}

Key multiply(Key a, Key b) {
  if (a == 0) return b;
  if (b == 0) return a;
  auto v = unpack(a);
  const auto w = unpack(b);
  v.insert(v.end(), w.begin(), w.end());
  return pack(v);
}

struct Poly {
  std::map<Key, double> terms;
  Poly& operator+=(const Poly& o) {
    for (const auto& [k, c] : o.terms) terms[k] += c;
    return *this;
  }
  bool empty() const { return terms.empty(); }
};

Poly symbol(int index) {
  Poly p;
  p.terms[pack({index})] = 1.0;
  return p;
}

Poly operator*(double s, const Poly& p) {
  Poly r;
  if (s == 0.0) return r;
  for (const auto& [k, c] : p.terms) r.terms[k] = s * c;
  return r;
}

Poly operator*(const Poly& a, const Poly& b) {
  Poly r;
  for (const auto& [ka, ca] : a.terms)
    for (const auto& [kb, cb] : b.terms) r.terms[multiply(ka, kb)] += ca * cb;
  return r;
}

Poly operator+(Poly a, const Poly& b) {
  a += b;
  return a;
}

using Poly3 = std::array<Poly, 3>;

Poly3 operator+(Poly3 a, const Poly3& b) {
  for (int i = 0; i < 3; ++i) a[i] += b[i];
  return a;
}

Poly3 times(const Eigen::Matrix3d& r, const Poly3& v) {  // r v
  Poly3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i] += r(i, j) * v[j];
  return out;
}

Poly3 times(const Poly& s, const Poly3& v) {
  return {s * v[0], s * v[1], s * v[2]};
}

Poly3 cross(const Eigen::Vector3d& a, const Poly3& b) {
  return {a[1] * b[2] + (-a[2]) * b[1], a[2] * b[0] + (-a[0]) * b[2], a[0] * b[1] + (-a[1]) * b[0]};
}

Poly3 cross(const Poly3& a, const Poly3& b) {
  return {a[1] * b[2] + (-1.0) * (a[2] * b[1]), a[2] * b[0] + (-1.0) * (a[0] * b[2]),
          a[0] * b[1] + (-1.0) * (a[1] * b[0])};
}

Poly dot(const Eigen::Vector3d& a, const Poly3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// One moving link as symbols, in its joint's frame: m, h = m c, J about the frame's origin, and
// the offset of its joint's origin in the previous frame (Σ ℓ_k u_k; zero for the first joint,
// whose offset only places the chain on its base and changes no torque).
struct SymbolicLink {
  Poly mass;
  Poly3 moment;
  std::array<Poly3, 3> inertia;  // rows
  Poly3 offset;
};

// Recursive Newton–Euler with q̇ = 0: the joint torques M(q) q̈ + g(q) when the base accelerates
// by base_acceleration (−gravity). Frames: E[i] is joint i's rotation in the previous frame.
std::vector<Poly> newton_euler(const std::vector<Eigen::Matrix3d>& e,
                               const std::vector<Eigen::Vector3d>& axes,
                               const std::vector<SymbolicLink>& links, const Eigen::VectorXd& qdd,
                               const Poly3& base_acceleration) {
  const int n = static_cast<int>(links.size());
  std::vector<Poly3> force(n), moment(n);
  Eigen::Vector3d alpha_prev = Eigen::Vector3d::Zero();
  Poly3 acc_prev = base_acceleration;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d et = e[i].transpose();
    const Eigen::Vector3d alpha = et * alpha_prev + axes[i] * qdd[i];
    const Poly3 acc = times(et, acc_prev + cross(alpha_prev, links[i].offset));
    force[i] = times(links[i].mass, acc) + cross(alpha, links[i].moment);
    Poly3 j_alpha;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) j_alpha[r] += alpha[c] * links[i].inertia[r][c];
    moment[i] = j_alpha + cross(links[i].moment, acc);
    alpha_prev = alpha;
    acc_prev = acc;
  }
  std::vector<Poly> tau(n);
  for (int i = n - 1; i >= 0; --i) {
    if (i + 1 < n) {
      const Poly3 f = times(e[i + 1], force[i + 1]);
      force[i] = force[i] + f;
      moment[i] = moment[i] + times(e[i + 1], moment[i + 1]) + cross(links[i + 1].offset, f);
    }
    tau[i] = dot(axes[i], moment[i]);
  }
  return tau;
}

std::string describe(const Joint& j) {
  return "joint '" + j.name + "' (" + j.where + ")";
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument(what);
}

Eigen::Vector3d unit(const Eigen::Vector3d& v, const std::string& what) {
  const double n = v.norm();
  if (!v.allFinite() || !(n > 1e-9)) fail(what + " is zero or not finite");
  return v / n;
}

constexpr const char* kComponents[3] = {"x", "y", "z"};
constexpr const char* kInertiaComponents[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
constexpr int kInertiaRow[6] = {0, 1, 2, 0, 0, 1};
constexpr int kInertiaCol[6] = {0, 1, 2, 1, 2, 2};

// The ten inertial values of a link (m, h, J about the joint frame's origin).
std::array<double, 10> inertial_values(const Inertial& in) {
  const double m = in.mass;
  const Eigen::Vector3d& c = in.center_of_mass;
  const Eigen::Matrix3d j =
      in.inertia + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  std::array<double, 10> v{};
  v[0] = m;
  for (int a = 0; a < 3; ++a) v[1 + a] = m * c[a];
  for (int a = 0; a < 6; ++a) v[4 + a] = j(kInertiaRow[a], kInertiaCol[a]);
  return v;
}

// A value this small (kg, kg m, kg m²) is a structural zero of the description.
constexpr double kStructuralZero = 1e-12;

std::string inertial_name(int slot, int joint) {
  const std::string i = std::to_string(joint + 1);
  if (slot == 0) return "m" + i;
  if (slot < 4) return "h" + i + kComponents[slot - 1];
  return "J" + i + kInertiaComponents[slot - 4];
}

std::string format_coefficient(double c, bool first) {
  const double a = std::fabs(c);
  std::string s = first ? (c < 0 ? "−" : "") : (c < 0 ? " − " : " + ");
  if (std::fabs(a - 1.0) > 1e-12) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g·", a);
    s += buf;
  }
  return s;
}

std::string format_monomial(const std::vector<int>& syms, const std::vector<Symbol>& table) {
  std::string s;
  for (std::size_t i = 0; i < syms.size();) {
    std::size_t j = i;
    while (j < syms.size() && syms[j] == syms[i]) ++j;
    if (!s.empty()) s += "·";
    s += table[static_cast<std::size_t>(syms[i])].name;
    const std::size_t power = j - i;
    if (power == 2) s += "²";
    if (power == 3) s += "³";
    if (power >= 4) {
      s += '^';
      s.append(std::to_string(power));
    }
    i = j;
  }
  return s.empty() ? "1" : s;
}

// The angle grid of the Fourier coefficients and the weight of factor d at grid point k.
double grid_angle(int k) {
  return 2.0 * std::numbers::pi * k / kFactors;
}
double dft_weight(int d, int k) {
  const double t = grid_angle(k);
  switch (d) {
    case 0:
      return 1.0 / kFactors;
    case 1:
      return 2.0 / kFactors * std::cos(t);
    case 2:
      return 2.0 / kFactors * std::sin(t);
    case 3:
      return 2.0 / kFactors * std::cos(2.0 * t);
    default:
      return 2.0 / kFactors * std::sin(2.0 * t);
  }
}

std::vector<int> digits(int index, int n) {  // base-5 digits, joint 1 most significant
  std::vector<int> d(static_cast<std::size_t>(n));
  for (int i = n - 1; i >= 0; --i) {
    d[static_cast<std::size_t>(i)] = index % kFactors;
    index /= kFactors;
  }
  return d;
}

// The structure shared by derive() and the checks of another chain against it.
void check_same_structure(const Derivation& d, const Chain& chain) {
  const std::string src = chain.source.empty() ? std::string("the chain") : chain.source;
  if (static_cast<int>(chain.joints.size()) != d.joints)
    fail(src + ": " + std::to_string(chain.joints.size()) + " joints, the model has " +
         std::to_string(d.joints));
  std::vector<int> per_frame(static_cast<std::size_t>(d.joints), 0);
  for (const auto& l : d.lengths) ++per_frame[static_cast<std::size_t>(l.frame)];
  std::size_t k = 0;
  auto same_lengths = [&](const std::vector<Length>& ls, int frame, const std::string& what) {
    if (static_cast<int>(ls.size()) != per_frame[static_cast<std::size_t>(frame)])
      fail(what + ": " + std::to_string(ls.size()) + " lengths, the model's structure has " +
           std::to_string(per_frame[static_cast<std::size_t>(frame)]));
    for (const auto& l : ls) {
      const Eigen::Vector3d u =
          unit(l.direction, what + ": the direction of length '" + l.name + "'");
      if ((u - d.lengths[k].direction).norm() > 1e-12)
        fail(what + ": length '" + l.name + "' has another direction than the model's '" +
             d.lengths[k].name + "'");
      ++k;
    }
  };
  for (int i = 0; i < d.joints; ++i) {
    const Joint& j = chain.joints[static_cast<std::size_t>(i)];
    const std::string w = describe(j);
    const Eigen::Vector3d a = unit(j.axis, w + ": the axis");
    if ((a - d.axes[static_cast<std::size_t>(i)]).norm() > 1e-12)
      fail(w + ": its axis differs from the model's");
    if ((j.rotation - d.rotations[static_cast<std::size_t>(i)]).norm() > 1e-12)
      fail(w + ": its rotation differs from the model's");
    if (i == 0) {
      Eigen::Vector3d o = Eigen::Vector3d::Zero();
      for (const auto& l : j.offset) o += l.value * l.direction;
      if ((o - d.base_offset).norm() > 1e-12)
        fail(w +
             ": its offset (the chain's place on its base, known structure) differs from the "
             "model's");
    } else {
      same_lengths(j.offset, i - 1, w + ": offset");
    }
  }
  same_lengths(chain.tip, d.joints - 1, src + ": tip");
}

}  // namespace

Derivation derive(const Chain& chain, const Eigen::Vector3d& gravity, int joints, int max_kinematic,
                  int max_dynamic) {
  const std::string src = chain.source.empty() ? std::string("the chain") : chain.source;
  const int n = joints;
  if (static_cast<int>(chain.joints.size()) != n)
    fail(src + ": the chain has " + std::to_string(chain.joints.size()) +
         " joints; this model needs " + std::to_string(n) + " (n = m = " + std::to_string(n) + ")");
  if (!gravity.allFinite()) fail(src + ": the gravity vector is not finite");
  Derivation d;
  d.joints = n;
  d.gravity = gravity;

  // ---- Structure and θk. ----------------------------------------------------------------------
  for (int i = 0; i < n; ++i) {
    const Joint& j = chain.joints[static_cast<std::size_t>(i)];
    const std::string w = describe(j);
    d.axes.push_back(unit(j.axis, w + ": the axis"));
    const Eigen::Matrix3d& r = j.rotation;
    if (!r.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
        r.determinant() < 0.0)
      fail(w + ": its rotation is not a rotation matrix");
    d.rotations.push_back(r);
    if (!(j.inertial.mass >= 0.0) || !std::isfinite(j.inertial.mass))
      fail(w + ": the mass of link '" + j.link + "' is negative or not finite");
    if (!j.inertial.center_of_mass.allFinite() || !j.inertial.inertia.allFinite())
      fail(w + ": the inertial parameters of link '" + j.link + "' are not finite");
    for (const auto& l : j.offset) {
      const Eigen::Vector3d u = unit(l.direction, w + ": the direction of length '" + l.name + "'");
      if (!std::isfinite(l.value)) fail(w + ": length '" + l.name + "' is not finite");
      if (i == 0)
        d.base_offset += l.value * u;
      else
        d.lengths.push_back({l.name, i - 1, u});
    }
  }
  for (const auto& l : chain.tip) {
    const Eigen::Vector3d u =
        unit(l.direction, src + ": the direction of tip length '" + l.name + "'");
    if (!std::isfinite(l.value)) fail(src + ": tip length '" + l.name + "' is not finite");
    d.lengths.push_back({l.name, n - 1, u});
  }
  if (static_cast<int>(d.lengths.size()) > max_kinematic)
    fail(src + ": " + std::to_string(d.lengths.size()) +
         " lengths of joints 2.. and the tip (θk), more than the model's bound of " +
         std::to_string(max_kinematic));
  if (d.lengths.empty()) fail(src + ": no length places joint 2 or the tip: θk is empty");

  // Base-frame joint axes at q = 0 (joint i's axis does not depend on its own angle).
  std::vector<Eigen::Vector3d> z(static_cast<std::size_t>(n));
  {
    Eigen::Matrix3d q = Eigen::Matrix3d::Identity();
    for (int i = 0; i < n; ++i) {
      q = q * d.rotations[static_cast<std::size_t>(i)];
      z[static_cast<std::size_t>(i)] = q * d.axes[static_cast<std::size_t>(i)];
    }
  }
  auto parallel = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.cross(b).norm() < 1e-9;
  };
  if (n == 2) {
    int normal = -1;
    for (int c = 0; c < 3; ++c)
      if (parallel(z[0], Eigen::Vector3d::Unit(c))) normal = c;
    if (normal < 0)
      fail(describe(chain.joints[0]) +
           ": a 2-joint chain must be planar with its joint axes along a base-frame coordinate "
           "axis; this axis is not");
    if (!parallel(z[1], z[0]))
      fail(describe(chain.joints[1]) + ": its axis is not parallel to that of " +
           describe(chain.joints[0]) + ": a 2-joint chain must be planar (n = m = 2)");
    // The tip's two coordinates in the plane, in right-handed order about the normal.
    d.task_axes = {(normal + 1) % 3, (normal + 2) % 3};
  } else {
    if (parallel(z[1], z[0]) && parallel(z[2], z[0]))
      fail(describe(chain.joints[2]) +
           ": all three joint axes are parallel: the chain is planar, its tip moves in a plane "
           "(m = 2 ≠ n = 3)");
    d.task_axes = {0, 1, 2};
  }

  // ---- Symbols: g, the lengths that enter the dynamics (offsets of joints 2..n), inertial. ----
  const double g = gravity.norm();
  int g_symbol = -1;
  if (g > 0.0) {
    g_symbol = static_cast<int>(d.symbols.size());
    d.symbols.push_back({Symbol::Kind::kGravity, 0, 0, "g"});
  }
  std::vector<int> length_symbol(d.lengths.size(), -1);
  for (std::size_t k = 0; k < d.lengths.size(); ++k) {
    if (d.lengths[k].frame >= n - 1) continue;  // the tip: no mass beyond it
    length_symbol[k] = static_cast<int>(d.symbols.size());
    d.symbols.push_back({Symbol::Kind::kLength, d.lengths[k].frame + 1, static_cast<int>(k),
                         "l_" + d.lengths[k].name});
  }
  std::vector<SymbolicLink> links(static_cast<std::size_t>(n));
  d.inertial_symbols.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto values = inertial_values(chain.joints[static_cast<std::size_t>(i)].inertial);
    auto& ids = d.inertial_symbols[static_cast<std::size_t>(i)];
    std::array<Poly, 10> p;
    for (int s = 0; s < 10; ++s) {
      ids[static_cast<std::size_t>(s)] = -1;
      if (std::fabs(values[static_cast<std::size_t>(s)]) <= kStructuralZero) continue;
      ids[static_cast<std::size_t>(s)] = static_cast<int>(d.symbols.size());
      const Symbol::Kind kind = s == 0  ? Symbol::Kind::kMass
                                : s < 4 ? Symbol::Kind::kFirstMoment
                                        : Symbol::Kind::kInertia;
      d.symbols.push_back({kind, i, s == 0 ? 0 : (s < 4 ? s - 1 : s - 4), inertial_name(s, i)});
      p[static_cast<std::size_t>(s)] = symbol(ids[static_cast<std::size_t>(s)]);
    }
    auto& link = links[static_cast<std::size_t>(i)];
    link.mass = p[0];
    link.moment = {p[1], p[2], p[3]};
    for (int a = 0; a < 6; ++a) {
      link.inertia[static_cast<std::size_t>(kInertiaRow[a])]
                  [static_cast<std::size_t>(kInertiaCol[a])] = p[static_cast<std::size_t>(4 + a)];
      link.inertia[static_cast<std::size_t>(kInertiaCol[a])]
                  [static_cast<std::size_t>(kInertiaRow[a])] = p[static_cast<std::size_t>(4 + a)];
    }
  }
  for (std::size_t k = 0; k < d.lengths.size(); ++k) {
    if (length_symbol[k] < 0) continue;
    auto& off = links[static_cast<std::size_t>(d.lengths[k].frame + 1)].offset;
    const Poly l = symbol(length_symbol[k]);
    for (int c = 0; c < 3; ++c) off[static_cast<std::size_t>(c)] += d.lengths[k].direction[c] * l;
  }
  Poly3 base_acc;  // −gravity = g · (−ĝ)
  if (g_symbol >= 0)
    for (int c = 0; c < 3; ++c)
      base_acc[static_cast<std::size_t>(c)] = (-gravity[c] / g) * symbol(g_symbol);

  // ---- 1. M and g on the grid, as polynomials. ------------------------------------------------
  const int n_m = n * (n + 1) / 2;  // upper-triangle entries, row-major
  const int n_entries = n_m + n;    // then g_1..g_n
  auto m_entry = [n](int r, int c) { return r * n - r * (r - 1) / 2 + (c - r); };
  int n_grid = 1;
  for (int i = 0; i < n; ++i) n_grid *= kFactors;
  std::map<Key, int> monomial_index;
  std::vector<std::vector<Poly>> values(static_cast<std::size_t>(n_grid));
  for (int gi = 0; gi < n_grid; ++gi) {
    const auto k = digits(gi, n);
    std::vector<Eigen::Matrix3d> e(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      e[static_cast<std::size_t>(i)] = d.rotations[static_cast<std::size_t>(i)] *
                                       Eigen::AngleAxisd(grid_angle(k[static_cast<std::size_t>(i)]),
                                                         d.axes[static_cast<std::size_t>(i)])
                                           .toRotationMatrix();
    auto& v = values[static_cast<std::size_t>(gi)];
    v.resize(static_cast<std::size_t>(n_entries));
    for (int c = 0; c < n; ++c) {
      const auto tau = newton_euler(e, d.axes, links, Eigen::VectorXd::Unit(n, c), Poly3{});
      for (int r = 0; r <= c; ++r)
        v[static_cast<std::size_t>(m_entry(r, c))] = tau[static_cast<std::size_t>(r)];
    }
    if (g_symbol >= 0) {
      const auto tau = newton_euler(e, d.axes, links, Eigen::VectorXd::Zero(n), base_acc);
      for (int r = 0; r < n; ++r)
        v[static_cast<std::size_t>(n_m + r)] = tau[static_cast<std::size_t>(r)];
    }
    for (const auto& p : v)
      for (const auto& [key, c] : p.terms) monomial_index.emplace(key, 0);
  }
  std::vector<Key> monomials;
  for (auto& [key, idx] : monomial_index) {
    idx = static_cast<int>(monomials.size());
    monomials.push_back(key);
  }
  const int n_mono = static_cast<int>(monomials.size());
  if (n_mono == 0) fail(src + ": the chain has no mass: M(q) is zero");

  // ---- 2. Exact Fourier coefficients: coefficient(b, e, monomial) = Σ_grid weight · value. -----
  Eigen::MatrixXd samples = Eigen::MatrixXd::Zero(n_grid, n_entries * n_mono);
  for (int gi = 0; gi < n_grid; ++gi)
    for (int e = 0; e < n_entries; ++e)
      for (const auto& [key, c] :
           values[static_cast<std::size_t>(gi)][static_cast<std::size_t>(e)].terms)
        samples(gi, e * n_mono + monomial_index[key]) = c;
  Eigen::MatrixXd weights(n_grid, n_grid);  // (basis, grid point)
  for (int b = 0; b < n_grid; ++b) {
    const auto db = digits(b, n);
    for (int gi = 0; gi < n_grid; ++gi) {
      const auto dg = digits(gi, n);
      double w = 1.0;
      for (int i = 0; i < n; ++i)
        w *= dft_weight(db[static_cast<std::size_t>(i)], dg[static_cast<std::size_t>(i)]);
      weights(b, gi) = w;
    }
  }
  Eigen::MatrixXd coefficients = weights * samples;  // (basis, entry·monomial)
  // The coefficients of the monomials are products of direction cosines (the symbols carry every
  // unit), so an absolute threshold separates rounding from structure.
  coefficients = coefficients.unaryExpr([](double c) { return std::fabs(c) < 1e-12 ? 0.0 : c; });
  auto functional = [&](int e, int b) -> Eigen::VectorXd {
    return coefficients.row(b).segment(e * n_mono, n_mono).transpose();
  };

  // ---- 3. θd: greedy maximal independent set, scanning M_nn, M_{n-1,n}, ..., M_11, then g_n..g_1.
  std::vector<int> scan;
  for (int e = n_m - 1; e >= 0; --e) scan.push_back(e);
  if (g_symbol >= 0)
    for (int r = n - 1; r >= 0; --r) scan.push_back(n_m + r);
  std::vector<Eigen::VectorXd> orthonormal;
  std::vector<std::pair<int, int>> chosen;  // (entry, basis)
  for (int e : scan)
    for (int b = 0; b < n_grid; ++b) {
      const Eigen::VectorXd w = functional(e, b);
      const double norm = w.norm();
      if (norm == 0.0) continue;
      Eigen::VectorXd r = w;
      for (int pass = 0; pass < 2; ++pass)
        for (const auto& q : orthonormal) r -= q.dot(r) * q;
      if (r.norm() > 1e-8 * norm) {
        orthonormal.push_back(r / r.norm());
        chosen.emplace_back(e, b);
      }
    }
  std::sort(chosen.begin(), chosen.end());
  const int p = static_cast<int>(chosen.size());
  if (p > max_dynamic)
    fail(src + ": " + std::to_string(p) +
         " base dynamic parameters (θd), more than the model's bound of " +
         std::to_string(max_dynamic));
  Eigen::MatrixXd a(n_mono, p);
  for (int k = 0; k < p; ++k)
    a.col(k) = functional(chosen[static_cast<std::size_t>(k)].first,
                          chosen[static_cast<std::size_t>(k)].second);
  for (int k = 0; k < p; ++k) {
    std::vector<Derivation::Monomial> poly;
    std::string formula = "θd" + std::to_string(k + 1) + " =";
    std::vector<std::pair<std::vector<int>, double>> ordered;
    for (int mi = 0; mi < n_mono; ++mi)
      if (a(mi, k) != 0.0) {
        auto syms = unpack(monomials[static_cast<std::size_t>(mi)]);
        std::sort(syms.begin(), syms.end());
        ordered.emplace_back(syms, a(mi, k));
      }
    // Printed by the link the term belongs to (its largest symbol), then by its other symbols.
    std::sort(ordered.begin(), ordered.end(), [](const auto& x, const auto& y) {
      if (x.first.back() != y.first.back()) return x.first.back() < y.first.back();
      return x.first < y.first;
    });
    bool first = true;
    for (const auto& [syms, c] : ordered) {
      poly.push_back({syms, c});
      formula +=
          (first ? " " : "") + format_coefficient(c, first) + format_monomial(syms, d.symbols);
      first = false;
    }
    d.parameters.push_back(std::move(poly));
    d.parameter_formulas.push_back(formula);
    d.parameter_is_gravity.push_back(chosen[static_cast<std::size_t>(k)].first >= n_m);
  }

  // ---- 4. Every coefficient as a combination of θd: the terms. --------------------------------
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  std::map<int, int> slot_of;  // basis → slot
  auto slot = [&](const std::vector<int>& factors) {
    int b = 0;
    for (int f : factors) b = b * kFactors + f;
    auto [it, inserted] = slot_of.emplace(b, static_cast<int>(d.basis.size()));
    if (inserted) d.basis.push_back(factors);
    return it->second;
  };
  for (int e = 0; e < n_entries; ++e) {
    if (e >= n_m && g_symbol < 0) break;
    int row = 0, col = -1;
    if (e < n_m) {
      for (int r = 0; r < n; ++r)
        for (int c = r; c < n; ++c)
          if (m_entry(r, c) == e) row = r, col = c;
    } else {
      row = e - n_m;
    }
    for (int b = 0; b < n_grid; ++b) {
      const Eigen::VectorXd w = functional(e, b);
      if (w.norm() == 0.0) continue;
      const Eigen::VectorXd c = qr.solve(w);
      if ((a * c - w).norm() > 1e-8 * w.norm())
        throw std::logic_error("aic::chain: a coefficient outside the span of θd");
      const double largest = c.cwiseAbs().maxCoeff();
      const auto factors = digits(b, n);
      for (int k = 0; k < p; ++k) {
        if (std::fabs(c[k]) < 1e-13 * largest) continue;
        Term t{row, col, -1, slot(factors), k, c[k]};
        (col < 0 ? d.gravity_terms : d.inertia_terms).push_back(t);
        if (col < 0) continue;
        // ∂/∂q_j of the factor of joint j: 1 → 0, cos → −sin, sin → cos, cos 2q → −2 sin 2q,
        // sin 2q → 2 cos 2q.
        for (int j = 0; j < n; ++j) {
          auto df = factors;
          double s = 0.0;
          switch (factors[static_cast<std::size_t>(j)]) {
            case 0:
              continue;
            case 1:
              df[static_cast<std::size_t>(j)] = 2, s = -1.0;
              break;
            case 2:
              df[static_cast<std::size_t>(j)] = 1, s = 1.0;
              break;
            case 3:
              df[static_cast<std::size_t>(j)] = 4, s = -2.0;
              break;
            default:
              df[static_cast<std::size_t>(j)] = 3, s = 2.0;
              break;
          }
          d.inertia_derivative_terms.push_back({row, col, j, slot(df), k, s * c[k]});
        }
      }
    }
  }
  return d;
}

namespace {

std::uint8_t narrow(int v) {
  if (v < 0 || v > 255) throw std::logic_error("aic::chain: an operation's index out of range");
  return static_cast<std::uint8_t>(v);
}

// Operations per cell, merged when they have the same slot, parameter and factors.
class ProgramBuilder {
 public:
  explicit ProgramBuilder(int cells) : cells_(static_cast<std::size_t>(cells)) {}
  void add(int cell, int slot, int parameter, int a, int b, double c) {
    if (a > b) std::swap(a, b);
    cells_[static_cast<std::size_t>(cell)][{slot, parameter, a, b}] += c;
  }
  Program finish() const {
    Program program;
    for (std::size_t c = 0; c < cells_.size(); ++c) {
      for (const auto& [key, coefficient] : cells_[c]) {
        if (coefficient == 0.0) continue;
        Operation op;
        op.coefficient = coefficient;
        op.cell = narrow(static_cast<int>(c));
        op.slot = narrow(key[0]);
        op.parameter = narrow(std::max(key[1], 0));
        op.a = narrow(key[2]);
        op.b = narrow(key[3]);
        program.operations.push_back(op);
      }
      if (program.operations.size() > 65535)
        throw std::logic_error("aic::chain: a program of more than 65535 operations");
      program.end.push_back(static_cast<std::uint16_t>(program.operations.size()));
    }
    return program;
  }

 private:
  std::vector<std::map<std::array<int, 4>, double>> cells_;
};

}  // namespace

Programs compile(const Derivation& d) {
  const int n = d.joints;
  const int p = static_cast<int>(d.parameters.size());
  auto m_entry = [n](int r, int c) { return r * n - r * (r - 1) / 2 + (c - r); };
  ProgramBuilder inertia(n * (n + 1) / 2), coriolis(n), gravity(n), regressor(n * p);
  auto qd = [](int i) { return 1 + i; };
  auto qdd = [n](int i) { return 1 + n + i; };
  for (const Term& t : d.inertia_terms) {
    inertia.add(m_entry(t.row, t.col), t.slot, t.parameter, 0, 0, t.coefficient);
    regressor.add(t.row + n * t.parameter, t.slot, -1, 0, qdd(t.col), t.coefficient);
    if (t.row != t.col)
      regressor.add(t.col + n * t.parameter, t.slot, -1, 0, qdd(t.row), t.coefficient);
  }
  // A term v of ∂M(row, col)/∂q_j stands for (row, col) and (col, row) of the symmetric M:
  // Ṁ q̇ adds v q̇_j q̇_col to row and v q̇_j q̇_row to col; −½ q̇ᵀ ∂M/∂q_j q̇ adds −v q̇_row q̇_col
  // to j (−½ v q̇_row² on the diagonal).
  for (const Term& t : d.inertia_derivative_terms) {
    auto emit = [&](int cell, int a, int b, double c) {
      coriolis.add(cell, t.slot, t.parameter, qd(a), qd(b), c);
      regressor.add(cell + n * t.parameter, t.slot, -1, qd(a), qd(b), c);
    };
    emit(t.row, t.joint, t.col, t.coefficient);
    if (t.row != t.col) {
      emit(t.col, t.joint, t.row, t.coefficient);
      emit(t.joint, t.row, t.col, -t.coefficient);
    } else {
      emit(t.joint, t.row, t.row, -0.5 * t.coefficient);
    }
  }
  for (const Term& t : d.gravity_terms) {
    gravity.add(t.row, t.slot, t.parameter, 0, 0, t.coefficient);
    regressor.add(t.row + n * t.parameter, t.slot, -1, 0, 0, t.coefficient);
  }
  return {inertia.finish(), coriolis.finish(), gravity.finish(), regressor.finish()};
}

std::vector<Operation> interleaved(const Program& program) {
  std::vector<Operation> flat;
  for (std::size_t round = 0;; ++round) {
    bool any = false;
    std::size_t begin = 0;
    for (const std::uint16_t end : program.end) {
      if (begin + round < end) {
        flat.push_back(program.operations[begin + round]);
        any = true;
      }
      begin = end;
    }
    if (!any) return flat;
  }
}

std::vector<double> symbol_values(const Derivation& d, const Chain& chain) {
  check_same_structure(d, chain);
  std::vector<double> v(d.symbols.size(), 0.0);
  std::vector<double> lengths;
  for (std::size_t i = 1; i < chain.joints.size(); ++i)
    for (const auto& l : chain.joints[i].offset) lengths.push_back(l.value);
  for (const auto& l : chain.tip) lengths.push_back(l.value);
  for (std::size_t s = 0; s < d.symbols.size(); ++s) {
    const Symbol& sym = d.symbols[s];
    if (sym.kind == Symbol::Kind::kGravity) v[s] = d.gravity.norm();
    if (sym.kind == Symbol::Kind::kLength) v[s] = lengths[static_cast<std::size_t>(sym.component)];
  }
  for (int i = 0; i < d.joints; ++i) {
    const Joint& j = chain.joints[static_cast<std::size_t>(i)];
    const auto values = inertial_values(j.inertial);
    const auto& ids = d.inertial_symbols[static_cast<std::size_t>(i)];
    for (int s = 0; s < 10; ++s) {
      const double x = values[static_cast<std::size_t>(s)];
      if (ids[static_cast<std::size_t>(s)] >= 0) {
        v[static_cast<std::size_t>(ids[static_cast<std::size_t>(s)])] = x;
      } else if (std::fabs(x) > kStructuralZero) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", x);
        fail(describe(j) + ": " + inertial_name(s, i) + " of link '" + j.link + "' is " + buf +
             ", but it is zero in the chain the model was derived from (a zero is structure)");
      }
    }
  }
  return v;
}

std::vector<double> dynamic_parameter_values(const Derivation& d, const Chain& chain) {
  const auto s = symbol_values(d, chain);
  std::vector<double> th;
  for (const auto& poly : d.parameters) {
    double sum = 0.0;
    for (const auto& m : poly) {
      double t = m.coefficient;
      for (int x : m.symbols) t *= s[static_cast<std::size_t>(x)];
      sum += t;
    }
    th.push_back(sum);
  }
  return th;
}

std::vector<double> kinematic_parameter_values(const Derivation& d, const Chain& chain) {
  check_same_structure(d, chain);
  std::vector<double> th;
  for (std::size_t i = 1; i < chain.joints.size(); ++i)
    for (const auto& l : chain.joints[i].offset) th.push_back(l.value);
  for (const auto& l : chain.tip) th.push_back(l.value);
  return th;
}

}  // namespace aic::chain
