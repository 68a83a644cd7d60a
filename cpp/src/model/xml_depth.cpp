// XML nesting depth without recursion (issue 16; xml_depth.hpp says why).
#include "model/xml_depth.hpp"

#include <cstring>
#include <stdexcept>

namespace weldcpp {

std::size_t xml_depth(const std::string& xml, std::size_t limit) {
  const std::size_t n = xml.size();
  std::size_t depth = 0, deepest = 0, i = 0;
  auto starts = [&](std::size_t at, const char* s) { return xml.compare(at, std::strlen(s), s) == 0; };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (starts(i, "<!--")) {  // TinyXML ends a comment at the first "-->", wherever it is
      const std::size_t end = xml.find("-->", i + 4);
      if (end == std::string::npos) break;
      i = end + 3;
      continue;
    }
    if (starts(i, "<!") || starts(i, "<?") || starts(i, "</")) {
      // Declarations, CDATA, DOCTYPE and closing tags: to the first '>', the earliest end
      // TinyXML may give them (a CDATA section's text is then scanned as markup, which can
      // only over-count).
      const bool closing = starts(i, "</");
      const std::size_t end = xml.find('>', i + 2);
      if (end == std::string::npos) break;
      if (closing && depth > 0) --depth;
      i = end + 1;
      continue;
    }
    // An opening tag: up to its '>', skipping quoted attribute values (a '>' or '<' in
    // one is text); "/>" closes it at once.
    deepest = std::max(deepest, ++depth);
    if (deepest > limit) return deepest;
    std::size_t j = i + 1;
    while (j < n && xml[j] != '>') {
      if (xml[j] == '"' || xml[j] == '\'') {
        const std::size_t close = xml.find(xml[j], j + 1);
        if (close == std::string::npos) return deepest;  // an unterminated value: TinyXML stops there
        j = close;
      }
      ++j;
    }
    if (j >= n) break;
    if (xml[j - 1] == '/') --depth;
    i = j + 1;
  }
  return deepest;
}

void require_xml_depth(const std::string& xml, const std::string& source) {
  if (xml_depth(xml) > kMaxXmlDepth)
    throw std::invalid_argument(source + ": XML nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
}

}  // namespace weldcpp
