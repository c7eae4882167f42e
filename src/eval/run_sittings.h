#pragma once
// Wall time of one experiment (run, seed) over all the sittings it took. A campaign is stopped and resumed
// (training resumes from checkpoints), and a killed sitting never reports its end: each sitting notes its
// start in <run folder>/sittings.json, and the next one closes an unfinished earlier sitting at the newest
// modification time of the files it left in the run folder (checkpoints, logs, rollouts), which is when
// its last work was saved.
#include <string>

namespace rvinav {

// Starts a sitting at `now_s` (seconds since the epoch): closes the open one, appends this one, writes the
// file atomically. Returns the seconds of every earlier sitting. A sittings.json that is not this shape is
// an error naming the file, the sitting and the field.
double begin_sitting(const std::string& run_dir, double now_s);

// Seconds since the epoch, as begin_sitting expects them.
double epoch_seconds();

}  // namespace rvinav
