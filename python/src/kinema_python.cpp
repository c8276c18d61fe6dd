// kinema._kinema: the compiled core of the Python package (nanobind).
//
// The binding is thin on purpose (DESIGN.md §3): every function takes C-contiguous NumPy arrays
// that the Python layer has already checked and shaped, loops over the batch in C++ with the GIL
// released, and writes into an output array that Python allocated. Python owns argument parsing,
// broadcasting and docstrings; C++ owns every per-element computation.
//
// Operand convention. An operand is a flat batch of n elements of k scalars each (its total size
// is n·k; its leading shape is the Python layer's business). Every input of a call has either n
// elements, the batch size of the output, or 1 element, which is then broadcast (stride 0).
//
// Checked functions (the from_* constructors) return (index, message): index −1 when every
// element was valid, otherwise the first flat batch index whose element failed, with the
// std::invalid_argument message of the C++ core. The Python layer turns that into a ValueError
// naming the (unravelled) batch index.
//
// Adding a group is one line in NB_MODULE: bind_group<SE3>(m, "se3") instantiates the whole
// Lie-group API of LieGroupBase for float and double.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <kinema/kinema.hpp>
#include <kinema/so3.hpp>
#if __has_include(<kinema/se3.hpp>)
#include <kinema/se3.hpp>
#define KINEMA_PY_HAS_SE3 1
#endif
#if __has_include(<kinema/so2.hpp>)
#include <kinema/so2.hpp>
#define KINEMA_PY_HAS_SO2 1
#endif
#if __has_include(<kinema/se2.hpp>)
#include <kinema/se2.hpp>
#define KINEMA_PY_HAS_SE2 1
#endif

namespace nb = nanobind;
using namespace nb::literals;

namespace kinema::python {

template <class S>
using In = nb::ndarray<const S, nb::c_contig, nb::device::cpu>;
template <class S>
using Out = nb::ndarray<S, nb::c_contig, nb::device::cpu>;

// ---- threads -----------------------------------------------------------------------------------
// Single-threaded by default (always safe); kinema.set_num_threads(n) allows n worker threads for
// batches of at least kMinPerThread elements per thread.
std::atomic<int> g_num_threads{1};
constexpr std::size_t kMinPerThread = 20000;
// Batches shorter than this keep the GIL: releasing and re-acquiring it costs more than the loop.
constexpr std::size_t kReleaseGilFrom = 512;

template <class Body>
void parallel_for(std::size_t n, const Body& body) {
  const std::size_t want = static_cast<std::size_t>(std::max(1, g_num_threads.load()));
  const std::size_t chunks = std::min(want, std::max<std::size_t>(1, n / kMinPerThread));
  if (chunks <= 1) {
    body(std::size_t(0), n);
    return;
  }
  const std::size_t step = (n + chunks - 1) / chunks;
  std::vector<std::thread> pool;
  pool.reserve(chunks - 1);
  for (std::size_t c = 1; c < chunks; ++c)
    pool.emplace_back([&body, c, step, n] { body(c * step, std::min(n, (c + 1) * step)); });
  body(std::size_t(0), std::min(n, step));
  for (auto& t : pool) t.join();
}

// ---- operands ----------------------------------------------------------------------------------
template <class S>
struct Src {
  const S* p;
  std::size_t n;
  std::size_t stride;
  const S* at(std::size_t i) const { return p + i * stride; }
};
template <class S>
struct Dst {
  S* p;
  std::size_t n;
  std::size_t k;
  S* at(std::size_t i) const { return p + i * k; }
};

inline void require(bool ok, const char* what) {
  if (!ok) throw nb::value_error(what);
}

template <class S>
Src<S> src(const In<S>& a, std::size_t k) {
  const std::size_t size = a.size();
  require(size % k == 0, "kinema._kinema: input size is not a multiple of the element size");
  const std::size_t n = size / k;
  return {a.data(), n, n == 1 ? 0 : k};
}
template <class S>
Dst<S> dst(Out<S>& a, std::size_t k) {
  const std::size_t size = a.size();
  require(size % k == 0, "kinema._kinema: output size is not a multiple of the element size");
  return {a.data(), size / k, k};
}
template <class S>
void check_count(const Src<S>& s, std::size_t n) {
  require(s.n == n || s.n == 1, "kinema._kinema: input batch does not match the output batch");
}

// Runs f(out_i, in_i...) over the batch; f must not throw.
template <class S, class F, class... Ins>
void run(const Dst<S>& out, const F& f, const Ins&... ins) {
  const std::size_t n = out.n;
  (check_count(ins, n), ...);
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) f(out.at(i), ins.at(i)...);
  };
  if (n >= kReleaseGilFrom) {
    nb::gil_scoped_release release;
    parallel_for(n, body);
  } else {
    body(0, n);
  }
}

