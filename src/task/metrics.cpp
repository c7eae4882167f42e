#include "task/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/json_io.h"
#include "task/detail/episode_json.h"
#include "task/dtw.h"

namespace rvinav {
namespace {

struct MetricKey {
  const char* name;
  std::optional<double> MetricValues::*field;
  bool rate;  // a failed value counts as 0 in the mean
  bool vln, objectnav;
};

// The order of VLN-CE's stats files.
const MetricKey kMetricKeys[] = {
    {"distance_to_goal", &MetricValues::distance_to_goal, false, true, true},
    {"success", &MetricValues::success, true, true, true},
    {"oracle_success", &MetricValues::oracle_success, true, true, true},
    {"spl", &MetricValues::spl, true, true, true},
    {"ndtw", &MetricValues::ndtw, true, true, false},
    {"sdtw", &MetricValues::sdtw, true, true, false},
    {"path_length", &MetricValues::path_length, false, true, true},
    {"steps_taken", &MetricValues::steps_taken, false, true, true},
    {"distance_to_success", &MetricValues::distance_to_success, false, false, true},
};

bool applies(const MetricKey& k, TaskKind t) { return t == TaskKind::kVln ? k.vln : k.objectnav; }

bool finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

std::string join_failures(const std::vector<std::string>& failures) {
  std::string out;
  for (const auto& f : failures) out += (out.empty() ? "" : "; ") + f;
  return out;
}

std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

}  // namespace

void append_if_moved(std::vector<Vec3>& path, const Vec3& p) {
  if (path.empty() || !(path.back() == p)) path.push_back(p);
}

EpisodeMetrics compute_metrics(const EpisodeOutcome& o, const DistanceToGoal& distance_to_goal) {
  EpisodeMetrics m;
  m.episode_id = o.episode_id;
  m.task = o.task;
  const bool vln = o.task == TaskKind::kVln;
  auto failure = [&](const std::string& what) { m.failures.push_back(what); };

  if (o.steps < 0) {
    failure("steps_taken: negative step count " + std::to_string(o.steps));
  } else {
    m.steps_taken = o.steps;
  }
  if (!(o.success_distance > 0)) {
    failure("success distance " + fmt(o.success_distance) + " is not > 0");
    return m;
  }
  if (o.path.empty()) {
    failure("empty agent path (it must hold at least the start position)");
    return m;
  }
  std::vector<Vec3> path;
  path.reserve(o.path.size());
  for (size_t i = 0; i < o.path.size(); ++i) {
    if (!finite(o.path[i])) {
      failure("agent path point " + std::to_string(i) + " is not finite");
      return m;
    }
    append_if_moved(path, o.path[i]);
  }

  double tl = 0;
  for (size_t i = 1; i < path.size(); ++i) tl += distance(path[i - 1], path[i]);
  m.path_length = tl;

  // Geodesic distance at every path point; +inf (no navmesh path) is a legitimate answer that never
  // counts as within the success distance, NaN is a broken distance function.
  std::vector<double> d(path.size());
  for (size_t i = 0; i < path.size(); ++i) d[i] = distance_to_goal(path[i]);
  bool any_nan = std::any_of(d.begin(), d.end(), [](double x) { return std::isnan(x); });
  if (any_nan) {
    failure("oracle_success: the distance function returned NaN on the path");
  } else {
    bool oracle = std::any_of(d.begin(), d.end(), [&](double x) { return x < o.success_distance; });
    m.oracle_success = oracle ? 1.0 : 0.0;
  }

  const double d0 = d.front(), dn = d.back();
  if (!std::isfinite(dn)) {
    failure("distance_to_goal: " +
            std::string(std::isnan(dn) ? "the distance function returned NaN" : "no navmesh path") +
            " from the final position to the goal");
  } else {
    m.distance_to_goal = dn;
    bool success = o.stop_called && dn < o.success_distance;
    m.success = success ? 1.0 : 0.0;
    if (!vln) m.distance_to_success = success ? 0.0 : std::max(0.0, dn - o.success_distance);
    if (!std::isfinite(d0)) {
      failure("spl: " + std::string(std::isnan(d0) ? "the distance function returned NaN" : "no navmesh path") +
              " from the start to the goal");
    } else {
      double denom = std::max(d0, tl);
      m.spl = denom > 0 ? *m.success * d0 / denom : *m.success;
    }
  }

  if (vln) {
    if (o.reference.empty()) {
      failure("ndtw: no reference path (the episode's _gt locations)");
    } else if (!std::all_of(o.reference.begin(), o.reference.end(), finite)) {
      failure("ndtw: the reference path has a non-finite point");
    } else {
      m.ndtw = ndtw(path, o.reference, o.success_distance);
      if (m.success) m.sdtw = *m.success * *m.ndtw;
    }
  }
  return m;
}

AggregateMetrics aggregate_metrics(const std::vector<EpisodeMetrics>& episodes) {
  AggregateMetrics agg;
  agg.num_episodes = static_cast<int>(episodes.size());
  for (const MetricKey& k : kMetricKeys) {
    double sum = 0;
    int count = 0;
    for (const auto& e : episodes) {
      if (!applies(k, e.task)) continue;
      const auto& v = e.*(k.field);
      if (v) {
        sum += *v;
        ++count;
      } else if (k.rate) {
        ++count;  // a rate that could not be computed is a failure: 0
      }
    }
    if (count > 0) agg.*(k.field) = sum / count;
  }
  for (const auto& e : episodes) {
    if (!e.failed()) continue;
    agg.failed.push_back({e.episode_id, join_failures(e.failures)});
  }
  return agg;
}

Json stats_json(const AggregateMetrics& agg) {
  Json j = Json::object();
  for (const MetricKey& k : kMetricKeys)
    if (const auto& v = agg.*(k.field)) j[k.name] = *v;
  j["num_episodes"] = agg.num_episodes;
  j["num_failed"] = agg.failed.size();
  if (!agg.failed.empty()) {
    Json list = Json::array();
    for (const auto& f : agg.failed) list.push_back({{"episode_id", f.episode_id}, {"reason", f.reason}});
    j["failed_episodes"] = std::move(list);
  }
  return j;
}

Json episode_stats_json(const std::vector<EpisodeMetrics>& episodes) {
  Json j = Json::object();
  for (const auto& e : episodes) {
    Json m = Json::object();
    for (const MetricKey& k : kMetricKeys)
      if (const auto& v = e.*(k.field)) m[k.name] = *v;
    if (e.failed()) m["failure"] = join_failures(e.failures);
    j[e.episode_id] = std::move(m);
  }
  return j;
}

void write_stats(const std::string& path, const AggregateMetrics& agg) { write_json(path, stats_json(agg), 2); }

void write_episode_stats(const std::string& path, const std::vector<EpisodeMetrics>& eps) {
  write_json(path, episode_stats_json(eps), 2);
}

std::vector<EpisodeMetrics> episode_stats_from_json(const Json& j, const std::string& file) {
  detail::JsonChecker top(file, "");
  top.expect_object(j, "");
  std::vector<EpisodeMetrics> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    detail::JsonChecker c(file, "episode " + it.key());
    c.expect_object(it.value(), "");
    EpisodeMetrics m;
    m.episode_id = it.key();
    for (const MetricKey& k : kMetricKeys)
      if (const Json* v = c.optional(it.value(), k.name)) m.*(k.field) = c.number(*v, k.name);
    if (const Json* f = c.optional(it.value(), "failure")) m.failures.push_back(c.string(*f, "failure"));
    m.task = m.distance_to_success ? TaskKind::kObjectNav : TaskKind::kVln;
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<EpisodeMetrics> read_episode_stats(const std::string& path) {
  return episode_stats_from_json(detail::read_dataset_json(path), path);
}

double vlnce_heading_from_planar(double planar_heading) { return wrap_angle(planar_heading - kPi / 2); }
double planar_heading_from_vlnce(double vlnce_heading) { return wrap_angle(vlnce_heading + kPi / 2); }

Json predictions_json(const Predictions& preds) {
  Json j = Json::object();
  for (const auto& [id, steps] : preds) {
    Json arr = Json::array();
    for (const auto& s : steps)
      arr.push_back({{"position", detail::vec3_json(s.position)},
                     {"heading", vlnce_heading_from_planar(s.heading)},
                     {"stop", s.stop}});
    j[id] = std::move(arr);
  }
  return j;
}

Predictions predictions_from_json(const Json& j, const std::string& file) {
  detail::JsonChecker top(file, "");
  top.expect_object(j, "");
  Predictions out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    detail::JsonChecker c(file, "episode " + it.key());
    c.expect_array(it.value(), "");
    if (it->empty()) c.fail("", "no steps (the start state comes first)");
    auto& steps = out[it.key()];
    for (size_t i = 0; i < it->size(); ++i) {
      std::string f = "[" + std::to_string(i) + "]";
      const Json& s = (*it)[i];
      c.expect_object(s, f);
      PredictionStep p;
      p.position = c.vec3(c.require(s, "position", f + ".position"), f + ".position");
      p.heading = planar_heading_from_vlnce(c.number(c.require(s, "heading", f + ".heading"), f + ".heading"));
      p.stop = c.boolean(c.require(s, "stop", f + ".stop"), f + ".stop");
      steps.push_back(p);
    }
  }
  return out;
}

void write_predictions(const std::string& path, const Predictions& preds) {
  write_json(path, predictions_json(preds), 2);
}

Predictions read_predictions(const std::string& path) {
  return predictions_from_json(detail::read_dataset_json(path), path);
}

}  // namespace rvinav
