// SO(3): the Lie-group API (operations.hpp) and the conversions of SciPy's Rotation.
#include <nanobind/stl/vector.h>

#include "operations.hpp"

namespace kinema::python {
namespace {

template <class G>
void so3_operations(Registry<G>& r) {
  using R = Registry<G>;
  using S = typename G::Scalar;
  using Q = Eigen::Quaternion<S>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  using V4 = Eigen::Matrix<S, 4, 1>;
  const auto store_q = [](const Q& q, S* o) { write(V4(q.coeffs()), o); };
  const auto quat = [](const S* p, bool scalar_first) {
    return scalar_first ? Q(p[0], p[1], p[2], p[3]) : Q(p[3], p[0], p[1], p[2]);
  };

  // ---- quaternions ----------------------------------------------------------------------------
  // params (normalize, scalar_first, tol): normalised (SciPy's default; only q = 0 and non-finite
  // entries are rejected) or checked within tol and then normalised.
  struct QuatCtx {
    bool normalize, scalar_first;
    S tol;
  };
  const auto quat_ctx = [](nb::handle p, std::size_t) {
    return QuatCtx{nb::cast<bool>(p[0]), nb::cast<bool>(p[1]),
                   tolerance_or<S>(p[2], constants<S>::quaternion_norm_tolerance)};
  };
  r.template op<1, 1, true>(
      {"from_quat", {R::value("`quat`", {4})}, {R::group("out")}, {{0, 0}}, {"normalize", "scalar_first", "tol"}},
      quat_ctx,
      [quat, store_q](const QuatCtx& c, const auto& in, const auto& out) {
        const Q q = quat(in[0], c.scalar_first);
        store_q((c.normalize ? G::from_quaternion_normalized(q) : G::from_quaternion(q, c.tol)).quaternion(), out[0]);
      },
      // dδ/dq (3×4, columns in the input order) of the normalisation.
      [quat](const QuatCtx& c, const auto& in, const auto&, const auto& jac) {
        Eigen::Matrix<S, 3, 4> J;  // columns x, y, z, w
        (void)G::from_quaternion_normalized(quat(in[0], c.scalar_first), &J);
        Eigen::Matrix<S, 3, 4> Jo = J;
        if (c.scalar_first) Jo << J.col(3), J.col(0), J.col(1), J.col(2);
        write(Jo, jac[0]);
      });
  // params (canonical, scalar_first): canonical picks, of q and −q, the one with w ≥ 0 (at w = 0
  // the first non-zero of x, y, z positive), as SciPy.
  struct AsQuatCtx {
    bool canonical, scalar_first;
  };
  r.template op<1, 1>(
      {"as_quat", {R::group("a")}, {R::value("out", {4})}, {}, {"canonical", "scalar_first"}},
      [](nb::handle p, std::size_t) {
        return AsQuatCtx{nb::cast<bool>(p[0]), nb::cast<bool>(p[1])};
      },
      [](const AsQuatCtx& c, const auto& in, const auto& out) {
        const S* p = in[0];
        S x = p[0], y = p[1], z = p[2], w = p[3];
        const bool flip = w < 0 || (w == 0 && (x < 0 || (x == 0 && (y < 0 || (y == 0 && z < 0)))));
        if (c.canonical && flip) x = -x, y = -y, z = -z, w = -w;
        S* o = out[0];
        if (c.scalar_first)
          o[0] = w, o[1] = x, o[2] = y, o[3] = z;
        else
          o[0] = x, o[1] = y, o[2] = z, o[3] = w;
      },
      no_jacobians);
  // d q / d δ of q ⊗ Exp(δ): 4×3, rows x, y, z, w (the Jacobian of as_quat).
  r.template op<1, 1>(
      {"quaternion_jacobian", {R::group("a")}, {R::value("out", {4, 3})}}, no_params,
      [](const auto&, const auto& in, const auto& out) { write(load<G>(in[0]).quaternion_jacobian(), out[0]); },
      no_jacobians);

  // ---- the rotation matrix: four elements at a time (rotation/matrix_batch.hpp), the same
  // matrices as the generic per-element "matrix" it replaces ---------------------------------------
  r.block_op(
      {"matrix", {R::group("a")}, {R::matrix("out")}}, no_params,
      [](NoParams, const S* q, S* m, std::size_t n, std::int64_t*) {
        quaternions_to_matrices(q, m, n);
        return std::int64_t(-1);
      },
      [](NoParams, const S*) {}, no_jacobians);

  // ---- rotation vectors and Euler angles (vector math over blocks) ------------------------
  // params (scale,): radians per unit of the input (π/180 for degrees).
  const auto scale_ctx = [](nb::handle p, std::size_t) { return nb::cast<double>(p[0]); };
  r.block_op(
      {"from_rotvec", {R::value("`rot_vec`", {3})}, {R::group("out")}, {}, {"scale"}}, scale_ctx,
      [](double scale, const S* v, S* q, std::size_t n, std::int64_t*) {
        return rotation_vectors_to_quaternions(v, S(scale), q, n);
      },
      [](double scale, const S* v) { (void)G::from_rotation_vector(V3(read<S, 3, 1>(v)) * S(scale)); }, no_jacobians);
  // SciPy's as_rotvec takes the canonical quaternion first, which decides the sign of the axis at
  // exactly π (w = 0); otherwise the same vector as log.
  r.block_op(
      {"as_rotvec", {R::group("a")}, {R::value("out", {3})}, {}, {"scale"}}, scale_ctx,
      [](double scale, const S* q, S* v, std::size_t n, std::int64_t*) {
        quaternions_to_rotation_vectors(q, S(scale), v, n, /*scipy_sign_at_pi=*/true);
        return std::int64_t(-1);
      },
      [](double, const S*) {}, no_jacobians);
  // params (seq, scale); J = d(R ⊕ δ)/d(angles) = E_B (× scale), the Euler-rate matrix.
  struct EulerCtx {
    EulerSequence seq;
    S scale;
  };
  const auto euler_ctx = [](nb::handle p, std::size_t) {
    return EulerCtx{EulerSequence(nb::cast<std::string>(p[0])), S(nb::cast<double>(p[1]))};
  };
  r.block_op(
      {"from_euler", {R::value("`angles`", {3})}, {R::group("out")}, {{0, 0}}, {"seq", "scale"}}, euler_ctx,
      [](const EulerCtx& c, const S* a, S* q, std::size_t n, std::int64_t*) {
        return euler_to_quaternions(c.seq, a, c.scale, q, n);
      },
      [](const EulerCtx& c, const S* a) { (void)G::from_euler(c.seq, V3(read<S, 3, 1>(a)) * c.scale); },
      [](const EulerCtx& c, const auto& in, const auto&, const auto& jac) {
        M3 J;
        (void)G::from_euler(c.seq, V3(read<S, 3, 1>(in[0]) * c.scale), &J);
        write(M3(J * c.scale), jac[0]);
      });
  // Angles in the core's canonical ranges; counts the elements in gimbal lock (the third angle is
  // then 0). J = d(angles)/dδ (× scale), which does not exist at gimbal lock: an error there.
  OpDecl as_euler{"as_euler", {R::group("a")}, {R::value("out", {3})}, {{0, 0}}, {"seq", "scale"}};
  as_euler.counts = true;
  r.block_op(
      std::move(as_euler), euler_ctx,
      [](const EulerCtx& c, const S* q, S* a, std::size_t n, std::int64_t* locks) {
        *locks = quaternions_to_euler(c.seq, q, c.scale, a, n);
        return std::int64_t(-1);
      },
      [](const EulerCtx&, const S*) {},
      [](const EulerCtx& c, const auto& in, const auto&, const auto& jac) {
        M3 J;
        bool lock = false;
        (void)load<G>(in[0]).to_euler(c.seq, &lock, &J);
        write(M3(J * c.scale), jac[0]);
      });

  // ---- modified Rodrigues parameters: p = v / (1 + w) with w ≥ 0, and back -----------------
  r.template op<1, 1, true>(
      {"from_mrp", {R::value("`mrp`", {3})}, {R::group("out")}}, no_params,
      [](const auto&, const auto& in, const auto& out) {
        const V3 v = read<S, 3, 1>(in[0]);
        if (!all_finite(v)) detail::fail("non-finite MRP ", v.transpose());
        const S n2 = v.squaredNorm(), d = S(1) + n2;
        S* o = out[0];
        o[0] = S(2) * v.x() / d, o[1] = S(2) * v.y() / d, o[2] = S(2) * v.z() / d, o[3] = (S(1) - n2) / d;
      },
      no_jacobians);
  r.template op<1, 1>(
      {"as_mrp", {R::group("a")}, {R::value("out", {3})}}, no_params,
      [](const auto&, const auto& in, const auto& out) {
        const S* p = in[0];
        const S sign = p[3] < 0 ? S(-1) : S(1);
        const S d = S(1) + sign * p[3];
        S* o = out[0];
        o[0] = sign * p[0] / d, o[1] = sign * p[1] / d, o[2] = sign * p[2] / d;
      },
      no_jacobians);
  r.template op<1, 1>(
      {"magnitude", {R::group("a")}, {R::scalar("out")}}, no_params,
      [](const auto&, const auto& in, const auto& out) { *out[0] = load<G>(in[0]).angle(); }, no_jacobians);

  // ---- reductions ------------------------------------------------------------------------------
  // The chordal L2 mean (geometry.hpp, SciPy's Rotation.mean) of (N, 4) quaternions with weights (N,).
  r.template op<2, 1, true>(
      {"mean", {R::value("`quat`", {kFree, 4}), R::value("`weights`", {kFree})}, {R::group("out")}},
      [](nb::handle, std::size_t n) { return n; },
      [](std::size_t n, const auto& in, const auto& out) {
        std::vector<G> rotations(n);
        for (std::size_t i = 0; i < n; ++i) rotations[i] = load<G>(in[0] + 4 * i);
        store(chordal_mean(rotations, std::vector<S>(in[1], in[1] + n)), out[0]);
      },
      no_jacobians);
  // Kabsch: R minimising ½ Σ wᵢ ‖aᵢ − R bᵢ‖² from the SVD of B = Σ wᵢ aᵢ bᵢᵀ = U S Vᵀ,
  // R = U diag(1, 1, det(U Vᵀ)) Vᵀ (Markley 1988), with the sensitivity of the estimate,
  // mean(w) / ζ (κ I + B Bᵀ) (SciPy's align_vectors), and the singular values (a degenerate
  // problem has s₁ + s₂ ≪ s₀). The SVD is of the triangular factor of B's column-pivoted QR
  // decomposition (Demmel & Veselić 1992, "Jacobi's method is more accurate than QR"): B's columns
  // scale with the weights, and Jacobi on the factor keeps that grading, where Jacobi on B loses
  // digits (3e-8 for weights 1e10 and 1). rssd = √(Σ wᵢ ‖aᵢ − R bᵢ‖²) directly: SciPy's
  // √(Σ wᵢ (‖aᵢ‖² + ‖bᵢ‖²) − 2 Σ s) cancels to ~1e-7 for a perfect fit.
  r.template op<3, 4>(
      {"align_vectors",
       {R::value("`a`", {kFree, 3}), R::value("`b`", {kFree, 3}), R::value("`weights`", {kFree})},
       {R::group("out"), R::scalar("rssd"), R::value("sensitivity", {3, 3}), R::value("singular_values", {3})}},
      [](nb::handle, std::size_t n) { return n; },
      [](std::size_t n, const auto& in, const auto& out) {
        M3 B = M3::Zero();
        S wsum = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const V3 a = read<S, 3, 1>(in[0] + 3 * i), b = read<S, 3, 1>(in[1] + 3 * i);
          B.noalias() += in[2][i] * a * b.transpose();
          wsum += in[2][i];
        }
        // B P = Q R and Rᵀ = U' S V'ᵀ give B = (Q V') S (P U')ᵀ.
        const Eigen::ColPivHouseholderQR<M3> qr(B);
        const M3 Rt = M3(qr.matrixR().template triangularView<Eigen::Upper>()).transpose();
        const Eigen::JacobiSVD<M3> svd(Rt, Eigen::ComputeFullU | Eigen::ComputeFullV);
        M3 U = M3(qr.householderQ()) * svd.matrixV();
        const M3 V = M3(qr.colsPermutation()) * svd.matrixU();
        V3 s = svd.singularValues();
        if ((U * V.transpose()).determinant() < S(0)) s(2) = -s(2), U.col(2) = -U.col(2);
        const G rot = G::from_matrix_unchecked(M3(U * V.transpose()));
        store(rot, out[0]);
        S ssd = 0;
        for (std::size_t i = 0; i < n; ++i)
          ssd += in[2][i] * (read<S, 3, 1>(in[0] + 3 * i) - rot.act(V3(read<S, 3, 1>(in[1] + 3 * i)))).squaredNorm();
        using std::sqrt;
        *out[1] = sqrt(ssd);
        const S zeta = (s(0) + s(1)) * (s(1) + s(2)) * (s(2) + s(0));
        const S kappa = s(0) * s(1) + s(1) * s(2) + s(2) * s(0);
        write(M3((wsum / S(n)) / zeta * (kappa * M3::Identity() + B * B.transpose())), out[2]);
        write(s, out[3]);
      },
      no_jacobians);
  // With one pair (a₀, b₀) aligned exactly (the first of the operands: an infinite weight, or the
  // only pair): the rotation of least angle taking b₀ to a₀, then the rotation about a₀ that best
  // aligns the other pairs (SciPy's align_vectors); rssd over all pairs with the weights given
  // (the caller gives an infinitely weighted primary pair the weight 0 there).
  r.template op<3, 2, true>(
      {"align_vectors_primary",
       {R::value("`a`", {kFree, 3}), R::value("`b`", {kFree, 3}), R::value("`weights`", {kFree})},
       {R::group("out"), R::scalar("rssd")}},
      [](nb::handle, std::size_t n) { return n; },
      [](std::size_t n, const auto& in, const auto& out) {
        using std::atan2;
        using std::sin;
        const auto a_at = [&](std::size_t i) { return V3(read<S, 3, 1>(in[0] + 3 * i)); };
        const auto b_at = [&](std::size_t i) { return V3(read<S, 3, 1>(in[1] + 3 * i)); };
        V3 a0 = a_at(0), b0 = b_at(0);
        const S na = a0.norm(), nb_ = b0.norm();
        if (na == S(0) || nb_ == S(0)) detail::fail("Cannot align zero length primary vectors");
        a0 /= na, b0 /= nb_;
        V3 cross = b0.cross(a0);
        S theta = atan2(cross.norm(), a0.dot(b0));
        const S tolerance(1e-3);  // small-angle series below this (SciPy's value)
        G flip;
        if (pi_v<S> - theta < tolerance) {
          // Antiparallel: a half turn about e_i × a₀, i the smallest component of a₀.
          int i = 0;
          a0.cwiseAbs().minCoeff(&i);
          V3 axis = cross;
          if (cross.norm() == S(0)) axis = V3::Unit(i).cross(a0);
          flip = G::exp(axis / axis.norm() * pi_v<S>);
          theta = pi_v<S> - theta;
          cross = -cross;
        }
        const S t2 = theta * theta;
        const V3 rv = std::abs(theta) < tolerance ? V3(cross * (S(1) + t2 / S(6) + t2 * t2 * S(7) / S(360)))
                                                  : V3(cross * theta / sin(theta));
        const G pri = G::exp(rv) * flip;
        G opt = pri;
        if (n > 1) {
          S sin_sum = 0, cos_sum = 0;
          for (std::size_t i = 1; i < n; ++i) {
            const V3 c = pri.act(b_at(i)), a = a_at(i);
            const S w = in[2][i];
            sin_sum += w * c.cross(a).dot(a0);
            cos_sum += w * (c.dot(a) - c.dot(a0) * a.dot(a0));
          }
          opt = G::exp(atan2(sin_sum, cos_sum) * a0) * pri;
        }
        S ssd = 0;  // weights[0] is the primary pair's weight in rssd (0 for an infinite one)
        for (std::size_t i = 0; i < n; ++i) ssd += in[2][i] * (a_at(i) - opt.act(b_at(i))).squaredNorm();
        store(opt, out[0]);
        using std::sqrt;
        *out[1] = sqrt(ssd);
      },
      no_jacobians);

