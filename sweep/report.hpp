#pragma once
// Text tables for the CLI: aligned, Markdown, CSV; and the Figure 10-style table of a campaign.
#include <optional>
#include <string>
#include <vector>

#include "db/curve.hpp"
#include "db/store.hpp"
#include "sweep/resolver.hpp"

namespace froth::sweep {

struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string format_aligned(const TextTable& table);
std::string format_markdown(const TextTable& table);
std::string format_csv(const TextTable& table);

// A query's rows: NULL shows as `NULL` (aligned) or empty (CSV); JSON keeps types and null.
TextTable query_table(const db::QueryResult& result, const std::string& null_text);
std::string query_json(const db::QueryResult& result);

// One row per x, one column per curve (eta_r ± stderr, `failed`, `pending` or `—`), then c1, c2,
// the rms residual and how each curve was fitted.
TextTable figure_table(const std::vector<db::Curve>& curves, const std::string& x_path);
Json figure_json(const std::string& campaign, const std::string& x_path, const std::vector<db::Curve>& curves);

}  // namespace froth::sweep
