#pragma once
// The typed face of the results database: every statement froth runs against it is in db/store.cpp.
// The sweep driver is the only writer; each state change is one transaction, so a driver killed at
// any moment leaves every finished result recorded exactly once.
#include <functional>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/curve.hpp"
#include "db/database.hpp"

namespace froth::db {

using Json = nlohmann::json;

enum class CaseStatus { queued, running, done, failed };
std::string to_string(CaseStatus status);
CaseStatus case_status_from_string(const std::string& text);

struct CampaignRecord {
  std::string name;
  std::string description;
  Json definition;                   // the campaign JSON as given
  std::optional<std::string> fit_x;  // dotted path, or none: no fit
};

// One expanded case of a campaign.
struct Membership {
  std::string case_id;
  Json resolved;
  Json user_case;  // before resolution
  int sweep_index = 0;
  int replica = 0;
};

// Records the campaign (inserted or its definition updated) and its cases: new cases are queued,
// known ones (from any campaign) keep their state; membership becomes exactly `members`.
std::int64_t record_campaign(const Database& database, const CampaignRecord& campaign,
                             const std::vector<Membership>& members);
std::optional<std::int64_t> find_campaign(const Database& database, const std::string& name);
std::optional<CampaignRecord> load_campaign(const Database& database, std::int64_t campaign_id);
std::vector<std::string> campaign_names(const Database& database);

struct CaseState {
  std::string case_id;
  CaseStatus status = CaseStatus::queued;
  int attempts = 0;
  int retries = 0;  // crash retries used so far, over all runs of any sweep
  // The Slurm array task of the submitted attempt (status running), if it went to Slurm.
  std::optional<std::string> slurm_job_id;
  std::optional<int> slurm_array_index;
};
std::vector<CaseState> campaign_case_states(const Database& database, std::int64_t campaign_id);
std::optional<CaseState> case_state(const Database& database, const std::string& case_id);

void mark_running(const Database& database, const std::string& case_id, const std::string& host);
// Cases handed to Slurm as one array job (one transaction): each is running, with its task index
// (its position in `case_ids`, the manifest's line order) and the job id.
void mark_submitted(const Database& database, const std::vector<std::string>& case_ids,
                    const std::string& slurm_job_id);
// Back to the queue (interrupted, or to be retried); `error` describes the last attempt, if any.
// The Slurm task, if any, is forgotten.
void mark_queued(const Database& database, const std::string& case_id,
                 const std::optional<std::string>& error = std::nullopt,
                 const std::optional<std::string>& exit_status = std::nullopt);
// Back to the queue after a crash, one more retry used (kept across runs: a resumed sweep does not
// get a fresh budget).
void mark_retry(const Database& database, const std::string& case_id, const std::string& error,
                const std::string& exit_status);
// A fresh retry budget: the user asked to run failed cases again (--retry-failed).
void reset_retries(const Database& database, const std::string& case_id);

struct Failure {
  std::string error;        // the physics reason, or what happened to the worker
  std::string exit_status;  // 'exit 1', 'signal 9', 'timeout after 60 s'
  std::string log_tail;
  std::optional<Json> result;  // result.json of a physics failure
  std::optional<double> wall_seconds;
};
void mark_failed(const Database& database, const std::string& case_id, const Failure& failure);

// One transaction: the results row, the series and the case's status `done`. Idempotent.
void ingest_result(const Database& database, const std::string& case_id, const Json& result,
                   double wall_seconds);

void record_run_start(const Database& database, std::int64_t campaign_id, int workers, int threads,
                      std::int64_t pid, const std::string& host);
void record_run_end(const Database& database, std::int64_t campaign_id);

struct CampaignSummary {
  std::string name;
  std::string description;
  int total = 0, done = 0, failed = 0, running = 0, queued = 0;
  std::optional<double> run_started_at, run_finished_at;
  std::optional<int> run_workers;
  std::optional<std::int64_t> run_pid;
  std::optional<std::string> run_host;
  std::optional<double> mean_wall_seconds;  // over this campaign's done cases
  double running_seconds = 0;               // summed elapsed time of running cases
};
// The Slurm tasks a campaign's cases are waiting for (status running with a job id), by job id.
struct SlurmTask {
  std::string case_id;
  std::string slurm_job_id;
  int slurm_array_index = 0;
};
std::vector<SlurmTask> campaign_slurm_tasks(const Database& database, std::int64_t campaign_id);

// All campaigns, or the one named (empty if unknown).
std::vector<CampaignSummary> campaign_summaries(const Database& database,
                                                const std::optional<std::string>& name = std::nullopt);

// What the curves of a campaign are built from.
struct CaseOutcome {
  std::string case_id;
  Json user_case;
  Json resolved;
  int sweep_index = 0;
  int replica = 0;
  CaseStatus status = CaseStatus::queued;
  std::optional<double> eta_r, eta_r_stderr;
  std::optional<std::string> error;
  // What the result cost, as the worker measured it (results columns of the same names).
  std::optional<double> cpu_seconds, wall_seconds, steps, solver_iterations_mean, solver_iterations_total;
};
std::vector<CaseOutcome> campaign_outcomes(const Database& database, std::int64_t campaign_id);

// The CPU seconds a case's stepping loop took (its results row), or none: no result, or none measured.
std::optional<double> measured_cpu_seconds(const Database& database, const std::string& case_id);

// A finished case's stress samples in order: (strain, eta_r); empty if it has none.
std::vector<std::pair<double, double>> case_series(const Database& database, const std::string& case_id);

// Replaces the campaign's stored curves, points and fits (one transaction).
void store_curves(const Database& database, std::int64_t campaign_id, const std::vector<Curve>& curves);
std::vector<Curve> stored_curves(const Database& database, std::int64_t campaign_id);

struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
};
class WriteRefused : public DbError {
 public:
  using DbError::DbError;
};
// Runs one statement that must be read-only (throws WriteRefused otherwise; nothing is executed),
// row by row: `on_columns` once, then `on_row` for each row as SQLite yields it, so an answer of any
// size is never held in memory (froth query).
void stream_read_only_query(const Database& database, const std::string& sql,
                            const std::function<void(const std::vector<std::string>&)>& on_columns,
                            const std::function<void(const std::vector<Cell>&)>& on_row);
// The same, collected (small answers only).
QueryResult run_read_only_query(const Database& database, const std::string& sql);

}  // namespace froth::db
