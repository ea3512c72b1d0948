#include "db/store.hpp"

#include <cmath>
#include <stdexcept>

namespace froth::db {
namespace {

// The JSON value at a dotted path, or nullptr.
const Json* find_path(const Json& root, const std::string& dotted) {
  const Json* node = &root;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t end = std::min(dotted.find('.', start), dotted.size());
    const std::string key = dotted.substr(start, end - start);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    start = end + 1;
  }
  return node;
}

// A finite number at the path, else none (NaN and absent values are stored as NULL).
std::optional<double> number_at(const Json& root, const std::string& dotted) {
  const Json* value = find_path(root, dotted);
  if (!value || !value->is_number()) return std::nullopt;
  const double number = value->get<double>();
  if (!std::isfinite(number)) return std::nullopt;
  return number;
}

std::optional<std::string> json_text_at(const Json& root, const std::string& dotted) {
  const Json* value = find_path(root, dotted);
  if (!value || value->is_null()) return std::nullopt;
  return value->dump();
}

std::optional<std::string> string_at(const Json& root, const std::string& dotted) {
  const Json* value = find_path(root, dotted);
  if (!value || !value->is_string()) return std::nullopt;
  return value->get<std::string>();
}

std::optional<int> optional_int(const Statement& row, int column) {
  if (row.is_null(column)) return std::nullopt;
  return static_cast<int>(row.integer(column));
}

void insert_results_row(const Database& database, const std::string& case_id, const Json& result) {
  auto insert = database.prepare(R"sql(
INSERT OR REPLACE INTO results (
  case_id, eta_r, eta_r_stderr, eta_r_solvent, eta_r_stresslet, eta_r_lubrication, eta_r_lj,
  eta_r_elastic, eta_r_repulsion, blocks, steps, strain, min_gap, overlaps, solver_iterations_mean,
  solver_iterations_max, solver_final_residual, wall_seconds, setup_seconds, cpu_seconds,
  active_terms, warnings, q6_mean, crystalline_fraction, g_eta_mean, engine_version, result,
  ingested_at)
VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20,
        ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28))sql");
  insert.bind(1, case_id);
  const char* numbers[] = {"eta_r",
                           "eta_r_stderr",
                           "eta_r_parts.solvent",
                           "eta_r_parts.stresslet",
                           "eta_r_parts.lubrication",
                           "eta_r_parts.lj",
                           "eta_r_parts.elastic",
                           "eta_r_parts.repulsion",
                           "blocks",
                           "steps",
                           "strain",
                           "min_gap"};
  int column = 2;
  for (const char* path : numbers) insert.bind(column++, number_at(result, path));
  insert.bind(column++, json_text_at(result, "overlaps"));
  for (const char* path : {"solver.iterations_mean", "solver.iterations_max", "solver.final_residual",
                           "wall_seconds", "setup_seconds", "cpu_seconds"})
    insert.bind(column++, number_at(result, path));
  insert.bind(column++, json_text_at(result, "active_terms"));
  insert.bind(column++, json_text_at(result, "warnings"));
  for (const char* path : {"q6_mean", "crystalline_fraction", "g_eta_mean"})
    insert.bind(column++, number_at(result, path));
  insert.bind(column++, string_at(result, "engine_version"));
  insert.bind(column++, result.dump());
  insert.bind(column++, unix_now());
  insert.run();
}

void replace_series(const Database& database, const std::string& case_id, const Json& result) {
  database.prepare("DELETE FROM series WHERE case_id = ?").bind(1, case_id).run();
  const Json* series = find_path(result, "series");
  if (!series || !series->is_array()) return;
  auto insert = database.prepare("INSERT INTO series (case_id, sample, strain, eta_r) VALUES (?, ?, ?, ?)");
  int sample = 0;
  for (const Json& point : *series) {
    if (!point.is_array() || point.size() < 2) continue;
    auto finite = [](const Json& value) -> std::optional<double> {
      if (!value.is_number() || !std::isfinite(value.get<double>())) return std::nullopt;
      return value.get<double>();
    };
    insert.bind(1, case_id).bind(2, sample++).bind(3, finite(point[0])).bind(4, finite(point[1]));
    insert.run();
    insert.reset();
  }
}

}  // namespace

