// rotation/euler_batch.hpp, rotation/rotvec_batch.hpp and rotation/matrix_batch.hpp against the
// scalar conversions. Built
// twice (tests/cpp/CMakeLists.txt): test_batch_conversions with std:: math, where a batch must
// equal SO3::from_euler / quaternion_to_euler / SO3::from_rotation_vector / SO3::log / SO3::matrix to the last
// bit, in each instruction set the block loops are compiled for (run once per KINEMA_VECTOR_MATH
// setting), and test_batch_conversions_libmvec with KINEMA_USE_LIBMVEC (when glibc has it), where
// glibc's vector routines may differ by a few ulp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <kinema/kinema.hpp>

#include "test_support.hpp"

namespace {

using namespace kinema;

#ifdef KINEMA_USE_LIBMVEC
// glibc's vector routines are within a few ulp of std::: measured here at most 4.4e-16 on the
// quaternion coefficients (2 ulp) and 1.8e-15 on angles up to π (4 ulp).
constexpr double kTol = 1e-15, kAngleTol = 4e-15;
#else
constexpr double kTol = 0.0, kAngleTol = 0.0;
#endif

// Random angles in (−π, π]³, with gimbal-lock and boundary cases mixed in.
std::vector<double> test_angles(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<double> a(3 * n);
  for (double& x : a) x = u(gen);
  const double special[] = {0.0, M_PI / 2, -M_PI / 2, M_PI, -M_PI, 1e-9, M_PI / 2 - 1e-9, 1e-300};
  for (std::size_t i = 0; i < n; i += 7) a[3 * i + 1] = special[(i / 7) % 8];
  return a;
}

TEST(BatchTargets, TheBlockLoopsRunTheInstructionSetAskedForWhereTheCpuHasIt) {
  std::printf("vector math: %s, block loops: %s\n", vector_math::implementation(), vector_math::block_target());
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  // Each run must exercise what its environment asks for (tests/cpp/CMakeLists.txt runs the
  // widest, "avx2" and "scalar"), else the bit-for-bit checks would pass on the baseline loops
  // and prove nothing about the others.
  const char* env = std::getenv("KINEMA_VECTOR_MATH");
  const std::string want = env ? env : "";
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const bool avx512 = __builtin_cpu_supports("avx512f");
  const std::string expected = want == "scalar"           ? "baseline"
                               : avx512 && want != "avx2" ? "avx512"
                               : avx2                     ? "avx2"
                                                          : "baseline";
  EXPECT_EQ(vector_math::block_target(), expected);
#ifdef KINEMA_USE_LIBMVEC
  // The libmvec build runs libmvec wherever the CPU has AVX2 and the environment does not ask for
  // the std:: loops.
  if (expected != "baseline") {
    EXPECT_STREQ(vector_math::implementation(), expected.c_str());
  }
#else
  EXPECT_STREQ(vector_math::implementation(), "scalar");
#endif
#endif
}

TEST(EulerBatch, FromEulerEqualsTheScalarConversionForEverySequence) {
  for (const std::string& seq : test::all_sequences()) {
    const EulerSequence s(seq);
    for (std::size_t n : {1u, 7u, 8u, 9u, 255u, 256u, 257u, 1000u}) {
      const auto a = test_angles(n, 17 + n);
      std::vector<double> q(4 * n);
      ASSERT_EQ(euler_to_quaternions(s, a.data(), 1.0, q.data(), n), -1);
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector4d ref = SO3d::from_euler(s, Eigen::Vector3d(a[3 * i], a[3 * i + 1], a[3 * i + 2])).xyzw();
        for (int k = 0; k < 4; ++k) ASSERT_NEAR(q[4 * i + k], ref(k), kTol) << seq << " n=" << n << " i=" << i;
      }
    }
  }
}

