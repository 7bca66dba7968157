#pragma once
// Running an external program (a solver in `aftmesh adapt`) through /bin/sh -c, its stdout and
// stderr going to a log file, and reading that log's last lines back for error messages.
#include <string>
#include <vector>

namespace aftmesh::cli {

// `s` as one word for /bin/sh: in single quotes, each ' written as '\''.
std::string shell_quote(const std::string& s);

// `pattern` with every `key` replaced by `value`.
std::string replace_all(std::string pattern, const std::string& key, const std::string& value);

struct CommandResult {
  int exit_code = 0;  // the program's exit status; 128 + the signal when a signal ended it
  double seconds = 0;
};

// Runs `command` with /bin/sh -c, stdin from /dev/null, stdout and stderr into `log` (created
// or truncated), and waits for it. WorkError when the log cannot be opened or the shell cannot
// be started.
CommandResult run_logged(const std::string& command, const std::string& log);

// The last `count` lines of the text file at `path` (fewer when it is shorter; none when it
// cannot be read). Reads at most its last 64 KiB.
std::vector<std::string> last_lines(const std::string& path, std::size_t count);

}  // namespace aftmesh::cli