std::string to_string(CaseStatus status) {
  switch (status) {
    case CaseStatus::queued: return "queued";
    case CaseStatus::running: return "running";
    case CaseStatus::done: return "done";
    case CaseStatus::failed: return "failed";
  }
  return "queued";
}

CaseStatus case_status_from_string(const std::string& text) {
  if (text == "queued") return CaseStatus::queued;
  if (text == "running") return CaseStatus::running;
  if (text == "done") return CaseStatus::done;
  if (text == "failed") return CaseStatus::failed;
  throw DbError("unknown case status '" + text + "'");
}

std::int64_t record_campaign(const Database& database, const CampaignRecord& campaign,
                             const std::vector<Membership>& members) {
  Transaction transaction(database);
  database
      .prepare(R"sql(
INSERT INTO campaigns (name, description, definition, fit_x, created_at) VALUES (?1, ?2, ?3, ?4, ?5)
ON CONFLICT (name) DO UPDATE SET description = ?2, definition = ?3, fit_x = ?4)sql")
      .bind(1, campaign.name)
      .bind(2, campaign.description)
      .bind(3, campaign.definition.dump())
      .bind(4, campaign.fit_x)
      .bind(5, unix_now())
      .run();
  const std::int64_t campaign_id = *find_campaign(database, campaign.name);
  database.prepare("DELETE FROM campaign_cases WHERE campaign_id = ?").bind(1, campaign_id).run();
  auto insert_case = database.prepare(
      "INSERT OR IGNORE INTO cases (case_id, resolved, status, queued_at) VALUES (?, ?, 'queued', ?)");
  auto insert_member = database.prepare(R"sql(
INSERT OR IGNORE INTO campaign_cases (campaign_id, case_id, position, sweep_index, replica, user_case)
VALUES (?, ?, ?, ?, ?, ?))sql");
  int position = 0;
  for (const Membership& member : members) {
    insert_case.bind(1, member.case_id).bind(2, member.resolved.dump()).bind(3, unix_now());
    insert_case.run();
    insert_case.reset();
    insert_member.bind(1, campaign_id)
        .bind(2, member.case_id)
        .bind(3, position++)
        .bind(4, member.sweep_index)
        .bind(5, member.replica)
        .bind(6, member.user_case.dump());
    insert_member.run();
    insert_member.reset();
  }
  transaction.commit();
  return campaign_id;
}

std::optional<std::int64_t> find_campaign(const Database& database, const std::string& name) {
  auto select = database.prepare("SELECT campaign_id FROM campaigns WHERE name = ?");
  select.bind(1, name);
  if (!select.step()) return std::nullopt;
  return select.integer(0);
}

std::optional<CampaignRecord> load_campaign(const Database& database, std::int64_t campaign_id) {
  auto select = database.prepare("SELECT name, description, definition, fit_x FROM campaigns WHERE campaign_id = ?");
  select.bind(1, campaign_id);
  if (!select.step()) return std::nullopt;
  return CampaignRecord{select.text(0), select.text(1), Json::parse(select.text(2)), select.optional_text(3)};
}

std::vector<std::string> campaign_names(const Database& database) {
  auto select = database.prepare("SELECT name FROM campaigns ORDER BY campaign_id");
  std::vector<std::string> names;
  while (select.step()) names.push_back(select.text(0));
  return names;
}

namespace {

// The columns of migration 2 (retries, the Slurm task) read as their defaults from a database still at
// schema 1: read-only commands (status, --dry-run) never migrate, and such a database has neither.
std::string case_state_columns(const Database& database) {
  return database.schema_version() >= 2 ? "c.case_id, c.status, c.attempts, c.retries, c.slurm_job_id, c.slurm_array_index"
                                        : "c.case_id, c.status, c.attempts, 0, NULL, NULL";
}

CaseState case_state_of(const Statement& row) {
  return {row.text(0), case_status_from_string(row.text(1)), static_cast<int>(row.integer(2)),
          static_cast<int>(row.integer(3)), row.optional_text(4), optional_int(row, 5)};
}

}  // namespace

