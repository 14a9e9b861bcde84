// `boomtab validate-attitude`: simulator, estimator and break location
// together, on simulated telemetry whose truth is known.
//
// Trials: breaks (every boom in turn, the break location X uniform inside
// each part of the boom in turn, severed or undeployed, nominal fuel over
// the table grid 0.1-0.9 with the true fuel either equal or off by
// N(0, 0.01)), files without an event and files with a thruster pulse but
// no inertia change.  Each file draws its noise (5-30 arcsec), a star
// tracker misalignment at the alignment floor, sample rate (0.1-10 Hz,
// jittered time tags), spin rate, decay time constant, gyro or not, gaps
// (one inside the nutation decay), ISO or numeric times, sign flips and
// sometimes a sigma_arcsec column, and goes through the CSV text to the
// estimator as a real file would.  A fraction of the trials uses a second
// spacecraft.  Break location: bt_locate on tables built from the trial's
// spacecraft at the nominal fuel and its grid neighbours.
#pragma once
#include <string>
#include <vector>

namespace boomtab::att {

struct ValidateOptions {
  int breaks = 240, quiet = 60, kicks = 60;
  int other_every = 4;           // every other_every-th trial on the second spacecraft (0: never)
  std::string other_spacecraft;  // path; empty: the default spacecraft (with other_every 0)
  unsigned long long seed = 20260301;
  int threads = 2;
  bool short_run = false;  // a few short files: the check `make test` runs
  std::string trials_csv;  // one line per trial (optional)
  // Write one trial's telemetry and truth into `dump_dir` instead of running
  // (reproducing a trial by hand): "break:35", "quiet:2", "kick:7".
  std::string dump_trial, dump_dir = ".";
};

// Runs the trials, prints the report (and the goals) to stdout; returns
// false if a goal of the run is missed (short run: any check fails).
bool validate_attitude(const ValidateOptions& o);

}  // namespace boomtab::att
