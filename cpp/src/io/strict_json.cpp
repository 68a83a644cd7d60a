// The strict JSON reader (strict_json.hpp says what and why).
#include "io/strict_json.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <unordered_set>
#include <vector>

#include "io/printable.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {

namespace {

// A pointer into the text that records how far nlohmann's lexer has read, so that an error
// found by the checking pass (Checker, below) can name its line.
struct Cursor {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  const char* p = nullptr;
  const char** progress = nullptr;
  reference operator*() const { return *p; }
  Cursor& operator++() {
    *progress = ++p;
    return *this;
  }
  Cursor operator++(int) {
    Cursor old = *this;
    ++*this;
    return old;
  }
  bool operator==(const Cursor& o) const { return p == o.p; }
  bool operator!=(const Cursor& o) const { return p != o.p; }
};

// One open object or list while parsing: its keys so far (objects) or the index of the
// element being read (lists).
struct Frame {
  bool list = false;
  std::size_t index = 0;
  std::string key;
  std::unordered_set<std::string> keys;
};

std::string field_of(const std::vector<Frame>& stack) {
  std::string out;
  for (const Frame& f : stack) {
    if (f.list)
      out += "[" + std::to_string(f.index) + "]";
    else if (!f.key.empty() || !f.keys.empty())
      out += (out.empty() ? "" : ".") + printable(f.key, 40);
  }
  return out.empty() ? "(top level)" : out;
}

std::string read_capped(const std::string& file, std::size_t max_bytes, const std::string& raise_hint) {
  require_regular_file(file, "scene file");  // a folder, FIFO or device: one line (issue 30)
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot read the scene file");
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (in) {  // by chunks, to one past the cap: a file growing while read is refused too
    in.read(chunk.data(), std::streamsize(chunk.size()));
    text.append(chunk.data(), std::size_t(in.gcount()));
    if (text.size() > max_bytes)
      throw std::invalid_argument(file + ": the scene file is larger than " + std::to_string(max_bytes) +
                                  " bytes (" + raise_hint + ")");
  }
  if (in.bad()) throw std::invalid_argument(file + ": read error");
  return text;
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 1,
// column 5: " prefix (the line is given by the caller).
std::string reason_of(const std::string& what) {
  std::string r = what;
  const std::size_t id = r.find("] ");
  if (r.rfind("[json.exception.", 0) == 0 && id != std::string::npos) r = r.substr(id + 2);
  const std::size_t at = r.find("parse error at line ");
  if (at == 0) {
    const std::size_t colon = r.find(": ");
    if (colon != std::string::npos) r = r.substr(colon + 2);
  }
  return printable(r, 160);
}

// A first pass over the text (nlohmann's SAX interface) that builds nothing: nesting,
// duplicate keys and every syntax error are found before any value exists. Not nlohmann's
// parser callback: its end_object scans the enclosing list once per object (quadratic:
// 100,000 objects took 9 s of a 10 s load).
class Checker {
 public:
  Checker(const std::string& file, const char* begin, const char* const& progress)
      : file_(file), begin_(begin), progress_(progress) {}
  bool null() { return done(); }
  bool boolean(bool) { return done(); }
  bool number_integer(Json::number_integer_t) { return done(); }
  bool number_unsigned(Json::number_unsigned_t) { return done(); }
  bool number_float(Json::number_float_t, const Json::string_t&) { return done(); }
  bool string(Json::string_t&) { return done(); }
  bool binary(Json::binary_t&) { return done(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(Json::string_t& k) {
    Frame& f = stack_.back();
    f.key = k;
    if (!f.keys.insert(k).second) fail(field_of(stack_) + ": a second key '" + printable(k, 40) + "'");
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const Json::exception& e) {
    if (e.id == 406) fail(field_of(stack_) + ": " + reason_of(e.what()));  // a number beyond double's range
    fail("not valid JSON: " + reason_of(e.what()));
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(file_ + ":" + std::to_string(1 + std::count(begin_, progress_, '\n')) + ": " + what);
  }
  bool open(bool list) {
    if (stack_.size() >= kMaxJsonDepth)
      fail(field_of(stack_) + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    stack_.push_back(Frame{list, 0, {}, {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return done();
  }
  bool done() {  // one value finished: the next element of its list
    if (!stack_.empty() && stack_.back().list) ++stack_.back().index;
    return true;
  }
  const std::string& file_;
  const char* begin_;
  const char* const& progress_;
  std::vector<Frame> stack_;
};

}  // namespace

Json read_json_file(const std::string& file, std::size_t max_bytes, const std::string& raise_hint) {
  const std::string text = read_capped(file, max_bytes, raise_hint);
  const char* begin = text.data();
  const char* progress = begin;
  Checker checker(file, begin, progress);
  Json::sax_parse(Cursor{begin, &progress}, Cursor{begin + text.size(), &progress}, &checker);
  // Then the values, by nlohmann's own parser (without recursion): the text is known good.
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    throw std::invalid_argument(file + ": not valid JSON: " + reason_of(e.what()));
  }
}

std::string brief(const Json& j) {
  if (j.is_array()) return "a list of " + std::to_string(j.size()) + (j.size() == 1 ? " value" : " values");
  if (j.is_object()) return "an object of " + std::to_string(j.size()) + (j.size() == 1 ? " key" : " keys");
  if (j.is_string()) return "\"" + printable(j.get_ref<const std::string&>(), 40) + "\"";
  return j.dump();  // a number, true, false or null: short
}

}  // namespace weldcpp
