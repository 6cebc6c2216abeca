#include "spacemesh/util/strict_toml_reader.h"

#include <cmath>
#include <sstream>

#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"

namespace spacemesh {

namespace {

[[noreturn]] void rethrow_parse_error(const toml::parse_error& e, const std::string& source) {
  std::ostringstream msg;
  msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
  throw Error(msg.str());
}

}  // namespace

std::string toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

toml::table parse_toml_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    rethrow_parse_error(e, source);
  }
}

toml::table parse_toml_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    rethrow_parse_error(e, path);
  }
}

StrictTomlReader::StrictTomlReader(std::string source, StrictTomlReaderOptions options)
    : source_(std::move(source)), options_(std::move(options)) {}

void StrictTomlReader::fail(const std::string& key, const std::string& what,
                            const toml::node* at) const {
  std::string message = source_;
  if (options_.with_lines && at && at->source().begin.line > 0)
    message += ":" + std::to_string(at->source().begin.line);
  message += ": ";
  if (!options_.where.empty()) message += options_.where + ": ";
  if (!key.empty()) message += "key '" + key + "': ";
  throw Error(message + what);
}

void StrictTomlReader::only_keys(const toml::table& t, const std::set<std::string>& allowed,
                                 const std::string& prefix, const std::string& context) const {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (allowed.count(key)) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(prefix + key, "unknown key (allowed" + context + ": " + list + ")", &v);
  }
}

const toml::table* StrictTomlReader::table(const toml::table& t, const std::string& key) const {
  const toml::node* n = t.get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(key, "must be a table [" + key + "]", n);
  return n->as_table();
}

const toml::node& StrictTomlReader::need(const toml::table& t, const std::string& key,
                                         const std::string& what) const {
  const toml::node* n = t.get(key);
  if (!n) fail(key, "missing (" + what + ")", &t);
  return *n;
}

double StrictTomlReader::number(const toml::node& n, const std::string& key) const {
  // toml++ refuses to convert an integer that a double cannot hold exactly, so integers are read
  // as integers and rounded here.
  if (auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
  if (auto d = n.value_exact<double>()) {
    if (!std::isfinite(*d)) fail(key, "must be a finite number", &n);
    return *d;
  }
  fail(key, "must be a number, got " + toml_type_name(n), &n);
}

double StrictTomlReader::positive(const toml::node& n, const std::string& key,
                                  const std::string& hint) const {
  const double v = number(n, key);
  if (!(v > 0)) fail(key, "must be > 0, got " + format_number(v) + hint, &n);
  return v;
}

int StrictTomlReader::integer(const toml::node& n, const std::string& key, int64_t lo,
                              int64_t hi) const {
  const auto i = n.value_exact<int64_t>();
  if (!i) fail(key, "must be an integer, got " + toml_type_name(n), &n);
  if (*i < lo || *i > hi)
    fail(key,
         "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
             std::to_string(*i),
         &n);
  return static_cast<int>(*i);
}

std::string StrictTomlReader::string(const toml::node& n, const std::string& key) const {
  if (auto s = n.value_exact<std::string>()) return *s;
  fail(key, "must be a string, got " + toml_type_name(n), &n);
}

std::vector<std::string> StrictTomlReader::strings(const toml::node& n,
                                                   const std::string& key) const {
  const toml::array* a = n.as_array();
  if (!a) fail(key, "must be an array of strings, got " + toml_type_name(n), &n);
  std::vector<std::string> out;
  for (size_t i = 0; i < a->size(); ++i)
    out.push_back(string(*a->get(i), key + "[" + std::to_string(i) + "]"));
  return out;
}

Vec3 StrictTomlReader::vec3(const toml::node& n, const std::string& key) const {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 3)
    fail(key,
         "must be an array of 3 numbers [x, y, z], got " +
             (a ? "an array of " + std::to_string(a->size()) : toml_type_name(n)),
         &n);
  Vec3 v{};
  for (size_t i = 0; i < 3; ++i) v[i] = number(*a->get(i), key + "[" + std::to_string(i) + "]");
  return v;
}

Vec3 StrictTomlReader::nonzero(const toml::node& n, const std::string& key) const {
  const Vec3 v = vec3(n, key);
  if (v[0] == 0 && v[1] == 0 && v[2] == 0) fail(key, "must not be the zero vector", &n);
  return v;
}

}  // namespace spacemesh
