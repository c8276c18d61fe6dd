// The operations of the Python package, declared once per group (docs/adding-a-group.md).
//
// An operation is declared by what it takes and gives: its operands (a group element, or data of
// a fixed item shape), its outputs, its Jacobians (which output with respect to which input), its
// parameters (flags and tolerances, not batched) and a body that computes one element, e.g.
//
//   r.op<2, 1>({"compose", {r.group("a"), r.group("b")}, {r.group("out")}, {{0, 0}, {0, 1}}},
//              no_params, [](auto&, auto& in, auto& out) { store(load(in[0]).compose(load(in[1])), out[0]); },
//              [](auto&, auto& in, auto&, auto& jac) { ... J_a, J_b of a right perturbation ... });
//
// register_group<SE3>(m, "SE3", names) declares the whole Lie-group API of LieGroupBase
// (lie_group_operations below) for double and float; a group adds its own conversions with the
// same op() calls. dispatch.cpp then gives every operation of every group the same path: the
// dtype rule (float64 and float32 kept, integers and booleans as float64, mixed as float64),
// NumPy broadcasting of the batch shapes, allocation of the outputs, the Jacobians (right ones
// from the body, left ones from them by the adjoint, here in C++), threads with the GIL released,
// and the ValueError that names the first failing batch index. The body of a value never depends
// on whether Jacobians are requested: they are computed by a second pass, so that the values are
// the same bits either way.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "binding.hpp"
#include "kinema/geometry/uncertainty.hpp"

namespace kinema::python {

// An item dimension equal to the operation's free extent R (the elements a reduction reduces).
constexpr int kFree = -1;
constexpr std::size_t kMaxOperands = 6;

struct OperandSpec {
  std::string name;       // as messages print it: "`quat`", "vector"
  std::vector<int> item;  // trailing shape of one element
  bool group = false;     // an element of the operation's group (its parameters)
};

// d outputs[output] / d inputs[input]; a group operand counts its tangent dimension.
struct JacobianSpec {
  int output;
  int input;
};

struct OpDecl {
  std::string name;
  std::vector<OperandSpec> inputs, outputs;
  std::vector<JacobianSpec> jacobians = {};
  std::vector<std::string> params = {};
  bool counts = false;  // the body also counts something (returned after the outputs)
};

template <class S>
struct Arg {
  const S* p;
  std::size_t step;  // scalars between elements: the item size, or 0 for a broadcast element
};

// One call of an operation on a batch of n elements, as dispatch.cpp prepared it.
template <class S>
struct Call {
  std::size_t n = 0;
  std::size_t free = 0;  // the free extent R, or 0
  int side = 0;          // 0 no Jacobians, 1 right perturbations, 2 left perturbations
  std::array<Arg<S>, kMaxOperands> in{};
  std::array<S*, kMaxOperands> out{};
  std::array<std::size_t, kMaxOperands> out_size{};
  std::array<S*, kMaxOperands> jac{};
  std::array<std::size_t, kMaxOperands> jac_size{};
  nb::handle params;
};

struct Outcome {
  std::int64_t bad = -1;  // the first failing flat batch index, or −1
  std::string message;
  std::int64_t count = 0;
};

template <class S>
using Kernel = std::function<Outcome(Call<S>&)>;
// One element of an operation without parameters, inputs and outputs given by their data: the
// path dispatch.cpp takes for single elements (it may throw std::exception for a bad element).
template <class S>
using SingleKernel = std::function<void(const S* const* in, S* const* out)>;

struct OpSpec {
  OpDecl decl;
  int dof = 0;  // tangent dimension of the group
  Kernel<double> f64;
  Kernel<float> f32;
  SingleKernel<double> single_f64;  // empty for operations with parameters or a free extent
  SingleKernel<float> single_f32;
};

// The operations of one group (shared by its double and float registrations) and its metadata.
struct GroupTable {
  std::string name;
  int parameters = 0, tangent = 0, point = 0, matrix = 0;
  int translation = 0;  // leading parameters that are a translation (rigid transformations)
  std::vector<std::string> parameter_names;
  std::vector<std::shared_ptr<OpSpec>> ops;
  std::shared_ptr<OpSpec>& find_or_add(const std::string& op_name) {
    for (auto& op : ops)
      if (op->decl.name == op_name) return op;
    ops.push_back(std::make_shared<OpSpec>());
    return ops.back();
  }
};

// dispatch.cpp: the module attribute `groups[name]` with the metadata and one callable per
// operation, kernel(side, params, *operands).
void publish_group(nb::module_& m, const GroupTable& table);

// ---- the typed loops ----------------------------------------------------------------------------
// Records the lowest failing index over the threads.
class FirstFailure {
 public:
  void record(std::size_t i, const char* what) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (bad_ < 0 || static_cast<std::int64_t>(i) < bad_) {
      bad_ = static_cast<std::int64_t>(i);
      message_ = what;
    }
  }
  Outcome outcome() const { return {bad_, message_, 0}; }

 private:
  std::mutex mutex_;
  std::int64_t bad_ = -1;
  std::string message_;
};

