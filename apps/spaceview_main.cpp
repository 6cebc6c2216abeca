// spaceview: fly through a space-mesh. This file is the window only: GLFW input, the traced view
// uploaded through a pixel buffer object (PoCL has no GL sharing) and the Dear ImGui panel. The
// camera, motion, progressive rendering, re-meshing and scripts live in viewer/ and the options
// in apps/lib (spacemesh/app/spaceview_cli.h).
#define GL_GLEXT_PROTOTYPES 1
#define GLFW_INCLUDE_GLEXT
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <thread>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/spaceview_cli.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/util/error.h"
#include "spacemesh/viewer/script.h"
#include "spacemesh/viewer/viewer.h"

namespace {

using namespace spacemesh;
using viewer::ScriptCommand;
using viewer::ScriptOp;

constexpr float kPanelWidth = 340;
constexpr double kMouseDegreesPerPixel = 0.2;
constexpr int kMaxWindowSide = 4096;

std::string glfw_error_text;
void glfw_error(int code, const char* text) {
  glfw_error_text = text ? text : "unknown";
}

// The traced view as a GL texture, filled through a pixel buffer object.
class ViewTexture {
 public:
  ViewTexture() {
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    // Nearest when magnifying, so that the preview shows its coarse pixels honestly.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glGenBuffers(1, &pbo_);
  }
  ~ViewTexture() {
    glDeleteBuffers(1, &pbo_);
    glDeleteTextures(1, &texture_);
  }
  void upload(const RgbImage& image) {
    const size_t bytes = image.pixels.size();
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_);
    // Orphan the old storage, so that the driver need not wait for the previous upload.
    glBufferData(GL_PIXEL_UNPACK_BUFFER, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
    void* p = glMapBufferRange(GL_PIXEL_UNPACK_BUFFER, 0, static_cast<GLsizeiptr>(bytes),
                               GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT);
    if (p) {
      std::memcpy(p, image.pixels.data(), bytes);
      glUnmapBuffer(GL_PIXEL_UNPACK_BUFFER);
      glBindTexture(GL_TEXTURE_2D, texture_);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      if (image.width != width_ || image.height != height_) {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB,
                     GL_UNSIGNED_BYTE, nullptr);
        width_ = image.width;
        height_ = image.height;
      }
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGB, GL_UNSIGNED_BYTE,
                      nullptr);
    }
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  }
  ImTextureID id() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture_)); }
  bool empty() const { return width_ == 0; }

 private:
  GLuint texture_ = 0, pbo_ = 0;
  int width_ = 0, height_ = 0;
};

// The window's framebuffer as a picture (what screenshot-window and F12 write).
RgbImage read_window(GLFWwindow* window) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window, &w, &h);
  RgbImage image;
  image.width = w;
  image.height = h;
  image.pixels.resize(static_cast<size_t>(w) * h * 3);
  std::vector<uint8_t> rows(image.pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < h; ++y)  // GL rows go bottom up
    std::memcpy(image.at(0, y), &rows[static_cast<size_t>(h - 1 - y) * w * 3],
                static_cast<size_t>(w) * 3);
  return image;
}

void write_view(const viewer::Viewer& view, const std::string& path) {
  if (!view.image()) throw Error("no frame has been rendered yet");
  write_png(*view.image(), path);
}

std::string next_screenshot_name(const char* stem) {
  for (int k = 1;; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%04d.png", stem, k);
    if (FILE* f = std::fopen(name, "r")) {
      std::fclose(f);
      continue;
    }
    return name;
  }
}

// The panel: settings, the camera readout, recording and the space's parameters.
struct PanelState {
  char record_path[256] = "camera_path.toml";
  std::string message;  // the last action's result or error
};