  // Spherical linear interpolation at time t of rotations (N, 4) at increasing times (N,), as
  // SciPy's Slerp: between the rotations i and i + 1 with times[i] < t ≤ times[i + 1] (i = 0 at
  // t = times[0]), rotations[i]·Exp(α·Log(rotations[i]⁻¹ rotations[i + 1])).
  r.template op<3, 1, true>(
      {"slerp", {R::value("`times`", {kFree}), R::value("`rotations`", {kFree, 4}), R::scalar("t")}, {R::group("out")}},
      [](nb::handle, std::size_t n) { return n; },
      [](std::size_t n, const auto& in, const auto& out) {
        const S* times = in[0];
        const S t = *in[2];
        if (!(t >= times[0] && t <= times[n - 1]))
          detail::fail("Interpolation times must be within the range [", times[0], ", ", times[n - 1],
                       "], both inclusive.");
        std::size_t i = static_cast<std::size_t>(std::lower_bound(times, times + n, t) - times);
        i = i == 0 ? 0 : i - 1;
        const S alpha = (t - times[i]) / (times[i + 1] - times[i]);
        store(load<G>(in[1] + 4 * i).interpolate(load<G>(in[1] + 4 * (i + 1)), alpha), out[0]);
      },
      no_jacobians);

  // ---- Davenport angles (rotation/davenport.hpp) ----------------------------------------------
  // Rotations about N = 1, 2 or 3 axes (N, 3) by angles (N,); params (intrinsic, scale).
  struct DavenportCtx {
    bool intrinsic;
    S scale;
    std::size_t n;
  };
  r.template op<2, 1, true>(
      {"from_davenport",
       {R::value("`axes`", {kFree, 3}), R::value("`angles`", {kFree})},
       {R::group("out")},
       {},
       {"intrinsic", "scale"}},
      [](nb::handle p, std::size_t n) {
        return DavenportCtx{nb::cast<bool>(p[0]), S(nb::cast<double>(p[1])), n};
      },
      [](const DavenportCtx& c, const auto& in, const auto& out) {
        V3 axes[3];
        Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 3, 1> angles(std::min<std::size_t>(c.n, 3));
        for (Eigen::Index i = 0; i < angles.size(); ++i)
          axes[i] = read<S, 3, 1>(in[0] + 3 * i), angles(i) = in[1][i] * c.scale;
        const DavenportAxes<S> d(axes, static_cast<int>(c.n), c.intrinsic);
        store(G::from_davenport(d, angles), out[0]);
      },
      no_jacobians);
  // The three angles about axes (3, 3), counting the elements in gimbal lock (the third angle is
  // then 0); params (intrinsic, scale).
  struct AsDavenportCtx {
    bool intrinsic;
    S scale;
    mutable std::atomic<std::int64_t> count{0};
  };
  OpDecl as_davenport{
      "as_davenport", {R::group("a"), R::value("`axes`", {3, 3})}, {R::value("out", {3})}, {}, {"intrinsic", "scale"}};
  as_davenport.counts = true;
  r.template op<2, 1, true>(
      std::move(as_davenport),
      [](nb::handle p, std::size_t) {
        return AsDavenportCtx{nb::cast<bool>(p[0]), S(nb::cast<double>(p[1]))};
      },
      [](const AsDavenportCtx& c, const auto& in, const auto& out) {
        const V3 axes[3] = {read<S, 3, 1>(in[1]), read<S, 3, 1>(in[1] + 3), read<S, 3, 1>(in[1] + 6)};
        const DavenportAxes<S> d(axes, 3, c.intrinsic);
        bool lock = false;
        write(V3(load<G>(in[0]).to_davenport(d, &lock) * c.scale), out[0]);
        if (lock) ++c.count;
      },
      no_jacobians);