std::vector<CaseState> campaign_case_states(const Database& database, std::int64_t campaign_id) {
  auto select = database.prepare("SELECT " + case_state_columns(database) + R"sql(
FROM campaign_cases m JOIN cases c USING (case_id) WHERE m.campaign_id = ? ORDER BY m.position)sql");
  select.bind(1, campaign_id);
  std::vector<CaseState> states;
  while (select.step()) states.push_back(case_state_of(select));
  return states;
}

std::optional<CaseState> case_state(const Database& database, const std::string& case_id) {
  auto select = database.prepare("SELECT " + case_state_columns(database) + " FROM cases c WHERE case_id = ?");
  select.bind(1, case_id);
  if (!select.step()) return std::nullopt;
  return case_state_of(select);
}

std::vector<SlurmTask> campaign_slurm_tasks(const Database& database, std::int64_t campaign_id) {
  if (database.schema_version() < 2) return {};  // before the Slurm backend: no case went to Slurm
  auto select = database.prepare(R"sql(
SELECT c.case_id, c.slurm_job_id, c.slurm_array_index FROM campaign_cases m JOIN cases c USING (case_id)
WHERE m.campaign_id = ? AND c.status = 'running' AND c.slurm_job_id IS NOT NULL
ORDER BY c.slurm_job_id, c.slurm_array_index)sql");
  select.bind(1, campaign_id);
  std::vector<SlurmTask> tasks;
  while (select.step())
    tasks.push_back({select.text(0), select.text(1), static_cast<int>(select.integer(2))});
  return tasks;
}

void mark_running(const Database& database, const std::string& case_id, const std::string& host) {
  Transaction transaction(database);
  database
      .prepare(R"sql(
UPDATE cases SET status = 'running', attempts = attempts + 1, host = ?2, started_at = ?3,
  finished_at = NULL WHERE case_id = ?1)sql")
      .bind(1, case_id)
      .bind(2, host)
      .bind(3, unix_now())
      .run();
  transaction.commit();
}

void mark_submitted(const Database& database, const std::vector<std::string>& case_ids,
                    const std::string& slurm_job_id) {
  Transaction transaction(database);
  auto update = database.prepare(R"sql(
UPDATE cases SET status = 'running', attempts = attempts + 1, host = NULL, started_at = ?2,
  finished_at = NULL, slurm_job_id = ?3, slurm_array_index = ?4 WHERE case_id = ?1)sql");
  int index = 0;
  for (const std::string& case_id : case_ids) {
    update.bind(1, case_id).bind(2, unix_now()).bind(3, slurm_job_id).bind(4, index++);
    update.run();
    update.reset();
  }
  transaction.commit();
}

namespace {

// Back to the queue, the Slurm task forgotten; `retries_used` (0 or 1) is added to the case's count.
void requeue(const Database& database, const std::string& case_id, const std::optional<std::string>& error,
             const std::optional<std::string>& exit_status, int retries_used) {
  Transaction transaction(database);
  database
      .prepare(R"sql(
UPDATE cases SET status = 'queued', queued_at = ?2, error = coalesce(?3, error),
  exit_status = coalesce(?4, exit_status), retries = retries + ?5, slurm_job_id = NULL,
  slurm_array_index = NULL WHERE case_id = ?1)sql")
      .bind(1, case_id)
      .bind(2, unix_now())
      .bind(3, error)
      .bind(4, exit_status)
      .bind(5, retries_used)
      .run();
  transaction.commit();
}

}  // namespace

void mark_queued(const Database& database, const std::string& case_id,
                 const std::optional<std::string>& error, const std::optional<std::string>& exit_status) {
  requeue(database, case_id, error, exit_status, 0);
}

void mark_retry(const Database& database, const std::string& case_id, const std::string& error,
                const std::string& exit_status) {
  requeue(database, case_id, error, exit_status, 1);
}

