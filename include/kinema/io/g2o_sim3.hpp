// Reading and writing Sim(3) pose graphs in g2o's text format (docs/pose-graph.md, "Sim(3) graphs").
//
// g2o has no VERTEX_SIM3:QUAT / EDGE_SIM3:QUAT records. Its Sim(3) types (types_seven_dof_expmap,
// after Strasdat, Montiel & Davison, "Scale drift-aware large scale monocular SLAM", RSS 2010)
// store an element as its exponential coordinates:
//   VERTEX_SIM3:EXPMAP id  w1 w2 w3  u1 u2 u3  sigma  [fx fy cx cy]
//   EDGE_SIM3:EXPMAP   i j w1 w2 w3  u1 u2 u3  sigma  I11 I12 .. I17 I22 .. I77   (28 numbers)
//   FIX                id [id ...]
// - The 7-vector is v = (ω, υ, σ): rotation vector first, then the translation part, then the
//   log-scale, with g2o's exponential Exp(v) = (Exp(ω), W υ, e^σ), W = ∫₀¹ e^{σu} Exp(uω) du: the
//   group exponential, the same map as kinema's Sim3::exp with the tangent reordered. kinema's
//   tangent is τ = (ρ, θ, σ) (docs/conventions.md), so τ = (υ, ω, σ) and v = (θ, ρ, σ).
// - A vertex's vector is the log of the camera-to-world element (g2o's vertex estimate is its
//   inverse, world-to-camera): the pose T_i of vertex i in the world, kinema's convention. The four
//   numbers after it are the camera parameters g2o's vertex carries (focal lengths, principal
//   point); a pose graph does not use them: they are optional, kept and written back.
// - An edge's vector is the log of the relative pose Z_ij = T_i⁻¹ · T_j (g2o's measurement is its
//   inverse), and g2o's error, Log(Z⁻¹ · T_i⁻¹ · T_j) in g2o's order, is kinema's residual of
//   ceres/residuals.hpp's RelativeSim3Cost up to the order of its entries. The information matrix
//   (upper triangle, row-major) is given in g2o's order (ω, υ, σ) and stored here permuted to
//   kinema's (ρ, θ, σ): Ω_kinema = P Ω_g2o Pᵀ with τ = P v.
// Errors are kinema::io::ParseError naming the file, the line and the field (io/parse.hpp); SE(3),
// SE(2) and Sim(3) records in one file are an error. The graph is returned only when the whole
// file parsed.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "kinema/groups/sim3.hpp"
#include "kinema/io/g2o.hpp"
#include "kinema/io/parse.hpp"

namespace kinema::io {

using Matrix7d = Eigen::Matrix<double, 7, 7>;
using Vector7d = Eigen::Matrix<double, 7, 1>;

// kinema's tangent index k holds g2o's entry kSim3G2oIndex[k]: τ = (ρ, θ, σ) = (v₃..₅, v₀..₂, v₆).
inline constexpr std::array<int, 7> kSim3G2oIndex{3, 4, 5, 0, 1, 2, 6};

// g2o's (ω, υ, σ) → kinema's (ρ, θ, σ), and back.
inline Vector7d sim3_tangent_from_g2o(const Vector7d& v) {
  Vector7d tau;
  for (int k = 0; k < 7; ++k) tau(k) = v(kSim3G2oIndex[k]);
  return tau;
}
inline Vector7d sim3_tangent_to_g2o(const Vector7d& tau) {
  Vector7d v;
  for (int k = 0; k < 7; ++k) v(kSim3G2oIndex[k]) = tau(k);
  return v;
}
// An information (or covariance) matrix of a g2o tangent, in kinema's order: P Ω Pᵀ; and back.
inline Matrix7d sim3_information_from_g2o(const Matrix7d& omega) {
  Matrix7d out;
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) out(r, c) = omega(kSim3G2oIndex[r], kSim3G2oIndex[c]);
  return out;
}
inline Matrix7d sim3_information_to_g2o(const Matrix7d& omega) {
  Matrix7d out;
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) out(kSim3G2oIndex[r], kSim3G2oIndex[c]) = omega(r, c);
  return out;
}