void draw_panel(viewer::Viewer& view, PanelState& panel, float x, float height) {
  ImGui::SetNextWindowPos(ImVec2(x, 0));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, height));
  ImGui::Begin("spaceview", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  auto guarded = [&](const auto& action) {
    try {
      action();
    } catch (const std::exception& e) {
      panel.message = e.what();
    }
  };
  const viewer::ViewSettings& s = view.settings();
  ImGui::TextWrapped("%s", view.space().source().c_str());
  ImGui::Text("%zu tets, %s", view.space().mesh().tet_count(),
              view.space().mesh().space.empty() ? "?" : view.space().mesh().space.c_str());
  if (const auto& objects = view.space().objects())
    ImGui::Text("%zu scene objects", objects->objects.size());
  if (const RgbImage* image = view.image())
    ImGui::Text("%s %dx%d, %d %s, %.0f ms", view.image_full() ? "refined" : "preview", image->width,
                image->height, view.image_samples(),
                view.image_samples() == 1 ? "ray a pixel" : "rays a pixel",
                1000 * view.last_frame_seconds());
  ImGui::TextWrapped("%s", view.walker_description().c_str());

  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    static const char* shades[] = {"checker", "position", "boundary", "depth", "steps"};
    int shade = 0;
    for (int k = 0; k < 5; ++k)
      if (s.shade_name == shades[k]) shade = k;
    if (ImGui::Combo("shade", &shade, shades, 5)) guarded([&] { view.set_shade(shades[shade]); });
    float fov = static_cast<float>(s.fov_degrees);
    if (ImGui::SliderFloat("fov", &fov, 10, 170, "%.0f deg")) guarded([&] { view.set_fov(fov); });
    float scale = static_cast<float>(s.scale);
    if (ImGui::SliderFloat("resolution", &scale, 0.1f, 1, "%.2f"))
      guarded([&] { view.set_scale(scale); });
    // spacetrace render's supersampling, for the still view only: the preview that follows the
    // moving camera stays at one ray a pixel, so flying is as fast as without it.
    const std::string samples_text = std::to_string(s.samples);
    if (ImGui::BeginCombo("samples", samples_text.c_str())) {
      for (int n : {1, 4, 9, 16})
        if (ImGui::Selectable(std::to_string(n).c_str(), n == s.samples))
          guarded([&] { view.set_samples(n); });
      ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("rays per pixel of the refined (still) view; the preview takes one");
    // In GeodesicModel's order (the index is the enum's value).
    static const char* models[] = {"flat", "smooth", "smooth-unlifted", "smooth-quadratic"};
    int model = static_cast<int>(s.geodesics);
    if (ImGui::Combo("geodesics", &model, models, 4))
      guarded([&] { view.set_geodesics(parse_geodesic_model(models[model], "geodesics")); });
    static const char* devices[] = {"auto", "cpu", "opencl"};
    int device = static_cast<int>(s.device.kind);
    if (ImGui::Combo("device", &device, devices, 3))
      guarded([&] { view.set_device(parse_device_spec(devices[device])); });
    float speed = static_cast<float>(view.speed());
    if (ImGui::SliderFloat("speed", &speed, static_cast<float>(view.space().size() / 100),
                           static_cast<float>(view.space().size()), "%.3f /s",
                           ImGuiSliderFlags_Logarithmic))
      view.set_speed(speed);
  }
  if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) {
    const ChartView c = view.camera();
    ImGui::Text("eye  %.4f, %.4f, %.4f", c.eye[0], c.eye[1], c.eye[2]);
    ImGui::Text("look %.3f, %.3f, %.3f", c.look[0], c.look[1], c.look[2]);
    ImGui::Text("tet %d   moved %.3f   %s", view.state().tet(), view.travelled(),
                view.move_status().c_str());
    if (const std::optional<double> r = view.areal_radius()) ImGui::Text("areal radius %.4f", *r);
    ImGui::InputText("path file", panel.record_path, sizeof panel.record_path);
    if (!view.recording()) {
      if (ImGui::Button("record")) guarded([&] { view.start_recording(panel.record_path); });
    } else {
      if (ImGui::Button("stop and write"))
        guarded([&] {
          const size_t n = view.recorded_keyframes();
          view.stop_recording();
          panel.message = "wrote " + std::to_string(n) + " keyframes to " + panel.record_path;
        });
      ImGui::SameLine();
      ImGui::Text("%zu keyframes", view.recorded_keyframes());
    }
  }
  const std::map<std::string, double> parameters = view.parameters();
  if (!parameters.empty() && ImGui::CollapsingHeader("Space", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextWrapped("Enter re-meshes in the background");
    for (const auto& [name, value] : parameters) {
      double edit = value;
      if (ImGui::InputDouble(name.c_str(), &edit, 0, 0, "%.4g",
                             ImGuiInputTextFlags_EnterReturnsTrue) &&
          edit != value)
        guarded([&] { view.set_parameter(name, edit); });
    }
    if (view.remeshing()) ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "re-meshing...");
    if (!view.remesh_error().empty())
      ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", view.remesh_error().c_str());
  }
  if (!view.render_error().empty())
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", view.render_error().c_str());
  if (!panel.message.empty()) ImGui::TextWrapped("%s", panel.message.c_str());
  ImGui::Separator();
  ImGui::TextWrapped(
      "W/S forward/back, A/D strafe, Q/E down/up, arrows or left-drag to look, P screenshot of "
      "the view, F12 of the window");
  ImGui::End();
}

