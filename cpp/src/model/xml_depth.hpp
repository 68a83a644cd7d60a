#pragma once
// A linear pre-scan of XML nesting depth, run before urdfdom's parser (issue 16). TinyXML
// 2.6.2, which urdfdom parses with, recurses once per nested element with no limit: XML
// nested 50,000 deep overflows the stack (SIGSEGV) before any error can be reported.
#include <cstddef>
#include <string>

namespace weldcpp {

// Assumption: a URDF nests a few levels (robot > link > collision > geometry > mesh);
// 64 leaves room for any real file and is far below what a thread's stack can take.
constexpr std::size_t kMaxXmlDepth = 64;

// The deepest element nesting of `xml`, counted without recursion, stopping at `limit` + 1.
// Never below TinyXML's own depth: comments are skipped to "-->" (as TinyXML does), quoted
// attribute values are skipped, and every other construct ends at its earliest possible
// end, so that nothing it might parse as an element is hidden from the count.
std::size_t xml_depth(const std::string& xml, std::size_t limit = kMaxXmlDepth);

// std::invalid_argument "SOURCE: XML nested deeper than 64 levels" when it is.
void require_xml_depth(const std::string& xml, const std::string& source);

}  // namespace weldcpp
