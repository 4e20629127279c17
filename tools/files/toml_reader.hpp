// One validating reader for every TOML file the programs load (scenarios, vision configs, the pool task): each
// error names the file, the line and the key, e.g. "scenarios/lab.toml:12: render.lens.k1: must be a number",
// and a key the reader does not know is an error, so that a typo never falls back to a default silently.
// `Error` is the loader's own exception type, constructed from the message.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>
#include <toml++/toml.h>

namespace wmaze::files {

template <typename Error>
class TomlReader {
 public:
  explicit TomlReader(std::string source) : source_(std::move(source)) {}

  [[nodiscard]] const std::string& source() const { return source_; }

  [[noreturn]] void fail(const toml::node* where, std::string_view key, std::string_view what) const {
    std::ostringstream msg;
    msg << source_;
    if (where != nullptr && where->source().begin.line > 0) msg << ':' << where->source().begin.line;
    msg << ": " << key << ": " << what;
    throw Error(msg.str());
  }

  // Unknown keys are errors; the message lists the allowed ones.
  void only_keys(const toml::table& t, std::string_view path, std::initializer_list<std::string_view> allowed) const {
    for (auto&& [k, v] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
        std::ostringstream what;
        what << "unknown key (allowed:";
        for (std::string_view a : allowed) what << ' ' << a;
        what << ')';
        fail(&v, join(path, k.str()), what.str());
      }
    }
  }

  static std::string join(std::string_view path, std::string_view key) {
    return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
  }
  static std::string index(std::string_view path, std::size_t i) {
    return std::string(path) + "[" + std::to_string(i) + "]";
  }
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  const toml::node& need(const toml::table& t, std::string_view path, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) fail(&t, join(path, key), "missing");
    return *n;
  }

  const toml::table& table(const toml::table& t, std::string_view path, std::string_view key) const {
    const toml::node& n = need(t, path, key);
    if (!n.is_table()) fail(&n, join(path, key), "must be a table");
    return *n.as_table();
  }
  // nullptr when absent.
  const toml::table* maybe_table(const toml::table& t, std::string_view path, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail(n, join(path, key), "must be a table");
    return n->as_table();
  }

  const toml::array& array(const toml::table& t, std::string_view path, std::string_view key) const {
    const toml::node& n = need(t, path, key);
    if (!n.is_array()) fail(&n, join(path, key), "must be an array");
    return *n.as_array();
  }

  const toml::table& element_table(const toml::array& a, std::size_t i, std::string_view path) const {
    const toml::table* t = a.get(i)->as_table();
    if (t == nullptr) fail(a.get(i), index(path, i), "must be a table");
    return *t;
  }

  // Integers count as numbers; NaN and infinities do not.
  double number(const toml::node& n, std::string_view key) const {
    std::optional<double> v = n.value_exact<double>();
    if (!v) {
      if (auto i = n.value_exact<std::int64_t>()) v = static_cast<double>(*i);
    }
    if (!v) fail(&n, key, "must be a number");
    if (!std::isfinite(*v)) fail(&n, key, "must be a finite number, got " + fmt(*v));
    return *v;
  }
  double number(const toml::table& t, std::string_view path, std::string_view key) const {
    return number(need(t, path, key), join(path, key));
  }
  std::optional<double> maybe_number(const toml::table& t, std::string_view path, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return std::nullopt;
    return number(*n, join(path, key));
  }
  // In [lo, hi].
  double number_in(const toml::node& n, std::string_view key, double lo, double hi) const {
    const double v = number(n, key);
    if (!(v >= lo && v <= hi)) fail(&n, key, "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    return v;
  }
  double number_in(const toml::table& t, std::string_view path, std::string_view key, double lo, double hi) const {
    return number_in(need(t, path, key), join(path, key), lo, hi);
  }
  // Leaves `out` as it is when the key is absent.
  void maybe_number_in(const toml::table& t, std::string_view path, std::string_view key, double lo, double hi,
                       double& out) const {
    if (const toml::node* n = t.get(key)) out = number_in(*n, join(path, key), lo, hi);
  }
  double positive(const toml::table& t, std::string_view path, std::string_view key) const {
    const double v = number(t, path, key);
    if (!(v > 0.0)) fail(t.get(key), join(path, key), "must be positive, got " + fmt(v));
    return v;
  }
  double non_negative(const toml::table& t, std::string_view path, std::string_view key) const {
    const double v = number(t, path, key);
    if (!(v >= 0.0)) fail(t.get(key), join(path, key), "must not be negative, got " + fmt(v));
    return v;
  }

  int integer_in(const toml::node& n, std::string_view key, int lo, int hi) const {
    auto v = n.value_exact<std::int64_t>();
    if (!v) fail(&n, key, "must be an integer");
    if (*v < lo || *v > hi) {
      fail(&n, key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(*v));
    }
    return static_cast<int>(*v);
  }
  int integer_in(const toml::table& t, std::string_view path, std::string_view key, int lo, int hi) const {
    return integer_in(need(t, path, key), join(path, key), lo, hi);
  }
  void maybe_integer_in(const toml::table& t, std::string_view path, std::string_view key, int lo, int hi, int& out) const {
    if (const toml::node* n = t.get(key)) out = integer_in(*n, join(path, key), lo, hi);
  }

  std::string string(const toml::table& t, std::string_view path, std::string_view key) const {
    const toml::node& n = need(t, path, key);
    auto s = n.value_exact<std::string>();
    if (!s) fail(&n, join(path, key), "must be a string");
    return *s;
  }
  std::optional<std::string> maybe_string(const toml::table& t, std::string_view path, std::string_view key) const {
    if (t.get(key) == nullptr) return std::nullopt;
    return string(t, path, key);
  }

  // An array of strings; empty when the key is absent.
  std::vector<std::string> maybe_strings(const toml::table& t, std::string_view path, std::string_view key) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (n == nullptr) return out;
    const std::string list = join(path, key);
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(n, list, "must be an array of strings");
    for (std::size_t i = 0; i < a->size(); ++i) {
      auto s = a->get(i)->value_exact<std::string>();
      if (!s) fail(a->get(i), index(list, i), "must be a string");
      out.push_back(*s);
    }
    return out;
  }

  // [x, y]; `what` says what the pair is ("a point [x, y] in metres").
  std::array<double, 2> pair(const toml::node& n, std::string_view key, std::string_view what) const {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != 2) fail(&n, key, "must be " + std::string(what));
    return {number(*a->get(0), key), number(*a->get(1), key)};
  }

 private:
  std::string source_;
};

// Parses a file or a text; a syntax error is "SOURCE:LINE: (TOML syntax): ..." as an `Error`.
template <typename Error>
toml::table parse_toml_file(const std::filesystem::path& file) {
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << file.string();
    if (e.source().begin.line > 0) msg << ':' << e.source().begin.line;
    msg << ": (TOML syntax): " << e.description();
    throw Error(msg.str());
  }
}
template <typename Error>
toml::table parse_toml_text(std::string_view text, std::string_view source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source_name << ':' << e.source().begin.line << ": (TOML syntax): " << e.description();
    throw Error(msg.str());
  }
}

}  // namespace wmaze::files