// Runs one script command that happens at once; throws Error naming the line.
void run_action(const ScriptCommand& c, viewer::Viewer& view, const std::string& script,
                bool& want_window_shot, std::string& window_shot) {
  try {
    switch (c.op) {
      case ScriptOp::kTurn:
        view.turn(c.name == "yaw" ? c.number : 0, c.name == "pitch" ? c.number : 0,
                  c.name == "roll" ? c.number : 0);
        break;
      case ScriptOp::kMouse:
        view.turn(c.dx * kMouseDegreesPerPixel, -c.dy * kMouseDegreesPerPixel, 0);
        break;
      case ScriptOp::kSet:
        view.set(c.name, c.value);
        break;
      case ScriptOp::kSetParam:
        view.set_parameter(c.name, c.number);
        break;
      case ScriptOp::kScreenshot:
        write_view(view, c.name);
        std::cerr << "spaceview: wrote " << c.name << "\n";
        break;
      case ScriptOp::kScreenshotWindow:
        want_window_shot = true;
        window_shot = c.name;
        break;
      case ScriptOp::kRecord:
        if (c.name == "stop")
          view.stop_recording();
        else
          view.start_recording(c.name);
        break;
      default:
        break;
    }
  } catch (const std::exception& e) {
    throw Error(script + ":" + std::to_string(c.line) + ": " + e.what());
  }
}

// What a screenshot prints on stdout: the camera, as `spacetrace fly --json` prints it, and the
// distance moved, so that a test can predict the view independently.
void print_camera(const viewer::Viewer& view, const std::string& shot) {
  const ChartView c = view.camera();
  std::printf(
      "{\"screenshot\": \"%s\", \"eye\": [%.17g, %.17g, %.17g], \"look\": [%.17g, %.17g, %.17g], "
      "\"up\": [%.17g, %.17g, %.17g], \"tet\": %d, \"travelled\": %.17g, \"fov\": %.17g, "
      "\"status\": \"%s\"}\n",
      shot.c_str(), c.eye[0], c.eye[1], c.eye[2], c.look[0], c.look[1], c.look[2], c.up[0], c.up[1],
      c.up[2], view.state().tet(), view.travelled(), view.settings().fov_degrees,
      view.move_status().c_str());
  std::fflush(stdout);
}

