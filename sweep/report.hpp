#pragma once
// Text tables for the CLI: aligned, Markdown, CSV; and the Figure 10-style table of a campaign.
#include <cstddef>
#include <optional>
#include <ostream>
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

// Prints a query's answer as it is read (froth query): CSV and JSON row by row; the aligned table
// buffers the first `aligned_rows` rows to size its columns (a wider cell further down widens only
// its own line). Output equals query_table/query_json for answers shorter than that.
class QueryWriter {
 public:
  enum class Format { table, csv, json };
  QueryWriter(std::ostream& out, Format format, std::size_t aligned_rows = 1000);
  void columns(const std::vector<std::string>& names);
  void row(const std::vector<db::Cell>& cells);
  void finish();

 private:
  void flush_held();
  void print_aligned(const std::vector<std::string>& cells);
  std::ostream& out_;
  Format format_;
  std::size_t aligned_rows_;
  std::vector<std::string> columns_;
  TextTable held_;
  std::vector<std::size_t> widths_;
  std::size_t rows_ = 0;
};

// One row per x, one column per curve (eta_r ± stderr, `failed`, `pending` or `—`), then c1, c2,
// the rms residual and how each curve was fitted.
TextTable figure_table(const std::vector<db::Curve>& curves, const std::string& x_path);
Json figure_json(const std::string& campaign, const std::string& x_path, const std::vector<db::Curve>& curves);

}  // namespace froth::sweep
