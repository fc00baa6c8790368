#pragma once
// Command-line parsing shared by the pushflow tools: CLI11, with one behaviour everywhere.
//
//   --help, -h       prints the tool's (or the verb's) help to stdout; the tool exits 0
//   a bad command line (unknown option, missing or bad value, stray argument) prints
//                    "TOOL: MESSAGE NAMING THE FLAG" and "see TOOL --help" to stderr; the tool exits 1
//   numbers          accepted only when the whole text is a decimal number in range: Integer() refuses "1e3",
//                    "2x", "2.5" and "99999999999999999999999"; Number() refuses "nan", "inf" and "1.5s"
//
// Example:
//   CLI::App app;
//   pushflow::tool_cli::configure(&app, "usage: my-tool --out FILE [options]\n\nWhat it does.");
//   int trials = 10;
//   app.add_option("--trials", trials, "trials per goal (default 10)")->option_text("N")
//       ->transform(pushflow::tool_cli::Integer(1, 1000000));
//   if (const int rc = pushflow::tool_cli::parse(&app, "my-tool", argc, argv); rc >= 0) return rc;

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace pushflow::tool_cli {

constexpr int kUsageError = 1;  // the exit code of a bad command line, in every tool

// Help as the tools always printed it: the description holds the usage lines and the prose, then the options
// (NAME TEXT  doc, the doc stating the default), then the footer.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() { column_width(24); }
  std::string make_usage(const CLI::App*, std::string) const override { return ""; }
  std::string make_positionals(const CLI::App*) const override { return ""; }
  std::string make_subcommands(const CLI::App*, CLI::AppFormatMode) const override { return ""; }
};

// Sets the help (description: usage lines and prose; footer: what follows the options), -h/--help, and the
// parsing rules every tool shares: a repeated single-valued option takes its last value, options are grouped
// under "options:".
inline void configure(CLI::App* app, const std::string& description, const std::string& footer = "") {
  app->formatter(std::make_shared<HelpFormatter>());
  app->description(description);
  if (!footer.empty()) app->footer(footer);
  app->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)->group("options");
  app->set_help_flag("-h,--help", "this text");
  app->allow_extras();  // parse() names the first extra itself ("unknown option", "unexpected argument")
}

// A whole decimal integer in [min, max]; the text is rewritten in canonical form ("010" -> "10"), so CLI11's own
// conversion (which reads a leading 0 as octal) sees plain decimal. Add it with ->transform(), not ->check() (a
// check may not rewrite the text).
template <typename T>
CLI::Validator Integer(T min, T max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        T value{};
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (error == std::errc::result_out_of_range) return "is out of range " + range + ": '" + text + "'";
        if (text.empty() || error != std::errc() || stop != end) return "needs a whole number, got '" + text + "'";
        if (value < min || value > max) return "must be in " + range + ", got " + text;
        text = std::to_string(value);
        return "";
      },
      "INT in " + range);
}

// A finite decimal number in [min, max] (or (min, max] with min_exclusive); "nan", "inf" and "1.5s" are refused.
// The text is rewritten in canonical form (shortest round trip) so CLI11's conversion reads the same value
// (->transform() it).
inline CLI::Validator Number(double min = -std::numeric_limits<double>::max(),
                             double max = std::numeric_limits<double>::max(), bool min_exclusive = false) {
  char range[96];
  std::snprintf(range, sizeof range, "%s%g, %g]", min_exclusive ? "(" : "[", min, max);
  const std::string range_text = range;
  return CLI::Validator(
      [min, max, min_exclusive, range_text](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])) || end != text.c_str() + text.size() ||
            !std::isfinite(value)) {
          return "needs a finite number, got '" + text + "'";
        }
        if (value < min || value > max || (min_exclusive && value == min)) {
          return "must be in " + range_text + ", got " + text;
        }
        char canonical[40];
        for (int digits = 1; digits <= 17; ++digits) {  // the shortest text that reads back as the same value
          std::snprintf(canonical, sizeof canonical, "%.*g", digits, value);
          if (std::strtod(canonical, nullptr) == value) break;
        }
        text = canonical;
        return "";
      },
      "NUMBER in " + range_text);
}

// One of the given words ("relu", "tanh", "silu").
inline CLI::Validator OneOf(std::vector<std::string> words) {
  std::string list;
  for (const auto& w : words) list += (list.empty() ? "" : ", ") + w;
  return CLI::Validator(
      [words, list](std::string& text) -> std::string {
        for (const auto& w : words)
          if (text == w) return "";
        return "must be one of " + list + ", got '" + text + "'";
      },
      "one of " + list);
}

// Parses argv into app. Returns -1 when the tool should go on, else the exit code to return: 0 after --help (the
// help of the verb given, if any, on stdout), kUsageError after a bad command line (the message on stderr).
inline int parse(CLI::App* app, const std::string& tool, int argc, const char* const* argv) {
  auto refuse = [&](const std::string& message) {
    std::cerr << tool << ": " << message << "\nsee " << tool << " --help\n";
    return kUsageError;
  };
  try {
    app->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app->help();
    return 0;
  } catch (const CLI::ValidationError& e) {
    // "--trials: needs a whole number, got '1e3'" -> "--trials needs a whole number, got '1e3'"
    std::string message = e.what();
    if (const size_t colon = message.find(": "); colon != std::string::npos) message.erase(colon, 1);
    return refuse(message);
  } catch (const CLI::ArgumentMismatch& e) {
    // "--trials: 1 required INT missing" -> "--trials needs a value"
    const std::string message = e.what();
    const size_t colon = message.find(": ");
    if (colon != std::string::npos && message.find(" missing") != std::string::npos) {
      return refuse(message.substr(0, colon) + " needs a value");
    }
    return refuse(message);
  } catch (const CLI::ParseError& e) {
    return refuse(e.what());
  }
  const std::vector<std::string> extras = app->remaining(true);
  if (!extras.empty()) {
    const std::string& a = extras.front();
    if (a.size() > 1 && a[0] == '-') return refuse("unknown option '" + a + "'");
    return refuse("unexpected argument '" + a + "'");
  }
  return -1;
}

}  // namespace pushflow::tool_cli