TEST(EulerBatch, AsEulerEqualsTheScalarConversionIncludingGimbalLock) {
  for (const std::string& seq : test::all_sequences()) {
    const EulerSequence s(seq);
    const std::size_t n = 1001;
    const auto a = test_angles(n, 5);
    std::vector<double> q(4 * n), back(3 * n);
    euler_to_quaternions(s, a.data(), 1.0, q.data(), n);
    q[4 * 3 + 0] *= 3.0;  // an unnormalised quaternion
    std::int64_t first = -2;
    const std::int64_t locks = quaternions_to_euler(s, q.data(), 1.0, back.data(), n, &first);
    std::int64_t ref_locks = 0, ref_first = -1;
    for (std::size_t i = 0; i < n; ++i) {
      bool lock = false;
      const Eigen::Vector3d ref =
          quaternion_to_euler(s, Eigen::Quaterniond(q[4 * i + 3], q[4 * i], q[4 * i + 1], q[4 * i + 2]), &lock);
      if (lock && ref_locks++ == 0) ref_first = static_cast<std::int64_t>(i);
      for (int k = 0; k < 3; ++k) {
        // ±π for the first and third angle are the same angle; the vector atan2 may pick the other.
        double d = std::abs(back[3 * i + k] - ref(k));
        if (k != 1 && kTol > 0) d = std::min(d, std::abs(d - 2 * M_PI));
        ASSERT_LE(d, kAngleTol + (lock ? 4e-9 : 0.0)) << seq << " i=" << i << " k=" << k;
      }
    }
    EXPECT_EQ(locks, ref_locks) << seq;
    EXPECT_EQ(first, ref_first) << seq;
    EXPECT_GT(locks, 0) << seq;  // the special middle angles do reach gimbal lock
  }
}

TEST(EulerBatch, ScaleIsAppliedBeforeTheFunctions) {
  const EulerSequence s("ZYX");
  const double deg[] = {30.0, -45.0, 120.0};
  double q[4], back[3];
  euler_to_quaternions(s, deg, M_PI / 180, q, 1);
  const Eigen::Vector4d ref = SO3d::from_euler(s, Eigen::Vector3d(deg[0], deg[1], deg[2]) * (M_PI / 180)).xyzw();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(q[k], ref(k), kTol + 1e-300);
  quaternions_to_euler(s, q, 180 / M_PI, back, 1);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], deg[k], 1e-12);
}

TEST(EulerBatch, TheFirstNonFiniteAngleIsReportedAndEarlierElementsAreWritten) {
  const EulerSequence s("xyz");
  const std::size_t n = 600;
  auto a = test_angles(n, 3);
  a[3 * 300 + 2] = std::numeric_limits<double>::quiet_NaN();
  a[3 * 450] = std::numeric_limits<double>::infinity();
  std::vector<double> q(4 * n, -7.0);
  EXPECT_EQ(euler_to_quaternions(s, a.data(), 1.0, q.data(), n), 300);
  EXPECT_NE(q[4 * 299 + 3], -7.0);
  EXPECT_EQ(q[4 * 300 + 3], -7.0);
  // A finite angle that overflows once scaled is non-finite too.
  const double big[3] = {1e308, 0, 0};
  EXPECT_EQ(euler_to_quaternions(s, big, 10.0, q.data(), 1), 0);
}

TEST(EulerBatch, AnElementsResultDoesNotDependOnItsPlaceInTheBatch) {
  const EulerSequence s("XYZ");
  const std::size_t n = 37;
  const auto a = test_angles(n, 11);
  std::vector<double> q(4 * n), one(4), e(3 * n), e1(3);
  euler_to_quaternions(s, a.data(), 1.0, q.data(), n);
  quaternions_to_euler(s, q.data(), 1.0, e.data(), n);
  for (std::size_t i = 0; i < n; ++i) {
    euler_to_quaternions(s, a.data() + 3 * i, 1.0, one.data(), 1);
    for (int k = 0; k < 4; ++k) ASSERT_EQ(one[k], q[4 * i + k]) << i;
    quaternions_to_euler(s, q.data() + 4 * i, 1.0, e1.data(), 1);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(e1[k], e[3 * i + k]) << i;
  }
}

TEST(EulerBatch, FloatUsesTheScalarPathExactly) {
  const EulerSequence s("zxz");
  const float a[6] = {0.3f, 1.2f, -2.0f, 3.1f, 0.0f, 0.5f};
  float q[8];
  euler_to_quaternions(s, a, 1.0f, q, 2);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector4f ref = SO3f::from_euler(s, Eigen::Vector3f(a[3 * i], a[3 * i + 1], a[3 * i + 2])).xyzw();
    for (int k = 0; k < 4; ++k) EXPECT_EQ(q[4 * i + k], ref(k));
  }
}

// Rotation vectors at the special angles of the exp/log tests (0, tiny, either side of the series
// threshold 1e-4, near and at π, beyond π) and random ones, in random directions.
std::vector<double> test_rotation_vectors(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> u(0, 3.5);
  const double special[] = {0.0, 1e-300, 1e-12, 9.999e-5, 1.0001e-4, 1.0, M_PI - 1e-8, M_PI, M_PI + 1e-6, 2 * M_PI};
  std::vector<double> v(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d axis(normal(gen), normal(gen), normal(gen));
    axis.normalize();
    const double angle = i % 5 == 0 ? special[(i / 5) % 10] : u(gen);
    Eigen::Map<Eigen::Vector3d>(v.data() + 3 * i) = angle * axis;
  }
  return v;
}

