#pragma once
// Strict reading of a CSV file's lines and numbers (issue 30), for the controller's path
// file: lines are read with a length cap (a file of one endless line, or /dev/zero, was
// read into memory whole), and a number is a plain decimal, read the same in any locale
// (strtod took hex "0x1p-3", " 1" with a blank before it and "infinity", and reads "1.5"
// as 1 where the C locale is German).
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace weldcpp {

class LineReader {
 public:
  // Throws std::invalid_argument "FILE: ..." when it cannot be opened. `raise_hint` ends
  // the too-long message ("raise it with ...").
  LineReader(const std::string& file, std::size_t max_line_bytes, std::string raise_hint);
  // The next line, without its "\n" or "\r\n"; false at the end of the file. Throws
  // std::invalid_argument "FILE:LINE: ..." for a line longer than max_line_bytes (before
  // reading more of it) or a read error.
  bool next(std::string& line);
  std::size_t line_number() const { return number_; }  // of the line last returned, from 1

 private:
  bool fill();
  std::string file_;
  std::size_t max_;
  std::string hint_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  std::vector<char> buf_;
  std::size_t begin_ = 0, end_ = 0, number_ = 0;
};

enum class Decimal { kOk, kNotDecimal, kOutOfRange };

// `cell` as a double when it is exactly [+-]digits[.digits][(e|E)[+-]digits] (or with the
// digits only after the point: ".5"): no blank, no hex, no inf or nan, no thousands
// separator. kOutOfRange: beyond double's range (1e400).
Decimal decimal(const std::string& cell, double& value);

}  // namespace weldcpp
