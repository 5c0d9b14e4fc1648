#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "report_tables.hpp"
#include "scooter/common/durable_file.hpp"
#include "scooter/experiment/causes.hpp"
#include "scooter/experiment/html.hpp"
#include "scooter/experiment/protocols.hpp"

// report.html (docs/results.md): one self-contained page per run, beside its attempts. Plain
// string building through html.hpp; every name and detail from the run is escaped there.

namespace scooter::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// What a breakdown groups by: a heading, and each attempt's group ("" leaves it out).
struct Grouping {
  const char* heading;
  std::function<std::string(const AttemptLine&)> key;
};

/// Lines that are picks of the task's object (8.3's place and neighbour lines are not).
bool isPick(const AttemptLine& a) { return a.phase().empty() || a.phase() == "pick"; }

/// Success per group. Task protocols: per task (grouped by its first line) its Task SR, and
/// Detect SR and Grasp SR over its picks; the others: Detect SR and Grasp SR over the attempts.
std::string breakdown(const std::vector<AttemptLine>& attempts, const Grouping& by) {
  const bool task_protocol = protocolNamed(attempts.front().protocol).tasks;
  std::map<std::string, std::vector<AttemptLine>> groups;
  if (task_protocol) {
    for (const auto& t : tasks(attempts)) {
      const std::string key = by.key(*t.front());
      if (key.empty()) continue;
      for (const AttemptLine* a : t) groups[key].push_back(*a);
    }
  } else {
    for (const auto& a : attempts)
      if (const std::string key = by.key(a); !key.empty()) groups[key].push_back(a);
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& [key, lines] : groups) {
    Rates r;
    for (const auto& a : lines)
      if (isPick(a)) tally(r, a);
    std::vector<std::string> row = {key};
    if (task_protocol) {
      const Rate task = taskRate(lines);
      row.push_back(std::to_string(task.trials));
      row.push_back(percent(task));
    }
    row.push_back(std::to_string(r.detect.trials));
    row.push_back(percent(r.detect));
    row.push_back(percent(r.grasp));
    rows.push_back(row);
  }
  std::vector<std::string> header = {by.heading};
  std::vector<bool> numeric = {false};
  if (task_protocol)
    header.insert(header.end(), {"tasks", "Task SR"}), numeric.insert(numeric.end(), {true, false});
  header.insert(header.end(), {task_protocol ? "picks" : "attempts", "Detect SR", "Grasp SR"});
  numeric.insert(numeric.end(), {true, false, false});
  return htmlTable(header, rows, numeric);
}

std::string successSections(const std::vector<AttemptLine>& attempts) {
  const std::string& protocol = attempts.front().protocol;
  const bool task_protocol = protocolNamed(protocol).tasks;
  std::string html = "<h2 id=\"by-object\">Success by object</h2>\n";
  html += std::string("<p class=\"muted\">") +
          (task_protocol
               ? "Per task, grouped by its object: Task SR by the task's last line; Detect SR and "
                 "Grasp SR over its picks."
               : "Detect SR over the attempts, Grasp SR over the detected ones.") +
          " 95% Wilson intervals.</p>\n";
  html += breakdown(attempts, {"object", [](const AttemptLine& a) { return a.target; }});
  html += "<h2 id=\"by-pose\">Success by pose</h2>\n";
  if (protocol == "pnp") {
    html += breakdown(attempts, {"pose", [](const AttemptLine& a) {
                                   return a.pnp ? std::string(a.pnp->upright ? "upright" : "lying")
                                                : std::string();
                                 }});
  } else {
    html +=
        "<p class=\"muted\">Every object of this protocol stands upright at the start (its lines "
        "carry no pose): one pose, the rates above.</p>\n";
  }
  if (task_protocol) {
    html += "<h2 id=\"by-surface\">Success by surface</h2>\n";
    html += breakdown(attempts, {"surface (where the object stood)", [](const AttemptLine& a) {
                                   return a.task ? a.task->surface : std::string();
                                 }});
  }
  return html;
}

std::string fixed(double v, const char* format) {
  char text[48];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

/// A JSON value as short text: strings bare, arrays joined.
std::string text(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_array()) {
    std::string out;
    for (const auto& e : j) out += (out.empty() ? "" : ", ") + text(e);
    return out;
  }
  return j.dump();
}

/// A relative path for src and href: characters outside [A-Za-z0-9._/-] percent-encoded.
std::string urlPath(const std::string& path) {
  std::string out;
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '/' || c == '-') {
      out += static_cast<char>(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      out += hex;
    }
  }
  return out;
}

