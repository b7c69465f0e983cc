#pragma once
// A run folder holds exactly one run. Every writer of a run folder (fes, vehicle_sim, flight_sw)
// calls PrepareRunFolder() on its --out before the run starts, so two runs' files are never mixed
// (a stale flight_log.csv beside a new log.csv would be judged or plotted as one run):
//   - absent: created (with its parents);
//   - empty: used;
//   - holds a previous run (the marker file `.fsvf_run` this function writes, or a summary.json
//     from before the marker existed): emptied, everything in it removed, then used;
//   - anything else (a file, a folder with files that are not a run's): refused, nothing touched.
// Errors are RunFolderError naming the folder and the reason (errno's); the mains report them as
// bad input ("--out DIR: reason", exit 2): the run has not started.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fsvf::run {

class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The marker file of a run folder (its text: the producer that prepared it).
inline constexpr const char* kRunFolderMarker = ".fsvf_run";

enum class RunFolderState { kCreated, kEmpty, kCleaned };

/// Makes `dir` an empty run folder of `producer` (see above); throws RunFolderError. A folder that
/// would be emptied while it holds one of `inputs` (`fes --mission RUN/config.resolved.yaml --out
/// RUN`) is refused: the run would delete what it is about to read.
RunFolderState PrepareRunFolder(const std::string& dir, const std::string& producer,
                                const std::vector<std::string>& inputs = {});

/// For main(), right after the command line is parsed: prepares the folder given as `option`
/// (e.g. "--out"); std::nullopt when it is ready, otherwise 2 after printing
/// "PRODUCER: --out DIR: reason" on stderr.
///   if (const auto code = fsvf::run::PrepareRunFolderOption("--out", out, "fes")) return *code;
[[nodiscard]] std::optional<int> PrepareRunFolderOption(const std::string& option, const std::string& dir,
                                                        const std::string& producer,
                                                        const std::vector<std::string>& inputs = {});

}  // namespace fsvf::run
