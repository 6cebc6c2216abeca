#include "spacemesh/meshing/domain.h"

#include <cmath>
#include <optional>
#include <sstream>

#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"

namespace spacemesh {

namespace {

std::vector<double> parse_numbers(const std::string& list, const std::string& field,
                                  const std::string& text) {
  std::vector<double> values;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    // Spaces around an item are fine ("0, 1"); anything else after the number is not.
    size_t last = item.size();
    while (last > 0 && std::isspace(static_cast<unsigned char>(item[last - 1]))) --last;
    const std::optional<double> v = try_parse_finite(item.substr(0, last));
    if (!v) throw Error(field + ": '" + item + "' in '" + text + "' is not a finite number");
    values.push_back(*v);
  }
  return values;
}

}  // namespace

Domain parse_domain(const std::string& text, const std::string& field) {
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  Domain d;
  const std::string forms = " (expected box:X0,Y0,Z0,X1,Y1,Z1, ball:R or shell:R0,R1)";
  if (kind == "box") {
    const auto v = parse_numbers(rest, field, text);
    if (v.size() != 6) throw Error(field + ": box needs 6 numbers, got '" + text + "'" + forms);
    d.kind = Domain::Kind::kBox;
    d.box_min = {v[0], v[1], v[2]};
    d.box_max = {v[3], v[4], v[5]};
    for (int c = 0; c < 3; ++c)
      if (!(d.box_max[c] > d.box_min[c]))
        throw Error(field + ": box '" + text + "' must have min < max on every axis");
  } else if (kind == "ball") {
    const auto v = parse_numbers(rest, field, text);
    if (v.size() != 1 || !(v[0] > 0))
      throw Error(field + ": ball needs one radius > 0, got '" + text + "'" + forms);
    d.kind = Domain::Kind::kBall;
    d.outer_radius = v[0];
  } else if (kind == "shell") {
    const auto v = parse_numbers(rest, field, text);
    if (v.size() != 2 || !(v[0] > 0) || !(v[1] > v[0]))
      throw Error(field + ": shell needs 0 < R0 < R1, got '" + text + "'" + forms);
    d.kind = Domain::Kind::kShell;
    d.inner_radius = v[0];
    d.outer_radius = v[1];
  } else {
    throw Error(field + ": unknown domain '" + text + "'" + forms);
  }
  return d;
}

std::string format_domain(const Domain& d) {
  std::ostringstream s;
  s.precision(17);
  switch (d.kind) {
    case Domain::Kind::kBox:
      s << "box:" << d.box_min[0] << "," << d.box_min[1] << "," << d.box_min[2] << ","
        << d.box_max[0] << "," << d.box_max[1] << "," << d.box_max[2];
      break;
    case Domain::Kind::kBall:
      s << "ball:" << d.outer_radius;
      break;
    case Domain::Kind::kShell:
      s << "shell:" << d.inner_radius << "," << d.outer_radius;
      break;
    case Domain::Kind::kSurfaces:
      s << "surfaces";
      break;
  }
  return s.str();
}

}  // namespace spacemesh