/// The attempt's steps from its trace line: each arm and gripper step, the grip width, the pads
/// touching the target, how far it moved and tilted, and when it left the hand.
std::string timeline(const json& t) {
  std::string html;
  auto fact = [&](const std::string& what, const std::string& value) {
    html += "<li>" + escapeHtml(what) + ": " + escapeHtml(value) + "</li>";
  };
  html += "<ul class=\"muted\">";
  fact("rests on", t.value("start_on", "?") + " before, " + t.value("end_on", "?") + " after");
  if (t.contains("laser") && t["laser"].is_object()) {
    const json& l = t["laser"];
    fact("laser", l.value("detected", false)
                      ? "found, " + fixed(100 * l.value("to_target_m", 0.0), "%.1f") +
                            " cm from the target's box"
                      : "no spot found");
  }
  if (t.contains("points") && t["points"].is_object())
    fact("points", std::to_string(t["points"].value("cloud", 0)) + " in the cloud, " +
                       std::to_string(t["points"].value("segment", 0)) + " in the segment");
  if (t.contains("grasps") && t["grasps"].is_object())
    fact("grasps", std::to_string(t["grasps"].value("candidates", 0)) + " candidates, " +
                       std::to_string(t["grasps"].value("reachable", 0)) + " reachable");
  if (t.contains("selected") && t["selected"].is_object()) {
    const json& s = t["selected"];
    fact("selected grasp",
         "score " + fixed(s.value("score", 0.0), "%.3f") + ", width " +
             fixed(1000 * s.value("width_m", 0.0), "%.1f") + " mm, " +
             (s.value("on_target", false) ? "on the target" : "NOT on the target"));
  }
  html += "</ul>\n";
  const json steps = t.value("steps", json::array());
  if (steps.empty()) return html + "<p class=\"muted\">No arm or gripper step ran.</p>\n";
  const json& left = t.contains("left_hand") ? t["left_hand"] : json();
  const std::string left_step = left.is_object() ? left.value("step", "") : "";
  html +=
      "<table>\n<thead><tr><th>step</th><th>kind</th><th>status</th><th class=\"num\">robot clock "
      "(s)</th>"
      "<th class=\"num\">grip width (mm)</th><th>pads touching (left, right)</th>"
      "<th class=\"num\">moved (mm)</th><th class=\"num\">tilted (°)</th><th>on</th></tr></thead>"
      "\n<tbody>\n";
  for (const auto& s : steps) {
    const std::string step = s.value("step", "?");
    const json pads = s.value("pads", json::array());
    std::string pads_text = pads.size() == 2 ? text(pads[0]) + ", " + text(pads[1]) : text(pads);
    html += std::string("<tr") + (step == left_step ? " class=\"bad\"" : "") + "><td>" +
            escapeHtml(step) + "</td><td>" + escapeHtml(s.value("kind", "")) + "</td><td>" +
            escapeHtml(s.value("status", "")) + "</td><td class=\"num\">" +
            fixed(s.value("t_s", 0.0), "%.2f") + "</td><td class=\"num\">" +
            fixed(1000 * s.value("grip_width_m", 0.0), "%.1f") + "</td><td>" +
            escapeHtml(pads_text) + "</td><td class=\"num\">" +
            fixed(1000 * s.value("moved_m", 0.0), "%.0f") + "</td><td class=\"num\">" +
            fixed(s.value("tilted_deg", 0.0), "%.1f") + "</td><td>" +
            escapeHtml(s.value("on", "")) + "</td></tr>\n";
  }
  html += "</tbody>\n</table>\n";
  if (left.is_object())
    html += "<p><strong>The object left the closed hand</strong> at t = " +
            fixed(left.value("t_s", 0.0), "%.2f") + " s, during the " + escapeHtml(left_step) +
            ".</p>\n";
  else
    html +=
        "<p class=\"muted\">The object did not leave the closed hand (a release is not a "
        "loss).</p>\n";
  return html;
}