TEST(RotvecBatch, FromRotvecEqualsTheScalarExpAtSpecialAndRandomAngles) {
  for (std::size_t n : {1u, 5u, 8u, 13u, 256u, 257u, 2000u}) {
    const auto v = test_rotation_vectors(n, 31 + n);
    std::vector<double> q(4 * n);
    ASSERT_EQ(rotation_vectors_to_quaternions(v.data(), 1.0, q.data(), n), -1);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector4d ref =
          SO3d::from_rotation_vector(Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2])).xyzw();
      for (int k = 0; k < 4; ++k) ASSERT_NEAR(q[4 * i + k], ref(k), kTol) << "n=" << n << " i=" << i;
    }
  }
}

// Unit quaternions of test_rotation_vectors, every third of the other sign, and θ = π exactly
// (w = 0) with a negative first component at element 7 (where the sign rule decides the axis).
std::vector<double> test_log_quaternions(std::size_t n, unsigned seed) {
  const auto v = test_rotation_vectors(n, seed);
  std::vector<double> q(4 * n);
  rotation_vectors_to_quaternions(v.data(), 1.0, q.data(), n);
  for (std::size_t i = 1; i < n; i += 3)  // the other sign of the same rotation
    for (int k = 0; k < 4; ++k) q[4 * i + k] = -q[4 * i + k];
  const double pi_q[4] = {-0.6, 0.8, 0.0, 0.0};
  if (n > 7)
    for (int k = 0; k < 4; ++k) q[4 * 7 + k] = pi_q[k];
  return q;
}

TEST(RotvecBatch, AsRotvecEqualsTheScalarLogIncludingThetaPiAndNegativeW) {
  // Sizes on either side of the AVX2 kernel's groups of four and its pipeline of three groups
  // (rotation/detail/quaternion_log_avx2.hpp), with series elements (θ = 0, 1e-300, 1e-12) among them.
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 8u, 11u, 12u, 13u, 14u, 16u, 17u, 63u, 2000u}) {
    const auto q = test_log_quaternions(n, 8 + n);
    std::vector<double> back(3 * n);
    for (bool scipy : {false, true}) {
      quaternions_to_rotation_vectors(q.data(), 1.0, back.data(), n, scipy);
      for (std::size_t i = 0; i < n; ++i) {
        Eigen::Vector4d c(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
        if (scipy && c(3) == 0 && c(0) < 0) c = -c;
        const Eigen::Vector3d ref = SO3d::from_storage_unchecked(c).log();
        for (int k = 0; k < 3; ++k)
          ASSERT_NEAR(back[3 * i + k], ref(k), kAngleTol) << "n=" << n << " i=" << i << " scipy=" << scipy;
      }
      if (n > 7) {
        EXPECT_EQ(back[3 * 7] > 0, scipy) << "the axis at θ = π follows the sign rule only when asked";
      }
    }
  }
}

#ifdef KINEMA_HAVE_LIBMVEC
TEST(RotvecBatch, TheAvx2KernelOfAsRotvecEqualsTheBlockLoopsBitForBit) {
  // Where the widest instruction set is AVX2, quaternions_to_rotation_vectors runs the pipelined
  // kernel; it must give the block loops' results exactly, at every size and place.
  if (std::string(vector_math::implementation()) != "avx2") GTEST_SKIP() << "the CPU does not run the AVX2 routines";
  for (std::size_t n : {1u, 3u, 4u, 7u, 12u, 13u, 15u, 16u, 25u, 2001u}) {
    const auto q = test_log_quaternions(n, 40 + n);
    for (bool scipy : {false, true}) {
      for (double scale : {1.0, 180 / M_PI}) {
        std::vector<double> fast(3 * n + 1, -7.0), blocks(3 * n + 1, -7.0);
        quaternions_to_rotation_vectors(q.data(), scale, fast.data(), n, scipy);
        detail::quaternions_to_rotation_vectors_blocks(q.data(), scale, blocks.data(), n, scipy);
        for (std::size_t i = 0; i < 3 * n; ++i)
          ASSERT_EQ(std::memcmp(&fast[i], &blocks[i], sizeof(double)), 0)
              << "n=" << n << " i=" << i << " scipy=" << scipy << ": " << fast[i] << " vs " << blocks[i];
        EXPECT_EQ(fast[3 * n], -7.0) << "nothing is written past the last vector";
      }
    }
  }
}
#endif

