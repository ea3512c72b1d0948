#pragma once
// Progress and status text shared by `froth sweep` (live) and `froth status` (from the database).
#include <optional>
#include <string>

#include "db/store.hpp"

namespace froth::sweep {

// "12 done, 1 failed, 2 running, 15 queued of 30 | elapsed 3m12s | ETA 4m05s"
std::string status_line(const db::CampaignSummary& summary, double now, std::optional<int> workers);

// Several lines: name, description, counts, who runs it, timings.
std::string status_report(const db::CampaignSummary& summary, double now);

std::string format_duration(double seconds);

}  // namespace froth::sweep
