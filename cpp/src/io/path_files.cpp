// The controller's CSV files (docs/file_formats.md "Controller files"): the path read
// strictly (strict_csv.hpp), the joint trajectory written. Every error names the file and
// the line, and the field where there is one; nothing is printed.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "io/printable.hpp"
#include "io/strict_csv.hpp"
#include "weldcpp/evaluation/seam_check.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {

namespace {

const char* const kHeader = "t,x,y,z,qx,qy,qz,qw";
const char* const kFields[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};

std::string shown(double x, const char* format = "%.9g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// "nan", "inf", "-Infinity", ...: refused, with a message that says why.
bool non_finite(std::string cell) {
  if (!cell.empty() && (cell[0] == '+' || cell[0] == '-')) cell.erase(0, 1);
  for (char& c : cell) c = char(std::tolower(static_cast<unsigned char>(c)));
  return cell == "nan" || cell == "inf" || cell == "infinity";
}

// One row's 8 values, or an error "FILE:LINE: FIELD: what".
void read_row(const std::string& line, const std::string& at, double (&v)[8]) {
  std::size_t start = 0;
  int k = 0;
  for (;; ++k) {
    const std::size_t comma = line.find(',', start);
    if (k == 8) {  // a 9th field, or a comma after the 8th
      const bool trailing = start == line.size();
      throw std::invalid_argument(at + "expected 8 values (" + kHeader + "), got " +
                                  (trailing ? "a trailing comma" : "more"));
    }
    const std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string field = at + kFields[k] + ": ";
    if (cell.empty()) throw std::invalid_argument(field + "empty");
    switch (decimal(cell, v[k])) {
      case Decimal::kOk: break;
      case Decimal::kOutOfRange: throw std::invalid_argument(field + "out of double's range: '" + printable(cell, 40) + "'");
      case Decimal::kNotDecimal:
        throw std::invalid_argument(field + (non_finite(cell) ? "not a finite number: '" : "not a number: '") +
                                    printable(cell, 40) + "' (expected a plain decimal such as -1.25e-3)");
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (k < 7)
    throw std::invalid_argument(at + kFields[k + 1] + ": missing (expected 8 values, got " + std::to_string(k + 1) + ")");
}

SeamPath read_path(const std::string& file, const FileLimits& limits) {
  require_regular_file(file, "path file");  // a folder, FIFO or device: one line (issue 30)
  LineReader in(file, limits.max_line_bytes, "raise it with check_seam --max-line-bytes N or FileLimits::max_line_bytes");
  std::string line;
  if (!in.next(line)) throw std::invalid_argument(file + ":1: empty file (expected the header " + kHeader + ")");
  if (line != kHeader) {
    const bool bom = line.rfind("\xEF\xBB\xBF", 0) == 0;
    throw std::invalid_argument(file + ":1: expected the header " + kHeader + ", got '" + printable(line) + "'" +
                                (bom ? " (a UTF-8 byte order mark before it)" : ""));
  }
  SeamPath path;
  path.file = file;
  std::size_t previous_line = 0;
  while (in.next(line)) {
    if (line.empty()) continue;
    const std::string at = file + ":" + std::to_string(in.line_number()) + ": ";
    if (path.times.size() == limits.max_path_rows)
      throw std::invalid_argument(at + "more than " + std::to_string(limits.max_path_rows) +
                                  " rows (raise it with check_seam --max-path-rows N or FileLimits::max_path_rows)");
    double v[8];
    read_row(line, at, v);
    for (int a = 1; a <= 3; ++a)  // issue 30: found only when checked, as "poses[2]: ..." with no file
      if (!(std::abs(v[a]) <= kMaxLength))
        throw std::invalid_argument(at + kFields[a] + ": expected a coordinate within " + shown(kMaxLength, "%g") +
                                    " m, got " + shown(v[a]));
    if (!path.times.empty() && !(v[0] - path.times.back() >= kMinTimeStep))
      throw std::invalid_argument(at + "t: times must increase strictly, by at least " + shown(kMinTimeStep) +
                                  " s (" + shown(v[0]) + " after " + shown(path.times.back()) + " at line " +
                                  std::to_string(previous_line) + ")");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!(std::abs(q.norm() - 1.0) <= 1e-6))
      throw std::invalid_argument(at + "qx..qw: not a unit quaternion (norm " + shown(q.norm()) + ")");
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    T.linear() = q.normalized().toRotationMatrix();
    path.times.push_back(v[0]);
    path.poses.push_back(T);
    previous_line = in.line_number();
  }
  if (path.poses.empty()) throw std::invalid_argument(file + ": no sample after the header");
  return path;
}

}  // namespace

SeamPath read_path_file(const std::string& file, const FileLimits& limits) {
  try {
    return read_path(file, limits);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(printable(e.what(), 1000));  // issue 30: the file name may hold them too
  }
}

void write_trajectory_file(const std::string& file, const PostureTrack& track, const SeamPath& path) {
  // Written beside it and renamed over it when complete: never a half-written file.
  const std::string partial = file + ".partial";
  std::ofstream out(partial);
  if (!out) throw std::invalid_argument(escape_controls(file) + ": cannot write the trajectory file");
  out << "t";
  for (const char* name : {"q", "qd", "tau"})
    for (int j = 1; j <= kDof; ++j) out << "," << name << j;
  out << ",x_m,y_m,z_m,feasible\n";
  char buf[32];
  auto put = [&](double x) {
    std::snprintf(buf, sizeof buf, "%.17g", x);
    out << buf;
  };
  for (size_t i = 0; i < track.q.size(); ++i) {
    put(path.times[i]);
    for (const std::vector<Vector6d>* v : {&track.q, &track.qd, &track.tau})
      for (int j = 0; j < kDof; ++j) {
        out << ",";
        put((*v)[i][j]);
      }
    for (int a = 0; a < 3; ++a) {
      out << ",";
      put(path.poses[i].translation()[a]);
    }
    out << "," << (track.verdicts[i].feasible() ? 1 : 0) << "\n";
  }
  out.close();
  if (!out || std::rename(partial.c_str(), file.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::invalid_argument(escape_controls(file) + ": write failed");
  }
}

}  // namespace weldcpp