// Runs f(i) for i in [0, n); f must not throw. For kernels with several outputs.
template <class F>
void run_indexed(std::size_t n, const F& f) {
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) f(i);
  };
  if (n >= kReleaseGilFrom) {
    nb::gil_scoped_release release;
    parallel_for(n, body);
  } else {
    body(0, n);
  }
}
template <class S>
void check_outputs(std::size_t n, std::initializer_list<const Dst<S>*> outs) {
  for (const Dst<S>* d : outs) require(d->n == n, "kinema._kinema: output batches differ");
}

using CheckResult = std::pair<std::int64_t, std::string>;

// Like run, but f may throw std::exception: returns the first failing index and its message.
template <class S, class F, class... Ins>
CheckResult run_checked(const Dst<S>& out, const F& f, const Ins&... ins) {
  const std::size_t n = out.n;
  (check_count(ins, n), ...);
  std::mutex mutex;
  std::int64_t bad = -1;
  std::string message;
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      try {
        f(out.at(i), ins.at(i)...);
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> lock(mutex);
        if (bad < 0 || static_cast<std::int64_t>(i) < bad) {
          bad = static_cast<std::int64_t>(i);
          message = ex.what();
        }
        return;  // later indices of this chunk cannot be the first failure
      }
    }
  };
  if (n >= kReleaseGilFrom) {
    nb::gil_scoped_release release;
    parallel_for(n, body);
  } else {
    body(0, n);
  }
  return {bad, message};
}

// ---- Eigen views -------------------------------------------------------------------------------
template <int R, int C>
constexpr int row_major_options() {
  return (C == 1 && R != 1) ? Eigen::ColMajor : Eigen::RowMajor;
}
// NumPy matrices are row-major: view them as such.
template <class S, int R, int C>
using MatrixView = Eigen::Map<const Eigen::Matrix<S, R, C, row_major_options<R, C>()>>;
template <class S, int R, int C>
using MatrixOut = Eigen::Map<Eigen::Matrix<S, R, C, row_major_options<R, C>()>>;
template <class S, int R>
using VectorView = Eigen::Map<const Eigen::Matrix<S, R, 1>>;
template <class S, int R>
using VectorOut = Eigen::Map<Eigen::Matrix<S, R, 1>>;

template <class G>
struct GroupInfo {
  using S = typename G::Scalar;
  using Traits = LieGroupTraits<G>;
  using Storage = typename Traits::Storage;
  static constexpr int P = Storage::RowsAtCompileTime;  // parameters per element
  static constexpr int DoF = Traits::DoF;
  static constexpr int Dim = Traits::Dim;
  static constexpr int M = Traits::MatrixDim;
  static G load(const S* p) { return G::from_storage_unchecked(Storage(VectorView<S, P>(p))); }
  static void store(const G& g, S* p) { VectorOut<S, P>{p} = g.storage(); }
  static typename G::Tangent tangent(const S* p) { return typename G::Tangent(VectorView<S, DoF>(p)); }
};

// ---- the Lie-group API, generic over the group -------------------------------------------------
template <class G>
struct GroupOps {
  using I = GroupInfo<G>;
  using S = typename I::S;
  static constexpr int P = I::P, DoF = I::DoF, Dim = I::Dim, M = I::M;