template <class S, std::size_t NI, std::size_t NO, bool Checked, class Ctx, class Value>
Outcome run_values(const Call<S>& c, const Ctx& ctx, const Value& value) {
  const auto loop = [&](std::size_t b, std::size_t e, FirstFailure* failure) {
    std::array<const S*, NI> in;
    std::array<S*, NO> out;
    for (std::size_t i = b; i < e; ++i) {
      for (std::size_t k = 0; k < NI; ++k) in[k] = c.in[k].p + i * c.in[k].step;
      for (std::size_t k = 0; k < NO; ++k) out[k] = c.out[k] + i * c.out_size[k];
      if constexpr (Checked) {
        try {
          value(ctx, in, out);
        } catch (const std::exception& ex) {
          failure->record(i, ex.what());
          return;  // later indices of this chunk cannot be the first failure
        }
      } else {
        value(ctx, in, out);
      }
    }
  };
  if constexpr (Checked) {
    FirstFailure failure;
    parallel_for_nogil(c.n, [&](std::size_t b, std::size_t e) { loop(b, e, &failure); });
    return failure.outcome();
  } else {
    parallel_for_nogil(c.n, [&](std::size_t b, std::size_t e) { loop(b, e, nullptr); });
    return Outcome{};
  }
}

// Left-perturbation Jacobian from the right one (Solà et al. 2018, §IV: J^L = Ad_out · J^R ·
// Ad_in⁻¹, where a group output contributes Ad_out and a group input Ad_in⁻¹).
template <class G>
void to_left_perturbation(typename G::Scalar* J, int rows, int cols, const typename G::Scalar* out_group,
                          const typename G::Scalar* in_group) {
  using S = typename G::Scalar;
  using I = GroupInfo<G>;
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<Mat> M(J, rows, cols);
  Mat R = M;
  if (out_group) R = (I::load(out_group).Adjoint() * R).eval();
  if (in_group) R = (R * I::load(in_group).inverse().Adjoint()).eval();
  M = R;
}

// Where each Jacobian sits and how it turns into a left-perturbation one.
struct JacobianPlan {
  std::size_t count = 0;
  std::array<int, kMaxOperands> rows{}, cols{}, output{}, input{};
  std::array<bool, kMaxOperands> out_group{}, in_group{};
};

template <class G, std::size_t NI, std::size_t NO, class Ctx, class Jacobians>
Outcome run_jacobians(const Call<typename G::Scalar>& c, const Ctx& ctx, const Jacobians& jacobians,
                      const JacobianPlan& plan) {
  using S = typename G::Scalar;
  FirstFailure failure;
  parallel_for_nogil(c.n, [&](std::size_t b, std::size_t e) {
    std::array<const S*, NI> in;
    std::array<const S*, NO> out;
    std::array<S*, kMaxOperands> jac{};
    for (std::size_t i = b; i < e; ++i) {
      for (std::size_t k = 0; k < NI; ++k) in[k] = c.in[k].p + i * c.in[k].step;
      for (std::size_t k = 0; k < NO; ++k) out[k] = c.out[k] + i * c.out_size[k];
      for (std::size_t k = 0; k < plan.count; ++k) jac[k] = c.jac[k] + i * c.jac_size[k];
      try {
        jacobians(ctx, in, out, jac);
      } catch (const std::exception& ex) {
        failure.record(i, ex.what());
        return;
      }
      if (c.side == 2)
        for (std::size_t k = 0; k < plan.count; ++k)
          to_left_perturbation<G>(jac[k], plan.rows[k], plan.cols[k], plan.out_group[k] ? out[plan.output[k]] : nullptr,
                                  plan.in_group[k] ? in[plan.input[k]] : nullptr);
    }
  });
  return failure.outcome();
}

// A context with a member `mutable std::atomic<std::int64_t> count` counts something over the batch
// (as_davenport's gimbal locks); the count is returned after the outputs (OpDecl::counts).
template <class T, class = void>
struct has_count : std::false_type {};
template <class T>
struct has_count<T, std::void_t<decltype(std::declval<T&>().count)>> : std::true_type {};

// An operation without parameters.
struct NoParams {};
inline constexpr auto no_params = [](nb::handle, std::size_t) { return NoParams{}; };
// An operation without Jacobians.
inline constexpr std::nullptr_t no_jacobians = nullptr;

// A tolerance parameter: None selects the default of Constants<S>.
template <class S>
S tolerance_or(nb::handle h, S fallback) {
  return h.is_none() ? fallback : static_cast<S>(nb::cast<double>(h));
}

// ---- declaring operations ---------------------------------------------------------------------
template <class G>
class Registry {
 public:
  using S = typename G::Scalar;
  using I = GroupInfo<G>;
  static constexpr int P = I::P, DoF = I::DoF, Dim = I::Dim, M = I::M;

  explicit Registry(GroupTable& table) : table_(table) {}

  static OperandSpec group(std::string name) { return {std::move(name), {P}, true}; }
  static OperandSpec value(std::string name, std::vector<int> item) {
    return {std::move(name), std::move(item), false};
  }
  static OperandSpec tangent(std::string name) { return value(std::move(name), {DoF}); }
  static OperandSpec point(std::string name) { return value(std::move(name), {Dim}); }
  static OperandSpec matrix(std::string name) { return value(std::move(name), {M, M}); }
  static OperandSpec jacobian(std::string name) { return value(std::move(name), {DoF, DoF}); }
  static OperandSpec scalar(std::string name) { return value(std::move(name), {}); }