struct G2oSim3Vertex {
  int id = 0;
  Sim3d pose;  // T_i: camera to world
  // g2o's camera parameters of the vertex (fx fy cx cy), unused by a pose graph; g2o's defaults.
  Eigen::Vector4d camera{1, 1, 0, 0};
};

struct G2oSim3Edge {
  int from = 0;                                 // i
  int to = 0;                                   // j
  Sim3d measurement;                            // Z_ij = T_i⁻¹ · T_j
  Matrix7d information = Matrix7d::Identity();  // in kinema's tangent order (ρ, θ, σ)
  int line = 0;                                 // where it was read (0 if built in memory)
};

struct Sim3PoseGraph {
  std::vector<G2oSim3Vertex> vertices;    // in file order
  std::vector<G2oSim3Edge> edges;         // in file order
  std::set<int> fixed;                    // ids named by FIX records
  std::unordered_map<int, int> index_of;  // id -> position in `vertices`
  bool vertex_values_given = true;        // false: read from a file of edges only (identity poses)

  // Rebuilds index_of from vertices; throws std::invalid_argument on a duplicate id.
  void reindex() {
    index_of.clear();
    for (int k = 0; k < static_cast<int>(vertices.size()); ++k)
      if (!index_of.emplace(vertices[k].id, k).second)
        throw std::invalid_argument("Sim3PoseGraph: duplicate vertex id " + std::to_string(vertices[k].id));
  }
};

inline bool is_g2o_sim3_record(const std::string& tag) {
  return tag == "VERTEX_SIM3:EXPMAP" || tag == "EDGE_SIM3:EXPMAP";
}

namespace detail {

// The element Exp(v) of a g2o 7-vector, or a ParseError when it is not a finite similarity (a
// log-scale beyond ±709 overflows e^σ, an angle beyond about 1e154 its square).
inline Sim3d sim3_from_g2o_fields(LineReader& r) {
  const Vector7d v = r.vector({"w1", "w2", "w3", "u1", "u2", "u3", "sigma"});
  const Sim3d S = Sim3d::exp(sim3_tangent_from_g2o(v));
  if (!(S.scale() > 0) || !S.storage().allFinite()) {
    std::ostringstream os;
    os.precision(17);
    os << "the exponential of (w u sigma) = (" << v.transpose()
       << ") is not a finite similarity (scale e^sigma = " << std::exp(v(6)) << ")";
    r.fail("sigma", os.str());
  }
  return S;
}

}  // namespace detail