TEST(RotvecBatch, TheFirstNonFiniteVectorIsReportedAndScaleApplies) {
  const std::size_t n = 300;
  auto v = test_rotation_vectors(n, 2);
  v[3 * 260 + 1] = std::numeric_limits<double>::infinity();
  std::vector<double> q(4 * n, -7.0);
  EXPECT_EQ(rotation_vectors_to_quaternions(v.data(), 1.0, q.data(), n), 260);
  EXPECT_NE(q[4 * 259 + 3], -7.0);
  EXPECT_EQ(q[4 * 260 + 3], -7.0);
  const double deg[3] = {0, 0, 90};
  double q1[4], back[3];
  EXPECT_EQ(rotation_vectors_to_quaternions(deg, M_PI / 180, q1, 1), -1);
  EXPECT_NEAR(q1[2], std::sqrt(0.5), 1e-15);
  quaternions_to_rotation_vectors(q1, 180 / M_PI, back, 1);
  EXPECT_NEAR(back[2], 90.0, 1e-12);
}

TEST(RotvecBatch, AnElementsResultDoesNotDependOnItsPlaceInTheBatch) {
  const std::size_t n = 29;
  const auto v = test_rotation_vectors(n, 4);
  std::vector<double> q(4 * n), one(4), r(3 * n), r1(3);
  rotation_vectors_to_quaternions(v.data(), 1.0, q.data(), n);
  quaternions_to_rotation_vectors(q.data(), 1.0, r.data(), n);
  for (std::size_t i = 0; i < n; ++i) {
    rotation_vectors_to_quaternions(v.data() + 3 * i, 1.0, one.data(), 1);
    for (int k = 0; k < 4; ++k) ASSERT_EQ(one[k], q[4 * i + k]) << i;
    quaternions_to_rotation_vectors(q.data() + 4 * i, 1.0, r1.data(), 1);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(r1[k], r[3 * i + k]) << i;
  }
}

// ---- quaternions → matrices ---------------------------------------------------------------------
// Unit quaternions of test_log_quaternions (both signs, θ = π, θ = 0 and tiny θ), with elements a
// few ε off unit length (the invariant allows 4ε) and exact axis quaternions mixed in.
std::vector<double> test_matrix_quaternions(std::size_t n, unsigned seed) {
  auto q = test_log_quaternions(n, seed);
  const double eps = std::numeric_limits<double>::epsilon();
  for (std::size_t i = 2; i < n; i += 5)
    for (int k = 0; k < 4; ++k) q[4 * i + k] *= 1 + (i % 2 ? 3 : -4) * eps;
  const double axes[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (std::size_t i = 3, a = 0; i < n; i += 11, ++a)
    for (int k = 0; k < 4; ++k) q[4 * i + k] = axes[a % 4][k];
  return q;
}

TEST(MatrixBatch, AsMatrixEqualsSo3MatrixBitForBit) {
  // Sizes on either side of the AVX2 loop's groups of four.
  for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 7u, 8u, 9u, 13u, 64u, 2001u}) {
    const auto q = test_matrix_quaternions(n, 17 + n);
    std::vector<double> m(9 * n + 1, -7.0);  // one past the end: must stay untouched
    quaternions_to_matrices(q.data(), m.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Matrix3d R =
          SO3d::from_storage_unchecked(Eigen::Vector4d(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3])).matrix();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) ASSERT_EQ(m[9 * i + 3 * r + c], R(r, c)) << "n=" << n << " i=" << i;
    }
    EXPECT_EQ(m[9 * n], -7.0) << "written past the end, n=" << n;
  }
}

TEST(MatrixBatch, TheMatricesAreOrthonormalOnRandomRotations) {
  const std::size_t n = 100000;
  std::mt19937 gen(5);
  std::normal_distribution<double> g;
  std::vector<double> q(4 * n), m(9 * n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector4d v(g(gen), g(gen), g(gen), g(gen));
    Eigen::Map<Eigen::Vector4d>(q.data() + 4 * i) = v.normalized();
  }
  quaternions_to_matrices(q.data(), m.data(), n);
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(m.data() + 9 * i);
    worst = std::max(worst, (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
    ASSERT_GT(R.determinant(), 0.0) << i;
  }
  EXPECT_LE(worst, 1e-15);
}

TEST(MatrixBatch, FloatUsesTheScalarFormulaExactly) {
  const std::size_t n = 37;
  const auto qd = test_matrix_quaternions(n, 3);
  std::vector<float> q(qd.begin(), qd.end()), m(9 * n);
  quaternions_to_matrices(q.data(), m.data(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3f R =
        SO3f::from_storage_unchecked(Eigen::Vector4f(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3])).matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(m[9 * i + 3 * r + c], R(r, c)) << i;
  }
}

}  // namespace