  // An element-wise operation. prepare(params, R) → Ctx runs with the GIL held; value(ctx, in,
  // out) computes one element (it may throw std::exception when Checked); jacobians(ctx, in, out,
  // jac) writes the right-perturbation Jacobians of one element (or no_jacobians).
  template <std::size_t NI, std::size_t NO, bool Checked = false, class Prepare, class Value, class Jacobians>
  void op(OpDecl decl, Prepare prepare, Value value, Jacobians jacobians) {
    check_decl(decl, NI, NO);
    const JacobianPlan plan = make_plan(decl);
    Kernel<S> kernel = [prepare, value, jacobians, plan](Call<S>& c) -> Outcome {
      const auto ctx = prepare(c.params, c.free);
      Outcome o = run_values<S, NI, NO, Checked>(c, ctx, value);
      std::int64_t count = 0;
      if constexpr (has_count<std::decay_t<decltype(ctx)>>::value) count = ctx.count.load();
      if constexpr (!std::is_same_v<Jacobians, std::nullptr_t>) {
        if (o.bad < 0 && c.side != 0) o = run_jacobians<G, NI, NO>(c, ctx, jacobians, plan);
      }
      o.count = count;
      return o;
    };
    SingleKernel<S> single;
    if constexpr (std::is_same_v<std::decay_t<decltype(prepare(nb::handle(), 0))>, NoParams>) {
      if (has_single_element_path(decl))
        single = [value](const S* const* in, S* const* out) {
          std::array<const S*, NI> i;
          std::array<S*, NO> o;
          std::copy(in, in + NI, i.begin());
          std::copy(out, out + NO, o.begin());
          value(NoParams{}, i, o);
        };
    }
    install(std::move(decl), std::move(kernel), std::move(single));
  }

  // A one-input, one-output conversion that runs on contiguous blocks of the batch (the vector
  // math of rotation/euler_batch.hpp and rotation/rotvec_batch.hpp). block(ctx, in, out, count,
  // &counter) returns the first failing index of its block or −1; message(ctx, in) throws the
  // core's error for a failing element. Jacobians as for op().
  template <class Prepare, class Block, class Message, class Jacobians>
  void block_op(OpDecl decl, Prepare prepare, Block block, Message message, Jacobians jacobians) {
    check_decl(decl, 1, 1);
    const JacobianPlan plan = make_plan(decl);
    Kernel<S> kernel = [prepare, block, message, jacobians, plan](Call<S>& c) -> Outcome {
      const auto ctx = prepare(c.params, c.free);
      const std::size_t k_in = c.in[0].step, k_out = c.out_size[0];
      std::atomic<std::int64_t> bad{-1};
      std::atomic<std::int64_t> count{0};
      parallel_for_nogil(c.n, [&](std::size_t b, std::size_t e) {
        std::int64_t local_count = 0;
        const std::int64_t i = block(ctx, c.in[0].p + k_in * b, c.out[0] + k_out * b, e - b, &local_count);
        count += local_count;
        keep_lowest(bad, i < 0 ? i : static_cast<std::int64_t>(b) + i);
      });
      Outcome o;
      o.count = count.load();
      if (bad >= 0) {
        o.bad = bad.load();
        try {
          message(ctx, c.in[0].p + k_in * static_cast<std::size_t>(o.bad));
          o.message = "non-finite input";
        } catch (const std::exception& ex) {
          o.message = ex.what();
        }
        return o;
      }
      if constexpr (!std::is_same_v<Jacobians, std::nullptr_t>) {
        if (c.side != 0) {
          Outcome j = run_jacobians<G, 1, 1>(c, ctx, jacobians, plan);
          j.count = o.count;
          return j;
        }
      }
      return o;
    };
    SingleKernel<S> single;
    if constexpr (std::is_same_v<std::decay_t<decltype(prepare(nb::handle(), 0))>, NoParams>) {
      if (has_single_element_path(decl))
        single = [block, message](const S* const* in, S* const* out) {
          std::int64_t count = 0;
          if (block(NoParams{}, in[0], out[0], 1, &count) >= 0) {
            message(NoParams{}, in[0]);
            throw std::invalid_argument("non-finite input");
          }
        };
    }
    install(std::move(decl), std::move(kernel), std::move(single));
  }

 private:
  // The single-element path of dispatch.cpp serves an operation without parameters whose shapes
  // are fixed (no free extent, outputs of at most 3 dimensions) and that counts nothing.
  static bool has_single_element_path(const OpDecl& decl) {
    bool fixed = !decl.counts && !decl.inputs.empty();
    for (const auto* ops : {&decl.inputs, &decl.outputs})
      for (const OperandSpec& o : *ops) {
        fixed = fixed && o.item.size() <= 3;
        for (int d : o.item) fixed = fixed && d != kFree;
      }
    return fixed;
  }
  static void check_decl(const OpDecl& decl, std::size_t ni, std::size_t no) {
    if (decl.inputs.size() != ni || decl.outputs.size() != no || ni > kMaxOperands || no > kMaxOperands ||
        decl.jacobians.size() > kMaxOperands)
      throw std::logic_error("kinema._kinema: operation " + decl.name + " declares other operand counts");
  }
  static int extent(const OperandSpec& o) {
    if (o.group) return DoF;
    int k = 1;
    for (int d : o.item) k *= d;
    return k;
  }
  static JacobianPlan make_plan(const OpDecl& decl) {
    JacobianPlan plan;
    plan.count = decl.jacobians.size();
    for (std::size_t k = 0; k < plan.count; ++k) {
      const JacobianSpec& j = decl.jacobians[k];
      const OperandSpec& o = decl.outputs[static_cast<std::size_t>(j.output)];
      const OperandSpec& i = decl.inputs[static_cast<std::size_t>(j.input)];
      plan.rows[k] = extent(o), plan.cols[k] = extent(i);
      plan.output[k] = j.output, plan.input[k] = j.input;
      plan.out_group[k] = o.group, plan.in_group[k] = i.group;
    }
    return plan;
  }
  void install(OpDecl decl, Kernel<S> kernel, SingleKernel<S> single) {
    std::shared_ptr<OpSpec>& spec = table_.find_or_add(decl.name);
    spec->decl = std::move(decl);
    spec->dof = DoF;
    if constexpr (std::is_same_v<S, double>)
      spec->f64 = std::move(kernel), spec->single_f64 = std::move(single);
    else
      spec->f32 = std::move(kernel), spec->single_f32 = std::move(single);
  }