  static void compose(In<S> a, In<S> b, Out<S> out) {
    run(dst(out, P), [](S* o, const S* x, const S* y) { I::store(I::load(x).compose(I::load(y)), o); },
        src(a, P), src(b, P));
  }
  static void inverse(In<S> a, Out<S> out) {
    run(dst(out, P), [](S* o, const S* x) { I::store(I::load(x).inverse(), o); }, src(a, P));
  }
  static void between(In<S> a, In<S> b, Out<S> out) {
    run(dst(out, P), [](S* o, const S* x, const S* y) { I::store(I::load(x).between(I::load(y)), o); },
        src(a, P), src(b, P));
  }
  static void act(In<S> a, In<S> pts, Out<S> out, bool inverse) {
    if (inverse)
      run(dst(out, Dim),
          [](S* o, const S* x, const S* p) {
            VectorOut<S, Dim>{o} = I::load(x).inverse().act(typename G::Point(VectorView<S, Dim>(p)));
          },
          src(a, P), src(pts, Dim));
    else
      run(dst(out, Dim),
          [](S* o, const S* x, const S* p) {
            VectorOut<S, Dim>{o} = I::load(x).act(typename G::Point(VectorView<S, Dim>(p)));
          },
          src(a, P), src(pts, Dim));
  }
  static void exp(In<S> tau, Out<S> out) {
    run(dst(out, P), [](S* o, const S* t) { I::store(G::exp(I::tangent(t)), o); }, src(tau, DoF));
  }
  static void log(In<S> a, Out<S> out) {
    run(dst(out, DoF), [](S* o, const S* x) { VectorOut<S, DoF>{o} = I::load(x).log(); }, src(a, P));
  }
  static void plus(In<S> a, In<S> tau, Out<S> out) {
    run(dst(out, P), [](S* o, const S* x, const S* t) { I::store(I::load(x).plus(I::tangent(t)), o); },
        src(a, P), src(tau, DoF));
  }
  static void lplus(In<S> a, In<S> tau, Out<S> out) {
    run(dst(out, P), [](S* o, const S* x, const S* t) { I::store(I::load(x).lplus(I::tangent(t)), o); },
        src(a, P), src(tau, DoF));
  }
  static void minus(In<S> a, In<S> b, Out<S> out) {
    run(dst(out, DoF), [](S* o, const S* x, const S* y) { VectorOut<S, DoF>{o} = I::load(x).minus(I::load(y)); },
        src(a, P), src(b, P));
  }
  static void lminus(In<S> a, In<S> b, Out<S> out) {
    run(dst(out, DoF), [](S* o, const S* x, const S* y) { VectorOut<S, DoF>{o} = I::load(x).lminus(I::load(y)); },
        src(a, P), src(b, P));
  }
  static void interpolate(In<S> a, In<S> b, In<S> t, Out<S> out) {
    run(dst(out, P),
        [](S* o, const S* x, const S* y, const S* s) { I::store(I::load(x).interpolate(I::load(y), *s), o); },
        src(a, P), src(b, P), src(t, 1));
  }
  static void matrix(In<S> a, Out<S> out) {
    run(dst(out, M * M), [](S* o, const S* x) { MatrixOut<S, M, M>{o} = I::load(x).matrix(); }, src(a, P));
  }
  static void Adjoint(In<S> a, Out<S> out) {
    run(dst(out, DoF * DoF), [](S* o, const S* x) { MatrixOut<S, DoF, DoF>{o} = I::load(x).Adjoint(); },
        src(a, P));
  }
  static void adjoint(In<S> tau, Out<S> out) {
    run(dst(out, DoF * DoF), [](S* o, const S* t) { MatrixOut<S, DoF, DoF>{o} = G::adjoint(I::tangent(t)); },
        src(tau, DoF));
  }
  static void hat(In<S> tau, Out<S> out) {
    run(dst(out, M * M), [](S* o, const S* t) { MatrixOut<S, M, M>{o} = G::hat(I::tangent(t)); },
        src(tau, DoF));
  }
  static void vee(In<S> m, Out<S> out) {
    run(dst(out, DoF),
        [](S* o, const S* x) {
          VectorOut<S, DoF>{o} = G::vee(typename G::MatrixType(MatrixView<S, M, M>(x)));
        },
        src(m, M * M));
  }
  // Checked construction from the homogeneous matrix (the core's from_matrix with tolerance).
  static CheckResult from_matrix_strict(In<S> m, Out<S> out, double tol) {
    return run_checked(
        dst(out, P),
        [tol](S* o, const S* x) {
          I::store(G::from_matrix(typename G::MatrixType(MatrixView<S, M, M>(x)), static_cast<S>(tol)), o);
        },
        src(m, M * M));
  }
};

// ---- Jacobians (right perturbations; the left ones follow in Python by the adjoint) ---------
template <class G>
struct GroupJacobians {
  using I = GroupInfo<G>;
  using S = typename I::S;
  static constexpr int P = I::P, DoF = I::DoF, Dim = I::Dim;
  using Jac = typename G::Jacobian;
  using JacOut = MatrixOut<S, DoF, DoF>;
  static constexpr std::size_t JJ = std::size_t(DoF) * DoF;