  // ---- point groups (geometry/point_groups.hpp) ------------------------------------------------
  // Rotation.reduce: for each rotation p the l·p·r of least angle over l in `left`, r in `right`
  // (quaternion arrays (L, 4), (M, 4) in params; an empty one is the identity alone), with the
  // indices of l and r (−1 for an empty side).
  struct ReduceCtx {
    std::vector<G> left, right;
  };
  r.template op<1, 3>(
      {"reduce",
       {R::group("p")},
       {R::group("out"), R::scalar("left_index"), R::scalar("right_index")},
       {},
       {"left", "right"}},
      [](nb::handle p, std::size_t) {
        const auto rotations = [](nb::handle h) {
          const auto a = nb::cast<nb::ndarray<const S, nb::c_contig, nb::device::cpu>>(h);
          require(a.size() % 4 == 0, "reduce: quaternion arrays must have shape (N, 4)");
          std::vector<G> v(a.size() / 4);
          for (std::size_t i = 0; i < v.size(); ++i) v[i] = load<G>(a.data() + 4 * i);
          return v;
        };
        return ReduceCtx{rotations(p[0]), rotations(p[1])};
      },
      [](const ReduceCtx& c, const auto& in, const auto& out) {
        const ReducedRotation<S> red = reduce_rotation(load<G>(in[0]), c.left, c.right);
        store(red.reduced, out[0]);
        *out[1] = S(red.left_index), *out[2] = S(red.right_index);
      },
      no_jacobians);

