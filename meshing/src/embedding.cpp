// User embeddings through muparser; the lift of mesh vertices into R^4.
#include "spacemesh/meshing/embedding.h"

#include <muParser.h>

#include <cmath>
#include <sstream>

#include "spacemesh/meshing/metric.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

namespace {

// One muparser program per expression, bound to shared x, y, z, r variables.
struct ExpressionProgram {
  double x = 0, y = 0, z = 0, r = 0;
  std::vector<std::unique_ptr<mu::Parser>> parsers;
  std::vector<std::string> labels;

  void add(const std::string& label, const std::string& text,
           const std::map<std::string, double>& parameters) {
    auto p = std::make_unique<mu::Parser>();
    try {
      p->DefineVar("x", &x);
      p->DefineVar("y", &y);
      p->DefineVar("z", &z);
      p->DefineVar("r", &r);
      p->DefineConst("pi", M_PI);
      for (const auto& [name, value] : parameters) {
        if (name == "x" || name == "y" || name == "z" || name == "r")
          throw Error("parameter '" + name + "' would hide the chart variable of that name");
        p->DefineConst(name, value);
      }
      p->SetExpr(text);
      p->Eval();  // forces the parse, so syntax errors and unknown names surface here
    } catch (mu::Parser::exception_type& e) {
      std::ostringstream msg;
      // muparser's text may end in its own 0-based " at position N."; where the position is
      // in the text, ours (1-based) replaces it rather than contradicting it.
      std::string what = e.GetMsg();
      const bool in_text = e.GetPos() >= 0 && e.GetPos() <= static_cast<int>(text.size());
      const size_t own_position = what.rfind(" at position ");
      if (in_text && own_position != std::string::npos) what.erase(own_position);
      msg << "expression " << label << " = \"" << text << "\": " << what;
      if (in_text) msg << " at position " << e.GetPos() + 1;
      if (!e.GetToken().empty()) msg << " (token '" << e.GetToken() << "')";
      msg << "; variables are x, y, z, r";
      if (!parameters.empty()) {
        msg << " and parameters";
        for (const auto& kv : parameters) msg << " " << kv.first;
      }
      throw Error(msg.str());
    }
    parsers.push_back(std::move(p));
    labels.push_back(label);
  }

  double eval(size_t i, const Vec3& p) {
    x = p[0];
    y = p[1];
    z = p[2];
    r = std::sqrt(x * x + y * y + z * z);
    try {
      return parsers[i]->Eval();
    } catch (mu::Parser::exception_type& e) {
      throw Error("expression " + labels[i] + ": " + e.GetMsg());
    }
  }
};

std::string point_text(const Vec3& p) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace

Embedding make_expression_embedding(const ExpressionSpec& spec) {
  auto program = std::make_shared<ExpressionProgram>();
  const bool full_map = !spec.components[0].empty() || !spec.components[1].empty() ||
                        !spec.components[2].empty() || !spec.components[3].empty();
  Embedding e;
  e.thread_safe = false;  // muparser evaluates through the parser's own stack
  if (full_map) {
    static const char* kNames[4] = {"X", "Y", "Z", "W"};
    for (int c = 0; c < 4; ++c) {
      if (spec.components[c].empty())
        throw Error(std::string("the map needs all four expressions; ") + kNames[c] +
                    " is missing");
      program->add(std::string("map ") + kNames[c], spec.components[c], spec.parameters);
    }
    e.map = [program](const Vec3& p) {
      return Vec4{program->eval(0, p), program->eval(1, p), program->eval(2, p),
                  program->eval(3, p)};
    };
  } else {
    if (spec.w.empty())
      throw Error("an expression embedding needs w or a full map (four expressions)");
    program->add("w", spec.w, spec.parameters);
    e.map = [program](const Vec3& p) { return Vec4{p[0], p[1], p[2], program->eval(0, p)}; };
  }
  return e;
}

void lift_vertices(SpaceMesh& mesh, const Embedding& embedding) {
  mesh.embedding.resize(mesh.chart.size());
  parallel_for(
      mesh.chart.size(),
      [&](size_t v) {
        Vec4 q;
        try {
          q = embedding.map(mesh.chart[v]);
        } catch (const Error& e) {
          throw Error(std::string(e.what()) + " at vertex " + std::to_string(v) + ", chart point " +
                      point_text(mesh.chart[v]));
        }
        for (int c = 0; c < 4; ++c)
          if (!std::isfinite(q[c]))
            throw Error("the embedding is " + std::string(std::isnan(q[c]) ? "NaN" : "infinite") +
                        " in component " + "XYZW"[c] + " at vertex " + std::to_string(v) +
                        ", chart point " + point_text(mesh.chart[v]));
        mesh.embedding[v] = q;
      },
      embedding.thread_safe ? 0 : 1);
}

Metric make_expression_metric(const std::vector<std::string>& components,
                              const std::map<std::string, double>& parameters) {
  static const char* kNames[6] = {"g11", "g12", "g13", "g22", "g23", "g33"};
  if (components.size() != 6)
    throw Error("metric needs six expressions g11;g12;g13;g22;g23;g33, got " +
                std::to_string(components.size()));
  auto program = std::make_shared<ExpressionProgram>();
  for (int c = 0; c < 6; ++c) {
    if (components[c].empty())
      throw Error(std::string("metric component ") + kNames[c] + " is empty");
    program->add(std::string("metric ") + kNames[c], components[c], parameters);
  }
  Metric m;
  m.thread_safe = false;  // one parser stack, as for expression embeddings
  m.source = components;
  m.tensor = [program](const Vec3& p) {
    MetricComponents g;
    for (int c = 0; c < 6; ++c) g[c] = program->eval(c, p);
    return g;
  };
  return m;
}

}  // namespace spacemesh
