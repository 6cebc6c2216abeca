// Strict reading of TOML tables (toml++) for every file format that is TOML: space specs, scenes
// and camera paths. Each problem is an Error that names the file, the table it is in and the key.
//
// This header includes toml++, so it is the toml++ corner: the libraries include it from their
// .cpp files only, and link spacemesh_toml_reader privately; no public header includes it.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "spacemesh/util/vec.h"

namespace spacemesh {

struct StrictTomlReaderOptions {
  // Printed after the source, before the key: "camera", "objects[2] 'ball'".
  std::string where;
  // Messages give the line of the offending node ("file.toml:12: key ..."), where it has one.
  bool with_lines = false;
};

class StrictTomlReader {
 public:
  explicit StrictTomlReader(std::string source, StrictTomlReaderOptions options = {});

  // "<source>[:<line>]: [<where>: ][key '<key>': ]<what>". The line is that of `at`, when the
  // reader was asked for lines and the node has one.
  [[noreturn]] void fail(const std::string& key, const std::string& what,
                         const toml::node* at = nullptr) const;

  // Refuses any key of `t` outside `allowed`: "unknown key (allowed<context>: a, b, c)", keyed
  // `prefix` + the key ("resolution.", " here", " for a sphere").
  void only_keys(const toml::table& t, const std::set<std::string>& allowed,
                 const std::string& prefix = "", const std::string& context = "") const;

  // The subtable `key` of `t`, or nullptr when absent; present but not a table is an error.
  const toml::table* table(const toml::table& t, const std::string& key) const;
  // The node `key` of `t`; absent is an error saying what it should have been.
  const toml::node& need(const toml::table& t, const std::string& key,
                         const std::string& what) const;

  // An integer or a finite float, as a double.
  double number(const toml::node& n, const std::string& key) const;
  // A number > 0; `hint` is appended to the refusal ("leave it out for no bound").
  double positive(const toml::node& n, const std::string& key, const std::string& hint = "") const;
  // Every integer setting is stored in an int; the range check keeps a huge value from wrapping
  // around into a small, plausible one.
  int integer(const toml::node& n, const std::string& key, int64_t lo, int64_t hi) const;
  std::string string(const toml::node& n, const std::string& key) const;
  std::vector<std::string> strings(const toml::node& n, const std::string& key) const;
  // An array of exactly 3 numbers; an element is named key[i].
  Vec3 vec3(const toml::node& n, const std::string& key) const;
  Vec3 nonzero(const toml::node& n, const std::string& key) const;

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  StrictTomlReaderOptions options_;
};

// "a string", "an integer", "a float", ...: what a node is, for messages.
std::string toml_type_name(const toml::node& n);

// Parse TOML text, or a file; a syntax error becomes an Error "<source>:<line>:<column>: <what>".
toml::table parse_toml_text(const std::string& text, const std::string& source);
toml::table parse_toml_file(const std::string& path);

}  // namespace spacemesh
