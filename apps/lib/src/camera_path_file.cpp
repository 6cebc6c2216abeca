// Camera path files through toml++: strict keys, errors with file, line and key.
#include "spacemesh/app/camera_path_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/strict_toml_reader.h"

namespace spacemesh::app {

namespace {

// The camera path's keys are read from their table with a fallback for the optional ones; the
// messages give the line.
class PathReader {
 public:
  explicit PathReader(const std::string& source) : in_(source, {"", /*with_lines=*/true}) {}

  [[noreturn]] void fail(const toml::node* at, const std::string& key,
                         const std::string& what) const {
    in_.fail(key, what, at);
  }

  void only_keys(const toml::table& t, const std::string& prefix,
                 const std::set<std::string>& allowed) const {
    in_.only_keys(t, allowed, prefix, " here");
  }

  double number(const toml::table& t, const std::string& key, const std::string& prefix,
                std::optional<double> fallback = std::nullopt) const {
    const toml::node* n = t.get(key);
    if (!n && fallback) return *fallback;
    if (!n) in_.fail(prefix + key, "missing (a number)", &t);
    return in_.number(*n, prefix + key);
  }

  Vec3 vec3(const toml::table& t, const std::string& key, const std::string& prefix,
            std::optional<Vec3> fallback = std::nullopt) const {
    const toml::node* n = t.get(key);
    if (!n && fallback) return *fallback;
    if (!n) in_.fail(prefix + key, "missing (an array of 3 numbers)", &t);
    return in_.vec3(*n, prefix + key);
  }

 private:
  StrictTomlReader in_;
};

constexpr Vec3 kDefaultUp{0, 0, 1};
constexpr double kDefaultFov = 60;

std::string number_text(double v) {
  char text[40];
  // -0 would read back as the TOML integer 0 and then write as "0": a round trip must be stable.
  std::snprintf(text, sizeof text, "%.17g", v == 0 ? 0.0 : v);
  return text;  // "1" reads back as a TOML integer, which the reader takes as a number too
}

std::string vec_text(const Vec3& v) {
  return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + "]";
}

}  // namespace

CameraPath parse_camera_path(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml_text(text, source);
  const PathReader in(source);
  in.only_keys(root, "", {"fov", "keyframe", "flight", "mesh"});
  const double default_fov = in.number(root, "fov", "", kDefaultFov);
  const toml::node* keyframes = root.get("keyframe");
  const toml::node* flight = root.get("flight");
  if (keyframes && flight)
    in.fail(flight, "flight", "a path is either [[keyframe]] tables or one [flight], not both");
  if (!keyframes && !flight)
    in.fail(nullptr, "", "no [[keyframe]] tables and no [flight] table: nothing to animate");

  CameraPath path;
  if (const toml::node* mesh = root.get("mesh")) {
    const auto text_value = mesh->value_exact<std::string>();
    if (!text_value) in.fail(mesh, "mesh", "must be a string (the mesh the path was recorded in)");
    path.mesh = *text_value;
  }
  if (flight) {
    const toml::table* f = flight->as_table();
    if (!f) in.fail(flight, "flight", "must be a table ([flight])");
    in.only_keys(
        *f, "flight.",
        {"eye", "look", "up", "speed", "duration", "fov", "yaw_rate", "pitch_rate", "roll_rate"});
    GeodesicFlight g;
    g.start.eye = in.vec3(*f, "eye", "flight.");
    g.start.look = in.vec3(*f, "look", "flight.");
    g.start.up = in.vec3(*f, "up", "flight.", kDefaultUp);
    g.speed = in.number(*f, "speed", "flight.");
    g.duration = in.number(*f, "duration", "flight.");
    if (!(g.duration > 0)) in.fail(f->get("duration"), "flight.duration", "must be positive");
    g.fov_degrees = in.number(*f, "fov", "flight.", default_fov);
    g.rates.yaw_degrees = in.number(*f, "yaw_rate", "flight.", 0.0);
    g.rates.pitch_degrees = in.number(*f, "pitch_rate", "flight.", 0.0);
    g.rates.roll_degrees = in.number(*f, "roll_rate", "flight.", 0.0);
    path.flight = g;
  } else {
    const toml::array* list = keyframes->as_array();
    if (!list || !list->is_array_of_tables())
      in.fail(keyframes, "keyframe", "must be an array of tables ([[keyframe]])");
    for (size_t i = 0; i < list->size(); ++i) {
      const toml::table& k = *list->get(i)->as_table();
      const std::string prefix = "keyframe[" + std::to_string(i + 1) + "].";
      in.only_keys(k, prefix, {"time", "eye", "look", "up", "fov"});
      CameraKeyframe frame;
      frame.time = in.number(k, "time", prefix);
      if (i > 0 && !(frame.time > path.keyframes.back().time))
        in.fail(k.get("time"), prefix + "time",
                "must be later than the keyframe before (" +
                    number_text(path.keyframes.back().time) + ")");
      frame.view.eye = in.vec3(k, "eye", prefix);
      frame.view.look = in.vec3(k, "look", prefix);
      frame.view.up = in.vec3(k, "up", prefix, kDefaultUp);
      frame.fov_degrees = in.number(k, "fov", prefix, default_fov);
      path.keyframes.push_back(frame);
    }
  }
  try {
    validate_camera_path(path);
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  return path;
}

CameraPath read_camera_path(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the camera path file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_camera_path(text.str(), path);
}

std::string camera_path_toml(const CameraPath& path) {
  std::ostringstream out;
  out << "# spacemesh camera path (docs/camera_paths.md); chart coordinates\n";
  if (!path.mesh.empty()) out << "mesh = " << toml::value<std::string>(path.mesh) << "\n";
  if (path.flight) {
    const GeodesicFlight& f = *path.flight;
    out << "[flight]\n"
        << "eye = " << vec_text(f.start.eye) << "\n"
        << "look = " << vec_text(f.start.look) << "\n"
        << "up = " << vec_text(f.start.up) << "\n"
        << "speed = " << number_text(f.speed) << "\n"
        << "duration = " << number_text(f.duration) << "\n"
        << "fov = " << number_text(f.fov_degrees) << "\n";
    if (f.turns())
      out << "yaw_rate = " << number_text(f.rates.yaw_degrees) << "\n"
          << "pitch_rate = " << number_text(f.rates.pitch_degrees) << "\n"
          << "roll_rate = " << number_text(f.rates.roll_degrees) << "\n";
    return out.str();
  }
  for (const CameraKeyframe& k : path.keyframes)
    out << "\n[[keyframe]]\n"
        << "time = " << number_text(k.time) << "\n"
        << "eye = " << vec_text(k.view.eye) << "\n"
        << "look = " << vec_text(k.view.look) << "\n"
        << "up = " << vec_text(k.view.up) << "\n"
        << "fov = " << number_text(k.fov_degrees) << "\n";
  return out.str();
}

void write_camera_path(const CameraPath& path, const std::string& file) {
  validate_camera_path(path);
  write_file_atomically(file, camera_path_toml(path));
}

}  // namespace spacemesh::app
