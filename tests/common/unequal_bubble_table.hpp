#pragma once
// The exact squeeze of two unequal shear-free bubbles (tests/reference/data/
// two_bubble_unequal_squeeze.csv, written by tests/reference/unequal_bubbles.py): beta = a2/a1,
// h/a1 and R_rel / (pi mu a1), isolated drags included.
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace froth::testing {

struct UnequalBubbleRow {
  double beta, h_over_a1, bubble_r_rel;
};

inline std::vector<UnequalBubbleRow> unequal_bubble_table() {
  const std::string path = std::string(FROTH_SOURCE_DIR) + "/tests/reference/data/two_bubble_unequal_squeeze.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + " is missing");
  std::vector<UnequalBubbleRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      if (line.rfind("beta,h_over_a1,bubble_R_rel", 0) != 0) throw std::runtime_error(path + ": unexpected header " + line);
      continue;
    }
    std::stringstream fields(line);
    std::string beta, h, r_rel;
    std::getline(fields, beta, ',');
    std::getline(fields, h, ',');
    std::getline(fields, r_rel, ',');
    rows.push_back({std::stod(beta), std::stod(h), std::stod(r_rel)});
  }
  return rows;
}

}  // namespace froth::testing
