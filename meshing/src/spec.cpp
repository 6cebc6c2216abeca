// TOML space files (toml++): strict parsing that names the file and key of every problem.
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "spacemesh/meshing/periodic.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"
#include "spacemesh/util/strict_toml_reader.h"

namespace spacemesh {

namespace {

// A bound that is given must bound something: 0 and negatives are refused.
const char* const kNoBoundHint = " (leave it out for no bound)";

SpaceSpec spec_from_table(const toml::table& root, const std::string& source,
                          const std::filesystem::path& base_dir) {
  const StrictTomlReader in(source);
  in.only_keys(root,
               {"space", "domain", "periodic", "twist", "parameters", "embedding", "metric",
                "surfaces", "resolution", "extrusion"},
               "", " here");
  SpaceSpec spec;
  const toml::node* space = root.get("space");
  if (!space) in.fail("space", "missing (the name of a space, e.g. space = \"blackhole\")");
  spec.space = in.string(*space, "space");
  // The space and its parameter names are checked against the registry here, so that the
  // message names the file and key.
  try {
    space_info(spec.space);
  } catch (const Error& e) {
    in.fail("space", e.what());
  }
  if (const toml::node* d = root.get("domain")) spec.domain = in.string(*d, "domain");
  if (const toml::node* d = root.get("periodic")) {
    spec.periodic = in.string(*d, "periodic");
    try {
      parse_periodic_axes(spec.periodic);
    } catch (const Error& e) {
      in.fail("periodic", e.what());
    }
  }
  if (const toml::node* d = root.get("twist")) {
    spec.twist = in.string(*d, "twist");
    try {
      parse_twist(spec.twist);
    } catch (const Error& e) {
      in.fail("twist", e.what());
    }
  }
  if (const toml::table* p = in.table(root, "parameters"))
    for (const auto& [k, v] : *p) {
      const std::string key = "parameters." + std::string(k.str());
      const double value = in.number(v, key);
      try {
        parameter_values(spec.space, {{std::string(k.str()), value}});
      } catch (const Error& e) {
        in.fail(key, e.what());
      }
      spec.parameters[std::string(k.str())] = value;
    }
  if (const toml::table* e = in.table(root, "embedding")) {
    in.only_keys(*e, {"w", "map"}, "embedding.", " here");
    if (const toml::node* w = e->get("w")) spec.w_expression = in.string(*w, "embedding.w");
    if (const toml::node* m = e->get("map")) {
      spec.map_expressions = in.strings(*m, "embedding.map");
      if (spec.map_expressions.size() != 4)
        in.fail("embedding.map", "needs exactly four expressions [X, Y, Z, W]");
    }
  }
  if (const toml::node* m = root.get("metric")) {
    spec.metric_expressions = in.strings(*m, "metric");
    if (spec.metric_expressions.size() != 6)
      in.fail("metric", "needs exactly six expressions [g11, g12, g13, g22, g23, g33], got " +
                            std::to_string(spec.metric_expressions.size()));
  }
  auto resolve = [&](const std::string& file) {
    const std::filesystem::path p(file);
    return p.is_absolute() ? file : (base_dir / p).lexically_normal().string();
  };
  if (const toml::table* s = in.table(root, "surfaces")) {
    in.only_keys(*s, {"outer", "inner", "outer_hash", "inner_hashes"}, "surfaces.", " here");
    if (const toml::node* o = s->get("outer"))
      spec.outer_surface = resolve(in.string(*o, "surfaces.outer"));
    if (const toml::node* i = s->get("inner"))
      for (const auto& f : in.strings(*i, "surfaces.inner"))
        spec.inner_surfaces.push_back(resolve(f));
    if (const toml::node* h = s->get("outer_hash")) {
      if (spec.outer_surface.empty())
        in.fail("surfaces.outer_hash", "is the hash of surfaces.outer, which is not given");
      spec.outer_surface_hash = in.string(*h, "surfaces.outer_hash");
    }
    if (const toml::node* h = s->get("inner_hashes")) {
      spec.inner_surface_hashes = in.strings(*h, "surfaces.inner_hashes");
      if (spec.inner_surface_hashes.size() != spec.inner_surfaces.size())
        in.fail("surfaces.inner_hashes",
                "needs one hash per inner surface (" + std::to_string(spec.inner_surfaces.size()) +
                    "), got " + std::to_string(spec.inner_surface_hashes.size()));
    }
  }
  if (const toml::table* r = in.table(root, "resolution")) {
    in.only_keys(*r,
                 {"max_volume", "max_edge", "quality", "min_dihedral", "tolerance",
                  "sphere_subdivisions", "max_refine_passes"},
                 "resolution.", " here");
    Resolution& res = spec.resolution;
    if (auto n = r->get("max_volume"))
      res.max_volume = in.positive(*n, "resolution.max_volume", kNoBoundHint);
    if (auto n = r->get("max_edge"))
      res.max_edge = in.positive(*n, "resolution.max_edge", kNoBoundHint);
    if (auto n = r->get("quality")) res.quality = in.number(*n, "resolution.quality");
    if (auto n = r->get("min_dihedral"))
      res.min_dihedral = in.number(*n, "resolution.min_dihedral");
    if (auto n = r->get("tolerance"))
      res.tolerance = in.positive(*n, "resolution.tolerance", kNoBoundHint);
    if (auto n = r->get("sphere_subdivisions"))
      res.sphere_subdivisions = in.integer(*n, "resolution.sphere_subdivisions", 0, 8);
    if (auto n = r->get("max_refine_passes"))
      res.max_refine_passes = in.integer(*n, "resolution.max_refine_passes", 0, 1000);
  }
  if (const toml::table* x = in.table(root, "extrusion")) {
    in.only_keys(*x, {"steps", "spacing", "subdivisions"}, "extrusion.", " here");
    if (auto n = x->get("steps")) spec.steps = in.integer(*n, "extrusion.steps", 1, 1000);
    if (auto n = x->get("spacing")) spec.spacing = in.string(*n, "extrusion.spacing");
    if (auto n = x->get("subdivisions"))
      spec.subdivisions = in.integer(*n, "extrusion.subdivisions", 0, 64);
  }
  // A key the space would ignore is refused here, with the file's name.
  try {
    require_applicable_settings(spec);
  } catch (const Error& e) {
    in.fail("", e.what());
  }
  return spec;
}

}  // namespace

void set_parameter(SpaceSpec& spec, const std::string& text, const std::string& option) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(option + " expects NAME=VALUE, got '" + text + "'", ErrorKind::kUsage);
  const std::string value = text.substr(eq + 1);
  spec.parameters[text.substr(0, eq)] = parse_finite(value, option + " " + text);
}

