// Reading and writing pose graphs in the g2o text format.
//
// Records understood (one per line; blank lines and lines starting with '#' are skipped):
//   VERTEX_SE3:QUAT id tx ty tz qx qy qz qw
//   EDGE_SE3:QUAT   i j tx ty tz qx qy qz qw  I11 I12 .. I16 I22 .. I66   (21 numbers)
//   VERTEX_SE2      id x y theta
//   EDGE_SE2        i j dx dy dtheta  I11 I12 I13 I22 I23 I33              (6 numbers)
//   FIX             id [id ...]
// (g2o's Sim(3) records, VERTEX_SIM3:EXPMAP / EDGE_SIM3:EXPMAP, are read by io/g2o_sim3.hpp.)
// The information matrix is given as its upper triangle, row-major, in g2o's order
// (translation, rotation) - the same order as kinema's tangent (ρ, θ), so no permutation is
// needed. The measurement of an edge i -> j is T_ij = T_i⁻¹ · T_j (the pose of j in the frame of i).
//
// Vertex ids need not be contiguous nor sorted; PoseGraph::index_of maps an id to its position.
// A file of edges only (SE-Sync's CSAIL, manhattan, ...) is a graph too: its vertices are the ids
// its edges name, in ascending order, with identity poses and PoseGraph::vertex_values_given
// false (the optimiser then computes its own start, docs/pose-graph.md). A file with vertex
// records must have one for every id an edge or FIX names.
// Malformed input (unknown record, missing or extra field, a field that is not a finite number,
// a quaternion far from unit norm, an edge or FIX naming an unknown vertex, duplicate vertex ids,
// 2-D and 3-D records in one file) throws kinema::io::ParseError naming the file, the line and the
// field. The graph is returned only when the whole file parsed: nothing is half-read into the
// caller's data.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "kinema/io/parse.hpp"

namespace kinema::io {

// Errors are kinema::io::ParseError (io/parse.hpp): "FILE:LINE: field 'RECORD NAME': PROBLEM".

// A pose as g2o stores it: 3-D translation + unit quaternion, or 2-D translation + angle.
template <int D>
struct G2oPose;
template <>
struct G2oPose<3> {
  static constexpr int DoF = 6;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
template <>
struct G2oPose<2> {
  static constexpr int DoF = 3;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  double theta = 0.0;
};

template <int D>
struct G2oVertex {
  int id = 0;
  G2oPose<D> pose;
};

template <int D>
struct G2oEdge {
  static constexpr int DoF = G2oPose<D>::DoF;
  int from = 0;            // i
  int to = 0;              // j
  G2oPose<D> measurement;  // T_ij = T_i⁻¹ · T_j
  Eigen::Matrix<double, DoF, DoF> information = Eigen::Matrix<double, DoF, DoF>::Identity();
  int line = 0;  // where it was read (0 if built in memory)
};

template <int D>
struct PoseGraph {
  std::vector<G2oVertex<D>> vertices;     // in file order
  std::vector<G2oEdge<D>> edges;          // in file order
  std::set<int> fixed;                    // ids named by FIX records
  std::unordered_map<int, int> index_of;  // id -> position in `vertices`
  bool vertex_values_given = true;        // false: read from a file of edges only (identity poses)

  // Rebuilds index_of from vertices; throws std::invalid_argument on a duplicate id.
  void reindex() {
    index_of.clear();
    for (int k = 0; k < static_cast<int>(vertices.size()); ++k)
      if (!index_of.emplace(vertices[k].id, k).second)
        throw std::invalid_argument("PoseGraph: duplicate vertex id " + std::to_string(vertices[k].id));
  }
};

// What a file held: a 2-D or a 3-D graph.
struct G2oFile {
  int dimension = 0;  // 2 or 3
  PoseGraph<2> graph2;
  PoseGraph<3> graph3;
};

namespace detail {

struct LineReader {
  const std::string& file;
  int line;
  std::string record;
  std::istringstream in;

  LineReader(const std::string& f, int l, const std::string& text, std::string rec)
      : file(f), line(l), record(std::move(rec)), in(text) {
    std::string tag;
    in >> tag;  // skip the record tag
  }

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw ParseError(file, line, record + " " + field, message);
  }

  std::string token(const std::string& field) {
    std::string tok;
    if (!(in >> tok)) fail(field, "missing (the line ends early)");
    return tok;
  }

  double number(const std::string& field) {
    return parse_finite_number(token(field), file, line, record + " " + field);
  }

  int integer(const std::string& field) { return integer_from(token(field), field); }

  int integer_from(const std::string& tok, const std::string& field) const {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(tok.c_str(), &end, 10);
    if (end == tok.c_str() || *end != '\0') fail(field, "expected an integer vertex id, got '" + tok + "'");
    if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(field, "vertex id '" + tok + "' is out of range");
    return static_cast<int>(v);
  }

  void expect_end() {
    std::string tok;
    if (in >> tok) fail("", "unexpected extra field '" + tok + "' after the last expected field");
  }

