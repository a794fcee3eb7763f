#pragma once
// Stopping a long run from outside without losing it. SIGINT (Ctrl-C) or SIGTERM, once a
// command-line tool has called installStopOnSignals (or requestStop, in tests), asks the
// loops that can checkpoint (the falling bed's preparation, dem_run's run, the plate drag)
// to stop after the step in hand, write their checkpoint and return as they do at a
// wall-clock limit, so that the same command resumes the run. A second signal ends the
// process at once (the default action is restored by the first). A loop that cannot
// checkpoint ignores the request.
namespace dem {

// SIGINT and SIGTERM set the request (and say so on stderr); a second one of either ends the
// process. A signal the process was started with ignored (a background job's SIGINT) stays
// ignored.
void installStopOnSignals();
bool stopRequested();
void requestStop();
void clearStopRequest();

}  // namespace dem