  // Jr(τ), Jr⁻¹(τ), Jl(τ), Jl⁻¹(τ): which = 0, 1, 2, 3.
  static void exp_jacobian(In<S> tau, Out<S> out, int which) {
    run(dst(out, JJ),
        [which](S* o, const S* t) {
          const typename G::Tangent v = I::tangent(t);
          switch (which) {
            case 0: JacOut{o} = G::right_jacobian(v); break;
            case 1: JacOut{o} = G::right_jacobian_inverse(v); break;
            case 2: JacOut{o} = G::left_jacobian(v); break;
            default: JacOut{o} = G::left_jacobian_inverse(v); break;
          }
        },
        src(tau, DoF));
  }
  // Two group inputs, group output: compose, between.
  template <class Op>
  static void group2(In<S> a, In<S> b, Out<S> out, Out<S> ja, Out<S> jb, const Op& op) {
    const Src<S> A = src(a, P), B = src(b, P);
    const Dst<S> O = dst(out, P), JA = dst(ja, JJ), JB = dst(jb, JJ);
    check_count(A, O.n), check_count(B, O.n), check_outputs<S>(O.n, {&JA, &JB});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J1, J2;
      I::store(op(I::load(A.at(i)), I::load(B.at(i)), &J1, &J2), O.at(i));
      JacOut{JA.at(i)} = J1, JacOut{JB.at(i)} = J2;
    });
  }
  static void compose(In<S> a, In<S> b, Out<S> out, Out<S> ja, Out<S> jb) {
    group2(a, b, out, ja, jb, [](const G& x, const G& y, Jac* j1, Jac* j2) { return x.compose(y, j1, j2); });
  }
  static void between(In<S> a, In<S> b, Out<S> out, Out<S> ja, Out<S> jb) {
    group2(a, b, out, ja, jb, [](const G& x, const G& y, Jac* j1, Jac* j2) { return x.between(y, j1, j2); });
  }
  // Two group inputs, tangent output: minus, lminus.
  template <class Op>
  static void tangent2(In<S> a, In<S> b, Out<S> out, Out<S> ja, Out<S> jb, const Op& op) {
    const Src<S> A = src(a, P), B = src(b, P);
    const Dst<S> O = dst(out, DoF), JA = dst(ja, JJ), JB = dst(jb, JJ);
    check_count(A, O.n), check_count(B, O.n), check_outputs<S>(O.n, {&JA, &JB});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J1, J2;
      VectorOut<S, DoF>{O.at(i)} = op(I::load(A.at(i)), I::load(B.at(i)), &J1, &J2);
      JacOut{JA.at(i)} = J1, JacOut{JB.at(i)} = J2;
    });
  }
  static void minus(In<S> a, In<S> b, Out<S> out, Out<S> ja, Out<S> jb) {
    tangent2(a, b, out, ja, jb, [](const G& x, const G& y, Jac* j1, Jac* j2) { return x.minus(y, j1, j2); });
  }
  static void lminus(In<S> a, In<S> b, Out<S> out, Out<S> ja, Out<S> jb) {
    tangent2(a, b, out, ja, jb, [](const G& x, const G& y, Jac* j1, Jac* j2) { return x.lminus(y, j1, j2); });
  }
  // Group and tangent inputs, group output: plus, lplus.
  template <class Op>
  static void plus2(In<S> a, In<S> tau, Out<S> out, Out<S> ja, Out<S> jt, const Op& op) {
    const Src<S> A = src(a, P), T = src(tau, DoF);
    const Dst<S> O = dst(out, P), JA = dst(ja, JJ), JT = dst(jt, JJ);
    check_count(A, O.n), check_count(T, O.n), check_outputs<S>(O.n, {&JA, &JT});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J1, J2;
      I::store(op(I::load(A.at(i)), I::tangent(T.at(i)), &J1, &J2), O.at(i));
      JacOut{JA.at(i)} = J1, JacOut{JT.at(i)} = J2;
    });
  }
  static void plus(In<S> a, In<S> tau, Out<S> out, Out<S> ja, Out<S> jt) {
    plus2(a, tau, out, ja, jt, [](const G& x, const typename G::Tangent& t, Jac* j1, Jac* j2) { return x.plus(t, j1, j2); });
  }
  static void lplus(In<S> a, In<S> tau, Out<S> out, Out<S> ja, Out<S> jt) {
    plus2(a, tau, out, ja, jt, [](const G& x, const typename G::Tangent& t, Jac* j1, Jac* j2) { return x.lplus(t, j1, j2); });
  }
  static void inverse(In<S> a, Out<S> out, Out<S> ja) {
    const Src<S> A = src(a, P);
    const Dst<S> O = dst(out, P), JA = dst(ja, JJ);
    check_count(A, O.n), check_outputs<S>(O.n, {&JA});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J;
      I::store(I::load(A.at(i)).inverse(&J), O.at(i));
      JacOut{JA.at(i)} = J;
    });
  }
  static void exp(In<S> tau, Out<S> out, Out<S> jt) {
    const Src<S> T = src(tau, DoF);
    const Dst<S> O = dst(out, P), JT = dst(jt, JJ);
    check_count(T, O.n), check_outputs<S>(O.n, {&JT});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J;
      I::store(G::exp(I::tangent(T.at(i)), &J), O.at(i));
      JacOut{JT.at(i)} = J;
    });
  }
  static void log(In<S> a, Out<S> out, Out<S> ja) {
    const Src<S> A = src(a, P);
    const Dst<S> O = dst(out, DoF), JA = dst(ja, JJ);
    check_count(A, O.n), check_outputs<S>(O.n, {&JA});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J;
      VectorOut<S, DoF>{O.at(i)} = I::load(A.at(i)).log(&J);
      JacOut{JA.at(i)} = J;
    });
  }
  static void interpolate(In<S> a, In<S> b, In<S> t, Out<S> out, Out<S> ja, Out<S> jb, Out<S> jt) {
    const Src<S> A = src(a, P), B = src(b, P), T = src(t, 1);
    const Dst<S> O = dst(out, P), JA = dst(ja, JJ), JB = dst(jb, JJ), JT = dst(jt, DoF);
    check_count(A, O.n), check_count(B, O.n), check_count(T, O.n), check_outputs<S>(O.n, {&JA, &JB, &JT});
    run_indexed(O.n, [&](std::size_t i) {
      Jac J1, J2;
      typename G::Tangent J3;
      I::store(I::load(A.at(i)).interpolate(I::load(B.at(i)), *T.at(i), &J1, &J2, &J3), O.at(i));
      JacOut{JA.at(i)} = J1, JacOut{JB.at(i)} = J2;
      VectorOut<S, DoF>{JT.at(i)} = J3;
    });
  }
  // X·p with J_X (Dim×DoF) and J_p (Dim×Dim).
  static void act(In<S> a, In<S> pts, Out<S> out, Out<S> ja, Out<S> jp) {
    const Src<S> A = src(a, P), Pt = src(pts, Dim);
    const Dst<S> O = dst(out, Dim), JA = dst(ja, std::size_t(Dim) * DoF), JP = dst(jp, std::size_t(Dim) * Dim);
    check_count(A, O.n), check_count(Pt, O.n), check_outputs<S>(O.n, {&JA, &JP});
    run_indexed(O.n, [&](std::size_t i) {
      Eigen::Matrix<S, Dim, DoF> J1;
      Eigen::Matrix<S, Dim, Dim> J2;
      VectorOut<S, Dim>{O.at(i)} = I::load(A.at(i)).act(typename G::Point(VectorView<S, Dim>(Pt.at(i))), &J1, &J2);
      MatrixOut<S, Dim, DoF>{JA.at(i)} = J1;
      MatrixOut<S, Dim, Dim>{JP.at(i)} = J2;
    });
  }
};

