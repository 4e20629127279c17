// CLI11 number options through cli/numbers.hpp: CLI11 alone takes "nan", "inf", and "-1" into an unsigned (wrapped).
#include "cli/number_options.hpp"

#include <string>

namespace wmaze::cli {

namespace {

// The CLI11 type of an option ("FLOAT", "INT", "UINT", "TEXT"...), before any check's ":description".
std::string type_of(const CLI::Option& opt) {
  const std::string full = opt.get_type_name();
  return full.substr(0, full.find(':'));
}

}  // namespace

CLI::Validator range(const Bounds& b) {
  return CLI::Validator(
      [b](std::string& text) {
        double v = 0.0;
        if (std::string p = read_real(text, v); !p.empty()) return p;
        return outside(v, b, text);
      },
      "in " + describe(b));
}

void check_numbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size_max() == 0) continue;  // a flag
    const std::string type = type_of(*opt);
    // Whole numbers are handed on in canonical decimal, so CLI11 never reads "010" as octal.
    if (type == "FLOAT") {
      opt->transform(CLI::Validator([](std::string& text) {
        double v = 0.0;
        return read_real(text, v);
      }, ""));
    } else if (type == "INT") {
      opt->transform(CLI::Validator([](std::string& text) {
        std::int64_t v = 0;
        std::string p = read_whole(text, v);
        if (p.empty()) text = std::to_string(v);
        return p;
      }, ""));
    } else if (type == "UINT") {
      opt->transform(CLI::Validator([](std::string& text) {
        std::uint64_t v = 0;
        std::string p = read_natural(text, v);
        if (p.empty()) text = std::to_string(v);
        return p;
      }, ""));
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) check_numbers(*sub);
}

}  // namespace wmaze::cli