SpaceSpec parse_spec_text(const std::string& text, const std::string& source_name) {
  return spec_from_table(parse_toml_text(text, source_name), source_name,
                         std::filesystem::path("."));
}

SpaceSpec parse_spec_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such spec file");
  return spec_from_table(parse_toml_file(path), path, std::filesystem::path(path).parent_path());
}

std::string spec_to_toml(const SpaceSpec& spec) {
  toml::table root;
  root.insert("space", spec.space);
  if (!spec.domain.empty()) root.insert("domain", spec.domain);
  if (!spec.periodic.empty()) root.insert("periodic", spec.periodic);
  if (!spec.twist.empty()) root.insert("twist", spec.twist);
  if (!spec.parameters.empty()) {
    toml::table p;
    for (const auto& [k, v] : spec.parameters) p.insert(k, v);
    root.insert("parameters", p);
  }
  if (!spec.w_expression.empty() || !spec.map_expressions.empty()) {
    toml::table e;
    if (!spec.w_expression.empty()) e.insert("w", spec.w_expression);
    if (!spec.map_expressions.empty()) {
      toml::array a;
      for (const auto& m : spec.map_expressions) a.push_back(m);
      e.insert("map", a);
    }
    root.insert("embedding", e);
  }
  if (!spec.metric_expressions.empty()) {
    toml::array a;
    for (const auto& m : spec.metric_expressions) a.push_back(m);
    root.insert("metric", a);
  }
  if (!spec.outer_surface.empty()) {
    toml::table s;
    s.insert("outer", spec.outer_surface);
    toml::array inner;
    for (const auto& f : spec.inner_surfaces) inner.push_back(f);
    if (!inner.empty()) s.insert("inner", inner);
    if (!spec.outer_surface_hash.empty()) s.insert("outer_hash", spec.outer_surface_hash);
    toml::array inner_hashes;
    for (const auto& h : spec.inner_surface_hashes) inner_hashes.push_back(h);
    if (!inner_hashes.empty()) s.insert("inner_hashes", inner_hashes);
    root.insert("surfaces", s);
  }
  const Resolution& r = spec.resolution;
  toml::table res;
  if (r.max_volume > 0) res.insert("max_volume", r.max_volume);
  if (r.max_edge > 0) res.insert("max_edge", r.max_edge);
  res.insert("quality", r.quality);
  res.insert("min_dihedral", r.min_dihedral);
  if (r.tolerance > 0) res.insert("tolerance", r.tolerance);
  if (r.sphere_subdivisions >= 0) res.insert("sphere_subdivisions", r.sphere_subdivisions);
  res.insert("max_refine_passes", r.max_refine_passes);
  root.insert("resolution", res);
  if (spec.steps > 0 || !spec.spacing.empty() || spec.subdivisions >= 0) {
    toml::table x;
    if (spec.steps > 0) x.insert("steps", spec.steps);
    if (!spec.spacing.empty()) x.insert("spacing", spec.spacing);
    if (spec.subdivisions >= 0) x.insert("subdivisions", spec.subdivisions);
    root.insert("extrusion", x);
  }
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

}  // namespace spacemesh
