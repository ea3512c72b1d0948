#pragma once
// Process exit codes shared by every froth command (documented in `froth run --help`, `froth sweep
// --help` and docs/campaigns.md), so scripts can tell "the work failed" from "it could not run".
namespace froth {

inline constexpr int exit_ok = 0;
// `froth run`: the simulation ran and failed (result.json says why); `froth sweep`: some cases failed.
inline constexpr int exit_failed = 1;
inline constexpr int exit_invalid_input = 2;  // bad input: named by its JSON path or option; nothing written
// The environment, not the input, prevented the work: a lock held by another process, a write that
// failed (disk full, read-only, I/O error), a database that is not froth's, not enough memory.
// Running again once the cause is gone may succeed.
inline constexpr int exit_cannot_run = 3;
inline constexpr int exit_interrupted = 130;  // SIGINT/SIGTERM: the same command resumes

}  // namespace froth
