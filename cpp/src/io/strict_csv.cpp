// Strict CSV lines and numbers (strict_csv.hpp says why).
#include "io/strict_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace weldcpp {

LineReader::LineReader(const std::string& file, std::size_t max_line_bytes, std::string raise_hint)
    : file_(file), max_(max_line_bytes), hint_(std::move(raise_hint)), f_(std::fopen(file.c_str(), "rb"), &std::fclose),
      buf_(1 << 16) {
  if (!f_) throw std::invalid_argument(file + ": cannot read the path file");
}

bool LineReader::fill() {
  begin_ = 0;
  end_ = std::fread(buf_.data(), 1, buf_.size(), f_.get());
  if (std::ferror(f_.get())) throw std::invalid_argument(file_ + ":" + std::to_string(number_ + 1) + ": read error");
  return end_ > 0;
}

bool LineReader::next(std::string& line) {
  line.clear();
  bool any = false;  // a last line without "\n" is a line
  for (;;) {
    if (begin_ == end_ && !fill()) {
      if (!any) return false;
      break;
    }
    any = true;
    const char* start = buf_.data() + begin_;
    const void* nl = std::memchr(start, '\n', end_ - begin_);
    const std::size_t n = nl ? std::size_t(static_cast<const char*>(nl) - start) : end_ - begin_;
    // +1: room for the '\r' of "\r\n", removed below.
    if (line.size() + n > max_ + 1)
      throw std::invalid_argument(file_ + ":" + std::to_string(number_ + 1) + ": a line longer than " +
                                  std::to_string(max_) + " bytes (" + hint_ + ")");
    line.append(start, n);
    begin_ += n;
    if (nl) {
      ++begin_;
      break;
    }
  }
  ++number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() > max_)
    throw std::invalid_argument(file_ + ":" + std::to_string(number_) + ": a line longer than " +
                                std::to_string(max_) + " bytes (" + hint_ + ")");
  return true;
}

namespace {

// The power of ten of a well-formed decimal's first non-zero digit (1.5e3: 3, 0.02: -2),
// the exponent's digits capped (only its sign matters to the caller).
long decimal_exponent(const std::string& cell) {
  const std::size_t start = (cell[0] == '+' || cell[0] == '-') ? 1 : 0;
  const std::size_t e = std::min(cell.find_first_of("eE"), cell.size());
  const std::size_t dot = std::min(cell.find('.'), e);
  long place = -1000000000L;  // all zeros: as if tiny
  for (std::size_t k = start; k < e; ++k)
    if (k != dot && cell[k] != '0') {
      place = k < dot ? long(dot - k) - 1 : -long(k - dot);
      break;
    }
  long exponent = 0;
  if (e < cell.size()) {
    for (std::size_t k = e + 1; k < cell.size(); ++k)
      if (cell[k] >= '0' && cell[k] <= '9') exponent = std::min(10L * exponent + (cell[k] - '0'), 1000000000L);
    if (e + 1 < cell.size() && cell[e + 1] == '-') exponent = -exponent;
  }
  return place + exponent;
}

}  // namespace

Decimal decimal(const std::string& cell, double& value) {
  const char* p = cell.data();
  const char* const end = p + cell.size();
  auto digits = [&] {
    const char* s = p;
    while (p < end && *p >= '0' && *p <= '9') ++p;
    return p > s;
  };
  if (p < end && (*p == '+' || *p == '-')) ++p;
  const char* number = !cell.empty() && cell[0] == '+' ? p : cell.data();  // from_chars takes no '+'
  bool mantissa = digits();
  if (p < end && *p == '.') {
    ++p;
    mantissa = digits() || mantissa;
  }
  if (!mantissa) return Decimal::kNotDecimal;
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    if (p < end && (*p == '+' || *p == '-')) ++p;
    if (!digits()) return Decimal::kNotDecimal;
  }
  if (p != end) return Decimal::kNotDecimal;
  const auto r = std::from_chars(number, end, value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // Beyond double's range, or below its smallest subnormal: 1e-400 is a decimal that
    // rounds to 0 (as Python and strtod read it), 1e400 is refused.
    if (decimal_exponent(cell) > 0) return Decimal::kOutOfRange;
    value = cell[0] == '-' ? -0.0 : 0.0;
    return Decimal::kOk;
  }
  return r.ec == std::errc() && r.ptr == end ? Decimal::kOk : Decimal::kNotDecimal;
}

}  // namespace weldcpp
