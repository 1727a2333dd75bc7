// Reader of Xface's .fdp XML (feature points, FAPU, FAP influences of a face model).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "fap/fapu.h"

namespace fapmuscle {

struct FdpInfluence {
  int fap = 0;  ///< 1-based FAP number (the file stores Xface's 0-based index)
  std::string type;
  double weight = 0;
};

/// One <fdp> element: a feature point on a mesh of the model.
struct FdpPoint {
  std::string name;                ///< FDP id, e.g. "2.1"
  std::string mesh;                ///< the `affects` attribute: the submesh the point lies on
  long long index = 0;             ///< vertex index of the point on that mesh
  std::vector<long long> indices;  ///< vertices its FAPs move
  std::vector<FdpInfluence> influences;
};

struct FdpFile {
  std::string version;                  ///< <file version>
  FapuValues fapu;                      ///< size of one unit: fapu0 / 1024, AU = 1e-5
  std::map<std::string, double> fapu0;  ///< the file's distances (ENS0, ES0, IRISD0, MNS0, MW0)
  std::string skin_mesh;                ///< the mesh most points lie on
  std::vector<FdpPoint> points;         ///< in file order
  std::array<double, 3> translation{};  ///< <translation x y z>, 0 when absent
  std::array<double, 4> rotation{};     ///< <rotation axis_angle axis_x axis_y axis_z>
};

/// Parses .fdp text; `file` names it in errors. Throws FapFormatError("file:line: reason") for
/// malformed XML, a missing <fapu> or one of its five units, non-numeric values or indices.
FdpFile read_fdp_text(const std::string& text, const std::string& file = "<fdp>");

/// Reads a .fdp file (FapIoError when it cannot be read).
FdpFile read_fdp_file(const std::string& path);

}  // namespace fapmuscle