// Parses a g2o file of VERTEX_SIM3:EXPMAP / EDGE_SIM3:EXPMAP / FIX records; `file` is the name
// used in error messages. A file of edges only is a graph too, as for parse_g2o: its vertices are
// the ids its edges name, ascending, at the identity, with vertex_values_given false.
inline Sim3PoseGraph parse_g2o_sim3(std::istream& input, const std::string& file) {
  Sim3PoseGraph g;
  detail::G2oRecordLoop loop(file);
  loop.read(input, [&](detail::LineReader& r) {
    const std::string& tag = r.record;
    if (tag == "VERTEX_SIM3:EXPMAP") {
      G2oSim3Vertex v;
      v.id = r.integer("id");
      v.pose = detail::sim3_from_g2o_fields(r);
      std::vector<std::string> rest;
      for (std::string tok; r.in >> tok;) rest.push_back(tok);
      if (rest.size() == 4) {
        const char* names[4] = {"fx", "fy", "cx", "cy"};
        for (int k = 0; k < 4; ++k)
          v.camera(k) = detail::parse_finite_number(rest[k], file, r.line, tag + " " + names[k]);
      } else if (!rest.empty()) {
        r.fail("", "expected 7 numbers, optionally followed by the 4 camera parameters fx fy cx cy, got " +
                       std::to_string(7 + rest.size()) + " numbers after the id");
      }
      loop.add_vertex(v.id, r);
      g.vertices.push_back(v);
    } else if (tag == "EDGE_SIM3:EXPMAP") {
      G2oSim3Edge e;
      e.from = r.integer("i");
      e.to = r.integer("j");
      e.measurement = detail::sim3_from_g2o_fields(r);
      e.information = sim3_information_from_g2o(r.upper_triangle<7>());
      r.expect_end();
      loop.check_edge(e, r);
      g.edges.push_back(e);
    } else if (tag == "VERTEX_SE3:QUAT" || tag == "EDGE_SE3:QUAT" || tag == "VERTEX_SE2" || tag == "EDGE_SE2") {
      throw ParseError(file, r.line, "",
                       tag +
                           " is not a Sim(3) record but the file has VERTEX_SIM3:EXPMAP/EDGE_SIM3:EXPMAP records; "
                           "one graph per file");
    } else {
      throw ParseError(file, r.line, "",
                       "unknown record type '" + tag + "' (expected VERTEX_SIM3:EXPMAP, EDGE_SIM3:EXPMAP or FIX)");
    }
  });
  if (g.edges.empty() && g.vertices.empty())
    throw ParseError(file, ParseError::kEndOfFile, "",
                     "no VERTEX_SIM3:EXPMAP or EDGE_SIM3:EXPMAP records: not a Sim(3) pose graph");
  loop.finish(g, "EDGE_SIM3:EXPMAP");
  return g;
}

inline Sim3PoseGraph read_g2o_sim3(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "", "cannot open file for reading");
  return parse_g2o_sim3(in, path);
}

// Whether the first record of a g2o file (skipping blank lines, comments and FIX) is a Sim(3)
// record: which reader a program should use. False for a file that cannot be opened (read_g2o
// then says so).
inline bool is_g2o_sim3_file(const std::string& path) {
  std::ifstream in(path);
  for (std::string text; std::getline(in, text);) {
    std::istringstream probe(text);
    std::string tag;
    if (!(probe >> tag) || tag[0] == '#' || tag == "FIX") continue;
    return is_g2o_sim3_record(tag);
  }
  return false;
}

// Writes a Sim(3) graph in g2o's records with 17 significant digits: the elements as their
// exponential coordinates in g2o's order, the information in g2o's order. (Reading it back gives
// the elements to the accuracy of Exp(Log(X)), about 1e-15 relative, not bit for bit.)
inline void write_g2o_sim3(std::ostream& os, const Sim3PoseGraph& g) {
  os << std::setprecision(17);
  auto put = [&os](const Sim3d& S) {
    const Vector7d v = sim3_tangent_to_g2o(S.log());
    for (int k = 0; k < 7; ++k) os << ' ' << v(k);
  };
  for (const auto& v : g.vertices) {
    os << "VERTEX_SIM3:EXPMAP " << v.id;
    put(v.pose);
    for (int k = 0; k < 4; ++k) os << ' ' << v.camera(k);
    os << '\n';
  }
  for (const auto& e : g.edges) {
    os << "EDGE_SIM3:EXPMAP " << e.from << ' ' << e.to;
    put(e.measurement);
    const Matrix7d info = sim3_information_to_g2o(e.information);
    for (int r = 0; r < 7; ++r)
      for (int c = r; c < 7; ++c) os << ' ' << info(r, c);
    os << '\n';
  }
  if (!g.fixed.empty()) {
    os << "FIX";
    for (int id : g.fixed) os << ' ' << id;
    os << '\n';
  }
}

inline void write_g2o_sim3(const std::string& path, const Sim3PoseGraph& g) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open file for writing");
  write_g2o_sim3(out, g);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace kinema::io