  GroupTable& table_;
};

// ---- element access -----------------------------------------------------------------------------
template <class G>
G load(const typename G::Scalar* p) {
  return GroupInfo<G>::load(p);
}
template <class G>
void store(const G& g, typename G::Scalar* p) {
  GroupInfo<G>::store(g, p);
}
template <class S, int R, int C>
Eigen::Matrix<S, R, C> read(const S* p) {
  if constexpr (C == 1)
    return VectorView<S, R>(p);
  else
    return MatrixView<S, R, C>(p);
}
template <class Derived>
void write(const Eigen::MatrixBase<Derived>& m, typename Derived::Scalar* p) {
  constexpr int R = Derived::RowsAtCompileTime, C = Derived::ColsAtCompileTime;
  if constexpr (C == 1)
    VectorOut<typename Derived::Scalar, R>{p} = m;
  else
    MatrixOut<typename Derived::Scalar, R, C>{p} = m;
}

// The storage of a group element from parameters. The group's storage_layout
// (groups/lie_group_base.hpp) says which parameters are the unit complex number or quaternion of
// the rotation, which is normalised (normalize) or checked to have unit norm within tol and then
// normalised, and which must be positive (a scale); the others (translations) take any finite
// value. Either way the element satisfies its invariant exactly.
template <class G>
struct ParameterRules {
  using S = typename G::Scalar;
  using Storage = typename GroupInfo<G>::Storage;
  static constexpr int P = GroupInfo<G>::P;
  static constexpr VectorPart Unit = LieGroupTraits<G>::storage_layout.unit_norm;
  static constexpr VectorPart Positive = LieGroupTraits<G>::storage_layout.positive;
  // How many parameters are translations (the metadata's `translation`, which random() scales):
  // the translational entries of the tangent, stored first (docs/conventions.md).
  static constexpr int T = LieGroupTraits<G>::tangent_layout.translation.size;
  static_assert(Unit.size > 0, "kinema._kinema: ParameterRules is for groups with a unit-norm rotation part");

  static G from_parameters(const S* p, bool normalize, S tol) {
    Storage s = VectorView<S, P>(p);
    if (!all_finite(s)) detail::fail("parameters have a non-finite entry (NaN or Inf): ", s.transpose());
    for (int i = Positive.offset; i < Positive.end(); ++i)
      if (!(s(i) > S(0))) detail::fail("parameter ", i, " must be positive, got ", s(i));
    auto unit = s.template segment<Unit.size>(Unit.offset);
    // Scale by the largest |entry| first, so that neither huge nor tiny values over- or underflow.
    const S big = unit.cwiseAbs().maxCoeff();
    if (!(big > S(0))) detail::fail("the rotation part of the parameters has zero norm, it is not a rotation");
    if (!normalize) {
      const S n = unit.norm();
      using std::abs;
      if (!(abs(n - S(1)) <= tol))
        detail::fail("the rotation part of the parameters has norm ", n, ", off from 1 by ", abs(n - S(1)),
                     " (tolerance ", tol, ")");
    }
    unit /= big;
    unit /= unit.norm();
    return G::from_storage_unchecked(s);
  }
};

