#include "rig/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rig/polygon_check.h"

namespace fapmuscle {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string edge_name(int a, int b) {
  return "edge between vertices " + std::to_string(a) + " and " + std::to_string(b);
}

// One polygon side, for finding shared edges by sorting instead of hashing (deterministic).
struct Side {
  std::uint64_t key;  // (min << 32) | max
  int poly;
  bool forward;  // a < b along the polygon's winding
};

void check_mesh(const SkinMesh& mesh) {
  const int n = static_cast<int>(mesh.rest.rows());
  for (int v = 0; v < n; ++v)
    if (!mesh.rest.row(v).allFinite())
      fail("skin vertex " + std::to_string(v) + " has a non-finite coordinate");
  check_polygons(mesh.polys, n);
}

// Unique undirected edges, after checking manifoldness, orientation and lengths.
std::vector<std::array<int, 2>> unique_edges(const SkinMesh& mesh) {
  std::vector<Side> sides;
  for (size_t p = 0; p < mesh.polys.size(); ++p) {
    const auto& poly = mesh.polys[p];
    for (size_t c = 0; c < poly.size(); ++c) {
      const std::uint32_t a = poly[c], b = poly[(c + 1) % poly.size()];
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      sides.push_back({key, static_cast<int>(p), a < b});
    }
  }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.key != y.key ? x.key < y.key : x.poly < y.poly;
  });

  double diagonal = 0;
  if (mesh.rest.rows() > 0)
    diagonal = (mesh.rest.colwise().maxCoeff() - mesh.rest.colwise().minCoeff()).norm();
  const double min_length = 1e-12 * diagonal;  // a zero-length edge, up to round-off
  std::vector<std::array<int, 2>> edges;
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    const int a = static_cast<int>(sides[i].key >> 32), b = static_cast<int>(sides[i].key);
    if (j - i > 2) {
      std::string users;
      for (size_t k = i; k < j; ++k) users += (k > i ? ", " : "") + std::to_string(sides[k].poly);
      fail("non-manifold " + edge_name(a, b) + ": shared by polygons " + users);
    }
    if (j - i == 2 && sides[i].forward == sides[i + 1].forward)
      fail("polygons " + std::to_string(sides[i].poly) + " and " +
           std::to_string(sides[i + 1].poly) + " run the " + edge_name(a, b) +
           " in the same direction (inconsistent orientation)");
    if ((mesh.rest.row(a) - mesh.rest.row(b)).norm() <= min_length)
      fail("zero-length " + edge_name(a, b) + " (polygon " + std::to_string(sides[i].poly) + ")");
    edges.push_back({a, b});
    i = j;
  }
  return edges;
}

// Symmetric CSR adjacency from an undirected pair list.
void build_adjacency(int n, const std::vector<std::array<int, 2>>& pairs, std::vector<int>& offset,
                     std::vector<int>& adjacent) {
  offset.assign(n + 1, 0);
  for (const auto& e : pairs) ++offset[e[0] + 1], ++offset[e[1] + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  adjacent.resize(offset[n]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (const auto& e : pairs) adjacent[fill[e[0]]++] = e[1], adjacent[fill[e[1]]++] = e[0];
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

MeshTopology::MeshTopology(const SkinMesh& mesh) {
  const int n = static_cast<int>(mesh.rest.rows());
  check_mesh(mesh);
  edges_ = unique_edges(mesh);
  polygon_count_ = static_cast<int>(mesh.polys.size());

  // Half-edge mesh. The checks above leave only non-manifold vertices for OpenMesh to reject.
  mesh_.reserve(n, edges_.size(), mesh.polys.size());
  for (int v = 0; v < n; ++v)
    mesh_.add_vertex(HalfEdgeMesh::Point(mesh.rest(v, 0), mesh.rest(v, 1), mesh.rest(v, 2)));
  std::vector<HalfEdgeMesh::VertexHandle> corners;
  for (size_t p = 0; p < mesh.polys.size(); ++p) {
    corners.clear();
    for (int v : mesh.polys[p]) corners.push_back(HalfEdgeMesh::VertexHandle(v));
    if (!mesh_.add_face(corners).is_valid()) {
      std::string list;
      for (int v : mesh.polys[p]) list += (list.empty() ? "" : ", ") + std::to_string(v);
      fail("polygon " + std::to_string(p) + " (vertices " + list +
           ") makes a non-manifold vertex: two surface sheets would meet at a single vertex");
    }
  }

  for (const auto& poly : mesh.polys)
    if (poly.size() == 4) {
      diagonals_.push_back({poly[0], poly[2]});
      diagonals_.push_back({poly[1], poly[3]});
    }
  build_adjacency(n, edges_, neighbour_offset_, neighbours_);
  build_adjacency(n, diagonals_, diagonal_offset_, diagonal_nb_);

  // Boundary loops: follow boundary half-edges around each hole.
  boundary_.assign(n, 0);
  std::vector<char> seen(mesh_.n_halfedges(), 0);
  for (auto h : mesh_.halfedges()) {
    if (!mesh_.is_boundary(h) || seen[h.idx()]) continue;
    std::vector<int> loop;
    for (auto g = h; !seen[g.idx()]; g = mesh_.next_halfedge_handle(g)) {
      seen[g.idx()] = 1;
      const int v = mesh_.from_vertex_handle(g).idx();
      loop.push_back(v);
      boundary_[v] = 1;
    }
    boundary_loops_.push_back(std::move(loop));
  }

  // Connected components by union-find, numbered in order of their lowest vertex.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& e : edges_) {
    const int a = find_root(parent, e[0]), b = find_root(parent, e[1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  component_.assign(n, -1);
  std::vector<int> id_of_root(n, -1);
  for (int v = 0; v < n; ++v) {
    const int r = find_root(parent, v);
    if (id_of_root[r] < 0) id_of_root[r] = component_count_++;
    component_[v] = id_of_root[r];
  }
}

}  // namespace fapmuscle