void reset_retries(const Database& database, const std::string& case_id) {
  database.prepare("UPDATE cases SET retries = 0 WHERE case_id = ?").bind(1, case_id).run();
}

void mark_failed(const Database& database, const std::string& case_id, const Failure& failure) {
  Transaction transaction(database);
  const std::optional<std::string> result =
      failure.result ? std::optional<std::string>(failure.result->dump()) : std::nullopt;
  database
      .prepare(R"sql(
UPDATE cases SET status = 'failed', error = ?2, exit_status = ?3, log_tail = ?4, failed_result = ?5,
  wall_seconds = ?6, finished_at = ?7 WHERE case_id = ?1)sql")
      .bind(1, case_id)
      .bind(2, failure.error)
      .bind(3, failure.exit_status)
      .bind(4, failure.log_tail)
      .bind(5, result)
      .bind(6, failure.wall_seconds)
      .bind(7, unix_now())
      .run();
  transaction.commit();
}

void ingest_result(const Database& database, const std::string& case_id, const Json& result,
                   double wall_seconds) {
  Transaction transaction(database);
  insert_results_row(database, case_id, result);
  replace_series(database, case_id, result);
  database
      .prepare(R"sql(
UPDATE cases SET status = 'done', error = NULL, exit_status = 'exit 0', log_tail = NULL,
  failed_result = NULL, wall_seconds = ?2, setup_seconds = ?3, cpu_seconds = ?4,
  engine_version = ?5, finished_at = ?6 WHERE case_id = ?1)sql")
      .bind(1, case_id)
      .bind(2, wall_seconds)
      .bind(3, number_at(result, "setup_seconds"))
      .bind(4, number_at(result, "cpu_seconds"))
      .bind(5, string_at(result, "engine_version"))
      .bind(6, unix_now())
      .run();
  transaction.commit();
}

void record_run_start(const Database& database, std::int64_t campaign_id, int workers, int threads,
                      std::int64_t pid, const std::string& host) {
  Transaction transaction(database);
  database
      .prepare(R"sql(
UPDATE campaigns SET run_started_at = ?2, run_finished_at = NULL, run_workers = ?3, run_threads = ?4,
  run_pid = ?5, run_host = ?6 WHERE campaign_id = ?1)sql")
      .bind(1, campaign_id)
      .bind(2, unix_now())
      .bind(3, workers)
      .bind(4, threads)
      .bind(5, pid)
      .bind(6, host)
      .run();
  transaction.commit();
}

void record_run_end(const Database& database, std::int64_t campaign_id) {
  Transaction transaction(database);
  database.prepare("UPDATE campaigns SET run_finished_at = ?2 WHERE campaign_id = ?1")
      .bind(1, campaign_id)
      .bind(2, unix_now())
      .run();
  transaction.commit();
}

std::vector<CampaignSummary> campaign_summaries(const Database& database,
                                                const std::optional<std::string>& name) {
  auto select = database.prepare(R"sql(
SELECT k.name, k.description, k.run_started_at, k.run_finished_at, k.run_workers, k.run_pid, k.run_host,
  count(c.case_id),
  coalesce(sum(c.status = 'done'), 0), coalesce(sum(c.status = 'failed'), 0),
  coalesce(sum(c.status = 'running'), 0), coalesce(sum(c.status = 'queued'), 0),
  avg(CASE WHEN c.status = 'done' THEN c.wall_seconds END),
  coalesce(sum(CASE WHEN c.status = 'running' THEN ?2 - c.started_at END), 0)
FROM campaigns k LEFT JOIN campaign_cases m USING (campaign_id) LEFT JOIN cases c USING (case_id)
WHERE ?1 IS NULL OR k.name = ?1
GROUP BY k.campaign_id ORDER BY k.campaign_id)sql");
  select.bind(1, name).bind(2, unix_now());
  std::vector<CampaignSummary> summaries;
  while (select.step()) {
    CampaignSummary summary;
    summary.name = select.text(0);
    summary.description = select.text(1);
    summary.run_started_at = select.optional_real(2);
    summary.run_finished_at = select.optional_real(3);
    summary.run_workers = optional_int(select, 4);
    if (!select.is_null(5)) summary.run_pid = select.integer(5);
    summary.run_host = select.optional_text(6);
    summary.total = static_cast<int>(select.integer(7));
    summary.done = static_cast<int>(select.integer(8));
    summary.failed = static_cast<int>(select.integer(9));
    summary.running = static_cast<int>(select.integer(10));
    summary.queued = static_cast<int>(select.integer(11));
    summary.mean_wall_seconds = select.optional_real(12);
    summary.running_seconds = select.real(13);
    summaries.push_back(std::move(summary));
  }
  return summaries;
}

