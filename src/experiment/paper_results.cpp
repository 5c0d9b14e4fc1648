#include "scooter/experiment/paper_results.hpp"

#include <cstdio>

namespace scooter::experiment::paper {

std::string Count::text() const {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f%% (%d/%d)", 100 * value(), successes, trials);
  return b;
}

}  // namespace scooter::experiment::paper
