#pragma once
// Which source the engine was built from, for the provenance of results.

namespace dem {

// The git commit of the build's source (12 hex digits), with "+dirty" when tracked files had
// uncommitted changes ("+unchecked" when git could not tell), or "unknown" when built outside
// a git checkout. Written into every run's summary.json (and a prepared bed's bed.json) as
// "engine_version".
const char* sourceVersion();

}  // namespace dem