  // ---- RotationSpline helpers (kinematics/rotation_spline.hpp) --------------------------------
  // n(θ, θ̇) = (d/dt Jr(θ)) θ̇, the part of the angular acceleration that is not Jr(θ) θ̈.
  r.template op<2, 1>(
      {"rate_jacobian_derivative", {R::tangent("`rotvec`"), R::tangent("`rotvec_dot`")}, {R::tangent("out")}},
      no_params,
      [](const auto&, const auto& in, const auto& out) {
        write(RotationSpline<S>::rate_jacobian_derivative(V3(read<S, 3, 1>(in[0])), V3(read<S, 3, 1>(in[1]))), out[0]);
      },
      no_jacobians);

  // ---- kinematics (rotation/euler_rates.hpp, kinematics/quaternion_rates.hpp) -----------------
  // params (seq, which): 0 E_B (Euler rates → body rates), 1 E_W (→ world rates), 2 E_B⁻¹, 3 E_W⁻¹.
  struct RateCtx {
    EulerSequence seq;
    int which;
  };
  r.template op<1, 1, true>(
      {"euler_rate_matrix", {R::value("`angles`", {3})}, {R::value("out", {3, 3})}, {}, {"seq", "which"}},
      [](nb::handle p, std::size_t) {
        return RateCtx{EulerSequence(nb::cast<std::string>(p[0])), nb::cast<int>(p[1])};
      },
      [](const RateCtx& c, const auto& in, const auto& out) {
        const V3 a = read<S, 3, 1>(in[0]);
        if (!all_finite(a)) detail::fail("non-finite Euler angles ", a.transpose());
        switch (c.which) {
          case 0:
            write(euler_rates_to_body_rates(c.seq, a), out[0]);
            break;
          case 1:
            write(euler_rates_to_world_rates(c.seq, a), out[0]);
            break;
          case 2:
            write(body_rates_to_euler_rates(c.seq, a), out[0]);
            break;
          default:
            write(world_rates_to_euler_rates(c.seq, a), out[0]);
            break;
        }
      },
      no_jacobians);
  // q̇ (x, y, z, w) = ½ q ⊗ (0, ω_B) (world = false) or ½ (0, ω_W) ⊗ q (world = true).
  r.template op<2, 1>(
      {"quaternion_rate", {R::group("a"), R::value("`omega`", {3})}, {R::value("out", {4})}, {}, {"world"}},
      [](nb::handle p, std::size_t) { return nb::cast<bool>(p[0]); },
      [](bool world, const auto& in, const auto& out) {
        const Q q = load<G>(in[0]).quaternion();
        const V3 w = read<S, 3, 1>(in[1]);
        write(V4((world ? quaternion_rate_world(q, w) : quaternion_rate_body(q, w)).coeffs()), out[0]);
      },
      no_jacobians);
}

}  // namespace

