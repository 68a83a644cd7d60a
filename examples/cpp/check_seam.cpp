// Usage: check_seam [--repeat N] ROBOT.urdf SCENE.json PATH.csv [TRAJECTORY.csv]
//
// The seam check a welding controller runs before it strikes the arc: which postures weld
// the path (tool poses and times, PATH.csv) from where the robot is clamped (SCENE.json),
// the first failure of the others, and the best posture's joint trajectory, written to
// TRAJECTORY.csv (default: trajectory.csv). The file formats are in the README
// ("Controller files"). One line per posture:
//   S+E-W+ FEASIBLE
//   S-E+W+ collision link2 - link4 at sample 57 (t = 0.76 s)
// Exit code: 0 when a posture is feasible, 1 when none is, 2 on bad input (one line on
// stderr naming the file, line and field). --repeat N checks the path N times more and
// prints the median time of one check on stderr (the controller's latency; the files are
// read once, before).
#include <weldcpp/seam_check.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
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

}  // namespace

int main(int argc, char** argv) {
  int repeat = 0;
  if (argc > 2 && std::string(argv[1]) == "--repeat") {
    repeat = std::atoi(argv[2]);
    argv += 2;
    argc -= 2;
  }
  if ((argc != 4 && argc != 5) || repeat < 0) {
    std::fprintf(stderr, "usage: check_seam [--repeat N] ROBOT.urdf SCENE.json PATH.csv [TRAJECTORY.csv]\n");
    return 2;
  }
  const std::string out = argc == 5 ? argv[4] : "trajectory.csv";
  try {
    const weldcpp::SeamChecker checker(argv[1], argv[2]);
    const weldcpp::SeamPath path = weldcpp::read_path_file(argv[3]);
    const std::vector<weldcpp::PostureTrack> tracks = checker.check(path);
    if (repeat > 0) {
      std::vector<double> ms;
      for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        checker.check(path);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
      std::fprintf(stderr, "check: median %.3f ms over %d runs (%zu samples, %zu postures)\n", ms[ms.size() / 2],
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
