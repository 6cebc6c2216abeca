#include "spacemesh/app/spacemesh_cli.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <set>
#include <string>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/mesh_2d_commands.h"
#include "spacemesh/app/mesh_commands.h"
#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"

namespace spacemesh::app {

namespace {

// A bound given on the command line must bound something (leaving the option out means none).
const CLI::Validator kPositive(
    [](std::string& text) {
      double v = 0;
      const bool ok = CLI::detail::lexical_cast(text, v) && v > 0 && std::isfinite(v);
      return ok ? std::string() : "must be a finite number > 0, got '" + text + "'";
    },
    "> 0", "positive");

// Flags that set one space parameter: the flag, the parameter, what it means.
constexpr const char* kParameterShortcuts[][3] = {{"--rs", "rs", "Schwarzschild radius"},
                                                  {"--r-in", "r_in", "inner radius"},
                                                  {"--r-out", "r_out", "outer radius"},
                                                  {"--k", "k", "hypercone slope"}};

// Generate's flags for spec settings, by the setting's key (SpaceInfo::settings).
constexpr const char* kSettingFlags[][2] = {{"--domain", "domain"},
                                            {"--periodic", "periodic"},
                                            {"--twist", "twist"},
                                            {"--w", "w"},
                                            {"--map", "map"},
                                            {"--metric", "metric"},
                                            {"--outer", "outer"},
                                            {"--inner", "inner"},
                                            {"--max-volume", "max_volume"},
                                            {"--quality", "quality"},
                                            {"--min-dihedral", "min_dihedral"},
                                            {"--max-edge", "max_edge"},
                                            {"--tolerance", "tolerance"},
                                            {"--sphere-subdivisions", "sphere_subdivisions"},
                                            {"--steps", "steps"},
                                            {"--spacing", "spacing"},
                                            {"--subdivisions", "subdivisions"}};

// What the space takes, in flags: its settings' flags and its parameters.
std::string flags_taken(const SpaceInfo& info) {
  std::string list;
  for (const auto& [flag, key] : kSettingFlags)
    if (std::find(info.settings.begin(), info.settings.end(), key) != info.settings.end())
      list += (list.empty() ? "" : ", ") + std::string(flag);
  for (const ParameterInfo& p : info.parameters) {
    std::string flag = "--param " + p.name + "=V";
    for (const auto& [option, name, meaning] : kParameterShortcuts)
      if (p.name == name) flag = option;
    list += (list.empty() ? "" : ", ") + flag;
  }
  if (info.name == "expr" || info.name == "surfaces") list += ", --param NAME=V";
  return list;
}

// The spec a .vtu written by `spacemesh generate` stores (its field data "spec").
SpaceSpec stored_spec(const std::string& path) {
  const SpaceMesh mesh = read_vtu(path);
  if (mesh.metadata.spec_toml.empty())
    throw Error(path +
                ": carries no stored spec (not written by spacemesh generate?), so "
                "--from cannot regenerate it");
  return parse_spec_text(mesh.metadata.spec_toml, path + " (its stored spec)");
}

// A flag the chosen space would ignore is a usage error that says what the space takes; a space
// named on the command line must be the spec file's.
void require_applicable_flags(const CLI::App& generate, const GenerateCommand& g) {
  if (g.has_spec_file && !g.space_name.empty() && g.space_name != g.spec.space)
    throw Error("the space '" + g.space_name + "' is not the spec file's space '" + g.spec.space +
                    "'; name one space (leave out the name to use the spec file's)",
                ErrorKind::kUsage);
  const std::string space = g.space_name.empty() ? g.spec.space : g.space_name;
  const SpaceInfo& info = space_info(space);
  for (const auto& [flag, key] : kSettingFlags)
    if (generate.count(flag) > 0 &&
        std::find(info.settings.begin(), info.settings.end(), key) == info.settings.end())
      throw Error(std::string(flag) + " does not apply to space '" + space + "' (it takes " +
                      flags_taken(info) + ")",
                  ErrorKind::kUsage);
}

struct SpacemeshCommands {
  GenerateCommand generate;
  std::map<std::string, double> shortcut_values;  // every --rs, --r-in, ... (given or not)
  std::string spec_file;
  std::string from_mesh;  // generate --from: the spec stored in this .vtu
  std::string mesh;       // check and info
  std::string help_topic;
  bool json = false;
  int dim = 3;               // generate --dim
  std::string surface_file;  // generate --dim 2 surface --surface FILE
};

struct SpacemeshApps {
  CLI::App* generate = nullptr;
  CLI::App* check = nullptr;
  CLI::App* info = nullptr;
  CLI::App* help = nullptr;
};

// Declares the subcommands on `app`, writing what is given into `commands`.
SpacemeshApps add_spacemesh_options(CLI::App& app, SpacemeshCommands& commands) {
  app.description(
      "spacemesh: build piecewise-linear space-meshes of curved 3D spaces embedded in R^4");
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("spacemesh ") + SPACEMESH_VERSION);
  SpacemeshApps apps;
  GenerateCommand& g = commands.generate;
  SpaceSpec& spec = g.spec;
  CLI::App* gen = apps.generate =
      app.add_subcommand("generate", "generate a space-mesh and write it as .vtu");
  // The space list belongs to generate only: check and info read meshes.
  gen->footer(spaces_help_text());
  gen->add_option("space", g.space_name, "space name (see below); optional with --spec");
  CLI::Option* spec_option =
      gen->add_option("--spec", commands.spec_file, "TOML space file (data/spaces/*.toml)");
  gen->add_option("--from", commands.from_mesh,
                  "regenerate from the spec a .vtu stored (other options change it)")
      ->excludes(spec_option);
  gen->add_option("--domain", spec.domain, "box:X0,Y0,Z0,X1,Y1,Z1 | ball:R | shell:R0,R1");
  gen->add_option("--periodic", spec.periodic,
                  "flat box: glue opposite faces along x | y | z | xy | xz | yz | xyz "
                  "(xyz: the 3-torus; docs/gluing.md)");
  gen->add_option("--twist", spec.twist,
                  "periodic box: glue the z faces turned by z:90 | z:180 | z:270 about the box's "
                  "centre line (with --periodic xyz: the quarter- and half-turn spaces)");
  gen->add_option("--param", g.params, "space or expression parameter NAME=VALUE (repeatable)");
  for (const auto& [option, name, meaning] : kParameterShortcuts)
    gen->add_option(option, commands.shortcut_values[name],
                    std::string(meaning) + " (same as --param " + name + "=...)");
  gen->add_option("--w", spec.w_expression, "expr/surfaces: w = f(x,y,z,r; params) (muparser)");
  gen->add_option("--map", g.map_text, "expr: full map \"X;Y;Z;W\" of four expressions");
  gen->add_option("--metric", g.metric_text,
                  "metric: the chart metric \"g11;g12;g13;g22;g23;g33\" as six expressions "
                  "(muparser; x, y, z, r and parameters)");
  gen->add_option("--outer", spec.outer_surface, "surfaces: outer boundary (OFF/OBJ/STL/PLY)");
  gen->add_option("--inner", spec.inner_surfaces, "surfaces: a hole's boundary (repeatable)");
  // The resolution bounds have no single default: without any of --max-volume, --max-edge and
  // --tolerance each space uses its own (README, "Resolution").
  const std::string per_space =
      " (default: the space's own when none of --max-volume, --max-edge, "
      "--tolerance is given; see README)";
  gen->add_option("--max-volume", spec.resolution.max_volume,
                  "TetGen max tet volume, in the chart" + per_space)
      ->check(kPositive);
  gen->add_option("--quality", spec.resolution.quality, "TetGen radius-edge bound (0 = off)")
      ->capture_default_str();
  gen->add_option("--min-dihedral", spec.resolution.min_dihedral,
                  "TetGen minimum dihedral angle, degrees (against slivers)")
      ->capture_default_str();
  gen->add_option("--max-edge", spec.resolution.max_edge, "max tet edge length, in R^4" + per_space)
      ->check(kPositive);
  gen->add_option("--tolerance", spec.resolution.tolerance,
                  "refine until every tet's linear interpolation is within E of the space, along "
                  "its normal in R^4 (metric spaces: until the metric's relative variation over "
                  "every tet is at most E)" +
                      per_space)
      ->check(kPositive);
  gen->add_option("--sphere-subdivisions", spec.resolution.sphere_subdivisions,
                  "icosphere level (0-8; level L has 20 4^L triangles) of spherical chart "
                  "boundaries (default: from --max-edge or --max-volume, else 3)")
      ->check(CLI::Range(0, 8).description(""));
  gen->add_option("--max-memory", g.max_memory,
                  "refuse meshes estimated to need more memory than SIZE (512M, 4G; default: $" +
                      std::string(kMaxMemoryVariable) + " or half the RAM)");
  gen->add_option("--steps", spec.steps, "extrusion recipes: number of extrusion steps");
  gen->add_option("--spacing", spec.spacing, "extrusion recipes: linear | quadratic");
  gen->add_option("--subdivisions", spec.subdivisions, "extrusion recipes: icosphere/cube level");
  gen->add_option("-o,--output", g.output, "output .vtu")->required();
  gen->add_option("--boundary", g.boundary_output, "also write the boundary faces as .vtp");
  gen->add_option("--bases", g.bases_output, "also write the tracer's packed bases (.bases)");
  gen->add_flag("--compress", g.compress, "zlib-compress the .vtu appended data");
  gen->add_flag("--no-check", g.no_check, "write the mesh even if a check fails");
  gen->add_flag("--quiet", g.quiet, "no progress on stderr");
  gen->add_option("--dim", commands.dim,
                  "2: a 2D space, a surface in R^3 (flat, blackhole; docs/spaces_2d.md)")
      ->check(CLI::Range(2, 3).description(""))
      ->capture_default_str();
  gen->add_option("--surface", commands.surface_file,
                  "--dim 2 surface: the triangle surface (OFF/OBJ/STL/PLY) that is the space");