  // Reads the named fields in order (function arguments would be evaluated in any order).
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const char* const (&names)[N]) {
    Eigen::Matrix<double, N, 1> v;
    for (int k = 0; k < N; ++k) v(k) = number(names[k]);
    return v;
  }

  Eigen::Quaterniond quaternion() {
    const double x = number("qx"), y = number("qy"), z = number("qz"), w = number("qw");
    const Eigen::Quaterniond q(w, x, y, z);
    const double n = q.norm();
    // g2o files print quaternions with a few digits; accept rounding, reject non-rotations.
    if (std::abs(n - 1.0) > 1e-3) {
      std::ostringstream os;
      os.precision(17);
      os << "quaternion (qx qy qz qw) = (" << x << " " << y << " " << z << " " << w << ") has norm " << n
         << ", not 1 (tolerance 1e-3)";
      fail("qw", os.str());
    }
    return q.normalized();
  }

  template <int N>
  Eigen::Matrix<double, N, N> upper_triangle() {
    Eigen::Matrix<double, N, N> m;
    for (int r = 0; r < N; ++r)
      for (int c = r; c < N; ++c) {
        m(r, c) = number("I" + std::to_string(r + 1) + std::to_string(c + 1));
        m(c, r) = m(r, c);
      }
    return m;
  }
};

// What the g2o readers (parse_g2o here, parse_g2o_sim3 in io/g2o_sim3.hpp) share: the loop over the
// lines, which skips blank lines and comments and collects the FIX records; the vertex ids with
// the lines that define them; and the checks after the last record.
struct G2oRecordLoop {
  const std::string& file;
  std::vector<std::pair<int, int>> fix_ids;  // (id, line)
  std::unordered_map<int, int> vertex_line;  // id -> the line that defines it
  int line = 0;

  explicit G2oRecordLoop(const std::string& f) : file(f) {}

  // Calls record(r) with a LineReader r (r.record is the tag) for every record but FIX.
  template <class OnRecord>
  void read(std::istream& input, OnRecord&& record) {
    std::string text;
    while (std::getline(input, text)) {
      ++line;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      std::istringstream probe(text);
      std::string tag;
      if (!(probe >> tag) || tag[0] == '#') continue;
      LineReader r(file, line, text, tag);
      if (tag == "FIX") {
        fix_ids.emplace_back(r.integer("id"), line);
        for (std::string tok; r.in >> tok;) fix_ids.emplace_back(r.integer_from(tok, "id"), line);
      } else {
        record(r);
      }
    }
    if (input.bad()) throw ParseError(file, line, "", "read error");
  }

  // A vertex record's id, which no earlier line may define.
  void add_vertex(int id, const LineReader& r) {
    auto [it, inserted] = vertex_line.emplace(id, line);
    if (!inserted)
      r.fail("id", "duplicate vertex id " + std::to_string(id) + " (first defined on line " +
                       std::to_string(it->second) + ")");
  }
  // An edge record's ends, which must differ; the edge keeps its line for later messages.
  template <class Edge>
  void check_edge(Edge& e, const LineReader& r) const {
    if (e.from == e.to) r.fail("j", "edge connects vertex " + std::to_string(e.from) + " to itself");
    e.line = line;
  }

  // After the last record. A graph of edges only gets a vertex per id its edges name, ascending,
  // default-constructed (the identity), and vertex_values_given false. Every edge's ids must be
  // vertices (edge_record names the record in the message); then graph.reindex(), and the FIX ids,
  // which must be vertices too, go into graph.fixed.
  template <class Graph>
  void finish(Graph& graph, const std::string& edge_record) {
    if (vertex_line.empty()) {
      if (graph.edges.empty()) throw ParseError(file, ParseError::kEndOfFile, "", "no edge records: not a pose graph");
      std::set<int> ids;
      for (const auto& e : graph.edges) ids.insert({e.from, e.to});
      for (int id : ids) {
        typename decltype(graph.vertices)::value_type v;
        v.id = id;
        graph.vertices.push_back(v);
        vertex_line.emplace(id, 0);
      }
      graph.vertex_values_given = false;
    }
    for (const auto& e : graph.edges)
      for (auto [id, field] : {std::pair<int, const char*>{e.from, "i"}, {e.to, "j"}})
        if (!vertex_line.count(id))
          throw ParseError(file, e.line, edge_record + " " + field, "unknown vertex id " + std::to_string(id));
    graph.reindex();
    for (auto [id, l] : fix_ids) {
      if (!vertex_line.count(id)) throw ParseError(file, l, "FIX id", "unknown vertex id " + std::to_string(id));
      graph.fixed.insert(id);
    }
  }
};

}  // namespace detail

