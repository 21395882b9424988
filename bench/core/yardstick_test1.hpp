#pragma once
// A benchmark yardstick, used by the benchmarks only: the paper's Test 1 (free space, Lissajous
// path, PD potential, filtered acceleration α, friction and torque saturation) written out by
// hand as one plain function over an array of 23 doubles, with the classic RK4 step at the same
// h. It is what a careful C++ programmer would write for this one test without the project's
// composition of parts; bench_core reports the project's closed-loop step against it, and
// yardstick_test1_process runs it for Test 1's duration so that a whole aic-sim process can be
// timed beside it. It implements no equation for the project: lib/ does.

#include <array>
#include <cmath>

namespace aic::bench::yardstick {

// State: q (2), q̇ (2), θ̂k (2), θ̂d (5), x_fe (2), ẋ_fe (2), low-pass of x (2), W_k (2×2,
// column-major), low-pass of q̇ (2): the same layout as the project's closed-loop state.
inline constexpr int kSize = 23;
using State = std::array<double, kSize>;

// Test 1's values (configs/paper/test1_unconstrained.yaml).
struct Test1 {
  // Plant: Table 1, friction and torque limits of Section 5.
  double l1 = 0.45, l2 = 0.45;
  double th[5] = {2.351, 0.084, 0.102, 38.465, 1.825};
  double fv[2] = {2.288, 0.175};
  double fcp[2] = {7.17, 1.734};
  double fcn[2] = {8.049, 1.734};
  double tmax[2] = {150.0, 15.0};
  // Path, eq. (39).
  double xo[2] = {0.35, -0.4};
  double rho = 0.25;
  double wa = 3.0, wb = 2.0;
  // Controller.
  double kp[2] = {15000.0, 15000.0};
  double kd[2] = {2000.0, 2000.0};
  double md[2] = {2.0, 2.0};
  double bd[2] = {0.0, 0.0};
  double ke[2] = {0.0, 0.0};
  double gd[5] = {2000.0, 0.007, 0.8, 200.0, 1.5};
  double gk[2] = {1.2, 1.2};
  double lk[2] = {50.0, 50.0};
  double lambda = 10.0;
  double lambda_a = 1.0 / 60.0;
  double thk0[2] = {0.5, 0.6};
  double thd0[5] = {2.0, 0.15, 0.15, 30.0, 1.0};

  State initial_state(double q1, double q2) const {
    State s{};
    s[0] = q1;
    s[1] = q2;
    s[4] = thk0[0];
    s[5] = thk0[1];
    for (int i = 0; i < 5; ++i) s[6 + i] = thd0[i];
    const double x1 = l1 * std::sin(q1) + l2 * std::sin(q1 + q2);
    const double x2 = -l1 * std::cos(q1) - l2 * std::cos(q1 + q2);
    s[15] = x1;
    s[16] = x2;
    return s;  // q̇(0) = 0: the low-pass of q̇ starts at 0
  }