// The matrix of the group element nearest to a homogeneous (or rotation) matrix: the K = M − D
// rows below the rotation block of a matrix larger than it (one for a rigid transformation, two
// for an extended pose) must be (0 | I_K) within tol, the rotation block must have a positive
// determinant, and unless it is orthonormal to SciPy's test (|B Bᵀ − I| ≤ 1e-12 + 1e-5·I
// entrywise) it is replaced by the nearest rotation (SVD, rotation/matrix.hpp).
template <class G>
typename G::MatrixType projected_matrix(const typename G::MatrixType& Mx, typename G::Scalar tol) {
  using S = typename G::Scalar;
  using Traits = LieGroupTraits<G>;
  constexpr int D = Traits::Dim;
  if (!all_finite(Mx)) detail::fail("matrix has a non-finite entry (NaN or Inf)");
  typename G::MatrixType Mp = Mx;
  if constexpr (Traits::MatrixDim > D) {
    constexpr int K = Traits::MatrixDim - D;
    Eigen::Matrix<S, K, Traits::MatrixDim> last = Eigen::Matrix<S, K, Traits::MatrixDim>::Zero();
    last.template rightCols<K>().setIdentity();
    const Eigen::Matrix<S, K, Traits::MatrixDim> rows = Mx.template bottomRows<K>();
    if (!((rows - last).cwiseAbs().maxCoeff() <= tol)) {
      if constexpr (K == 1)
        detail::fail("Expected last row of transformation matrix to be (", last, "), got (", rows, ")");
      else
        detail::fail("Expected the last ", K, " rows of the matrix to be\n", last, "\ngot\n", rows);
    }
    Mp.template bottomRows<K>() = last;
  }
  // A group with a scale (Sim(n)) has the block s R: the scale s = ‖block‖_F/√D is divided out
  // before the test and multiplied back after the projection.
  // (Only then: D² divisions by a scale of 1 took a quarter of the time of SO(3)'s from_matrix.)
  Eigen::Matrix<S, D, D> block = Mx.template topLeftCorner<D, D>();
  S scale(1);
  if constexpr (Traits::storage_layout.positive.size > 0) {
    using std::sqrt;
    scale = block.norm() / sqrt(S(D));
    if (!(scale > S(0))) detail::fail("the top-left block of the matrix is zero");
    block /= scale;
  }
  const S det = block.determinant();
  if (!(det > S(0)))
    detail::fail("Non-positive determinant (left-handed or null coordinate frame) in rotation matrix: ", det);
  const Eigen::Matrix<S, D, D> gram = block * block.transpose();
  bool orthonormal = true;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) {
      using std::abs;
      const double id = i == j ? 1.0 : 0.0;
      orthonormal = orthonormal && abs(double(gram(i, j)) - id) <= 1e-12 + 1e-5 * id;
    }
  if (!orthonormal) Mp.template topLeftCorner<D, D>() = scale * project_to_rotation(block);
  return Mp;
}
template <class G>
G from_matrix_projected(const typename G::MatrixType& Mx, typename G::Scalar tol) {
  return G::from_matrix_unchecked(projected_matrix<G>(Mx, tol));
}