/// The pictures `run --dump-images` wrote for one attempt (OUT/images/tTT_aAAA_<what>/), the
/// ones that tell a failure first, linked relative to the report.
std::string pictures(const fs::path& out, int trial, int attempt) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "t%02d_a%03d_", trial, attempt);
  const fs::path images = out / "images";
  if (!fs::is_directory(images)) return "";
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(images))
    if (entry.is_directory() && entry.path().filename().string().rfind(prefix, 0) == 0)
      folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  const std::vector<std::pair<const char*, const char*>> shown = {
      {"monitor_choice.png", "the monitor with the grasp clusters"},
      {"lit_scene.png", "the lit scene, as the user saw it"},
      {"overview_after.png", "the overview after"},
      {"monitor.png", "the monitor's last screen: the cloud from above"},
      {"dsar.png", "the projector's image"}};
  std::string html;
  for (const auto& folder : folders) {
    const std::string name = folder.filename().string();
    std::string figures;
    for (const auto& [file, caption] : shown) {
      if (!fs::exists(folder / file)) continue;
      const std::string src = urlPath("images/" + name + "/" + file);
      figures += "<figure><a href=\"" + escapeHtml(src) + "\"><img src=\"" + escapeHtml(src) +
                 "\" alt=\"" + escapeHtml(caption) + "\"></a><figcaption>" + escapeHtml(caption) +
                 "</figcaption></figure>\n";
    }
    if (figures.empty()) continue;
    const auto files = std::distance(fs::directory_iterator(folder), fs::directory_iterator{});
    html += "<div class=\"pictures\">\n" + figures +
            "</div>\n<p class=\"muted\">The folder: <a href=\"" +
            escapeHtml(urlPath("images/" + name + "/")) + "\">images/" + escapeHtml(name) +
            "/</a> (" + std::to_string(files) + " files).</p>\n";
  }
  return html;
}

std::string causesSection(const fs::path& out, const std::vector<AttemptLine>& attempts) {
  const fs::path trace_file = out / "trace.jsonl";
  const bool traced = fs::exists(trace_file);
  // Without a trace every failed attempt's cause is "no trace": the paper's types, with examples.
  const std::vector<CauseRow> causes = failureCauses(attempts, trace_file);
  const auto traces = traced ? readTrace(trace_file) : std::map<std::pair<int, int>, json>{};
  std::map<std::pair<int, int>, const AttemptLine*> by_key;
  for (const auto& a : attempts) by_key[{a.trial, a.attempt}] = &a;

  std::string html = "<h2 id=\"causes\">Failure causes</h2>\n";
  html += traced ? "<p class=\"muted\">From trace.jsonl (<code>run --trace</code>): below the "
                   "paper's failure types, what the twin saw go wrong; each with its first "
                   "examples, their steps and, where <code>run --dump-images</code> wrote them, "
                   "their pictures.</p>\n"
                 : "<p class=\"muted\">This run has no trace.jsonl (<code>run --trace</code> "
                   "writes it): the paper's failure types with their first examples.</p>\n";
  if (causes.empty()) return html + "<p>No attempt failed.</p>\n";
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : causes) {
    std::string examples;
    for (const auto& [t, a] : c.examples)
      examples += (examples.empty() ? "" : "; ") + std::to_string(t) + ", " + std::to_string(a);
    rows.push_back({c.failure, c.cause, std::to_string(c.count), examples});
  }
  html += htmlTable({"failure", "cause", "attempts", "examples (trial, attempt)"}, rows,
                    {false, false, true, false});
  int index = 0;
  for (const auto& c : causes) {
    html += "<h3 id=\"cause-" + std::to_string(index++) + "\">" + escapeHtml(c.failure) + ": " +
            escapeHtml(c.cause) + " (" + std::to_string(c.count) + ")</h3>\n";
    for (const auto& key : c.examples) {
      const AttemptLine& a = *by_key.at(key);
      html += "<div class=\"example\">\n<h4>trial " + std::to_string(a.trial) + ", attempt " +
              std::to_string(a.attempt) + ": " + escapeHtml(a.target) +
              (a.phase().empty() ? "" : " (" + escapeHtml(a.phase()) + ")") + "</h4>\n";
      html += "<p>" + escapeHtml(a.failure) +
              (a.detail.empty() ? "" : ": " + escapeHtml(a.detail)) + "</p>\n";
      const auto t = traces.find(key);
      if (t != traces.end()) html += timeline(t->second);
      html += pictures(out, a.trial, a.attempt);
      html += "</div>\n";
    }
  }
  return html;
}

