#include "rig/campaign/report.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>

#include "rig/supervisor/child_process.hpp"

namespace rig::campaign {
namespace {

namespace fs = std::filesystem;

// A report as data, rendered once as Markdown and once as HTML.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
struct Section {
  std::string title;
  std::vector<std::string> paragraphs{};
  std::vector<Table> tables{};
  std::vector<std::string> code{};    //!< command lines
  std::vector<std::string> images{};  //!< file names in report/
};

std::string fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string percent(double v) {
  return fixed(100.0 * v, 1) + " %";
}

std::optional<double> number_at(const std::optional<nlohmann::json>& j, const char* key) {
  if (!j || !j->contains(key) || !(*j)[key].is_number()) return std::nullopt;
  return (*j)[key].get<double>();
}

std::string interval_text(const Interval& i) {
  std::string text = "[";
  text += percent(i.lo);
  text += ", ";
  text += percent(i.hi);
  return text + "]";
}

Table rate_table(const std::string& what, const std::vector<GroupRate>& rates) {
  Table t{{what, "runs", "passed", "pass rate", "95 % Wilson interval"}, {}};
  for (const auto& g : rates) {
    t.rows.push_back({g.name, std::to_string(g.runs), std::to_string(g.passed),
                      g.runs > 0 ? percent(static_cast<double>(g.passed) / g.runs) : "-",
                      interval_text(g.wilson95)});
  }
  return t;
}

struct Distribution {
  std::vector<double> values;
  std::string text(int digits) {
    if (values.empty()) return "-";
    std::sort(values.begin(), values.end());
    const auto at = [&](double q) {
      return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5)];
    };
    return fixed(at(0.5), digits) + " (" + fixed(values.front(), digits) + " to " +
           fixed(values.back(), digits) + ")";
  }
};

Table touchdown_table(const std::vector<RunStatus>& statuses) {
  std::map<std::string, std::pair<Distribution, Distribution>> per_scenario;
  for (const auto& s : statuses) {
    if (s.state != RunState::done) continue;
    auto& d = per_scenario[s.run->spec.scenario];
    if (const auto t = number_at(s.result, "t_touchdown_s")) d.first.values.push_back(*t);
    if (const auto o = number_at(s.result, "touchdown_offset_m")) d.second.values.push_back(*o);
  }
  Table t{{"scenario", "touchdowns", "touchdown time s: median (min to max)",
           "touchdown offset m: median (min to max)"},
          {}};
  for (auto& [name, d] : per_scenario)
    t.rows.push_back(
        {name, std::to_string(d.first.values.size()), d.first.text(2), d.second.text(3)});
  return t;
}

std::string run_label(const IndexedRun& r) {
  std::string label = r.spec.entry + "/" + r.spec.scenario;
  if (!r.spec.fault_set.empty())
    label += "/" + r.spec.fault_set + "#" + std::to_string(r.spec.sample);
  return label + "/seed " + std::to_string(r.spec.seed);
}

std::string joined(const std::vector<std::string>& words, const std::string& sep) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += sep;
    out += w;
  }
  return out;
}

Section failures_section(const std::vector<RunStatus>& statuses, const ReportOptions& options) {
  Section s{"Failing runs"};
  Table t{{"run", "entry", "scenario", "fault set", "seed", "outcome", "why"}, {}};
  for (const auto& st : statuses) {
    if (!st.failed()) continue;
    const auto& r = *st.run;
    t.rows.push_back(
        {r.id, r.spec.entry, r.spec.scenario,
         r.spec.fault_set.empty() ? "-" : r.spec.fault_set + " #" + std::to_string(r.spec.sample),
         std::to_string(r.spec.seed), st.verdict->outcome, joined(st.verdict->reasons, "; ")});
    s.code.push_back("# " + r.id + " " + run_label(r) + "\n" +
                     r.folder.reproduce_command(options.rig_binary, "runs/repro-" + r.id));
  }
  if (t.rows.empty()) {
    s.paragraphs.push_back("None.");
  } else {
    s.paragraphs.push_back(
        "Each command reruns the run (same scenario file, seed, clock and camera "
        "scale) into a new folder, with pictures.");
    s.tables.push_back(t);
  }
  return s;
}