template <class G>
void bind_jacobians_scalar(nb::module_& m, const std::string& prefix) {
  using J = GroupJacobians<G>;
  auto name = [&](const char* op) { return prefix + "_" + op + "_jac"; };
  m.def((prefix + "_exp_jacobian").c_str(), &J::exp_jacobian, "tau"_a, "out"_a, "which"_a);
  m.def(name("compose").c_str(), &J::compose, "a"_a, "b"_a, "out"_a, "ja"_a, "jb"_a);
  m.def(name("between").c_str(), &J::between, "a"_a, "b"_a, "out"_a, "ja"_a, "jb"_a);
  m.def(name("minus").c_str(), &J::minus, "a"_a, "b"_a, "out"_a, "ja"_a, "jb"_a);
  m.def(name("lminus").c_str(), &J::lminus, "a"_a, "b"_a, "out"_a, "ja"_a, "jb"_a);
  m.def(name("plus").c_str(), &J::plus, "a"_a, "tau"_a, "out"_a, "ja"_a, "jt"_a);
  m.def(name("lplus").c_str(), &J::lplus, "a"_a, "tau"_a, "out"_a, "ja"_a, "jt"_a);
  m.def(name("inverse").c_str(), &J::inverse, "a"_a, "out"_a, "ja"_a);
  m.def(name("exp").c_str(), &J::exp, "tau"_a, "out"_a, "jt"_a);
  m.def(name("log").c_str(), &J::log, "a"_a, "out"_a, "ja"_a);
  m.def(name("interpolate").c_str(), &J::interpolate, "a"_a, "b"_a, "t"_a, "out"_a, "ja"_a, "jb"_a, "jt"_a);
  m.def(name("act").c_str(), &J::act, "a"_a, "points"_a, "out"_a, "ja"_a, "jp"_a);
}