int run_window(const app::SpaceviewCommand& command, app::SpaceviewSetup& setup) {
  const viewer::ViewSettings& s = setup.settings;
  const int window_w = std::min(kMaxWindowSide, s.width + static_cast<int>(kPanelWidth));
  const int window_h = std::min(kMaxWindowSide, std::max(s.height, 560));
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  GLFWwindow* window = glfwCreateWindow(window_w, window_h, "spaceview", nullptr, nullptr);
  if (!window)
    throw Error("cannot open an OpenGL 3.3 window (" + glfw_error_text +
                "); under xvfb-run, Mesa's llvmpipe (package libgl1-mesa-dri) provides it");
  glfwMakeContextCurrent(window);
  glfwSwapInterval(command.script.empty() ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int exit_code = app::kExitOk;
  {
    viewer::Viewer view(setup.space, setup.settings, setup.start, setup.motion);
    ViewTexture texture;
    PanelState panel;
    const bool scripted = !command.script.empty();
    viewer::ScriptPlayer player(setup.script);
    uint64_t uploaded = 0;
    double last_x = 0, last_y = 0;
    bool dragging = false;
    auto last = std::chrono::steady_clock::now();
    auto settle_start = last;
    bool waiting = false;
    bool want_window_shot = false;
    std::string window_shot;
    bool p_down = false, f12_down = false;
    std::string told_remesh_error;
    while (!glfwWindowShouldClose(window)) {
      glfwPollEvents();
      const auto now = std::chrono::steady_clock::now();
      const double frame_dt = std::min(0.1, std::chrono::duration<double>(now - last).count());
      last = now;
      if (scripted) {
        const bool settled = view.settled();
        const viewer::ScriptPlayer::Tick tick = player.tick(app::kScriptTimeStep, settled);
        for (const ScriptCommand& c : tick.actions) {
          run_action(c, view, command.script, want_window_shot, window_shot);
          if (c.op == ScriptOp::kScreenshot) print_camera(view, c.name);
        }
        view.step(tick.motion, tick.yaw, tick.pitch, app::kScriptTimeStep);
        if (tick.finished && !want_window_shot) break;
        // A wait-refined that takes too long fails the script rather than hanging it.
        const ScriptCommand* current = player.current();
        const bool now_waiting = current && current->op == ScriptOp::kWaitRefined;
        if (now_waiting && !waiting) settle_start = now;
        waiting = now_waiting;
        if (waiting) {
          if (!view.render_error().empty() && !view.remeshing())
            throw Error(command.script + ":" + std::to_string(current->line) +
                        ": the view cannot be rendered: " + view.render_error());
          if (std::chrono::duration<double>(now - settle_start).count() > command.script_timeout)
            throw Error(command.script + ":" + std::to_string(current->line) +
                        ": wait-refined timed out after " + std::to_string(command.script_timeout) +
                        " s");
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      } else {
        const ImGuiIO& io = ImGui::GetIO();
        viewer::MotionInput input;
        double yaw = 0, pitch = 0;
        if (!io.WantCaptureKeyboard) {
          auto down = [&](int key) { return glfwGetKey(window, key) == GLFW_PRESS; };
          input.forward = (down(GLFW_KEY_W) ? 1 : 0) - (down(GLFW_KEY_S) ? 1 : 0);
          input.strafe = (down(GLFW_KEY_D) ? 1 : 0) - (down(GLFW_KEY_A) ? 1 : 0);
          input.vertical = (down(GLFW_KEY_E) ? 1 : 0) - (down(GLFW_KEY_Q) ? 1 : 0);
          if (down(GLFW_KEY_LEFT)) viewer::key_turn("left", frame_dt, yaw, pitch);
          if (down(GLFW_KEY_RIGHT)) viewer::key_turn("right", frame_dt, yaw, pitch);
          if (down(GLFW_KEY_UP)) viewer::key_turn("up", frame_dt, yaw, pitch);
          if (down(GLFW_KEY_DOWN)) viewer::key_turn("down", frame_dt, yaw, pitch);
          const bool p = down(GLFW_KEY_P), f12 = down(GLFW_KEY_F12);
          try {
            if (p && !p_down) {
              const std::string name = next_screenshot_name("spaceview");
              write_view(view, name);
              panel.message = "wrote " + name;
            }
          } catch (const std::exception& e) {
            panel.message = e.what();
          }
          if (f12 && !f12_down) {
            want_window_shot = true;
            window_shot = next_screenshot_name("spaceview_window");
          }
          p_down = p;
          f12_down = f12;
        }
        double x = 0, y = 0;
        glfwGetCursorPos(window, &x, &y);
        const bool button = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        if (button && !dragging && !io.WantCaptureMouse) dragging = true;
        if (!button) dragging = false;
        if (dragging) {
          yaw += (x - last_x) * kMouseDegreesPerPixel;
          pitch -= (y - last_y) * kMouseDegreesPerPixel;
        }
        last_x = x;
        last_y = y;
        view.step(input, yaw, pitch, frame_dt);
        // Nothing to do while the view is refined and still: don't spin a core.
        if (view.settled()) glfwWaitEventsTimeout(0.05);
      }

      // The panel shows re-mesh failures; a script has only its log.
      if (view.remesh_error() != told_remesh_error) {
        told_remesh_error = view.remesh_error();
        if (!told_remesh_error.empty()) std::cerr << "spaceview: " << told_remesh_error << "\n";
      }
      if (view.image() && view.image_serial() != uploaded) {
        texture.upload(*view.image());
        uploaded = view.image_serial();
      }
      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      if (fb_w <= 0 || fb_h <= 0) continue;  // minimised: nothing to draw into
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      const ImVec2 display = ImGui::GetIO().DisplaySize;
      const float view_w = std::max(1.0f, display.x - kPanelWidth);
      if (!texture.empty()) {
        // The view fills the area left of the panel, at its own aspect ratio.
        const float aspect = static_cast<float>(s.width) / static_cast<float>(s.height);
        float w = view_w, h = view_w / aspect;
        if (h > display.y) {
          h = display.y;
          w = h * aspect;
        }
        const ImVec2 p0((view_w - w) / 2, (display.y - h) / 2);
        ImGui::GetBackgroundDrawList()->AddImage(texture.id(), p0, ImVec2(p0.x + w, p0.y + h));
      }
      draw_panel(view, panel, view_w, display.y);
      ImGui::Render();
      glViewport(0, 0, fb_w, fb_h);
      glClearColor(0.05f, 0.05f, 0.07f, 1);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (want_window_shot) {
        try {
          write_png(read_window(window), window_shot);
          std::cerr << "spaceview: wrote " << window_shot << "\n";
          panel.message = "wrote " + window_shot;
        } catch (const std::exception& e) {
          if (scripted) throw;
          panel.message = e.what();
        }
        want_window_shot = false;
      }
      glfwSwapBuffers(window);
    }
    if (view.recording()) view.stop_recording();
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"spaceview: fly through a space-mesh along its geodesics (docs/spaceview.md)"};
  app::SpaceviewCommand command;
  app::add_spaceview_options(cli, command);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? app::kExitOk : app::kExitUsage;
  }
  return app::run_with_exit_code(
      "spaceview",
      [&] {
        // The display first: a missing one fails before a long mesh load.
        if (!command.benchmark) {
          glfwSetErrorCallback(glfw_error);
          if (!glfwInit()) throw Error(app::no_display_message(glfw_error_text));
        }
        app::SpaceviewSetup setup = app::prepare_spaceview(command, std::cerr);
        if (command.benchmark)
          return app::run_spaceview_benchmark(command, setup, std::cout, std::cerr);
        const int code = run_window(command, setup);
        glfwTerminate();
        return code;
      },
      std::cerr);
}
