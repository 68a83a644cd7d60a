#pragma once
// A JSON file read strictly and safely (issue 30), for the controller's scene file:
// - at most `max_bytes` bytes are read (a regular file; an endless one is refused);
// - nesting is counted by a first pass that builds no value, before nlohmann builds them:
//   a 400 KB array nested 200,000 deep crashed check_seam (SIGSEGV) when its error
//   message serialised it, recursively;
// - a key given twice in one object is an error (nlohmann keeps the last, silently);
// - every error names the file and the line ("scene.json:12: objects[0].name: a second
//   key 'name'"), with the field where there is one, and quotes no value whole.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace weldcpp {

using Json = nlohmann::json;

// Assumption: a weldcpp-scene/1 file nests 5 levels (objects[i].pose.xyz_m); 32 leaves
// room for any later version and keeps every later recursion (destruction, comparison)
// shallow.
constexpr std::size_t kMaxJsonDepth = 32;

// The file parsed. Throws std::invalid_argument "FILE:LINE: FIELD: what" (FILE: what when
// the file cannot be read). `raise_hint` ends the too-large message ("raise it with ...").
Json read_json_file(const std::string& file, std::size_t max_bytes, const std::string& raise_hint);

// A short description of a value for a message, built without recursion: a number, true,
// false or null as written; a string quoted, escaped (printable.hpp) and cut; a list or an
// object by its size ("a list of 200000 values").
std::string brief(const Json& j);

}  // namespace weldcpp