Section pending_section(const std::vector<RunStatus>& statuses) {
  Section s{"Runs not done"};
  Table t{{"run", "label", "state"}, {}};
  for (const auto& st : statuses)
    if (st.state != RunState::done)
      t.rows.push_back({st.run->id, run_label(*st.run), to_string(st.state)});
  if (t.rows.empty())
    s.paragraphs.push_back("None: every run is done.");
  else
    s.tables.push_back(t);
  return s;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string md_cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string markdown(const std::string& title, const std::vector<Section>& sections) {
  std::string md = "# " + title + "\n";
  for (const auto& s : sections) {
    md += "\n## " + s.title + "\n\n";
    for (const auto& p : s.paragraphs) md += p + "\n\n";
    for (const auto& t : s.tables) {
      md += "|";
      for (const auto& h : t.header) md.append(" ").append(md_cell(h)).append(" |");
      md += "\n|";
      for (std::size_t i = 0; i < t.header.size(); ++i) md += "---|";
      md += "\n";
      for (const auto& row : t.rows) {
        md += "|";
        for (const auto& c : row) md.append(" ").append(md_cell(c)).append(" |");
        md += "\n";
      }
      md += "\n";
    }
    for (const auto& img : s.images) md += "![" + img + "](" + img + ")\n\n";
    for (const auto& c : s.code) md += "```\n" + c + "\n```\n\n";
  }
  return md;
}

std::string html(const std::string& title, const std::vector<Section>& sections) {
  std::string h = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" +
                  html_escaped(title) +
                  "</title>\n<style>body{font-family:sans-serif;max-width:72em;margin:2em auto}"
                  "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
                  "padding:.2em .6em;text-align:right}td:first-child,th:first-child{text-align:"
                  "left}pre{background:#f4f4f4;padding:.5em;overflow-x:auto}</style></head>"
                  "<body>\n<h1>" +
                  html_escaped(title) + "</h1>\n";
  for (const auto& s : sections) {
    h += "<h2>" + html_escaped(s.title) + "</h2>\n";
    for (const auto& p : s.paragraphs) h += "<p>" + html_escaped(p) + "</p>\n";
    for (const auto& t : s.tables) {
      h += "<table><tr>";
      for (const auto& c : t.header) h += "<th>" + html_escaped(c) + "</th>";
      h += "</tr>\n";
      for (const auto& row : t.rows) {
        h += "<tr>";
        for (const auto& c : row) h += "<td>" + html_escaped(c) + "</td>";
        h += "</tr>\n";
      }
      h += "</table>\n";
    }
    for (const auto& img : s.images)
      h += "<p><img src=\"" + html_escaped(img) + "\" alt=\"" + html_escaped(img) + "\"></p>\n";
    for (const auto& c : s.code) h += "<pre>" + html_escaped(c) + "</pre>\n";
  }
  return h + "</body></html>\n";
}

std::string junit(const std::string& name, const std::vector<RunStatus>& statuses,
                  const StatusCounts& c, const ReportOptions& options) {
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" +
                  html_escaped(name) + "\" tests=\"" + std::to_string(c.runs) + "\" failures=\"" +
                  std::to_string(c.failed) + "\" skipped=\"" + std::to_string(c.runs - c.done) +
                  "\">\n";
  std::map<std::string, std::vector<const RunStatus*>> per_entry;
  for (const auto& s : statuses) per_entry[s.run->spec.entry].push_back(&s);
  for (const auto& [entry, runs] : per_entry) {
    int failed = 0, skipped = 0;
    double time_s = 0;
    for (const auto* s : runs) {
      failed += s->failed() ? 1 : 0;
      skipped += s->state == RunState::done ? 0 : 1;
      time_s += number_at(s->record, "wall_s").value_or(0.0);
    }
    x += " <testsuite name=\"" + html_escaped(name + "." + entry) + "\" tests=\"" +
         std::to_string(runs.size()) + "\" failures=\"" + std::to_string(failed) + "\" skipped=\"" +
         std::to_string(skipped) + "\" time=\"" + fixed(time_s, 3) + "\">\n";
    for (const auto* s : runs) {
      const auto& r = *s->run;
      x += "  <testcase classname=\"" + html_escaped(name + "." + entry + "." + r.spec.scenario) +
           "\" name=\"" + html_escaped(run_label(r) + " [" + r.id + "]") + "\" time=\"" +
           fixed(number_at(s->record, "wall_s").value_or(0.0), 3) + "\"";
      if (s->state != RunState::done) {
        x += "><skipped message=\"" + to_string(s->state) + "\"/></testcase>\n";
      } else if (s->failed()) {
        x += "><failure message=\"" + html_escaped(joined(s->verdict->reasons, "; ")) + "\">" +
             html_escaped(r.folder.reproduce_command(options.rig_binary, "runs/repro-" + r.id)) +
             "</failure></testcase>\n";
      } else {
        x += "/>\n";
      }
    }
    x += " </testsuite>\n";
  }
  return x + "</testsuites>\n";
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string runs_csv(const std::vector<RunStatus>& statuses) {
  std::string csv =
      "id,entry,scenario,fault_set,sample,fault_kinds,seed,state,outcome,passed,t_touchdown_s,"
      "touchdown_offset_m,t_landed_s,wall_s\n";
  for (const auto& s : statuses) {
    const auto& r = *s.run;
    const bool done = s.state == RunState::done;
    auto num = [](std::optional<double> v) {
      return v ? nlohmann::json(*v).dump() : std::string();
    };
    csv += csv_field(r.id) + "," + csv_field(r.spec.entry) + "," + csv_field(r.spec.scenario) +
           "," + csv_field(r.spec.fault_set) + "," + std::to_string(r.spec.sample) + "," +
           csv_field(joined(r.spec.fault_kinds, ";")) + "," + std::to_string(r.spec.seed) + "," +
           to_string(s.state) + "," + csv_field(done ? s.verdict->outcome : "") + "," +
           (done ? (s.verdict->passed ? "1" : "0") : "") + "," +
           num(number_at(s.result, "t_touchdown_s")) + "," +
           num(number_at(s.result, "touchdown_offset_m")) + "," +
           num(number_at(s.result, "t_landed_s")) + "," + num(number_at(s.record, "wall_s")) + "\n";
  }
  return csv;
}

nlohmann::json rates_json(const std::vector<GroupRate>& rates) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& g : rates)
    j.push_back({{"name", g.name},
                 {"runs", g.runs},
                 {"passed", g.passed},
                 {"wilson95", {g.wilson95.lo, g.wilson95.hi}}});
  return j;
}

