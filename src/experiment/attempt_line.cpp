#include "scooter/experiment/attempt_line.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace scooter::experiment {

using nlohmann::json;

namespace {

/// What a field of type T holds, for a message.
template <typename T>
const char* expected() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  if constexpr (std::is_integral_v<T>) return "a whole number";
  if constexpr (std::is_floating_point_v<T>) return "a number";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of strings";
  return "a JSON object";
}

/// `j` as a T, or std::invalid_argument naming the field, what it must hold and what it held.
template <typename T>
T as(const json& j, const std::string& key) {
  const bool fits = std::is_same_v<T, bool> ? j.is_boolean()
                    : std::is_integral_v<T>
                        ? j.is_number_integer() && (std::is_signed_v<T> || j.is_number_unsigned())
                    : std::is_floating_point_v<T>    ? j.is_number()
                    : std::is_same_v<T, std::string> ? j.is_string()
                    : std::is_same_v<T, std::vector<std::string>>
                        ? j.is_array() && std::all_of(j.begin(), j.end(),
                                                      [](const json& e) { return e.is_string(); })
                        : j.is_object();
  bool in_range = true;
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    if (fits && j.is_number_unsigned())
      in_range =
          j.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    else if (fits)
      in_range =
          j.get<std::int64_t>() >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
          j.get<std::int64_t>() <= static_cast<std::int64_t>(std::numeric_limits<T>::max());
  }
  if (!fits || !in_range)
    throw std::invalid_argument(
        "field \"" + key + "\" must be " + expected<T>() + " (got " +
        j.dump(-1, ' ', false, json::error_handler_t::replace).substr(0, 40) + ")");
  return j.get<T>();
}

/// Reads a line's keys, remembering which it took, so that a key no part knows is an error.
class Fields {
 public:
  explicit Fields(const json& j) : j_(j) {
    if (!j.is_object()) throw std::invalid_argument("an attempt line must be a JSON object");
  }
  template <typename T>
  void take(const char* key, T& out) {
    if (!has(key)) throw std::invalid_argument("missing field \"" + std::string(key) + "\"");
    out = as<T>(j_.at(key), key);
    taken_.insert(key);
  }
  template <typename T>
  void takeIf(const char* key, std::optional<T>& out) {
    if (!has(key)) return;
    out = as<T>(j_.at(key), key);
    taken_.insert(key);
  }
  bool has(const char* key) const { return j_.contains(key); }
  void checkAllTaken() const {
    for (const auto& item : j_.items())
      if (!taken_.count(item.key()))
        throw std::invalid_argument("unknown field \"" + item.key() + "\"");
  }

 private:
  const json& j_;
  std::set<std::string> taken_;
};

template <typename T>
void putIf(json& j, const char* key, const std::optional<T>& value) {
  if (value) j[key] = *value;
}

}  // namespace

const std::string& AttemptLine::phase() const {
  static const std::string kNone;
  return pnp ? pnp->phase : kNone;
}

const std::string& AttemptLine::mode() const {
  static const std::string kNone;
  return pair ? pair->mode : kNone;
}