template <class G>
void bind_group_scalar(nb::module_& m, const std::string& prefix) {
  using O = GroupOps<G>;
  auto name = [&](const char* op) { return prefix + "_" + op; };
  m.def(name("compose").c_str(), &O::compose, "a"_a, "b"_a, "out"_a);
  m.def(name("inverse").c_str(), &O::inverse, "a"_a, "out"_a);
  m.def(name("between").c_str(), &O::between, "a"_a, "b"_a, "out"_a);
  m.def(name("act").c_str(), &O::act, "a"_a, "points"_a, "out"_a, "inverse"_a);
  m.def(name("exp").c_str(), &O::exp, "tau"_a, "out"_a);
  m.def(name("log").c_str(), &O::log, "a"_a, "out"_a);
  m.def(name("plus").c_str(), &O::plus, "a"_a, "tau"_a, "out"_a);
  m.def(name("lplus").c_str(), &O::lplus, "a"_a, "tau"_a, "out"_a);
  m.def(name("minus").c_str(), &O::minus, "a"_a, "b"_a, "out"_a);
  m.def(name("lminus").c_str(), &O::lminus, "a"_a, "b"_a, "out"_a);
  m.def(name("interpolate").c_str(), &O::interpolate, "a"_a, "b"_a, "t"_a, "out"_a);
  m.def(name("matrix").c_str(), &O::matrix, "a"_a, "out"_a);
  m.def(name("Adjoint").c_str(), &O::Adjoint, "a"_a, "out"_a);
  m.def(name("adjoint").c_str(), &O::adjoint, "tau"_a, "out"_a);
  m.def(name("hat").c_str(), &O::hat, "tau"_a, "out"_a);
  m.def(name("vee").c_str(), &O::vee, "m"_a, "out"_a);
  m.def(name("from_matrix_strict").c_str(), &O::from_matrix_strict, "m"_a, "out"_a, "tol"_a);
}

// One line per group: the whole generic API for float and double.
template <template <class> class Group>
void bind_group(nb::module_& m, const char* prefix) {
  bind_group_scalar<Group<double>>(m, prefix);
  bind_group_scalar<Group<float>>(m, prefix);
  bind_jacobians_scalar<Group<double>>(m, prefix);
  bind_jacobians_scalar<Group<float>>(m, prefix);
}

// ---- SO(3): the SciPy-compatible conversions ---------------------------------------------------
template <class S>
struct SO3Ops {
  using G = SO3<S>;
  using Q = Eigen::Quaternion<S>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;

  static void store(const Q& q, S* o) { VectorOut<S, 4>{o} = q.coeffs(); }

