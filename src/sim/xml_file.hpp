#pragma once
/// Reading SUMO's XML files with pugixml (issue 14: one real XML parser, no scanners over XML).
/// Private to src/sim: pugixml stays out of the public headers.
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>

namespace swarmdrive::sim::detail {

/// The file's bytes; InputError "PATH: cannot open file (...)" / "PATH: is a directory ...".
std::string read_file_bytes(const std::string& path);

/// Parses `bytes` (the content of `path`) into `doc`; comments are dropped. A document that is
/// not well-formed is an InputError "PATH: not well-formed XML (line L): <pugixml's reason>".
void parse_xml(const std::string& path, const std::string& bytes, pugi::xml_document& doc);

/// A SUMO time value in seconds: a number ("14400", "0.5") or SUMO's "[D:]H:M:S" ("4:00:00");
/// nullopt for anything else ("triggered", "now", "begin", "").
std::optional<double> parse_sumo_time(std::string_view text);

/// Calls f(element) for every element below `root` in document order, without recursion (deep
/// nesting cannot overflow the stack).
template <class F>
void for_each_element(const pugi::xml_node& root, F&& f) {
  pugi::xml_node node = root.first_child();
  while (node && node != root) {
    if (node.type() == pugi::node_element) f(node);
    if (node.first_child()) {
      node = node.first_child();
      continue;
    }
    while (node && node != root && !node.next_sibling()) node = node.parent();
    if (node && node != root) node = node.next_sibling();
  }
}

}  // namespace swarmdrive::sim::detail