  apps.check = app.add_subcommand("check", "run every validity check; exit 0 only if all pass");
  apps.check->add_option("mesh", commands.mesh, "mesh .vtu")->required();
  apps.check->add_flag("--json", commands.json, "print the report as JSON");
  apps.info = app.add_subcommand("info", "counts, bounding boxes, quality and boundaries");
  apps.info->add_option("mesh", commands.mesh, "mesh .vtu")->required();
  apps.info->add_flag("--json", commands.json, "print as JSON");
  apps.help = app.add_subcommand("help", "print this help, or a subcommand's (help generate)");
  apps.help->add_option("subcommand", commands.help_topic, "generate, check or info");
  // Set last: subcommands copy their parent's footer when they are added.
  app.footer("The spaces and their parameters: spacemesh help generate");
  return apps;
}

// generate --dim 2: the flags a 2D space takes, handed to the 2D generator.
void run_generate_2d_from(const CLI::App& generate, const SpacemeshCommands& commands,
                          std::ostream& out, std::ostream& log) {
  static const std::set<std::string> kTaken = {
      "--dim",      "space",    "--domain",   "--param", "--rs", "--r-in",    "--r-out",
      "--max-edge", "--output", "--no-check", "--quiet", "--w",  "--surface", "--bases"};
  for (const CLI::Option* option : generate.get_options())
    if (option->count() > 0 && kTaken.count(option->get_name()) == 0)
      throw Error(option->get_name() +
                      " does not apply to 2D spaces (generate --dim 2 takes --domain, --param, "
                      "--rs, --r-in, --r-out, --w, --surface, --max-edge, -o, --bases, --no-check, "
                      "--quiet)",
                  ErrorKind::kUsage);
  const GenerateCommand& g = commands.generate;
  Generate2DCommand c;
  c.space = g.space_name;
  c.params = g.params;
  for (const auto& [option, name, meaning] : kParameterShortcuts)
    if (generate.count(option)) c.shortcuts[name] = commands.shortcut_values.at(name);
  c.domain = g.spec.domain;
  c.w = g.spec.w_expression;
  c.max_edge = g.spec.resolution.max_edge;
  c.output = g.output;
  c.no_check = g.no_check;
  c.quiet = g.quiet;
  c.surface = commands.surface_file;
  c.bases_output = g.bases_output;
  run_generate_2d(c, out, log);
}

}  // namespace

