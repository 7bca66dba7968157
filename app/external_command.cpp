#include "external_command.hpp"

#include <aftmesh/core/error.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

extern char** environ;

namespace aftmesh::cli {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string replace_all(std::string pattern, const std::string& key, const std::string& value) {
  for (std::size_t at = pattern.find(key); at != std::string::npos;
       at = pattern.find(key, at + value.size()))
    pattern.replace(at, key.size(), value);
  return pattern;
}

CommandResult run_logged(const std::string& command, const std::string& log) {
  // The log is opened here, not by the child, so that a bad path is our error, not the shell's.
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WorkError(log + ": cannot write the file: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fd, 1);
  posix_spawn_file_actions_adddup2(&actions, fd, 2);
  std::string shell = "/bin/sh", flag = "-c", text = command;
  char* argv[] = {shell.data(), flag.data(), text.data(), nullptr};
  std::fflush(nullptr);  // what we printed comes before what the child prints
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/bin/sh", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fd);
  if (spawned != 0) throw WorkError("cannot start /bin/sh: " + std::string(std::strerror(spawned)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      throw WorkError("waiting for the solver: " + std::string(std::strerror(errno)));
  CommandResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::vector<std::string> last_lines(const std::string& path, std::size_t count) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg(), keep = 64 * 1024;
  in.seekg(size > keep ? size - keep : 0);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!text.empty() && text.back() == '\n') text.pop_back();
  std::vector<std::string> lines;
  if (text.empty()) return lines;
  std::size_t end = text.size();
  while (lines.size() < count) {
    const std::size_t at = text.rfind('\n', end == 0 ? 0 : end - 1);
    if (at == std::string::npos || end == 0) {
      lines.push_back(text.substr(0, end));
      break;
    }
    lines.push_back(text.substr(at + 1, end - at - 1));
    end = at;
  }
  return {lines.rbegin(), lines.rend()};
}

}  // namespace aftmesh::cli