// SciPy's RotationSpline (kinematics/rotation_spline.hpp), in float64 as SciPy computes it: fitted
// when constructed, evaluated in C++ at any number of times.
void bind_rotation_spline(nb::module_& m) {
  using Spline = kinema::RotationSpline<double>;
  nb::class_<Spline>(m, "RotationSplineCore")
      .def(
          "__init__",
          [](Spline* self, In<double> times, In<double> quats) {
            require(quats.size() == 4 * times.size(), "RotationSplineCore: one quaternion (x, y, z, w) per time");
            std::vector<double> t(times.data(), times.data() + times.size());
            std::vector<SO3d> r(t.size());
            for (std::size_t i = 0; i < r.size(); ++i) r[i] = load<SO3d>(quats.data() + 4 * i);
            new (self) Spline(std::move(t), std::move(r));
          },
          "times"_a, "quats"_a)
      // Rotations (N, 4) for order 0, angular rates or accelerations (N, 3) for orders 1 and 2.
      .def(
          "evaluate",
          [](const Spline& s, In<double> times, int order, Out<double> out) {
            require(out.size() == (order == 0 ? 4 : 3) * times.size(), "RotationSplineCore.evaluate: output size");
            nb::gil_scoped_release release;
            s.evaluate(times.data(), times.size(), order, out.data());
          },
          "times"_a, "order"_a, "out"_a)
      .def_prop_ro("iterations", &Spline::iterations)
      .def_prop_ro("converged", &Spline::converged);
}

void bind_so3(nb::module_& m) {
  register_group<kinema::SO3>(m, "SO3", {"qx", "qy", "qz", "qw"}, [](auto& r) { so3_operations(r); });
  // Rotation.create_group: the elements (n, 4) (x, y, z, w) of C_n, D_n, T, O or I, in SciPy's order.
  m.def(
      "so3_point_group",
      [](const std::string& group, const std::string& axis) {
        const std::vector<SO3d> g = create_rotation_group<double>(group, axis);
        std::vector<double> out(4 * g.size());
        for (std::size_t i = 0; i < g.size(); ++i) store(g[i], out.data() + 4 * i);
        return out;
      },
      "group"_a, "axis"_a);
  bind_rotation_spline(m);
}

}  // namespace kinema::python