struct SpacemeshCli::Parser {
  CLI::App app;
  SpacemeshCommands commands;
  SpacemeshApps apps = add_spacemesh_options(app, commands);
  int argc = 0;
  char** argv = nullptr;
};

SpacemeshCli::SpacemeshCli() : parser_(std::make_unique<Parser>()) {}
SpacemeshCli::~SpacemeshCli() = default;

std::optional<int> SpacemeshCli::parse(int argc, char** argv) {
  parser_->argc = argc;
  parser_->argv = argv;
  try {
    parser_->app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parser_->app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

int SpacemeshCli::run(std::ostream& out, std::ostream& log) {
  const SpacemeshApps& apps = parser_->apps;
  SpacemeshCommands& commands = parser_->commands;
  if (apps.generate->parsed() && commands.dim == 2) {
    run_generate_2d_from(*apps.generate, commands, out, log);
    return kExitOk;
  }
  if (apps.generate->parsed()) {
    if (apps.generate->count("--surface"))
      throw Error(
          "--surface applies to --dim 2 surface (a 2D space); a 3D space bounded by "
          "surfaces takes --outer and --inner",
          ErrorKind::kUsage);
    GenerateCommand& g = commands.generate;
    if (!commands.spec_file.empty() || !commands.from_mesh.empty()) {
      g.spec = commands.from_mesh.empty() ? parse_spec_file(commands.spec_file)
                                          : stored_spec(commands.from_mesh);
      g.has_spec_file = true;
      // The options given on the command line go on top of the file's.
      parser_->app.parse(parser_->argc, parser_->argv);
    }
    for (const auto& [option, name, meaning] : kParameterShortcuts)
      if (apps.generate->count(option)) g.shortcuts[name] = commands.shortcut_values[name];
    if (!g.space_name.empty() || g.has_spec_file) require_applicable_flags(*apps.generate, g);
    run_generate(g, out, log);
    return kExitOk;
  }
  if (apps.help->parsed()) {
    const std::string& topic = commands.help_topic;
    if (topic.empty()) {
      // App::help() would show the parsed subcommand's help, which is help's own.
      CLI::App& app = parser_->app;
      out << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
      return kExitOk;
    }
    for (CLI::App* sub : {apps.generate, apps.check, apps.info})
      if (sub->get_name() == topic) {
        out << sub->help(parser_->app.get_name());
        return kExitOk;
      }
    throw Error("help: unknown subcommand '" + topic + "' (generate, check, info)",
                ErrorKind::kUsage);
  }
  // A 2D space-mesh (field data "dim") has its own checks and summary.
  if (apps.check->parsed() && is_vtu_2d(commands.mesh))
    return run_check_2d(commands.mesh, commands.json, out) ? kExitOk : kExitInvalidInput;
  if (apps.info->parsed() && is_vtu_2d(commands.mesh)) {
    run_info_2d(commands.mesh, commands.json, out);
    return kExitOk;
  }
  if (apps.check->parsed())
    return run_check(commands.mesh, commands.json, out) ? kExitOk : kExitInvalidInput;
  run_info(commands.mesh, commands.json, out);
  return kExitOk;
}

}  // namespace spacemesh::app