// Parses g2o text; `file` is the name used in error messages.
inline G2oFile parse_g2o(std::istream& input, const std::string& file) {
  G2oFile out;
  detail::G2oRecordLoop loop(file);
  auto set_dimension = [&](int d, const detail::LineReader& r) {
    if (out.dimension != 0 && out.dimension != d)
      throw ParseError(file, r.line, "",
                       r.record + " is a " + std::to_string(d) + "-D record but the file already has " +
                           std::to_string(out.dimension) + "-D records; one graph per file");
    out.dimension = d;
  };
  loop.read(input, [&](detail::LineReader& r) {
    const std::string& tag = r.record;
    if (tag == "VERTEX_SE3:QUAT") {
      set_dimension(3, r);
      G2oVertex<3> v;
      v.id = r.integer("id");
      v.pose.t = r.vector({"tx", "ty", "tz"});
      v.pose.q = r.quaternion();
      r.expect_end();
      loop.add_vertex(v.id, r);
      out.graph3.vertices.push_back(v);
    } else if (tag == "EDGE_SE3:QUAT") {
      set_dimension(3, r);
      G2oEdge<3> e;
      e.from = r.integer("i");
      e.to = r.integer("j");
      e.measurement.t = r.vector({"tx", "ty", "tz"});
      e.measurement.q = r.quaternion();
      e.information = r.upper_triangle<6>();
      r.expect_end();
      loop.check_edge(e, r);
      out.graph3.edges.push_back(e);
    } else if (tag == "VERTEX_SE2") {
      set_dimension(2, r);
      G2oVertex<2> v;
      v.id = r.integer("id");
      v.pose.t = r.vector({"x", "y"});
      v.pose.theta = r.number("theta");
      r.expect_end();
      loop.add_vertex(v.id, r);
      out.graph2.vertices.push_back(v);
    } else if (tag == "EDGE_SE2") {
      set_dimension(2, r);
      G2oEdge<2> e;
      e.from = r.integer("i");
      e.to = r.integer("j");
      e.measurement.t = r.vector({"dx", "dy"});
      e.measurement.theta = r.number("dtheta");
      e.information = r.upper_triangle<3>();
      r.expect_end();
      loop.check_edge(e, r);
      out.graph2.edges.push_back(e);
    } else if (tag == "VERTEX_SIM3:EXPMAP" || tag == "EDGE_SIM3:EXPMAP") {
      // g2o's Sim(3) records (io/g2o_sim3.hpp reads those graphs).
      throw ParseError(file, r.line, "",
                       tag +
                           " is a Sim(3) record: a Sim(3) graph is read by read_g2o_sim3 (io/g2o_sim3.hpp), and "
                           "SE(3)/SE(2) and Sim(3) records do not mix in one file");
    } else {
      throw ParseError(
          file, r.line, "",
          "unknown record type '" + tag + "' (expected VERTEX_SE3:QUAT, EDGE_SE3:QUAT, VERTEX_SE2, EDGE_SE2 or FIX)");
    }
  });
  if (out.dimension == 0)
    throw ParseError(file, ParseError::kEndOfFile, "",
                     "no VERTEX_SE3:QUAT, EDGE_SE3:QUAT, VERTEX_SE2 or EDGE_SE2 records: not a pose graph");
  if (out.dimension == 3)
    loop.finish(out.graph3, "EDGE_SE3:QUAT");
  else
    loop.finish(out.graph2, "EDGE_SE2");
  return out;
}

inline G2oFile read_g2o(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "", "cannot open file for reading");
  return parse_g2o(in, path);
}

// Writes a graph in g2o format with 17 significant digits (a lossless round trip). Every vertex
// is written, also for a graph read from a file of edges only (its values are then whatever the
// caller put there, e.g. the optimised poses).
template <int D>
void write_g2o(std::ostream& os, const PoseGraph<D>& g) {
  os << std::setprecision(17);
  for (const auto& v : g.vertices) {
    if constexpr (D == 3) {
      const auto& q = v.pose.q;
      os << "VERTEX_SE3:QUAT " << v.id << ' ' << v.pose.t.x() << ' ' << v.pose.t.y() << ' ' << v.pose.t.z() << ' '
         << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
    } else {
      os << "VERTEX_SE2 " << v.id << ' ' << v.pose.t.x() << ' ' << v.pose.t.y() << ' ' << v.pose.theta << '\n';
    }
  }
  for (const auto& e : g.edges) {
    const auto& m = e.measurement;
    if constexpr (D == 3) {
      os << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ' << m.t.x() << ' ' << m.t.y() << ' ' << m.t.z() << ' '
         << m.q.x() << ' ' << m.q.y() << ' ' << m.q.z() << ' ' << m.q.w();
    } else {
      os << "EDGE_SE2 " << e.from << ' ' << e.to << ' ' << m.t.x() << ' ' << m.t.y() << ' ' << m.theta;
    }
    for (int r = 0; r < e.DoF; ++r)
      for (int c = r; c < e.DoF; ++c) os << ' ' << e.information(r, c);
    os << '\n';
  }
  if (!g.fixed.empty()) {
    os << "FIX";
    for (int id : g.fixed) os << ' ' << id;
    os << '\n';
  }
}

template <int D>
void write_g2o(const std::string& path, const PoseGraph<D>& g) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open file for writing");
  write_g2o(out, g);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace kinema::io
