#include "spacemesh/app/options.h"

#include <cmath>
#include <sstream>

#include "spacemesh/util/numbers.h"

namespace spacemesh::app {

Vec3 parse_vec3(const std::string& text, const std::string& flag) {
  Vec3 v{};
  std::stringstream s(text);
  std::string part;
  int n = 0;
  while (std::getline(s, part, ',')) {
    if (n == 3)
      throw Error(flag + " must be X,Y,Z (three numbers), not '" + text + "'", ErrorKind::kUsage);
    v[n++] = parse_finite(part, flag, ErrorKind::kUsage);
  }
  if (n != 3)
    throw Error(flag + " must be X,Y,Z (three numbers), not '" + text + "'", ErrorKind::kUsage);
  return v;
}

ImageSize parse_size(const std::string& text, const std::string& flag) {
  const size_t x = text.find('x');
  if (x == std::string::npos)
    throw Error(flag + " must be WxH, not '" + text + "'", ErrorKind::kUsage);
  const double w = parse_finite(text.substr(0, x), flag + " width", ErrorKind::kUsage);
  const double h = parse_finite(text.substr(x + 1), flag + " height", ErrorKind::kUsage);
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > kMaxImageSide ||
      h > kMaxImageSide)
    throw Error(flag + " must be WxH with whole numbers 1.." + std::to_string(kMaxImageSide) +
                    ", not '" + text + "'",
                ErrorKind::kUsage);
  return {static_cast<int>(w), static_cast<int>(h)};
}

ShadeChoice parse_shade(const std::string& text, const std::string& flag) {
  static const std::pair<const char*, ShadeKind> kNames[] = {{"checker", ShadeKind::kChecker},
                                                             {"position", ShadeKind::kPosition},
                                                             {"boundary", ShadeKind::kBoundary},
                                                             {"depth", ShadeKind::kDepth},
                                                             {"steps", ShadeKind::kSteps}};
  for (const auto& [name, kind] : kNames)
    if (text == name) return {kind, "", {}};
  const std::string texture_prefix = "texture:";
  if (text.rfind(texture_prefix, 0) == 0 && text.size() > texture_prefix.size()) {
    const std::string list = text.substr(texture_prefix.size());
    if (list.find('=') == std::string::npos) return {ShadeKind::kTexture, list, {}};
    ShadeChoice choice{ShadeKind::kTexture, "", {}};
    auto bad = [&](const std::string& why) {
      return Error(flag + " " + text + ": " + why +
                       " (the list is KEY=FILE,... with KEY a boundary id or name, and at most "
                       "one FILE without a key for the other boundaries)",
                   ErrorKind::kUsage);
    };
    std::stringstream entries(list);
    std::string entry;
    bool any = false;
    while (std::getline(entries, entry, ',')) {
      any = true;
      const size_t eq = entry.find('=');
      if (entry.empty()) throw bad("an entry is empty");
      if (eq == std::string::npos) {
        if (!choice.texture_path.empty()) throw bad("two files without a boundary key");
        choice.texture_path = entry;
        continue;
      }
      const std::string key = entry.substr(0, eq), file = entry.substr(eq + 1);
      if (key.empty()) throw bad("entry '" + entry + "' has no boundary key");
      if (file.empty()) throw bad("entry '" + entry + "' has no file");
      for (const auto& [other, unused] : choice.boundary_textures)
        if (other == key) throw bad("boundary '" + key + "' is named twice");
      choice.boundary_textures.emplace_back(key, file);
    }
    if (!any || list.back() == ',') throw bad("an entry is empty");
    return choice;
  }
  throw Error(flag + " must be checker, position, boundary, depth, steps or texture:FILE, not '" +
                  text + "'",
              ErrorKind::kUsage);
}

std::array<double, 3> parse_sky_rotation(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');)
    values.push_back(parse_finite(part, flag, ErrorKind::kUsage));
  if (!text.empty() && text.back() == ',') values.clear();
  if (values.size() == 1) return {values[0], 0, 0};
  if (values.size() == 3) return {values[0], values[1], values[2]};
  throw Error(flag + " must be DEG (a yaw) or YAW,PITCH,ROLL in degrees, not '" + text + "'",
              ErrorKind::kUsage);
}

double checked_max_length(double max_length) {
  if (!std::isfinite(max_length) || max_length < 0)
    throw Error(
        "--max-length must be a finite length >= 0 (0: no bound), got " + format_number(max_length),
        ErrorKind::kUsage);
  return max_length;
}

void require_positive_steps(int max_steps, const std::string& flag) {
  if (max_steps < 1)
    throw Error(flag + " must be at least 1, got " + std::to_string(max_steps), ErrorKind::kUsage);
}

namespace {

// The flag for the parameter name that starts `text` at `at` and ends at a word boundary.
const std::pair<std::string, std::string>* flag_at(const std::string& text, size_t at,
                                                   const FlagNames& flags) {
  for (const auto& entry : flags) {
    const std::string& name = entry.first;
    if (text.compare(at, name.size(), name) != 0) continue;
    const size_t end = at + name.size();
    if (end == text.size() || text[end] == ' ' || text[end] == ':') return &entry;
  }
  return nullptr;
}

}  // namespace

Error with_flag_names(const Error& error, const FlagNames& flags) {
  const std::string message = error.what();
  const std::string joiner = " and ";
  std::string out;
  size_t at = 0;
  auto take_name = [&]() {
    if (const auto* entry = flag_at(message, at, flags)) {
      out += entry->second;
      at += entry->first.size();
    }
  };
  take_name();
  while (at < message.size()) {
    if (message.compare(at, joiner.size(), joiner) == 0) {
      out += joiner;
      at += joiner.size();
      take_name();
    } else {
      out += message[at++];
    }
  }
  return Error(out, error.kind());
}

}  // namespace spacemesh::app
