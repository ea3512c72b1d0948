#include "sweep/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace froth::sweep {
namespace {

// Display width: code points, so `±` and `—` count once.
std::size_t width(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string pad(const std::string& text, std::size_t to) { return text + std::string(to - std::min(to, width(text)), ' '); }

std::vector<std::size_t> column_widths(const TextTable& table) {
  std::vector<std::size_t> widths(table.header.size(), 0);
  for (std::size_t c = 0; c < table.header.size(); ++c) widths[c] = std::max<std::size_t>(width(table.header[c]), 3);
  for (const auto& row : table.rows)
    for (std::size_t c = 0; c < row.size() && c < widths.size(); ++c) widths[c] = std::max(widths[c], width(row[c]));
  return widths;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string number(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string last_component(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string cell_text(const db::CurvePoint& point) {
  if (!point.eta_r) {
    if (point.replicas_failed > 0) return "failed";
    return point.replicas > 0 ? "pending" : "—";
  }
  std::string text = number("%.4f", *point.eta_r);
  if (point.eta_r_stderr) text.append(" ± ").append(number("%.2g", *point.eta_r_stderr));
  const int missing = point.replicas - point.replicas_done;
  if (point.replicas_failed > 0) text.append(" (").append(std::to_string(point.replicas_failed)).append(" failed)");
  else if (missing > 0) text.append(" (").append(std::to_string(missing)).append(" pending)");
  if (point.replicas_drifting > 0 && point.drift_relative_change)
  {
    const double percent = 100 * *point.drift_relative_change;
    text.append(" drifting ").append(number(std::abs(percent) < 9.95 ? "%+.1f" : "%+.0f", percent)).append(" %");
  }
  return text;
}

Json optional_number(const std::optional<double>& value) { return value ? Json(*value) : Json(); }

}  // namespace

std::string format_aligned(const TextTable& table) {
  const auto widths = column_widths(table);
  std::string text;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < widths.size(); ++c) {
      const std::string cell = c < cells.size() ? cells[c] : std::string();
      if (c > 0) text += "  ";
      text += c + 1 < widths.size() ? pad(cell, widths[c]) : cell;
    }
    text += "\n";
  };
  line(table.header);
  std::vector<std::string> rule;
  for (const std::size_t w : widths) rule.push_back(std::string(w, '-'));
  line(rule);
  for (const auto& row : table.rows) line(row);
  return text;
}

std::string format_markdown(const TextTable& table) {
  const auto widths = column_widths(table);
  std::string text;
  auto line = [&](const std::vector<std::string>& cells) {
    text += "|";
    for (std::size_t c = 0; c < widths.size(); ++c)
      text.append(" ").append(pad(c < cells.size() ? cells[c] : std::string(), widths[c])).append(" |");
    text += "\n";
  };
  line(table.header);
  text += "|";
  for (const std::size_t w : widths) text += std::string(w + 2, '-') + "|";
  text += "\n";
  for (const auto& row : table.rows) line(row);
  return text;
}

std::string format_csv(const TextTable& table) {
  std::string text;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) text += ",";
      text += csv_field(cells[c]);
    }
    text += "\n";
  };
  line(table.header);
  for (const auto& row : table.rows) line(row);
  return text;
}

TextTable query_table(const db::QueryResult& result, const std::string& null_text) {
  TextTable table{result.columns, {}};
  for (const auto& row : result.rows) {
    std::vector<std::string> cells;
    for (const db::Cell& cell : row) cells.push_back(cell.text.value_or(null_text));
    table.rows.push_back(std::move(cells));
  }
  return table;
}

namespace {

Json cell_json(const db::Cell& cell) {
  if (cell.text && cell.is_number) {
    try {
      return Json::parse(*cell.text);
    } catch (const Json::exception&) {
      return *cell.text;
    }
  }
  return cell.text ? Json(*cell.text) : Json();
}

}  // namespace

QueryWriter::QueryWriter(std::ostream& out, Format format, std::size_t aligned_rows)
    : out_(out), format_(format), aligned_rows_(aligned_rows) {}

void QueryWriter::columns(const std::vector<std::string>& names) {
  columns_ = names;
  if (format_ == Format::csv) {
    out_ << format_csv({names, {}});
  } else if (format_ == Format::table) {
    held_.header = names;
  }
}

void QueryWriter::row(const std::vector<db::Cell>& cells) {
  if (format_ == Format::json) {
    Json object = Json::object();
    for (std::size_t c = 0; c < cells.size(); ++c) object[columns_[c]] = cell_json(cells[c]);
    // As `rows.dump(2)` would print it, one row at a time.
    std::string text = object.dump(2);
    std::string indented = "  ";
    for (const char ch : text) {
      indented += ch;
      if (ch == '\n') indented += "  ";
    }
    out_ << (rows_ == 0 ? "[\n" : ",\n") << indented;
  } else {
    std::vector<std::string> texts;
    for (const db::Cell& cell : cells) texts.push_back(cell.text.value_or(format_ == Format::csv ? "" : "NULL"));
    if (format_ == Format::csv) {
      TextTable line{{}, {texts}};
      std::string text = format_csv(line);
      out_ << text.substr(text.find('\n') + 1);
    } else if (widths_.empty()) {
      held_.rows.push_back(std::move(texts));
      if (held_.rows.size() >= aligned_rows_) flush_held();
    } else {
      print_aligned(texts);
    }
  }
  ++rows_;
  if (rows_ % 1024 == 0) out_.flush();
}