  // ds = f(t, s).
  void derivative(double t, const State& s, State& ds) const {
    const double q1 = s[0], q2 = s[1], v1 = s[2], v2 = s[3];
    const double a1 = s[4], a2 = s[5];  // θ̂k
    const double* d = &s[6];            // θ̂d
    const double xfe1 = s[11], xfe2 = s[12], vfe1 = s[13], vfe2 = s[14];
    const double p1 = s[15], p2 = s[16];
    const double w11 = s[17], w21 = s[18], w12 = s[19], w22 = s[20];
    const double u1 = s[21], u2 = s[22];

    const double s1 = std::sin(q1), c1 = std::cos(q1);
    const double s2 = std::sin(q2), c2 = std::cos(q2);
    const double s12 = s1 * c2 + c1 * s2, c12 = c1 * c2 - s1 * s2;

    // Plant position (free space: no contact force).
    const double x1 = l1 * s1 + l2 * s12, x2 = -l1 * c1 - l2 * c12;

    // Desired path.
    const double sa = std::sin(wa * t), ca = std::cos(wa * t);
    const double sb = std::sin(wb * t), cb = std::cos(wb * t);
    const double xd1 = xo[0] + rho * sa, xd2 = xo[1] + rho * sb;
    const double vd1 = rho * wa * ca, vd2 = rho * wb * cb;
    const double ad1 = -rho * wa * wa * sa, ad2 = -rho * wb * wb * sb;

    // Impedance filter with f_e = 0.
    const double afe1 = (-bd[0] * vfe1 - ke[0] * xfe1) / md[0];
    const double afe2 = (-bd[1] * vfe2 - ke[1] * xfe2) / md[1];

    // Estimated Jacobian, impedance error and its rate, command acceleration.
    const double j11 = a1 * c1 + a2 * c12, j12 = a2 * c12;
    const double j21 = a1 * s1 + a2 * s12, j22 = a2 * s12;
    const double e1 = xd1 - x1 - xfe1, e2 = xd2 - x2 - xfe2;
    const double r1 = vd1 - (j11 * v1 + j12 * v2) - vfe1;
    const double r2 = vd2 - (j21 * v1 + j22 * v2) - vfe2;
    const double cmd1 = ad1 - afe1 + (kp[0] * e1 + kd[0] * r1) / md[0];
    const double cmd2 = ad2 - afe2 + (kp[1] * e2 + kd[1] * r2) / md[1];

    // Nominal inertia M̂0 and ω = M̂0⁻ᵀ Ĵᵀ M_d (ξ̃ + ζ̂).
    const double m0_11 = thd0[0] + 2.0 * thd0[1] * c2, m0_12 = thd0[2] + thd0[1] * c2;
    const double m0_22 = thd0[2];
    const double m0_det = m0_11 * m0_22 - m0_12 * m0_12;
    const double we1 = md[0] * (e1 + r1), we2 = md[1] * (e2 + r2);
    const double jt1 = j11 * we1 + j21 * we2, jt2 = j12 * we1 + j22 * we2;
    const double om1 = (m0_22 * jt1 - m0_12 * jt2) / m0_det;
    const double om2 = (-m0_12 * jt1 + m0_11 * jt2) / m0_det;

    // θ̂k rate, eq. (18) with f_e = 0: −Γ_k W_kᵀ Λ_k (W_k θ̂k − z), z = λ (x − low-pass of x).
    const double z1 = lambda * (x1 - p1), z2 = lambda * (x2 - p2);
    const double pe1 = lk[0] * (w11 * a1 + w12 * a2 - z1);
    const double pe2 = lk[1] * (w21 * a1 + w22 * a2 - z2);
    ds[4] = gk[0] * -(w11 * pe1 + w21 * pe2);
    ds[5] = gk[1] * -(w12 * pe1 + w22 * pe2);

    // Ĵ̇ q̇ with θ̂k held, joint acceleration Ĵ⁻¹ (a − Ĵ̇ q̇).
    const double sq1 = v1 * v1, sq12 = (v1 + v2) * (v1 + v2);
    const double jd1 = -a1 * s1 * sq1 - a2 * s12 * sq12;
    const double jd2 = a1 * c1 * sq1 + a2 * c12 * sq12;
    const double j_det = j11 * j22 - j12 * j21;
    const double b1 = cmd1 - jd1, b2 = cmd2 - jd2;
    const double qa1 = (j22 * b1 - j12 * b2) / j_det;
    const double qa2 = (-j21 * b1 + j11 * b2) / j_det;

    // τ = M̂0 Ĵ⁻¹(a − Ĵ̇ q̇) + Ĉ q̇ + ĝ + (M̂ − M̂0) α, eqs. (16), (25).
    const double al1 = (v1 - u1) / lambda_a, al2 = (v2 - u2) / lambda_a;
    const double mh11 = d[0] + 2.0 * d[1] * c2, mh12 = d[2] + d[1] * c2, mh22 = d[2];
    double tau1 = m0_11 * qa1 + m0_12 * qa2 - d[1] * s2 * (2.0 * v1 * v2 + v2 * v2) + d[3] * s1 +
                  d[4] * s12 + (mh11 - m0_11) * al1 + (mh12 - m0_12) * al2;
    double tau2 = m0_12 * qa1 + m0_22 * qa2 + d[1] * s2 * v1 * v1 + d[4] * s12 +
                  (mh12 - m0_12) * al1 + (mh22 - m0_22) * al2;
    tau1 = std::fmin(tmax[0], std::fmax(-tmax[0], tau1));
    tau2 = std::fmin(tmax[1], std::fmax(-tmax[1], tau2));

    // Plant, eq. (7) with friction: M q̈ = τ − C q̇ − g − f_r.
    const double fr1 = fv[0] * v1 + (v1 > 0.0 ? fcp[0] : (v1 < 0.0 ? -fcn[0] : 0.0));
    const double fr2 = fv[1] * v2 + (v2 > 0.0 ? fcp[1] : (v2 < 0.0 ? -fcn[1] : 0.0));
    const double h1 =
        tau1 - (-th[1] * s2 * (2.0 * v1 * v2 + v2 * v2) + th[3] * s1 + th[4] * s12 + fr1);
    const double h2 = tau2 - (th[1] * s2 * v1 * v1 + th[4] * s12 + fr2);
    const double m11 = th[0] + 2.0 * th[1] * c2, m12 = th[2] + th[1] * c2, m22 = th[2];
    const double m_det = m11 * m22 - m12 * m12;
    const double acc1 = (m22 * h1 - m12 * h2) / m_det;
    const double acc2 = (-m12 * h1 + m11 * h2) / m_det;

    ds[0] = v1;
    ds[1] = v2;
    ds[2] = acc1;
    ds[3] = acc2;

    // θ̂d rate, eq. (17): Γ_d Y_d(q, q̇, α)ᵀ ω.
    const double y12 = (2.0 * al1 + al2) * c2 - (2.0 * v1 + v2) * v2 * s2;
    const double y22 = al1 * c2 + v1 * v1 * s2;
    ds[6] = gd[0] * (al1 * om1);
    ds[7] = gd[1] * (y12 * om1 + y22 * om2);
    ds[8] = gd[2] * (al2 * om1 + (al1 + al2) * om2);
    ds[9] = gd[3] * (s1 * om1);
    ds[10] = gd[4] * (s12 * om1 + s12 * om2);

    // Impedance filter, low-passes of x, W_k (λ (Y_k − W_k)) and q̇.
    ds[11] = vfe1;
    ds[12] = vfe2;
    ds[13] = afe1;
    ds[14] = afe2;
    ds[15] = lambda * (x1 - p1);
    ds[16] = lambda * (x2 - p2);
    const double v12 = v1 + v2;
    ds[17] = lambda * (v1 * c1 - w11);
    ds[18] = lambda * (v1 * s1 - w21);
    ds[19] = lambda * (v12 * c12 - w12);
    ds[20] = lambda * (v12 * s12 - w22);
    ds[21] = al1;
    ds[22] = al2;
  }
};

// The classic RK4 step, y ← y + h/6 (k1 + 2 k2 + 2 k3 + k4).
struct Rk4 {
  State k1, k2, k3, k4, tmp;

  void step(const Test1& f, double t, State& y, double h) {
    const double half = 0.5 * h;
    f.derivative(t, y, k1);
    for (int i = 0; i < kSize; ++i) tmp[i] = y[i] + half * k1[i];
    f.derivative(t + half, tmp, k2);
    for (int i = 0; i < kSize; ++i) tmp[i] = y[i] + half * k2[i];
    f.derivative(t + half, tmp, k3);
    for (int i = 0; i < kSize; ++i) tmp[i] = y[i] + h * k3[i];
    f.derivative(t + h, tmp, k4);
    for (int i = 0; i < kSize; ++i) y[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
};

}  // namespace aic::bench::yardstick