/// What made the run: run.json's fields, or why there is none.
std::string manifestSection(const fs::path& out) {
  std::string html = "<h2 id=\"run\">What made the run (run.json)</h2>\n";
  const fs::path file = out / "run.json";
  if (!fs::exists(file))
    return html +
           "<p class=\"muted\">No run.json beside the attempts (a run writes one; this folder "
           "holds only its lines). The seed and trials above are the lines'.</p>\n";
  std::ifstream in(file);
  std::stringstream raw;
  raw << in.rdbuf();
  const json j = json::parse(raw.str(), nullptr, false);
  if (!j.is_object())
    return html + "<p>run.json is not a JSON object:</p>\n<pre>" + escapeHtml(raw.str()) +
           "</pre>\n";
  std::vector<std::vector<std::string>> rows;
  for (const auto& [key, value] : j.items()) rows.push_back({key, text(value)});
  return html + htmlTable({"field", "value"}, rows);
}

/// The run's folder name ("isolation" for results/isolation/).
std::string runName(const fs::path& out) {
  const fs::path full = fs::absolute(out).lexically_normal();
  return (full.has_filename() ? full : full.parent_path()).filename().string();
}

/// The run at a glance: protocol, seeds, trials, attempts and its headline rates.
std::string summary(const fs::path& out, const std::vector<AttemptLine>& attempts) {
  const ProtocolInfo& info = protocolNamed(attempts.front().protocol);
  std::set<std::uint64_t> seeds;
  std::set<int> trials;
  for (const auto& a : attempts) seeds.insert(a.seed), trials.insert(a.trial);
  std::string seed_text;
  for (const auto s : seeds) seed_text += (seed_text.empty() ? "" : ", ") + std::to_string(s);
  std::vector<std::vector<std::string>> rows;
  if (info.tasks) rows.push_back({"Task SR", percent(taskRate(attempts))});
  if (info.paired_modes) {
    for (const char* mode : {"auto", "manual"}) {
      const Rates r = rates(attempts, mode);
      rows.push_back({std::string("Detect SR (") + mode + ")", percent(r.detect)});
      rows.push_back({std::string("Grasp SR (") + mode + ")", percent(r.grasp)});
    }
  } else {
    std::vector<AttemptLine> picks;
    for (const auto& a : attempts)
      if (isPick(a)) picks.push_back(a);
    const Rates r = rates(picks);
    const char* over = info.tasks ? " (over the picks)" : "";
    rows.push_back({std::string("Detect SR") + over, percent(r.detect)});
    rows.push_back({std::string("Grasp SR") + over, percent(r.grasp)});
  }
  std::string html = "<p>Protocol <strong>" + escapeHtml(info.name) + "</strong> (the paper's " +
                     escapeHtml(info.section) + "), seed " + escapeHtml(seed_text) + ", " +
                     std::to_string(trials.size()) + " trials, " + std::to_string(attempts.size()) +
                     " attempt lines, from <code>" + escapeHtml(runName(out)) +
                     "/attempts.jsonl</code>. The same tables as text: <a href=\"tables.md\">"
                     "tables.md</a>; the chart as a picture: <a href=\"rates.png\">rates.png</a>."
                     "</p>\n";
  html +=
      "<div id=\"headline\">" + htmlTable({"rate", "twin, 95% Wilson interval"}, rows) + "</div>\n";
  html +=
      "<p class=\"muted\">Sections: <a href=\"#tables\">the paper's tables</a> · <a "
      "href=\"#by-object\">by object</a> · <a href=\"#by-pose\">by pose</a>" +
      std::string(info.tasks ? " · <a href=\"#by-surface\">by surface</a>" : "") +
      " · <a href=\"#causes\">failure causes</a> · <a href=\"#run\">run.json</a></p>\n";
  return html;
}

}  // namespace

void writeReportHtml(const fs::path& out, const std::vector<AttemptLine>& attempts,
                     const ProtocolTables& tables) {
  const ProtocolInfo& info = protocolNamed(attempts.front().protocol);
  // The tables' Markdown without its pointer to rates.png: the chart is drawn above them.
  std::string md = tables.md;
  if (const auto chart = md.rfind("\nChart: rates.png"); chart != std::string::npos)
    md.erase(chart);
  std::string body = summary(out, attempts);
  body += svgRateChart(tables.chart_title, tables.bars);
  body += "<section id=\"tables\">\n" + markdownToHtml(md) + "</section>\n";
  body += successSections(attempts);
  body += causesSection(out, attempts);
  body += manifestSection(out);
  const std::string name = runName(out),
                    protocol = std::string(info.name) + " (" + info.section + ")";
  durable::replaceFile(
      out / "report.html",
      htmlPage("ScooterTwin report: " + (name == info.name ? protocol : name + ", " + protocol),
               body));
}

}  // namespace scooter::experiment