// ---- the Lie-group API of every group (LieGroupBase) ----------------------------------------
template <class G>
void lie_group_operations(Registry<G>& r) {
  using R = Registry<G>;
  using S = typename G::Scalar;
  using Jac = typename G::Jacobian;
  using Tangent = typename G::Tangent;
  using Point = typename G::Point;
  constexpr int DoF = R::DoF, Dim = R::Dim, M = R::M;
  const auto tangent = [](const S* p) { return Tangent(read<S, DoF, 1>(p)); };
  // Tangent inputs of constructors are checked: a non-finite one would give a non-element.
  const auto finite_tangent = [](const S* p) {
    const Tangent t = read<S, DoF, 1>(p);
    if (!all_finite(t)) detail::fail("non-finite tangent vector ", t.transpose());
    return t;
  };

  r.template op<2, 1>(
      {"compose", {R::group("a"), R::group("b")}, {R::group("out")}, {{0, 0}, {0, 1}}}, no_params,
      [](const auto&, const auto& in, const auto& out) { store(load<G>(in[0]).compose(load<G>(in[1])), out[0]); },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jb;
        (void)load<G>(in[0]).compose(load<G>(in[1]), &Ja, &Jb);
        write(Ja, jac[0]), write(Jb, jac[1]);
      });
  r.template op<2, 1>(
      {"between", {R::group("a"), R::group("b")}, {R::group("out")}, {{0, 0}, {0, 1}}}, no_params,
      [](const auto&, const auto& in, const auto& out) { store(load<G>(in[0]).between(load<G>(in[1])), out[0]); },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jb;
        (void)load<G>(in[0]).between(load<G>(in[1]), &Ja, &Jb);
        write(Ja, jac[0]), write(Jb, jac[1]);
      });
  r.template op<1, 1>(
      {"inverse", {R::group("a")}, {R::group("out")}, {{0, 0}}}, no_params,
      [](const auto&, const auto& in, const auto& out) { store(load<G>(in[0]).inverse(), out[0]); },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac J;
        (void)load<G>(in[0]).inverse(&J);
        write(J, jac[0]);
      });
  r.template op<2, 1>(
      {"act", {R::group("a"), R::value("vector", {Dim})}, {R::point("out")}, {{0, 0}, {0, 1}}}, no_params,
      [](const auto&, const auto& in, const auto& out) {
        write(load<G>(in[0]).act(Point(read<S, Dim, 1>(in[1]))), out[0]);
      },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Eigen::Matrix<S, Dim, DoF> Ja;
        Eigen::Matrix<S, Dim, Dim> Jp;
        (void)load<G>(in[0]).act(Point(read<S, Dim, 1>(in[1])), &Ja, &Jp);
        write(Ja, jac[0]), write(Jp, jac[1]);
      });
  // X⁻¹·p; J_X by the chain rule through the inverse: J_{X⁻¹}·(−Ad_X).
  r.template op<2, 1>(
      {"act_inverse", {R::group("a"), R::value("vector", {Dim})}, {R::point("out")}, {{0, 0}, {0, 1}}}, no_params,
      [](const auto&, const auto& in, const auto& out) {
        write(load<G>(in[0]).inverse().act(Point(read<S, Dim, 1>(in[1]))), out[0]);
      },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Jinv;
        const G Xi = load<G>(in[0]).inverse(&Jinv);
        Eigen::Matrix<S, Dim, DoF> Ja;
        Eigen::Matrix<S, Dim, Dim> Jp;
        (void)Xi.act(Point(read<S, Dim, 1>(in[1])), &Ja, &Jp);
        write(Eigen::Matrix<S, Dim, DoF>(Ja * Jinv), jac[0]), write(Jp, jac[1]);
      });
  r.template op<1, 1, true>(
      {"exp", {R::tangent("tau")}, {R::group("out")}, {{0, 0}}}, no_params,
      [finite_tangent](const auto&, const auto& in, const auto& out) { store(G::exp(finite_tangent(in[0])), out[0]); },
      [tangent](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac J;
        (void)G::exp(tangent(in[0]), &J);
        write(J, jac[0]);
      });
  r.template op<1, 1>(
      {"log", {R::group("a")}, {R::tangent("out")}, {{0, 0}}}, no_params,
      [](const auto&, const auto& in, const auto& out) { write(load<G>(in[0]).log(), out[0]); },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac J;
        (void)load<G>(in[0]).log(&J);
        write(J, jac[0]);
      });
  r.template op<2, 1, true>(
      {"plus", {R::group("a"), R::tangent("tau")}, {R::group("out")}, {{0, 0}, {0, 1}}}, no_params,
      [finite_tangent](const auto&, const auto& in, const auto& out) {
        store(load<G>(in[0]).plus(finite_tangent(in[1])), out[0]);
      },
      [tangent](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jt;
        (void)load<G>(in[0]).plus(tangent(in[1]), &Ja, &Jt);
        write(Ja, jac[0]), write(Jt, jac[1]);
      });
  r.template op<2, 1, true>(
      {"lplus", {R::group("a"), R::tangent("tau")}, {R::group("out")}, {{0, 0}, {0, 1}}}, no_params,
      [finite_tangent](const auto&, const auto& in, const auto& out) {
        store(load<G>(in[0]).lplus(finite_tangent(in[1])), out[0]);
      },
      [tangent](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jt;
        (void)load<G>(in[0]).lplus(tangent(in[1]), &Ja, &Jt);
        write(Ja, jac[0]), write(Jt, jac[1]);
      });
  r.template op<2, 1>(
      {"minus", {R::group("a"), R::group("b")}, {R::tangent("out")}, {{0, 0}, {0, 1}}}, no_params,
      [](const auto&, const auto& in, const auto& out) { write(load<G>(in[0]).minus(load<G>(in[1])), out[0]); },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jb;
        (void)load<G>(in[0]).minus(load<G>(in[1]), &Ja, &Jb);
        write(Ja, jac[0]), write(Jb, jac[1]);
      });
  r.template op<2, 1>(
      {"lminus", {R::group("a"), R::group("b")}, {R::tangent("out")}, {{0, 0}, {0, 1}}}, no_params,
      [](const auto&, const auto& in, const auto& out) { write(load<G>(in[0]).lminus(load<G>(in[1])), out[0]); },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jb;
        (void)load<G>(in[0]).lminus(load<G>(in[1]), &Ja, &Jb);
        write(Ja, jac[0]), write(Jb, jac[1]);
      });
  r.template op<3, 1, true>(
      {"interpolate", {R::group("a"), R::group("b"), R::scalar("t")}, {R::group("out")}, {{0, 0}, {0, 1}, {0, 2}}},
      no_params,
      [](const auto&, const auto& in, const auto& out) {
        if (!std::isfinite(*in[2])) detail::fail("non-finite interpolation parameter t = ", *in[2]);
        store(load<G>(in[0]).interpolate(load<G>(in[1]), *in[2]), out[0]);
      },
      [](const auto&, const auto& in, const auto&, const auto& jac) {
        Jac Ja, Jb;
        Tangent Jt;
        (void)load<G>(in[0]).interpolate(load<G>(in[1]), *in[2], &Ja, &Jb, &Jt);
        write(Ja, jac[0]), write(Jb, jac[1]), write(Jt, jac[2]);
      });
  // X^n = Exp(n·Log X) (SciPy's __pow__ for Rotation and RigidTransform: n = 0, 1, −1 give the
  // identity, X and X⁻¹ exactly); params (n,); J_X = n·Jr(nτ)·Jr⁻¹(τ).
  r.template op<1, 1>(
      {"pow", {R::group("a")}, {R::group("out")}, {{0, 0}}, {"n"}},
      [](nb::handle p, std::size_t) { return static_cast<S>(nb::cast<double>(p[0])); },
      [](const S& n, const auto& in, const auto& out) { store(load<G>(in[0]).pow(n), out[0]); },
      [](const S& n, const auto& in, const auto&, const auto& jac) {
        Jac J;
        (void)load<G>(in[0]).pow(n, &J);
        write(J, jac[0]);
      });
  // Geodesic distance ‖a ⊖ b‖.
  r.template op<2, 1>(
      {"distance", {R::group("a"), R::group("b")}, {R::scalar("out")}}, no_params,
      [](const auto&, const auto& in, const auto& out) { *out[0] = load<G>(in[0]).minus(load<G>(in[1])).norm(); },
      no_jacobians);
  // (SO(3) replaces this with a vector loop over the batch: bind_so3.cpp.)
  r.template op<1, 1>(
      {"matrix", {R::group("a")}, {R::matrix("out")}}, no_params,
      [](const auto&, const auto& in, const auto& out) { write(load<G>(in[0]).matrix(), out[0]); }, no_jacobians);
  r.template op<1, 1>(
      {"Adjoint", {R::group("a")}, {R::jacobian("out")}}, no_params,
      [](const auto&, const auto& in, const auto& out) { write(load<G>(in[0]).Adjoint(), out[0]); }, no_jacobians);
  r.template op<1, 1>(
      {"adjoint", {R::tangent("tau")}, {R::jacobian("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) { write(G::adjoint(tangent(in[0])), out[0]); },
      no_jacobians);
  r.template op<1, 1>(
      {"hat", {R::tangent("tau")}, {R::matrix("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) { write(G::hat(tangent(in[0])), out[0]); }, no_jacobians);
  r.template op<1, 1>(
      {"vee", {R::matrix("matrix")}, {R::tangent("out")}}, no_params,
      [](const auto&, const auto& in, const auto& out) {
        write(G::vee(typename G::MatrixType(read<S, M, M>(in[0]))), out[0]);
      },
      no_jacobians);
  r.template op<2, 1>(
      {"lie_bracket", {R::tangent("a"), R::tangent("b")}, {R::tangent("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) {
        write(G::lie_bracket(tangent(in[0]), tangent(in[1])), out[0]);
      },
      no_jacobians);
  r.template op<1, 1>(
      {"right_jacobian", {R::tangent("tau")}, {R::jacobian("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) { write(G::right_jacobian(tangent(in[0])), out[0]); },
      no_jacobians);
  r.template op<1, 1>(
      {"right_jacobian_inverse", {R::tangent("tau")}, {R::jacobian("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) {
        write(G::right_jacobian_inverse(tangent(in[0])), out[0]);
      },
      no_jacobians);
  r.template op<1, 1>(
      {"left_jacobian", {R::tangent("tau")}, {R::jacobian("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) { write(G::left_jacobian(tangent(in[0])), out[0]); },
      no_jacobians);
  r.template op<1, 1>(
      {"left_jacobian_inverse", {R::tangent("tau")}, {R::jacobian("out")}}, no_params,
      [tangent](const auto&, const auto& in, const auto& out) {
        write(G::left_jacobian_inverse(tangent(in[0])), out[0]);
      },
      no_jacobians);
  // From parameter vectors; params (normalize: bool, tol: float | None).
  struct ParamCtx {
    bool normalize;
    S tol;
  };
  r.template op<1, 1, true>(
      {"from_parameters", {R::value("`parameters`", {R::P})}, {R::group("out")}, {}, {"normalize", "tol"}},
      [](nb::handle p, std::size_t) {
        return ParamCtx{nb::cast<bool>(p[0]), tolerance_or<S>(p[1], constants<S>::quaternion_norm_tolerance)};
      },
      [](const ParamCtx& ctx, const auto& in, const auto& out) {
        store(ParameterRules<G>::from_parameters(in[0], ctx.normalize, ctx.tol), out[0]);
      },
      no_jacobians);
  // From matrices; params (project: bool, tol: float | None): project = true replaces the rotation
  // block by the nearest rotation (the last row is checked within tol); false checks the whole
  // matrix within tol (the core's from_matrix).
  struct MatrixCtx {
    bool project;
    S tol;
  };
  r.template op<1, 1, true>(
      {"from_matrix", {R::value("`matrix`", {M, M})}, {R::group("out")}, {}, {"project", "tol"}},
      [](nb::handle p, std::size_t) {
        return MatrixCtx{nb::cast<bool>(p[0]), tolerance_or<S>(p[1], constants<S>::orthonormality_tolerance)};
      },
      [](const MatrixCtx& ctx, const auto& in, const auto& out) {
        const typename G::MatrixType Mx = read<S, M, M>(in[0]);
        store(ctx.project ? from_matrix_projected<G>(Mx, ctx.tol) : G::from_matrix(Mx, ctx.tol), out[0]);
      },
      no_jacobians);
}

// ---- uncertainty propagation of every group (geometry/uncertainty.hpp, docs/uncertainty.md) ----
// Means and covariances (..., DoF, DoF) in, the propagated mean and covariance out; params (left,):
// the side of every perturbation, right (False) or left (True). The core checks the covariances
// (finite, symmetric, positive semidefinite) and its message names the failing batch index.
template <class G>
void uncertainty_operations(Registry<G>& r) {
  using R = Registry<G>;
  using S = typename G::Scalar;
  constexpr int DoF = R::DoF, Dim = R::Dim;
  using Cov = TangentCovariance<G>;
  using PointCov = Eigen::Matrix<S, Dim, Dim>;
  const auto cov = [](const S* p) { return Cov(read<S, DoF, DoF>(p)); };
  const auto side_of = [](nb::handle p, std::size_t) {
    return nb::cast<bool>(p[0]) ? Perturbation::left : Perturbation::right;
  };
  const auto element_out = [](const UncertainElement<G>& u, const auto& out) {
    store(u.mean, out[0]);
    write(u.covariance, out[1]);
  };
  const OperandSpec ca = R::jacobian("`cov_a`"), cb = R::jacobian("`cov_b`"), cross = R::jacobian("`cross`");
  const OperandSpec out_cov = R::jacobian("out_cov");

  r.template op<2, 1, true>(
      {"convert_covariance", {R::group("x"), R::jacobian("`cov`")}, {R::jacobian("out")}, {}, {"left"}}, side_of,
      [cov](Perturbation to, const auto& in, const auto& out) {
        const G X = load<G>(in[0]);
        write(to == Perturbation::left ? covariance_right_to_left(X, cov(in[1]))
                                       : covariance_left_to_right(X, cov(in[1])),
              out[0]);
      },
      no_jacobians);
  r.template op<4, 2, true>(
      {"propagate_compose", {R::group("a"), ca, R::group("b"), cb}, {R::group("out"), out_cov}, {}, {"left"}}, side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_compose(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), side), out);
      },
      no_jacobians);
  r.template op<5, 2, true>(
      {"propagate_compose_correlated",
       {R::group("a"), ca, R::group("b"), cb, cross},
       {R::group("out"), out_cov},
       {},
       {"left"}},
      side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_compose(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), cov(in[4]), side), out);
      },
      no_jacobians);
  r.template op<4, 2, true>(
      {"propagate_compose_fourth_order",
       {R::group("a"), ca, R::group("b"), cb},
       {R::group("out"), out_cov},
       {},
       {"left"}},
      side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_compose_fourth_order(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), side), out);
      },
      no_jacobians);
  r.template op<2, 1, true>(
      {"compound_covariance_fourth_order", {R::jacobian("`cov_u`"), R::jacobian("`cov_v`")}, {R::jacobian("out")}},
      no_params,
      [cov](const auto&, const auto& in, const auto& out) {
        write(compound_covariance_fourth_order<G>(cov(in[0]), cov(in[1])), out[0]);
      },
      no_jacobians);
  r.template op<2, 2, true>(
      {"propagate_inverse", {R::group("x"), R::jacobian("`cov`")}, {R::group("out"), out_cov}, {}, {"left"}}, side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_inverse(load<G>(in[0]), cov(in[1]), side), out);
      },
      no_jacobians);
  r.template op<4, 2, true>(
      {"propagate_between", {R::group("a"), ca, R::group("b"), cb}, {R::group("out"), out_cov}, {}, {"left"}}, side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_between(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), side), out);
      },
      no_jacobians);
  r.template op<5, 2, true>(
      {"propagate_between_correlated",
       {R::group("a"), ca, R::group("b"), cb, cross},
       {R::group("out"), out_cov},
       {},
       {"left"}},
      side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_between(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), cov(in[4]), side), out);
      },
      no_jacobians);
  r.template op<4, 2, true>(
      {"propagate_act",
       {R::group("x"), R::jacobian("`cov_x`"), R::value("`points`", {Dim}), R::value("`cov_points`", {Dim, Dim})},
       {R::point("out"), R::value("out_cov", {Dim, Dim})},
       {},
       {"left"}},
      side_of,
      [cov](Perturbation side, const auto& in, const auto& out) {
        const auto q = propagate_act(load<G>(in[0]), cov(in[1]), typename G::Point(read<S, Dim, 1>(in[2])),
                                     PointCov(read<S, Dim, Dim>(in[3])), side);
        write(q.mean, out[0]), write(q.covariance, out[1]);
      },
      no_jacobians);
  r.template op<2, 2, true>(
      {"propagate_exp", {R::tangent("`tau`"), R::jacobian("`cov_tau`")}, {R::group("out"), out_cov}, {}, {"left"}},
      side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_exp<G>(typename G::Tangent(read<S, DoF, 1>(in[0])), cov(in[1]), side), out);
      },
      no_jacobians);
  r.template op<2, 2, true>(
      {"propagate_log", {R::group("x"), R::jacobian("`cov`")}, {R::tangent("out"), out_cov}, {}, {"left"}}, side_of,
      [cov](Perturbation side, const auto& in, const auto& out) {
        const auto t = propagate_log(load<G>(in[0]), cov(in[1]), side);
        write(t.mean, out[0]), write(t.covariance, out[1]);
      },
      no_jacobians);
  r.template op<5, 2, true>(
      {"propagate_interpolate",
       {R::group("a"), ca, R::group("b"), cb, R::scalar("`t`")},
       {R::group("out"), out_cov},
       {},
       {"left"}},
      side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(propagate_interpolate(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), *in[4], side), out);
      },
      no_jacobians);
  r.template op<6, 2, true>(
      {"propagate_interpolate_correlated",
       {R::group("a"), ca, R::group("b"), cb, R::scalar("`t`"), cross},
       {R::group("out"), out_cov},
       {},
       {"left"}},
      side_of,
      [cov, element_out](Perturbation side, const auto& in, const auto& out) {
        element_out(
            propagate_interpolate(load<G>(in[0]), cov(in[1]), load<G>(in[2]), cov(in[3]), *in[4], cov(in[5]), side),
            out);
      },
      no_jacobians);
}