// Runs the plot script on the report folder; returns what went wrong, or "".
std::string draw_plots(const fs::path& script, const fs::path& report_dir) {
  if (script.empty()) return "not asked for";
  if (!fs::exists(script)) return "plot script " + script.string() + " not found";
  // Started by its own #! line (Debian's python3 with python3-matplotlib), as rig run does.
  fs::remove(report_dir / "plot.log");
  try {
    supervisor::ChildProcess plot(
        {"plot_campaign", {script.string(), report_dir.string()}, report_dir / "plot.log", {}, {}});
    const auto status = plot.wait_for(std::chrono::seconds(120));
    if (!status) return "plot script took longer than 120 s";
    if (!status->ok()) return "plot script " + status->describe() + ", see report/plot.log";
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::vector<Section> sections(const ReportSummary& sum, const std::vector<RunStatus>& statuses,
                              const ReportOptions& options, const nlohmann::json& header) {
  const auto& c = sum.counts;
  Section overview{"Overview"};
  if (!header.value("description", std::string()).empty())
    overview.paragraphs.push_back(header.value("description", std::string()));
  overview.paragraphs.push_back(
      std::to_string(c.runs) + " runs: " + std::to_string(c.done) + " done (" +
      std::to_string(c.passed) + " passed, " + std::to_string(c.failed) + " failed), " +
      std::to_string(c.interrupted) + " started and not ended, " + std::to_string(c.pending) +
      " pending. Pass rates count done runs; the intervals are Wilson score intervals at 95 %.");
  Section scen{"Pass rate per scenario", {}, {rate_table("scenario", sum.per_scenario)}};
  scen.images.push_back("pass_rates.png");
  Section kinds{"Pass rate per fault kind",
                {"A run counts for every kind in its fault schedule; \"none\": no fault."},
                {rate_table("fault kind", sum.per_fault_kind)}};
  Section entries{"Pass rate per entry", {}, {rate_table("entry", sum.per_entry)}};
  Section touch{"Touchdown", {}, {touchdown_table(statuses)}};
  touch.images = {"touchdown_time.png", "touchdown_offset.png"};
  std::vector<Section> out = {overview,
                              scen,
                              kinds,
                              entries,
                              touch,
                              failures_section(statuses, options),
                              pending_section(statuses)};
  if (!sum.plot_problem.empty()) {
    for (auto& s : out) s.images.clear();
    out.front().paragraphs.push_back("No plots: " + sum.plot_problem + ".");
  }
  return out;
}

}  // namespace

std::vector<GroupRate> group_rates(
    const std::vector<RunStatus>& statuses,
    const std::function<std::vector<std::string>(const RunStatus&)>& key_of) {
  std::map<std::string, GroupRate> groups;
  for (const auto& s : statuses) {
    if (s.state != RunState::done) continue;
    for (const auto& key : key_of(s)) {
      auto& g = groups[key];
      g.name = key;
      ++g.runs;
      if (!s.failed()) ++g.passed;
    }
  }
  std::vector<GroupRate> out;
  for (auto& [name, g] : groups) {
    g.wilson95 = wilson_interval(g.passed, g.runs);
    out.push_back(g);
  }
  return out;
}

ReportSummary write_report(const CampaignDir& campaign, const ReportOptions& options) {
  const auto header = campaign.header();
  const auto runs = campaign.runs();
  std::vector<RunStatus> statuses;
  statuses.reserve(runs.size());
  for (const auto& r : runs) statuses.push_back(status_of(r));
  ReportSummary sum;
  sum.counts = count(statuses);
  sum.per_scenario = group_rates(
      statuses, [](const RunStatus& s) { return std::vector<std::string>{s.run->spec.scenario}; });
  sum.per_fault_kind = group_rates(statuses, [](const RunStatus& s) {
    const auto& k = s.run->spec.fault_kinds;
    return k.empty() ? std::vector<std::string>{"none"} : k;
  });
  sum.per_entry = group_rates(statuses, [](const RunStatus& s) {
    return std::vector<std::string>{s.run->spec.entry + " (expect " +
                                    to_string(s.run->spec.expect) + ")"};
  });
  const fs::path out = campaign.dir() / "report";
  fs::create_directories(out);
  nlohmann::json summary = {{"name", header.value("name", "")},
                            {"runs", sum.counts.runs},
                            {"done", sum.counts.done},
                            {"passed", sum.counts.passed},
                            {"failed", sum.counts.failed},
                            {"interrupted", sum.counts.interrupted},
                            {"pending", sum.counts.pending},
                            {"per_scenario", rates_json(sum.per_scenario)},
                            {"per_fault_kind", rates_json(sum.per_fault_kind)},
                            {"per_entry", rates_json(sum.per_entry)}};
  write_file_atomically(out / "summary.json", summary.dump(1) + "\n");
  write_file_atomically(out / "runs.csv", runs_csv(statuses));
  sum.plot_problem = draw_plots(options.plot_script, out);
  const std::string title = "Campaign " + header.value("name", std::string("?"));
  const auto secs = sections(sum, statuses, options, header);
  write_file_atomically(out / "report.md", markdown(title, secs));
  write_file_atomically(out / "report.html", html(title, secs));
  write_file_atomically(out / "junit.xml",
                        junit(header.value("name", "campaign"), statuses, sum.counts, options));
  return sum;
}

}  // namespace rig::campaign