  // Quaternion from an orthonormal matrix with SciPy's branch choice (Markley 2008): the largest
  // of (R00, R11, R22, trace), ties going to the diagonal, gives the positive component. The
  // quaternion is the same as kinema::matrix_to_quaternion's up to this tie-break, which fixes the
  // sign (SciPy-compatible as_quat for matrices like a 90° turn about x).
  static Q quaternion_of_matrix(const M3& R) {
    const S tr = R.trace();
    int choice = 0;
    S best = R(0, 0);
    if (R(1, 1) > best) best = R(1, 1), choice = 1;
    if (R(2, 2) > best) best = R(2, 2), choice = 2;
    if (tr > best) choice = 3;
    Eigen::Matrix<S, 4, 1> v;  // x y z w
    if (choice == 3) {
      v << R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1), S(1) + tr;
    } else {
      const int i = choice, j = (i + 1) % 3, k = (j + 1) % 3;
      v(i) = S(1) - tr + S(2) * R(i, i);
      v(j) = R(j, i) + R(i, j);
      v(k) = R(k, i) + R(i, k);
      v(3) = R(k, j) - R(j, k);
    }
    v /= v.norm();
    return Q(v(3), v(0), v(1), v(2));
  }

  static CheckResult from_quat(In<S> q, Out<S> out, bool normalize, bool scalar_first, double tol) {
    return run_checked(
        dst(out, 4),
        [=](S* o, const S* p) {
          Q in = scalar_first ? Q(p[0], p[1], p[2], p[3]) : Q(p[3], p[0], p[1], p[2]);
          if (normalize) {
            // Scale by the largest component first, so that neither huge (norm overflow) nor tiny
            // (norm underflow) quaternions are mistaken for zero: only q = 0 is rejected.
            const S m = in.coeffs().cwiseAbs().maxCoeff();
            if (std::isfinite(m) && m > S(0)) in.coeffs() /= m;
            store(G::from_quaternion_normalized(in).quaternion(), o);
          } else {
            store(G::from_quaternion(in, S(tol)).quaternion(), o);
          }
        },
        src(q, 4));
  }
  // Canonical form: w ≥ 0, and at w = 0 the first non-zero of (x, y, z) positive.
  template <class V>
  static bool canonical_flip(const V& p) {
    const S x = p[0], y = p[1], z = p[2], w = p[3];
    return w < 0 || (w == 0 && (x < 0 || (x == 0 && (y < 0 || (y == 0 && z < 0)))));
  }
  static void as_quat(In<S> q, Out<S> out, bool canonical, bool scalar_first) {
    run(dst(out, 4),
        [=](S* o, const S* p) {
          S x = p[0], y = p[1], z = p[2], w = p[3];
          if (canonical && canonical_flip(p)) x = -x, y = -y, z = -z, w = -w;
          if (scalar_first)
            o[0] = w, o[1] = x, o[2] = y, o[3] = z;
          else
            o[0] = x, o[1] = y, o[2] = z, o[3] = w;
        },
        src(q, 4));
  }
  // project = true (SciPy's default): the nearest rotation (U Vᵀ of the SVD) for a matrix that is
  // not orthonormal within SciPy's test (|MMᵀ − I| ≤ 1e-12 + 1e-5·I entrywise); raises for
  // det ≤ 0 or non-finite entries. project = false: the core's strict check within tol.
  static CheckResult from_matrix(In<S> m, Out<S> out, bool project, double tol) {
    return run_checked(
        dst(out, 4),
        [=](S* o, const S* p) {
          const M3 R = MatrixView<S, 3, 3>(p);
          if (!project) {
            G::from_matrix(R, S(tol));  // throws with the core's message
            store(quaternion_of_matrix(R), o);
            return;
          }
          if (!all_finite(R)) detail::fail("from_matrix: matrix has a non-finite entry (NaN or Inf)");
          const S det = R.determinant();
          if (!(det > S(0)))
            detail::fail("from_matrix: matrix has determinant ", det,
                         " (a reflection or a degenerate matrix, not a rotation)");
          const M3 gram = R * R.transpose();
          bool orthogonal = true;
          for (int r = 0; r < 3 && orthogonal; ++r)
            for (int c = 0; c < 3; ++c) {
              const double id = r == c ? 1.0 : 0.0;
              if (!(std::abs(double(gram(r, c)) - id) <= 1e-12 + 1e-5 * id)) {
                orthogonal = false;
                break;
              }
            }
          store(quaternion_of_matrix(orthogonal ? R : M3(project_to_rotation(R))), o);
        },
        src(m, 9));
  }
  static CheckResult from_rotvec(In<S> v, Out<S> out, double scale) {
    return run_checked(
        dst(out, 4),
        [=](S* o, const S* p) {
          store(G::from_rotation_vector(V3(VectorView<S, 3>(p)) * S(scale)).quaternion(), o);
        },
        src(v, 3));
  }
  static void as_rotvec(In<S> q, Out<S> out, double scale) {
    // SciPy's as_rotvec takes the canonical quaternion first, which decides the sign of the
    // axis at exactly π (w = 0); the core's log keeps q there. Same vector otherwise.
    run(dst(out, 3),
        [=](S* o, const S* p) {
          Eigen::Matrix<S, 4, 1> c(p[0], p[1], p[2], p[3]);
          if (canonical_flip(c)) c = -c;
          VectorOut<S, 3>{o} = G::from_storage_unchecked(c).log() * S(scale);
        },
        src(q, 4));
  }
  static CheckResult from_euler(const std::string& seq, In<S> angles, Out<S> out, double scale) {
    const EulerSequence sequence(seq);  // throws std::invalid_argument → ValueError
    return run_checked(
        dst(out, 4),
        [&sequence, scale](S* o, const S* p) {
          store(G::from_euler(sequence, V3(VectorView<S, 3>(p)) * S(scale)).quaternion(), o);
        },
        src(angles, 3));
  }
  // Returns (number of elements in gimbal lock, first such index or −1). Angles are in the
  // core's canonical ranges (first and third in [−π, π]; SciPy may return −π where kinema
  // returns π and vice versa: the same angle).
  static std::pair<std::int64_t, std::int64_t> as_euler(const std::string& seq, In<S> q, Out<S> out,
                                                         double scale) {
    const EulerSequence sequence(seq);
    const Src<S> s = src(q, 4);
    const Dst<S> d = dst(out, 3);
    check_count(s, d.n);
    std::atomic<std::int64_t> locks{0};
    std::atomic<std::int64_t> first{-1};
    auto body = [&](std::size_t b, std::size_t e) {
      std::int64_t local = 0, local_first = -1;
      for (std::size_t i = b; i < e; ++i) {
        bool lock = false;
        const S* p = s.at(i);
        V3 a = quaternion_to_euler(sequence, Q(p[3], p[0], p[1], p[2]), &lock);
        a *= S(scale);
        VectorOut<S, 3>{d.at(i)} = a;
        if (lock) {
          if (local == 0) local_first = static_cast<std::int64_t>(i);
          ++local;
        }
      }
      if (local) {
        locks += local;
        std::int64_t cur = first.load();
        while ((cur < 0 || local_first < cur) && !first.compare_exchange_weak(cur, local_first)) {
        }
      }
    };
    if (d.n >= kReleaseGilFrom) {
      nb::gil_scoped_release release;
      parallel_for(d.n, body);
    } else {
      body(0, d.n);
    }
    return {locks.load(), first.load()};
  }
  // Modified Rodrigues parameters p = v / (1 + w) with w ≥ 0 (SciPy's as_mrp) and back,
  // q = (2p, 1 − |p|²) / (1 + |p|²).
  static CheckResult from_mrp(In<S> mrp, Out<S> out) {
    return run_checked(
        dst(out, 4),
        [](S* o, const S* p) {
          const V3 v = VectorView<S, 3>(p);
          if (!all_finite(v)) detail::fail("from_mrp: non-finite MRP ", v.transpose());
          const S n2 = v.squaredNorm(), d = S(1) + n2;
          o[0] = S(2) * v.x() / d, o[1] = S(2) * v.y() / d, o[2] = S(2) * v.z() / d, o[3] = (S(1) - n2) / d;
        },
        src(mrp, 3));
  }
  static void as_mrp(In<S> q, Out<S> out) {
    run(dst(out, 3),
        [](S* o, const S* p) {
          const S sign = p[3] < 0 ? S(-1) : S(1);
          const S d = S(1) + sign * p[3];
          o[0] = sign * p[0] / d, o[1] = sign * p[1] / d, o[2] = sign * p[2] / d;
        },
        src(q, 4));
  }
  static void magnitude(In<S> q, Out<S> out) {
    run(dst(out, 1), [](S* o, const S* p) { *o = G::from_storage_unchecked(VectorView<S, 4>(p)).angle(); },
        src(q, 4));
  }
  // Re-normalises each quaternion (used after NumPy arithmetic such as the mean).
  static CheckResult normalize(In<S> q, Out<S> out) {
    return run_checked(
        dst(out, 4),
        [](S* o, const S* p) {
          store(G::from_quaternion_normalized(Q(p[3], p[0], p[1], p[2])).quaternion(), o);
        },
        src(q, 4));
  }
};

