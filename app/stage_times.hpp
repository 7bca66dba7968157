#pragma once
// The wall and CPU time of each stage of a command, for --timings: lap("stage") ends the stage
// running since the previous lap (or the construction), print() writes the table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace aftmesh::cli {

class StageTimes {
 public:
  void lap(const char* stage) {
    const Clock::time_point now = Clock::now();
    const std::clock_t cpu_now = std::clock();
    laps_.push_back({stage, std::chrono::duration<double>(now - start_).count(),
                     double(cpu_now - cpu_start_) / CLOCKS_PER_SEC});
    start_ = now;
    cpu_start_ = cpu_now;
  }

  // One row per stage, then the total with the wall time per element ("triangle", ...).
  void print(double elements, const char* element) const {
    double wall = 0, cpu = 0;
    std::printf("  %-34s %9s %9s\n", "stage", "wall (s)", "cpu (s)");
    for (const Lap& t : laps_) {
      std::printf("  %-34s %9.3f %9.3f\n", t.stage.c_str(), t.wall, t.cpu);
      wall += t.wall;
      cpu += t.cpu;
    }
    std::printf("  %-34s %9.3f %9.3f (%.2f us per %s, wall)\n", "total", wall, cpu,
                1e6 * wall / std::max(elements, 1.0), element);
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Lap {
    std::string stage;
    double wall, cpu;
  };
  std::vector<Lap> laps_;
  Clock::time_point start_ = Clock::now();
  std::clock_t cpu_start_ = std::clock();
};

}  // namespace aftmesh::cli
