// Mesh topology of a skin: an OpenMesh half-edge mesh plus flat adjacency arrays for hot loops.
#pragma once

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <array>
#include <vector>

#include "rig/skin_solver.h"

namespace fapmuscle {

/// The half-edge mesh type. Vertex handle idx() == SkinMesh vertex index, face idx() == polygon.
using HalfEdgeMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

/// Validated connectivity of a SkinMesh. Construction checks the input and throws
/// std::invalid_argument naming the offending element: a polygon with fewer than 3 corners or a
/// repeated vertex, a vertex index out of range, a non-finite coordinate, a zero-length edge, an
/// edge shared by more than two polygons (non-manifold), two polygons using the same directed edge
/// (inconsistent orientation), or a polygon the half-edge mesh rejects (non-manifold vertex).
class MeshTopology {
 public:
  explicit MeshTopology(const SkinMesh& mesh);

  int vertex_count() const { return static_cast<int>(neighbour_offset_.size()) - 1; }
  int polygon_count() const { return polygon_count_; }

  /// Neighbours of v along mesh edges: neighbours_begin(v) .. neighbours_end(v).
  const int* neighbours_begin(int v) const { return neighbours_.data() + neighbour_offset_[v]; }
  const int* neighbours_end(int v) const { return neighbours_.data() + neighbour_offset_[v + 1]; }
  int valence(int v) const { return neighbour_offset_[v + 1] - neighbour_offset_[v]; }

  /// Undirected mesh edges, each once, (a, b) with a < b.
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  /// Both diagonals of every quad: (c0, c2) and (c1, c3). Triangles and n-gons (n > 4) have none.
  const std::vector<std::array<int, 2>>& quad_diagonals() const { return diagonals_; }
  /// Opposite corners of v across its quads: diagonal_begin(v) .. diagonal_end(v).
  const int* diagonal_begin(int v) const { return diagonal_nb_.data() + diagonal_offset_[v]; }
  const int* diagonal_end(int v) const { return diagonal_nb_.data() + diagonal_offset_[v + 1]; }
  /// Open boundary loops (mesh rim, mouth slit, eye openings), vertices in half-edge order.
  const std::vector<std::vector<int>>& boundary_loops() const { return boundary_loops_; }
  bool is_boundary(int v) const { return boundary_[v] != 0; }

  /// Connected component id per vertex (0 .. component_count()-1); isolated vertices get their own.
  const std::vector<int>& components() const { return component_; }
  int component_count() const { return component_count_; }

  /// The OpenMesh half-edge mesh (positions are the SkinMesh rest positions).
  const HalfEdgeMesh& halfedge_mesh() const { return mesh_; }

 private:
  HalfEdgeMesh mesh_;
  int polygon_count_ = 0;
  std::vector<int> neighbour_offset_, neighbours_;
  std::vector<std::array<int, 2>> edges_, diagonals_;
  std::vector<int> diagonal_offset_, diagonal_nb_;
  std::vector<std::vector<int>> boundary_loops_;
  std::vector<char> boundary_;
  std::vector<int> component_;
  int component_count_ = 0;
};

}  // namespace fapmuscle
