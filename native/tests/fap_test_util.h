// Helpers shared by the FAP tests: building .fap text line by line.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "fap/fap_table.h"

namespace fapmuscle::test {

/// A mask line with the given FAPs (1-based) set; 68 tokens, or 69 with Greta's spare slot.
inline std::string mask_line(std::initializer_list<int> faps, int tokens = kNumFaps) {
  std::vector<char> bits(tokens, '0');
  for (int f : faps) bits[f - 1] = '1';
  std::string s;
  for (int i = 0; i < tokens; ++i) {
    if (i) s += ' ';
    s += bits[i];
  }
  return s;
}

/// Every .fap file under ../shared/data/fap (empty when the data is absent).
inline std::vector<std::filesystem::path> shared_fap_files() {
  std::vector<std::filesystem::path> out;
  std::filesystem::path dir = std::filesystem::path(FAPMUSCLE_SHARED_DIR) / "data" / "fap";
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".fap") out.push_back(e.path());
  return out;
}

inline std::filesystem::path shared_path(const std::string& rel) {
  return std::filesystem::path(FAPMUSCLE_SHARED_DIR) / rel;
}

}  // namespace fapmuscle::test
