#pragma once
// The paper's tables from a results directory (DESIGN §5). The regression gate is in
// regression.hpp, the statistics in statistics.hpp, the paper's numbers in paper_results.hpp.

#include <filesystem>
#include <string>
#include <vector>

#include "scooter/experiment/attempt_line.hpp"

namespace scooter::experiment {

/// The attempts of a results directory (DIR/attempts.jsonl, or the file itself), all of one
/// protocol. Throws std::runtime_error naming the file and line for unreadable results, and for
/// a file without attempts or with several protocols' lines.
std::vector<AttemptLine> readRun(const std::filesystem::path& dir);

/// The paper's tables from DIR/attempts.jsonl, by the protocol its lines name: isolation (8.1)
/// gives Tables 1 and 2 (table1.csv, table2.csv), insitu (8.2) Tables 3 and 4, pnp (8.3) Tables
/// 5 and 6, selection (8.4) Table 7 (table7.csv); each also writes tables.md and rates.png (the
/// rates with their intervals beside the paper's) into DIR and returns the Markdown.
std::string writeReport(const std::filesystem::path& dir);

}  // namespace scooter::experiment