std::vector<CaseOutcome> campaign_outcomes(const Database& database, std::int64_t campaign_id) {
  auto select = database.prepare(R"sql(
SELECT c.case_id, m.user_case, c.resolved, m.sweep_index, m.replica, c.status, r.eta_r, r.eta_r_stderr,
  c.error, r.cpu_seconds, r.wall_seconds, r.steps, r.solver_iterations_mean,
  json_extract(r.result, '$.solver.iterations_total')  -- from the JSON: no migration, old files still read
FROM campaign_cases m JOIN cases c USING (case_id) LEFT JOIN results r USING (case_id)
WHERE m.campaign_id = ? ORDER BY m.position)sql");
  select.bind(1, campaign_id);
  std::vector<CaseOutcome> outcomes;
  while (select.step()) {
    CaseOutcome outcome;
    outcome.case_id = select.text(0);
    outcome.user_case = Json::parse(select.text(1));
    outcome.resolved = Json::parse(select.text(2));
    outcome.sweep_index = static_cast<int>(select.integer(3));
    outcome.replica = static_cast<int>(select.integer(4));
    outcome.status = case_status_from_string(select.text(5));
    outcome.eta_r = select.optional_real(6);
    outcome.eta_r_stderr = select.optional_real(7);
    outcome.error = select.optional_text(8);
    outcome.cpu_seconds = select.optional_real(9);
    outcome.wall_seconds = select.optional_real(10);
    outcome.steps = select.optional_real(11);
    outcome.solver_iterations_mean = select.optional_real(12);
    outcome.solver_iterations_total = select.optional_real(13);
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

std::optional<double> measured_cpu_seconds(const Database& database, const std::string& case_id) {
  auto select = database.prepare("SELECT cpu_seconds FROM results WHERE case_id = ?");
  select.bind(1, case_id);
  if (!select.step()) return std::nullopt;
  return select.optional_real(0);
}

std::vector<std::pair<double, double>> case_series(const Database& database, const std::string& case_id) {
  auto select = database.prepare(
      "SELECT strain, eta_r FROM series WHERE case_id = ? AND strain IS NOT NULL AND eta_r IS NOT NULL ORDER BY sample");
  select.bind(1, case_id);
  std::vector<std::pair<double, double>> series;
  while (select.step()) series.emplace_back(*select.optional_real(0), *select.optional_real(1));
  return series;
}

void store_curves(const Database& database, std::int64_t campaign_id, const std::vector<Curve>& curves) {
  Transaction transaction(database);
  for (const char* table : {"fits", "curve_points", "curves"})
    database.prepare(std::string("DELETE FROM ") + table + " WHERE campaign_id = ?").bind(1, campaign_id).run();
  auto curve_row = database.prepare(
      "INSERT INTO curves (campaign_id, curve_index, label, group_keys) VALUES (?, ?, ?, ?)");
  auto point_row = database.prepare(R"sql(
INSERT INTO curve_points (campaign_id, curve_index, x, eta_r, eta_r_stderr, replicas_done,
  replicas_failed, replicas) VALUES (?, ?, ?, ?, ?, ?, ?, ?))sql");
  auto fit_row = database.prepare(R"sql(
INSERT INTO fits (campaign_id, curve_index, c1, c2, rms_residual, weighted, points, fitted_at)
VALUES (?, ?, ?, ?, ?, ?, ?, ?))sql");
  for (const Curve& curve : curves) {
    curve_row.bind(1, campaign_id).bind(2, curve.index).bind(3, curve.label).bind(4, curve.group_keys.dump());
    curve_row.run();
    curve_row.reset();
    for (const CurvePoint& point : curve.points) {
      point_row.bind(1, campaign_id)
          .bind(2, curve.index)
          .bind(3, point.x)
          .bind(4, point.eta_r)
          .bind(5, point.eta_r_stderr)
          .bind(6, point.replicas_done)
          .bind(7, point.replicas_failed)
          .bind(8, point.replicas);
      point_row.run();
      point_row.reset();
    }
    if (curve.fit) {
      fit_row.bind(1, campaign_id)
          .bind(2, curve.index)
          .bind(3, curve.fit->c1)
          .bind(4, curve.fit->c2)
          .bind(5, curve.fit->rms_residual)
          .bind(6, curve.fit->weighted ? 1 : 0)
          .bind(7, curve.fit->points)
          .bind(8, unix_now());
      fit_row.run();
      fit_row.reset();
    }
  }
  transaction.commit();
}

std::vector<Curve> stored_curves(const Database& database, std::int64_t campaign_id) {
  std::vector<Curve> curves;
  auto curve_rows = database.prepare(
      "SELECT curve_index, label, group_keys FROM curves WHERE campaign_id = ? ORDER BY curve_index");
  curve_rows.bind(1, campaign_id);
  while (curve_rows.step()) {
    Curve curve;
    curve.index = static_cast<int>(curve_rows.integer(0));
    curve.label = curve_rows.text(1);
    curve.group_keys = Json::parse(curve_rows.text(2));
    curves.push_back(std::move(curve));
  }
  for (Curve& curve : curves) {
    auto points = database.prepare(R"sql(
SELECT x, eta_r, eta_r_stderr, replicas_done, replicas_failed, replicas FROM curve_points
WHERE campaign_id = ? AND curve_index = ? ORDER BY x)sql");
    points.bind(1, campaign_id).bind(2, curve.index);
    while (points.step()) {
      CurvePoint point;  // the drift marks are not stored: froth table computes them from the series
      point.x = points.real(0);
      point.eta_r = points.optional_real(1);
      point.eta_r_stderr = points.optional_real(2);
      point.replicas_done = static_cast<int>(points.integer(3));
      point.replicas_failed = static_cast<int>(points.integer(4));
      point.replicas = static_cast<int>(points.integer(5));
      curve.points.push_back(point);
    }
    auto fit = database.prepare(
        "SELECT c1, c2, rms_residual, weighted, points FROM fits WHERE campaign_id = ? AND curve_index = ?");
    fit.bind(1, campaign_id).bind(2, curve.index);
    if (fit.step())
      curve.fit = QuadraticFit{fit.real(0), fit.real(1), fit.real(2), fit.integer(3) != 0,
                               static_cast<int>(fit.integer(4))};
  }
  return curves;
}

void stream_read_only_query(const Database& database, const std::string& sql,
                            const std::function<void(const std::vector<std::string>&)>& on_columns,
                            const std::function<void(const std::vector<Cell>&)>& on_row) {
  Statement statement = database.prepare(sql);
  if (!statement.readonly())
    throw WriteRefused("froth query is read-only: this statement would modify the database");
  std::vector<std::string> columns;
  for (int column = 0; column < statement.column_count(); ++column) columns.push_back(statement.column_name(column));
  on_columns(columns);
  std::vector<Cell> row;
  while (statement.step()) {
    row.clear();
    for (int column = 0; column < statement.column_count(); ++column) row.push_back(statement.cell(column));
    on_row(row);
  }
}

QueryResult run_read_only_query(const Database& database, const std::string& sql) {
  QueryResult result;
  stream_read_only_query(
      database, sql, [&result](const std::vector<std::string>& columns) { result.columns = columns; },
      [&result](const std::vector<Cell>& row) { result.rows.push_back(row); });
  return result;
}

}  // namespace froth::db
