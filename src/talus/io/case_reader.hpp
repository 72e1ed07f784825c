#pragma once
// The strict case reader: YAML case file (docs/case-format.md) -> validated config::Case.
//
// Every problem is collected and reported at once in one talus::CaseError whose messages read
//   FILE:LINE: key.path: found 'VALUE', expected WHAT
// where key.path uses the --set syntax (list items by index, e.g. geometry.blocks.0.min) and a
// problem coming from the N-th override is located at "--set:N" instead of FILE:LINE.
#include <string>
#include <vector>

#include "talus/config/case.hpp"

namespace talus::io {

// Reads the case file at path, applies the overrides ("key.path=value", value parsed as a YAML
// scalar or flow value; list items by index, list items with a `name` also by name, e.g.
// "materials.water.density=998"; "blocks.*" and "tanks.*" are short for "geometry.blocks.*" and
// "geometry.tanks.*"), then checks types, unknown keys and meaning (config::validate). Throws
// talus::CaseError with all problems (a missing file and a YAML syntax error are CaseErrors too).
// Case::source_file is path as given; Case::name defaults to the file name stem.
config::Case read_case(const std::string& path, const std::vector<std::string>& overrides = {});

// Same as read_case, from YAML text; name_for_messages stands for the file name in messages, in
// Case::source_file and for the default Case::name (its stem).
config::Case parse_case_string(const std::string& yaml_text, const std::string& name_for_messages,
                               const std::vector<std::string>& overrides = {});

// The case with every default filled in, as YAML in the same schema: reading it back gives an
// equal Case (doubles are written in their shortest round-trip form). Optional keys without a
// default (time.max_steps, numerics.dt_fixed) appear only when set.
std::string resolved_yaml(const config::Case& c);

}  // namespace talus::io