void to_json(json& j, const AttemptLine& a) {
  j = json::object();
  j["protocol"] = a.protocol;
  j["seed"] = a.seed;
  j["trial"] = a.trial;
  j["attempt"] = a.attempt;
  j["target"] = a.target;
  j["laser_detected"] = a.laser_detected;
  j["detection_success"] = a.detection_success;
  j["grasp_success"] = a.grasp_success;
  j["failure"] = a.failure;
  j["detail"] = a.detail;
  j["grasps"] = a.grasps;
  j["reachable"] = a.reachable;
  json stages = json::object();
  for (const auto& [name, s] : a.stages)
    stages[name] = {{"ok", s.ok}, {"twin_s", s.twin_s}, {"compute_s", s.compute_s}};
  j["stages"] = stages;
  j["twin_s"] = a.twin_s;
  j["compute_s"] = a.compute_s;
  putIf(j, "retry", a.retry);
  putIf(j, "reset_by_experimenter", a.reset_by_experimenter);
  putIf(j, "oracle", a.oracle);
  putIf(j, "objects_not_placed", a.objects_not_placed);
  if (a.trial_done) j["trial_done"] = true;
  if (a.pair) j["mode"] = a.pair->mode, j["neighbour"] = a.pair->neighbour;
  if (a.manual) j["clusters"] = a.manual->clusters, j["key_presses"] = a.manual->key_presses;
  if (const auto& t = a.task) {
    j["task"] = t->task;
    j["surface"] = t->surface;
    j["driving_twin_s"] = t->driving_twin_s;
    j["driving_m"] = t->driving_m;
    putIf(j, "driving_detail", t->driving_detail);
    putIf(j, "driving_waypoints", t->driving_waypoints);
    putIf(j, "parked_beside_m", t->parked_beside_m);
    putIf(j, "driving_tries", t->driving_tries);
    if (t->task_success) j["task_done"] = true, j["task_success"] = *t->task_success;
  }
  if (const auto& p = a.pnp) {
    j["phase"] = p->phase;
    j["target_surface"] = p->target_surface;
    j["tag"] = p->tag;
    j["upright"] = p->upright;
    putIf(j, "place_success", p->place_success);
    putIf(j, "place_error_m", p->place_error_m);
    putIf(j, "place_detail", p->place_detail);
    putIf(j, "moving_for", p->moving_for);
    putIf(j, "home_detail", p->home_detail);
    putIf(j, "aim_detail", p->aim_detail);
    putIf(j, "user_action", p->user_action);
  }
  if (const auto& w = a.timing) {
    j["span_compute_s"] = w->span_compute_s;
    j["capture_compute_s"] = w->capture_compute_s;
    j["scene_compute_s"] = w->scene_compute_s;
    j["drive_compute_s"] = w->drive_compute_s;
    j["settle_compute_s"] = w->settle_compute_s;
    j["judge_compute_s"] = w->judge_compute_s;
    j["user_compute_s"] = w->user_compute_s;
    j["home_compute_s"] = w->home_compute_s;
    j["io_compute_s"] = w->io_compute_s;
  }
}

