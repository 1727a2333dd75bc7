// Procedural test meshes for the skin, topology and distance tests.
#pragma once

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "rig/skin_solver.h"

namespace fapmuscle::testing {

/// nx by ny vertices in the z = 0 plane, spacing h, quads (or each quad split into 2 triangles).
/// Vertex (i, j) has index j * nx + i.
inline SkinMesh grid(int nx, int ny, double h = 1.0, bool triangles = false) {
  SkinMesh m;
  m.rest.resize(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.rest.row(j * nx + i) << i * h, j * h, 0.0;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + 1 + nx, d = a + nx;
      if (triangles) {
        m.polys.push_back({a, b, c});
        m.polys.push_back({a, c, d});
      } else {
        m.polys.push_back({a, b, c, d});
      }
    }
  return m;
}

/// A quad grid with a closed-lips slit: along row j = ny / 2, for columns i0 < i < i1, the quads
/// above use their own copies of the row's vertices, so the two lips touch but are not connected.
/// Copies are appended after the grid's vertices; slit_copy(i) gives the copy of (i, ny / 2).
struct SlitGrid {
  SkinMesh mesh;
  int nx, ny, i0, i1;
  int below(int i) const { return (ny / 2) * nx + i; }
  int above(int i) const { return nx * ny + (i - i0 - 1); }
};

inline SlitGrid slit_grid(int nx, int ny, int i0, int i1) {
  SlitGrid s{grid(nx, ny), nx, ny, i0, i1};
  const int row = ny / 2, copies = i1 - i0 - 1;
  const int n = nx * ny;
  s.mesh.rest.conservativeResize(n + copies, 3);
  for (int i = i0 + 1; i < i1; ++i) s.mesh.rest.row(s.above(i)) = s.mesh.rest.row(s.below(i));
  for (auto& poly : s.mesh.polys) {
    // Quads whose lower edge lies on the slit row belong to the upper lip.
    const int lower_left = poly[0];
    if (lower_left / nx != row) continue;
    for (int& v : poly)
      if (v / nx == row && v % nx > i0 && v % nx < i1) v = s.above(v % nx);
  }
  return s;
}

/// An open cylinder of radius r along z: nu around, nv along, quads.
inline SkinMesh cylinder(int nu, int nv, double r = 1.0, double height = 2.0) {
  SkinMesh m;
  m.rest.resize(nu * nv, 3);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double t = 2 * M_PI * i / nu;
      m.rest.row(j * nu + i) << r * std::cos(t), r * std::sin(t), height * j / (nv - 1);
    }
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int i1 = (i + 1) % nu;
      m.polys.push_back({j * nu + i, j * nu + i1, (j + 1) * nu + i1, (j + 1) * nu + i});
    }
  return m;
}

/// A UV sphere: quads between the rings, triangle fans at the two poles (a mixed mesh).
inline SkinMesh uv_sphere(int nu, int nv, double r = 1.0) {
  SkinMesh m;
  const int rings = nv - 1;  // latitude rings without the poles
  m.rest.resize(nu * rings + 2, 3);
  for (int j = 0; j < rings; ++j) {
    const double phi = M_PI * (j + 1) / nv;
    for (int i = 0; i < nu; ++i) {
      const double t = 2 * M_PI * i / nu;
      m.rest.row(j * nu + i) << r * std::sin(phi) * std::cos(t), r * std::sin(phi) * std::sin(t),
          r * std::cos(phi);
    }
  }
  const int north = nu * rings, south = north + 1;
  m.rest.row(north) << 0, 0, r;
  m.rest.row(south) << 0, 0, -r;
  for (int i = 0; i < nu; ++i) {
    const int i1 = (i + 1) % nu;
    m.polys.push_back({north, i1, i});
    for (int j = 0; j + 1 < rings; ++j)
      m.polys.push_back({j * nu + i, j * nu + i1, (j + 1) * nu + i1, (j + 1) * nu + i});
    m.polys.push_back({south, (rings - 1) * nu + i, (rings - 1) * nu + i1});
  }
  return m;
}

/// Reads the vertices and faces of an OBJ file (indices may be v, v/t or v/t/n); false if absent.
inline bool read_obj(const std::string& path, SkinMesh& m) {
  std::ifstream in(path);
  if (!in) return false;
  std::vector<double> xyz;
  m.polys.clear();
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y, z;
      ls >> x >> y >> z;
      xyz.insert(xyz.end(), {x, -z, y});  // OBJ Y-up -> Blender axes
    } else if (tag == "f") {
      std::vector<int> poly;
      for (std::string corner; ls >> corner;) poly.push_back(std::stoi(corner) - 1);
      m.polys.push_back(poly);
    }
  }
  m.rest.resize(xyz.size() / 3, 3);
  for (size_t v = 0; v < xyz.size() / 3; ++v)
    m.rest.row(v) << xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2];
  return true;
}

inline std::string shared_dir() {
#ifdef FAPMUSCLE_SHARED_DIR
  return FAPMUSCLE_SHARED_DIR;
#else
  return "../shared";
#endif
}

}  // namespace fapmuscle::testing
