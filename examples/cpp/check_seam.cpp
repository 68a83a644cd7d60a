// Usage: check_seam [OPTIONS] ROBOT.urdf SCENE.json PATH.csv [TRAJECTORY.csv]
//
// The seam check a welding controller runs before it strikes the arc: which postures weld
// the path (tool poses and times, PATH.csv) from where the robot is clamped (SCENE.json),
// the first failure of the others, and the best posture's joint trajectory, written to
// TRAJECTORY.csv (default: trajectory.csv). The file formats are in docs/file_formats.md
// ("Controller files"). One line per posture:
//   S+E-W+ FEASIBLE
//   S-E+W+ collision link2 - link4 at sample 57 (t = 0.76 s)
// Exit code: 0 when a posture is feasible, 1 when none is, 2 on bad input (one line on
// stderr naming the file, and the line or field). Options:
//   --repeat N           check the path N times more and print the median time of one check
//                        on stderr (the controller's latency; the files are read once, before)
//   --max-path-rows N    the caps on the files (weldcpp::FileLimits): path rows (200000),
//   --max-line-bytes N   bytes in one path line (4096) and bytes in the scene file (64 MiB)
//   --max-scene-bytes N
#include <weldcpp/evaluation/seam_check.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

namespace {

std::string what_of(const weldcpp::SeamChecker& c, const weldcpp::PostureFailure& f) {
  static const char* kFamilies[3] = {"shoulder", "elbow", "wrist"};
  if (f.rule == weldcpp::kRuleCollision) {
    auto [a, b] = weldcpp::pair_names(c.scene(), c.robot(), f.pair);
    return a + " - " + b;
  }
  if (f.rule == weldcpp::kRuleSingular && f.family >= 0) return kFamilies[f.family];
  if (f.joint >= 0) return "joint " + std::to_string(f.joint + 1);
  if (f.rule == weldcpp::kRuleReach && f.cuspidal) return "cuspidal";
  return f.rule == weldcpp::kRuleReach ? "unreachable or branch change" : "";
}

// A whole number in [lo, hi] written in plain digits, or -1 (atoi took "abc" as 0).
long long whole(const char* s, long long lo, long long hi) {
  long long v = 0;
  if (!*s) return -1;
  for (; *s; ++s) {
    if (*s < '0' || *s > '9' || v > hi) return -1;
    v = 10 * v + (*s - '0');
  }
  return v >= lo && v <= hi ? v : -1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage =
      "usage: check_seam [--repeat N] [--max-path-rows N] [--max-line-bytes N] [--max-scene-bytes N] ROBOT.urdf "
      "SCENE.json PATH.csv [TRAJECTORY.csv]";
  long long repeat = 0;
  weldcpp::FileLimits limits;
  int i = 1;
  for (; i < argc && std::string(argv[i]).rfind("--", 0) == 0; i += 2) {
    const std::string option = argv[i];
    const long long v = i + 1 < argc ? whole(argv[i + 1], option == "--repeat" ? 0 : 1, 1LL << 40) : -1;
    if (option == "--repeat" || option == "--max-path-rows" || option == "--max-line-bytes" ||
        option == "--max-scene-bytes") {
      if (v < 0) {
        std::fprintf(stderr, "check_seam: %s: expected a whole number%s (%s)\n", option.c_str(),
                     option == "--repeat" ? "" : " >= 1", usage);
        return 2;
      }
    } else {
      std::fprintf(stderr, "check_seam: an unknown option (%s)\n", usage);
      return 2;
    }
    if (option == "--repeat") repeat = v;
    if (option == "--max-path-rows") limits.max_path_rows = std::size_t(v);
    if (option == "--max-line-bytes") limits.max_line_bytes = std::size_t(v);
    if (option == "--max-scene-bytes") limits.max_scene_bytes = std::size_t(v);
  }
  argv += i - 1;
  argc -= i - 1;
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "%s\n", usage);
    return 2;
  }
  const std::string out = argc == 5 ? argv[4] : "trajectory.csv";
  try {
    const weldcpp::SeamChecker checker(argv[1], argv[2], limits);
    const weldcpp::SeamPath path = weldcpp::read_path_file(argv[3], limits);
    const std::vector<weldcpp::PostureTrack> tracks = checker.check(path);
    if (repeat > 0) {
      std::vector<double> ms;
      for (long long r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        checker.check(path);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
      std::fprintf(stderr, "check: median %.3f ms over %lld runs (%zu samples, %zu postures)\n", ms[ms.size() / 2],
                   repeat, path.poses.size(), tracks.size());
    }
    bool any = false;
    for (const weldcpp::PostureTrack& t : tracks) {
      const std::string label = checker.ik().posture_name(t.start_label);
      if (t.feasible()) {
        any = true;
        std::printf("%s FEASIBLE\n", label.c_str());
        continue;
      }
      const weldcpp::PostureFailure f = weldcpp::first_failure(t);
      std::printf("%s %s %s at sample %d (t = %.6g s)\n", label.c_str(), weldcpp::rule_name(f.rule),
                  what_of(checker, f).c_str(), f.sample, path.times[size_t(f.sample)]);
    }
    const int best = weldcpp::best_posture(tracks);
    if (best >= 0) weldcpp::write_trajectory_file(out, tracks[size_t(best)], path);
    return any ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "check_seam: %s\n", e.what());
    return 2;
  }
}