void QueryWriter::finish() {
  if (format_ == Format::json) out_ << (rows_ == 0 ? "[]\n" : "\n]\n");
  if (format_ == Format::table && widths_.empty()) flush_held();
  out_.flush();
}

void QueryWriter::flush_held() {
  widths_ = column_widths(held_);
  if (widths_.empty()) widths_.push_back(0);  // no columns: nothing to align, but the header is printed
  print_aligned(held_.header);
  std::vector<std::string> rule;
  for (std::size_t c = 0; c < held_.header.size(); ++c) rule.push_back(std::string(widths_[c], '-'));
  print_aligned(rule);
  for (const auto& cells : held_.rows) print_aligned(cells);
  held_.rows.clear();
}

void QueryWriter::print_aligned(const std::vector<std::string>& cells) {
  const std::size_t count = held_.header.size();
  for (std::size_t c = 0; c < count; ++c) {
    const std::string cell = c < cells.size() ? cells[c] : std::string();
    if (c > 0) out_ << "  ";
    out_ << (c + 1 < count ? pad(cell, widths_[c]) : cell);
  }
  out_ << "\n";
}

std::string query_json(const db::QueryResult& result) {
  Json rows = Json::array();
  for (const auto& row : result.rows) {
    Json object = Json::object();
    for (std::size_t c = 0; c < row.size(); ++c) {
      const db::Cell& cell = row[c];
      Json value;
      if (cell.text && cell.is_number) {
        try {
          value = Json::parse(*cell.text);
        } catch (const Json::exception&) {
          value = *cell.text;
        }
      } else if (cell.text) {
        value = *cell.text;
      }
      object[result.columns[c]] = value;
    }
    rows.push_back(std::move(object));
  }
  return rows.dump(2) + "\n";
}

TextTable figure_table(const std::vector<db::Curve>& curves, const std::string& x_path) {
  TextTable table;
  table.header.push_back(last_component(x_path));
  std::set<double> xs;
  for (const db::Curve& curve : curves) {
    table.header.push_back(curve.label);
    for (const db::CurvePoint& point : curve.points) xs.insert(point.x);
  }
  for (const double x : xs) {
    std::vector<std::string> row = {number("%g", x)};
    for (const db::Curve& curve : curves) {
      const auto point = std::find_if(curve.points.begin(), curve.points.end(),
                                      [x](const db::CurvePoint& p) { return p.x == x; });
      row.push_back(point == curve.points.end() ? "—" : cell_text(*point));
    }
    table.rows.push_back(std::move(row));
  }
  auto fit_row = [&](const std::string& name, auto field) {
    std::vector<std::string> row = {name};
    for (const db::Curve& curve : curves) row.push_back(curve.fit ? field(*curve.fit) : "—");
    table.rows.push_back(std::move(row));
  };
  fit_row("c1", [](const db::QuadraticFit& fit) { return number("%.4g", fit.c1); });
  fit_row("c2", [](const db::QuadraticFit& fit) { return number("%.4g", fit.c2); });
  fit_row("rms residual", [](const db::QuadraticFit& fit) { return number("%.2g", fit.rms_residual); });
  fit_row("fit", [](const db::QuadraticFit& fit) {
    return std::string(fit.weighted ? "weighted 1/stderr^2" : "unweighted") + ", " + std::to_string(fit.points) + " points";
  });
  return table;
}

Json figure_json(const std::string& campaign, const std::string& x_path, const std::vector<db::Curve>& curves) {
  Json json = {{"campaign", campaign}, {"x", x_path}, {"curves", Json::array()}};
  for (const db::Curve& curve : curves) {
    Json points = Json::array();
    for (const db::CurvePoint& point : curve.points)
      points.push_back({{"x", point.x},
                        {"eta_r", optional_number(point.eta_r)},
                        {"eta_r_stderr", optional_number(point.eta_r_stderr)},
                        {"replicas", point.replicas},
                        {"replicas_done", point.replicas_done},
                        {"replicas_failed", point.replicas_failed},
                        {"replicas_drifting", point.replicas_drifting},
                        {"drift_relative_change", optional_number(point.drift_relative_change)}});
    Json fit;
    if (curve.fit)
      fit = {{"c1", curve.fit->c1},
             {"c2", curve.fit->c2},
             {"rms_residual", curve.fit->rms_residual},
             {"weighted", curve.fit->weighted},
             {"points", curve.fit->points}};
    json["curves"].push_back({{"label", curve.label}, {"group_keys", curve.group_keys}, {"points", points}, {"fit", fit}});
  }
  return json;
}

}  // namespace froth::sweep