void from_json(const json& j, AttemptLine& a) {
  Fields f(j);
  f.take("protocol", a.protocol);
  f.take("seed", a.seed);
  f.take("trial", a.trial);
  f.take("attempt", a.attempt);
  f.take("target", a.target);
  f.take("laser_detected", a.laser_detected);
  f.take("detection_success", a.detection_success);
  f.take("grasp_success", a.grasp_success);
  f.take("failure", a.failure);
  f.take("detail", a.detail);
  f.take("grasps", a.grasps);
  f.take("reachable", a.reachable);
  json stages;
  f.take("stages", stages);
  a.stages.clear();
  for (const auto& [name, s] : stages.items()) {
    const std::string at = "stages." + name;
    if (!s.is_object() || !s.contains("ok") || !s.contains("twin_s") || !s.contains("compute_s"))
      throw std::invalid_argument("field \"" + at +
                                  "\" must be {\"ok\", \"twin_s\", \"compute_s\"}");
    a.stages[name] = {as<bool>(s["ok"], at + ".ok"), as<double>(s["twin_s"], at + ".twin_s"),
                      as<double>(s["compute_s"], at + ".compute_s")};
  }
  if (a.trial < 0 || a.attempt < 0)
    throw std::invalid_argument("fields \"trial\" and \"attempt\" must be >= 0");
  f.take("twin_s", a.twin_s);
  f.take("compute_s", a.compute_s);
  f.takeIf("retry", a.retry);
  f.takeIf("reset_by_experimenter", a.reset_by_experimenter);
  f.takeIf("oracle", a.oracle);
  f.takeIf("objects_not_placed", a.objects_not_placed);
  std::optional<bool> trial_done;
  f.takeIf("trial_done", trial_done);
  a.trial_done = trial_done.value_or(false);
  if (f.has("mode")) {
    a.pair.emplace();
    f.take("mode", a.pair->mode);
    f.take("neighbour", a.pair->neighbour);
  }
  if (f.has("clusters")) {
    a.manual.emplace();
    f.take("clusters", a.manual->clusters);
    f.take("key_presses", a.manual->key_presses);
  }
  if (f.has("task")) {
    TaskPart& t = a.task.emplace();
    f.take("task", t.task);
    f.take("surface", t.surface);
    f.take("driving_twin_s", t.driving_twin_s);
    f.take("driving_m", t.driving_m);
    f.takeIf("driving_detail", t.driving_detail);
    f.takeIf("driving_waypoints", t.driving_waypoints);
    f.takeIf("parked_beside_m", t.parked_beside_m);
    f.takeIf("driving_tries", t.driving_tries);
    std::optional<bool> done;
    f.takeIf("task_done", done);
    if (done.value_or(false)) {
      bool success = false;
      f.take("task_success", success);
      t.task_success = success;
    }
  }
  if (f.has("phase")) {
    PnpPart& p = a.pnp.emplace();
    f.take("phase", p.phase);
    f.take("target_surface", p.target_surface);
    f.take("tag", p.tag);
    f.take("upright", p.upright);
    f.takeIf("place_success", p.place_success);
    f.takeIf("place_error_m", p.place_error_m);
    f.takeIf("place_detail", p.place_detail);
    f.takeIf("moving_for", p.moving_for);
    f.takeIf("home_detail", p.home_detail);
    f.takeIf("aim_detail", p.aim_detail);
    f.takeIf("user_action", p.user_action);
  }
  if (f.has("span_compute_s")) {
    TimingPart& w = a.timing.emplace();
    f.take("span_compute_s", w.span_compute_s);
    f.take("capture_compute_s", w.capture_compute_s);
    f.take("scene_compute_s", w.scene_compute_s);
    f.take("drive_compute_s", w.drive_compute_s);
    f.take("settle_compute_s", w.settle_compute_s);
    f.take("judge_compute_s", w.judge_compute_s);
    f.take("user_compute_s", w.user_compute_s);
    f.take("home_compute_s", w.home_compute_s);
    f.take("io_compute_s", w.io_compute_s);
  }
  f.checkAllTaken();
}

std::string formatLine(const AttemptLine& line) {
  // Text from outside (an external detector's message in `detail`) may hold bytes that are not
  // UTF-8: they become U+FFFD rather than make the line unwritable.
  return json(line).dump(-1, ' ', false, json::error_handler_t::replace);
}

AttemptLine parseLine(const std::string& text, const std::filesystem::path& file, int line_number) {
  const std::string where = file.string() + ":" + std::to_string(line_number) + ": ";
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception&) {
    throw std::runtime_error(where + "not a JSON line");
  }
  try {
    return j.get<AttemptLine>();
  } catch (const json::exception& e) {
    throw std::runtime_error(where + "not an attempt line (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where + "not an attempt line (" + e.what() + ")");
  }
}

std::vector<AttemptLine> readAttempts(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error(file.string() + ": cannot read (expected a run's attempts.jsonl)");
  std::vector<AttemptLine> lines;
  std::map<std::pair<int, int>, int> seen;  // (trial, attempt) -> line number
  int number = 0;
  for (std::string text; std::getline(in, text);) {
    ++number;
    if (text.empty()) continue;
    AttemptLine line = parseLine(text, file, number);
    const auto [it, fresh] = seen.insert({{line.trial, line.attempt}, number});
    if (!fresh)
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": trial " +
                               std::to_string(line.trial) + " attempt " +
                               std::to_string(line.attempt) + " again (first on line " +
                               std::to_string(it->second) + ")");
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace scooter::experiment
