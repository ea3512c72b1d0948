// The schema as an ordered list of migrations: migration k takes schema_version k-1 to k. Never edit a
// released migration; append a new one (docs/database.md describes the current schema).
#include <string>
#include <vector>

#include "db/database.hpp"

namespace froth::db {

const std::vector<std::string>& migrations();

const std::vector<std::string>& migrations() {
  static const std::vector<std::string> list = {
      // 1: campaigns, cases and their results.
      R"sql(
CREATE TABLE campaigns (
  campaign_id      INTEGER PRIMARY KEY,
  name             TEXT NOT NULL UNIQUE,
  description      TEXT NOT NULL DEFAULT '',
  definition       TEXT NOT NULL,          -- the campaign JSON as given
  fit_x            TEXT,                   -- dotted path of the fit's abscissa, or NULL: no fit
  created_at       REAL NOT NULL,          -- unix seconds
  run_started_at   REAL,
  run_finished_at  REAL,
  run_workers      INTEGER,
  run_threads      INTEGER,
  run_pid          INTEGER,
  run_host         TEXT
);
CREATE TABLE cases (
  case_id          TEXT PRIMARY KEY,       -- the engine's case_id (hash of the resolved case)
  resolved         TEXT NOT NULL,          -- resolved case JSON
  status           TEXT NOT NULL DEFAULT 'queued'
                   CHECK (status IN ('queued', 'running', 'done', 'failed')),
  attempts         INTEGER NOT NULL DEFAULT 0,
  error            TEXT,                   -- failure reason (physics) or crash description
  exit_status      TEXT,                   -- of the last attempt: 'exit 1', 'signal 9', 'timeout'
  log_tail         TEXT,                   -- end of the worker's log, for failures
  failed_result    TEXT,                   -- result.json of a physics failure
  wall_seconds     REAL,                   -- measured by the driver, last attempt
  setup_seconds    REAL,
  cpu_seconds      REAL,
  host             TEXT,
  engine_version   TEXT,
  queued_at        REAL,
  started_at       REAL,
  finished_at      REAL
);
CREATE TABLE campaign_cases (
  campaign_id      INTEGER NOT NULL REFERENCES campaigns(campaign_id) ON DELETE CASCADE,
  case_id          TEXT NOT NULL REFERENCES cases(case_id),
  position         INTEGER NOT NULL,       -- order of expansion
  sweep_index      INTEGER NOT NULL,       -- which entry of "sweeps" produced it
  replica          INTEGER NOT NULL,
  user_case        TEXT NOT NULL,          -- the expanded case before resolution
  PRIMARY KEY (campaign_id, case_id)
);
CREATE INDEX campaign_cases_by_case ON campaign_cases(case_id);
CREATE TABLE results (
  case_id                 TEXT PRIMARY KEY REFERENCES cases(case_id),
  eta_r                   REAL,
  eta_r_stderr            REAL,
  eta_r_solvent           REAL,
  eta_r_stresslet         REAL,
  eta_r_lubrication       REAL,
  eta_r_lj                REAL,
  eta_r_elastic           REAL,
  eta_r_repulsion         REAL,
  blocks                  INTEGER,
  steps                   INTEGER,
  strain                  REAL,
  min_gap                 REAL,
  overlaps                TEXT,           -- JSON object
  solver_iterations_mean  REAL,
  solver_iterations_max   REAL,
  solver_final_residual   REAL,
  wall_seconds            REAL,           -- as the worker measured it
  setup_seconds           REAL,
  cpu_seconds             REAL,
  active_terms            TEXT,           -- JSON
  warnings                TEXT,           -- JSON array
  q6_mean                 REAL,
  crystalline_fraction    REAL,
  g_eta_mean              REAL,
  engine_version          TEXT,
  result                  TEXT NOT NULL,  -- the full result.json
  ingested_at             REAL NOT NULL
);
CREATE TABLE series (
  case_id   TEXT NOT NULL REFERENCES cases(case_id),
  sample    INTEGER NOT NULL,
  strain    REAL,
  eta_r     REAL,
  PRIMARY KEY (case_id, sample)
);
CREATE TABLE curves (
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(campaign_id) ON DELETE CASCADE,
  curve_index   INTEGER NOT NULL,
  label         TEXT NOT NULL,
  group_keys    TEXT NOT NULL,            -- JSON object: resolved dotted path -> value
  PRIMARY KEY (campaign_id, curve_index)
);
CREATE TABLE curve_points (
  campaign_id   INTEGER NOT NULL,
  curve_index   INTEGER NOT NULL,
  x             REAL NOT NULL,
  eta_r         REAL,                     -- mean over finished replicas; NULL: none finished
  eta_r_stderr  REAL,
  replicas_done INTEGER NOT NULL,
  replicas_failed INTEGER NOT NULL,
  replicas      INTEGER NOT NULL,
  PRIMARY KEY (campaign_id, curve_index, x),
  FOREIGN KEY (campaign_id, curve_index) REFERENCES curves(campaign_id, curve_index) ON DELETE CASCADE
);
CREATE TABLE fits (
  campaign_id   INTEGER NOT NULL,
  curve_index   INTEGER NOT NULL,
  c1            REAL,
  c2            REAL,
  rms_residual  REAL,
  weighted      INTEGER NOT NULL,         -- 1: weights 1/stderr^2; 0: unweighted
  points        INTEGER NOT NULL,
  fitted_at     REAL NOT NULL,
  PRIMARY KEY (campaign_id, curve_index),
  FOREIGN KEY (campaign_id, curve_index) REFERENCES curves(campaign_id, curve_index) ON DELETE CASCADE
);
)sql",
      // 2: the Slurm backend (a case's array task) and retries that survive a resumed sweep.
      R"sql(
ALTER TABLE cases ADD COLUMN retries INTEGER NOT NULL DEFAULT 0;  -- crash retries used, over all runs
ALTER TABLE cases ADD COLUMN slurm_job_id TEXT;        -- array job of the submitted attempt, or NULL
ALTER TABLE cases ADD COLUMN slurm_array_index INTEGER; -- its task: the case's line in the manifest
CREATE INDEX cases_by_slurm_job ON cases(slurm_job_id) WHERE slurm_job_id IS NOT NULL;
)sql",
  };
  return list;
}

int current_schema_version() { return static_cast<int>(migrations().size()); }

}  // namespace froth::db