// The metadata of a group and its Lie-group operations for double and float, then `extras`
// (called with the Registry of each scalar) for the group's own operations.
template <template <class> class Group, class Extras>
void register_group(nb::module_& m, const char* name, std::vector<std::string> parameter_names, Extras extras) {
  GroupTable table;
  using I = GroupInfo<Group<double>>;
  table.name = name;
  table.parameters = I::P, table.tangent = I::DoF, table.point = I::Dim, table.matrix = I::M;
  table.translation = ParameterRules<Group<double>>::T;
  table.parameter_names = std::move(parameter_names);
  if (static_cast<int>(table.parameter_names.size()) != I::P)
    throw std::logic_error(std::string("kinema._kinema: ") + name + ": one parameter name per parameter");
  {
    Registry<Group<double>> r(table);
    lie_group_operations(r);
    uncertainty_operations(r);
    extras(r);
  }
  {
    Registry<Group<float>> r(table);
    lie_group_operations(r);
    uncertainty_operations(r);
    extras(r);
  }
  publish_group(m, table);
}

template <template <class> class Group>
void register_group(nb::module_& m, const char* name, std::vector<std::string> parameter_names) {
  register_group<Group>(m, name, std::move(parameter_names), [](auto&) {});
}

}  // namespace kinema::python
