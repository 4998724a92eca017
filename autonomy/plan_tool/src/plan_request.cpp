// Parsing a request, planning, and writing the answer. Every problem with the
// input is reported by naming the field ("limits.j_max[2]: expected a
// number") rather than by an exception escaping.
#include "autonomy/plan_tool/plan_request.hpp"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "autonomy/planning/trajectory.hpp"

namespace autonomy::plan_tool {
namespace {

using json = nlohmann::ordered_json;
using planning::kAxes;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Vec3 = std::array<double, kAxes>;

Vec3 vec3(const json& parent, const std::string& where, const char* key, bool required,
          const Vec3& fallback = {0.0, 0.0, 0.0}) {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!parent.contains(key)) {
    if (required) throw InputError(name + ": missing (expected an array of 3 numbers)");
    return fallback;
  }
  const json& v = parent.at(key);
  if (!v.is_array() || v.size() != kAxes)
    throw InputError(name + ": expected an array of 3 numbers");
  Vec3 out{};
  for (std::size_t i = 0; i < kAxes; ++i) {
    if (!v[i].is_number()) {
      throw InputError(name + "[" + std::to_string(i) + "]: expected a number, got " + v[i].dump());
    }
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) throw InputError(name + "[" + std::to_string(i) + "]: not finite");
  }
  return out;
}

const json& object(const json& parent, const char* key) {
  if (!parent.contains(key)) throw InputError(std::string(key) + ": missing (expected an object)");
  const json& v = parent.at(key);
  if (!v.is_object()) throw InputError(std::string(key) + ": expected an object");
  return v;
}

planning::State3 state(const json& request, const char* key) {
  const json& o = object(request, key);
  const Vec3 p = vec3(o, key, "p", true);
  const Vec3 v = vec3(o, key, "v", false);
  const Vec3 a = vec3(o, key, "a", false);
  planning::State3 s;
  for (std::size_t i = 0; i < kAxes; ++i) s.axis[i] = {p[i], v[i], a[i]};
  return s;
}

planning::Limits3 limits(const json& request) {
  const json& o = object(request, "limits");
  const Vec3 v_max = vec3(o, "limits", "v_max", true);
  const Vec3 a_max = vec3(o, "limits", "a_max", true);
  const Vec3 j_max = vec3(o, "limits", "j_max", true);
  const Vec3 v_min = vec3(o, "limits", "v_min", false, {-v_max[0], -v_max[1], -v_max[2]});
  const Vec3 a_min = vec3(o, "limits", "a_min", false, {-a_max[0], -a_max[1], -a_max[2]});
  planning::Limits3 l;
  for (std::size_t i = 0; i < kAxes; ++i)
    l.axis[i] = {v_max[i], v_min[i], a_max[i], a_min[i], j_max[i]};
  return l;
}

json vec_json(double x, double y, double z) {
  return json::array({x, y, z});
}

json answer(const json& request, const AnswerOptions& options) {
  if (!request.is_object()) throw InputError("expected a JSON object");
  if (!request.contains("mode") || !request.at("mode").is_string()) {
    throw InputError(
        "mode: missing (expected \"time_optimal\", \"synchronized\" or \"intercept\")");
  }
  const std::string mode = request.at("mode").get<std::string>();
  const planning::State3 start = state(request, "start");
  const planning::Limits3 lim = limits(request);
  planning::Trajectory tr;
  planning::Status status;
  json extra = json::object();
  if (mode == "intercept") {
    const json& t = object(request, "target");
    const Vec3 pt = vec3(t, "target", "p", true);
    const Vec3 vt = vec3(request, "", "target_velocity", true);
    status = planning::plan_intercept(start, pt, vt, lim, tr);
    if (status.ok()) {
      extra["intercept"] = {{"t", tr.duration},
                            {"p", vec_json(pt[0] + vt[0] * tr.duration, pt[1] + vt[1] * tr.duration,
                                           pt[2] + vt[2] * tr.duration)}};
    }
  } else if (mode == "time_optimal" || mode == "synchronized") {
    if (request.contains("target_velocity")) {
      throw InputError("target_velocity: only for mode \"intercept\"");
    }
    const planning::State3 target = state(request, "target");
    status = mode == "time_optimal" ? planning::plan_time_optimal(start, target, lim, tr)
                                    : planning::plan_synchronized(start, target, lim, tr);
  } else {
    throw InputError("mode: \"" + mode +
                     "\" is not one of \"time_optimal\", \"synchronized\", \"intercept\"");
  }
  json out;
  if (status.ok()) {
    out["status"] = "ok";
  } else if (status.result == planning::Result::kTargetInfeasible ||
             status.result == planning::Result::kSyncInfeasible) {
    out["status"] = "infeasible";
  } else {
    out["status"] = "error";
  }
  out["message"] = status.ok() ? "" : status.message;
  if (status.ok()) {
    out["duration"] = tr.duration;
    json axes = json::array();
    for (const auto& prof : tr.axes) {
      json phases = json::array();
      for (std::size_t i = 0; i < prof.count; ++i) {
        phases.push_back({{"t", prof.phases[i].duration}, {"j", prof.phases[i].jerk}});
      }
      axes.push_back(
          {{"duration", prof.duration()}, {"brake_phases", prof.brake_count}, {"phases", phases}});
    }
    out["axes"] = axes;
    out.update(extra);
    if (options.sample_period_s > 0.0) {
      json samples = json::array();
      const std::size_t n =
          static_cast<std::size_t>(std::floor(tr.duration / options.sample_period_s));
      for (std::size_t k = 0; k <= n && k < 100000; ++k) {
        const double t = k * options.sample_period_s;
        const planning::State3 s = tr.state_at(t);
        samples.push_back({{"t", t},
                           {"p", vec_json(s.axis[0].p, s.axis[1].p, s.axis[2].p)},
                           {"v", vec_json(s.axis[0].v, s.axis[1].v, s.axis[2].v)},
                           {"a", vec_json(s.axis[0].a, s.axis[1].a, s.axis[2].a)}});
      }
      out["samples"] = samples;
    }
  }
  return out;
}

}  // namespace

std::string answer_line(const std::string& line, const AnswerOptions& options) {
  json out;
  json id;
  try {
    const json request = json::parse(line);
    if (request.is_object() && request.contains("id")) id = request.at("id");
    out = answer(request, options);
  } catch (const json::parse_error& e) {
    out = {{"status", "error"}, {"message", std::string("invalid JSON: ") + e.what()}};
  } catch (const InputError& e) {
    out = {{"status", "error"}, {"message", e.what()}};
  } catch (const std::exception& e) {
    out = {{"status", "error"}, {"message", std::string("bad request: ") + e.what()}};
  }
  if (!id.is_null()) out["id"] = id;
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace autonomy::plan_tool
