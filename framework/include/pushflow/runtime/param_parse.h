#pragma once
// Parameter text <-> typed values, with range and choice checks.

#include <pushflow/node.h>

#include <string>

namespace pushflow::runtime {

// Parses `text` as the spec's type and checks its range or choices. The error says what was expected.
Status parse_param(const ParamSpec& spec, const std::string& text, ParamValue* out);
Status check_param(const ParamSpec& spec, const ParamValue& value);

std::string format_param(const ParamValue& value);
// "[0, 100]", "one of: kf, ukf", or "" when unrestricted.
std::string describe_range(const ParamSpec& spec);

}  // namespace pushflow::runtime