template <class S>
void bind_so3_scalar(nb::module_& m) {
  using O = SO3Ops<S>;
  m.def("so3_from_quat", &O::from_quat, "q"_a, "out"_a, "normalize"_a, "scalar_first"_a, "tol"_a);
  m.def("so3_as_quat", &O::as_quat, "q"_a, "out"_a, "canonical"_a, "scalar_first"_a);
  m.def("so3_from_matrix", &O::from_matrix, "m"_a, "out"_a, "project"_a, "tol"_a);
  m.def("so3_from_rotvec", &O::from_rotvec, "v"_a, "out"_a, "scale"_a);
  m.def("so3_as_rotvec", &O::as_rotvec, "q"_a, "out"_a, "scale"_a);
  m.def("so3_from_euler", &O::from_euler, "seq"_a, "angles"_a, "out"_a, "scale"_a);
  m.def("so3_as_euler", &O::as_euler, "seq"_a, "q"_a, "out"_a, "scale"_a);
  m.def("so3_from_mrp", &O::from_mrp, "mrp"_a, "out"_a);
  m.def("so3_as_mrp", &O::as_mrp, "q"_a, "out"_a);
  m.def("so3_magnitude", &O::magnitude, "q"_a, "out"_a);
  m.def("so3_normalize", &O::normalize, "q"_a, "out"_a);
}

}  // namespace kinema::python

NB_MODULE(_kinema, m) {
  using namespace kinema::python;
  m.doc() = "kinema's compiled core: batched kernels over NumPy arrays (use the kinema package).";

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("set_num_threads", [](int n) { g_num_threads = std::max(1, n); }, "n"_a);
  m.def("get_num_threads", [] { return g_num_threads.load(); });
  m.attr("min_batch_per_thread") = kMinPerThread;

  bind_group<kinema::SO3>(m, "so3");
  bind_so3_scalar<double>(m);
  bind_so3_scalar<float>(m);
#ifdef KINEMA_PY_HAS_SE3
  bind_group<kinema::SE3>(m, "se3");
#endif
#ifdef KINEMA_PY_HAS_SO2
  bind_group<kinema::SO2>(m, "so2");
#endif
#ifdef KINEMA_PY_HAS_SE2
  bind_group<kinema::SE2>(m, "se2");
#endif
}
