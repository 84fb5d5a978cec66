// HTML for the report page.
#include "master/report/report_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/util/number_text.h"
#include "common/util/sample_statistics.h"
#include "master/report/claims.h"
#include "master/report/report_data.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

std::string PValue(double p) {
  if (p < 1e-4) {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%.1e", p);
    return buffer;
  }
  return Fixed(p, 4);
}

// A JSON text inside <script>: "</" would end the element early, so it is escaped ("<\/" is
// the same JSON string).
std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += json[i];
    }
  }
  return out;
}

// SVG text without its XML prolog, to sit inside the page.
std::string InlineSvg(const std::string& svg) {
  const std::size_t start = svg.find("<svg");
  return start == std::string::npos ? svg : svg.substr(start);
}

const char kStyle[] = R"css(
body { font-family: system-ui, sans-serif; margin: 0 auto; max-width: 1100px; padding: 1em 2em;
       color: #222; }
h1 { margin-bottom: 0.2em; }
nav a { margin-right: 1em; }
section { margin: 2.5em 0; }
figure.chart svg { max-width: 100%; height: auto; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
td.significant { background: #e8f3e8; }
#claims { table-layout: fixed; width: 100%; }
#claims td, #claims th { text-align: left; vertical-align: top; overflow-wrap: anywhere; }
#claims td:nth-child(3), #claims td:nth-child(4) { font-size: 0.85em; }
#claims td:nth-child(4) > span { display: block; margin-bottom: 0.3em; }
td.holds { background: #e8f3e8; }
td.contradicted { background: #f6dede; }
td.not-significant, td.inconclusive, td.not-testable { background: #f3f0e0; }
td.not-in-this-sweep { color: #777; }
tr.not-meaningful td { color: #777; }
p.in-progress { background: #f3f0e0; padding: 0.4em 0.8em; }
p.summary { font-size: 1.05em; }
.gallery { display: grid; grid-template-columns: repeat(auto-fill, minmax(220px, 1fr));
           gap: 0.8em; }
.gallery figure { margin: 0; border: 1px solid #ddd; padding: 0.3em; }
.gallery img { width: 100%; }
.gallery figcaption, .note { font-size: 0.85em; color: #555; }
#replay-view { position: relative; width: 100%; height: 480px; border: 1px solid #ccc; }
#replay-view canvas { width: 100%; height: 100%; display: block; }
#replay-controls { margin: 0.5em 0; }
#replay-controls input[type=range] { width: 60%; vertical-align: middle; }
table.heat-map td { width: 3em; height: 1.6em; padding: 0; text-align: center; }
table.heat-map td a { display: block; color: #111; text-decoration: none; }
table.heat-map th { font-weight: normal; font-size: 0.8em; color: #555; }
)css";

std::string FinalBestTable(const pb::Report& report) {
  std::string html =
      "<table id=\"final-best\"><tr><th>treatment</th><th>ribbon</th><th>motors</th><th>runs</th>"
      "<th>mean</th><th>sd</th><th>min</th><th>max</th><th>runs still at 0</th><th>first "
      "viable generation (median, range)</th></tr>\n";
  for (const pb::TreatmentResult& t : report.treatments()) {
    std::uint32_t finished = 0;
    std::vector<double> first_viable;
    for (const pb::RunResult& run : t.runs()) {
      finished += run.finished() ? 1 : 0;
      if (run.has_first_viable_generation()) first_viable.push_back(run.first_viable_generation());
    }
    const std::string viable =
        first_viable.empty()
            ? "-"
            : Fixed(Median(first_viable), 0) + " (" +
                  Fixed(*std::min_element(first_viable.begin(), first_viable.end()), 0) + "-" +
                  Fixed(*std::max_element(first_viable.begin(), first_viable.end()), 0) + ")";
    html += "<tr><td>" + EscapeHtml(t.name()) + "</td><td>" + EscapeHtml(t.ribbon()) + "</td><td>" +
            (t.variable_length() ? "varies" : std::to_string(t.motors())) + "</td><td>" +
            std::to_string(finished) + " of " + std::to_string(t.runs_planned()) + "</td><td>" +
            Fixed(t.final_best().mean(), 3) + "</td><td>" + Fixed(t.final_best().sd(), 3) +
            "</td><td>" + Fixed(t.final_best().min(), 3) + "</td><td>" +
            Fixed(t.final_best().max(), 3) + "</td><td>" +
            std::to_string(t.runs_size() - static_cast<int>(first_viable.size())) + "</td><td>" +
            viable + "</td></tr>\n";
  }
  return html + "</table>\n";
}

// One rescore's table: per treatment, the runs' best robots as evolved, over solver seeds and
// with their motors held.
std::string PhysicsCheckTable(const pb::PhysicsCheck& check) {
  const auto mean_sd = [](const pb::SampleSummary& s) {
    return "<td>" + Fixed(s.mean(), 2) + " (" + Fixed(s.sd(), 2) + ")</td>";
  };
  std::string html = "<h3>" + EscapeHtml(check.name()) + "</h3>\n<p class=\"note\">" +
                     (check.settings().empty() ? std::string("The sweep's own model.")
                                               : "Settings merged in: <code>" +
                                                     EscapeHtml(check.settings()) + "</code>.") +
                     " " + std::to_string(check.seeds()) +
                     " other solver seeds. Mean (sd) over runs.</p>\n"
                     "<table class=\"physics\"><tr><th>treatment</th><th>runs</th><th>fitness as "
                     "evolved</th><th>mean over solver seeds</th><th>spread over seeds (sd)</th>"
                     "<th>travel with motors held (m)</th><th>most, motors held</th><th>runs over "
                     "1 m held</th><th>segment pairs inside each other</th></tr>\n";
  for (const pb::PhysicsCheckTreatment& t : check.treatments()) {
    html += "<tr><td>" + EscapeHtml(t.treatment()) + "</td><td>" + std::to_string(t.runs()) +
            "</td>" + mean_sd(t.as_evolved()) + mean_sd(t.mean_over_seeds()) +
            mean_sd(t.sd_over_seeds()) + mean_sd(t.motors_held_travel()) + "<td>" +
            Fixed(t.motors_held_travel().max(), 2) + "</td><td>" +
            std::to_string(t.runs_held_over_1m()) + "</td>" + mean_sd(t.start_overlaps()) +
            "</tr>\n";
  }
  return html + "</table>\n";
}

std::string ComparisonTable(const pb::Report& report) {
  std::string html =
      "<table id=\"comparisons\"><tr><th>first</th><th>second</th><th>difference of means</th>"
      "<th>95% CI (Welch)</th><th>Student t</th><th>df</th><th>p</th><th>Welch t</th><th>df</th>"
      "<th>p</th><th>Mann-Whitney p</th><th>A12</th><th>note</th></tr>\n";
  for (const pb::Comparison& c : report.comparisons()) {
    // A sample whose every run scored the same (a treatment whose robots all fold into
    // themselves scores 0 in each run) is no measurement of spread: a test against it is
    // computed, but says nothing, so it is marked and not shaded.
    std::string flat;
    for (const std::string& name : {c.first(), c.second()}) {
      const pb::TreatmentResult* t = FindTreatment(report, name);
      if (t && t->final_best().n() >= 2 && t->final_best().sd() == 0.0) {
        flat += (flat.empty() ? "" : "; ") + name + ": all " + std::to_string(t->final_best().n()) +
                " runs scored " + Fixed(t->final_best().mean(), 3);
      }
    }
    const auto p_cell = [&flat](double p) {
      return std::string(p < 0.05 && flat.empty() ? "<td class=\"significant\">" : "<td>") +
             PValue(p) + "</td>";
    };
    html += std::string(flat.empty() ? "<tr>" : "<tr class=\"not-meaningful\">") + "<td>" +
            EscapeHtml(c.first()) + "</td><td>" + EscapeHtml(c.second()) + "</td><td>" +
            Fixed(c.difference_of_means(), 3) + "</td><td>" +
            (c.has_ci_low() ? Fixed(c.ci_low(), 2) + " to " + Fixed(c.ci_high(), 2) : "-") +
            "</td>";
    if (!c.testable()) {
      html += "<td colspan=\"6\">too few runs or no spread to test</td>";
    } else {
      html += "<td>" + Fixed(c.student_t(), 3) + "</td><td>" + Fixed(c.student_df(), 0) + "</td>" +
              p_cell(c.student_p()) + "<td>" + Fixed(c.welch_t(), 3) + "</td><td>" +
              Fixed(c.welch_df(), 1) + "</td>" + p_cell(c.welch_p());
    }
    html +=
        (c.has_mann_whitney_p() ? p_cell(c.mann_whitney_p()) : std::string("<td>-</td>")) + "<td>" +
        (c.has_a12() ? Fixed(c.a12(), 2) : std::string("-")) + "</td><td>" +
        (flat.empty() ? std::string() : "not meaningful: " + EscapeHtml(flat) + " (no spread)") +
        "</td></tr>\n";
  }
  return html + "</table>\n";
}

std::string Level(double level) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", level);
  return buffer;
}

std::string VerdictClass(pb::ClaimVerdict verdict) {
  std::string name = VerdictName(verdict);
  for (char& c : name) c = c == ' ' ? '-' : c;
  return name;
}

// How the claims table names a figure it links to.
std::string FigureName(const std::string& figure) {
  if (figure == "fig5-final-best") return "Fig. 5";
  if (figure == "fig7-collisions") return "Fig. 7";
  if (figure == "lengths-chosen") return "lengths chosen";
  return figure;
}

std::string TestName(pb::ClaimTest test) {
  switch (test) {
    case pb::WELCH:
      return "Welch";
    case pb::MANN_WHITNEY:
      return "Mann-Whitney";
    default:
      return "Student";
  }
}

// " (Holm 0.0123)" when the adjustment changed p.
std::string Adjusted(double p, double adjusted) {
  return adjusted != p ? " (Holm " + PValue(adjusted) + ")" : "";
}

// "+2.31 [0.52, 4.10]; p 0.0123 (Holm 0.0370); A12 0.71", and for a claim of no difference its
// two one-sided tests' p; or why it was not tested.
std::string ComparisonFigures(const pb::ClaimComparisonResult& c) {
  if (c.has_untestable()) return EscapeHtml(c.untestable());
  const auto sign = [](double v) { return (v >= 0 ? "+" : "") + Fixed(v, 2); };
  std::string out = sign(c.difference_of_means()) + " [" + Fixed(c.ci_low(), 2) + ", " +
                    Fixed(c.ci_high(), 2) + "]; p " + PValue(c.p()) +
                    Adjusted(c.p(), c.adjusted_p()) + "; A12 " + Fixed(c.a12(), 2);
  if (c.has_equivalence_p()) {
    out += "; within +-" + Fixed(c.margin(), 2) + ": p " + PValue(c.equivalence_p()) +
           Adjusted(c.equivalence_p(), c.adjusted_equivalence_p());
  }
  return out;
}

// One row per claim: the statement, the paper's figures, this sweep's, the tests and a verdict.
std::string ClaimsTable(const pb::ClaimsReport& claims) {
  std::string html =
      "<table id=\"claims\"><colgroup><col style=\"width: 22%\"><col style=\"width: 13%\">"
      "<col style=\"width: 17%\"><col style=\"width: 36%\"><col style=\"width: 12%\">"
      "</colgroup><tr><th>claim</th><th>the paper</th><th>this sweep (best so far: "
      "mean, sd, runs)</th><th>tests (difference of means [95% CI]; the claim's p, " +
      std::string(claims.correction() == pb::NONE ? "uncorrected" : "Holm-adjusted") +
      "; A12)</th><th>verdict</th></tr>\n";
  for (const pb::ClaimResult& claim : claims.claims()) {
    const pb::ClaimCheck& last = claim.final();
    std::string figures;
    for (const pb::ClaimTreatmentResult& t : claim.treatments()) {
      figures += EscapeHtml(t.id()) + ": " + Fixed(t.final_best().mean(), 2) + " (sd " +
                 Fixed(t.final_best().sd(), 2) + ", " + std::to_string(t.final_best().n()) +
                 " runs)<br>";
    }
    if (!claim.treatments().empty())
      figures +=
          "<span class=\"note\">at generation " + std::to_string(last.generation()) + "</span>";
    std::string tests;
    for (const pb::ClaimComparisonResult& c : last.comparisons()) {
      tests += "<span class=\"" + VerdictClass(c.verdict()) + "\">" +
               EscapeHtml(DescribeComparison(c)) + ": " + ComparisonFigures(c) + " (" +
               EscapeHtml(ComparisonVerdictName(c)) + ")</span>";
    }
    if (claim.has_final() && last.comparisons().empty() && !claim.treatments().empty()) {
      tests += std::to_string(last.count()) + " of " + std::to_string(last.total()) +
               " runs; mean share " + Fixed(last.share(), 3) + "; one-sided p " +
               (last.has_p() ? PValue(last.p()) + Adjusted(last.p(), last.adjusted_p()) : "-");
    }
    if (!claim.margin().empty())
      tests += "<span class=\"note\">margin " + EscapeHtml(claim.margin()) + "</span>";
    std::string verdict = VerdictName(last.verdict());
    if (!claim.missing().empty()) {
      verdict += ": ";
      for (int i = 0; i < claim.missing_size(); ++i) verdict += (i ? ", " : "") + claim.missing(i);
    }
    const std::string figure = claim.figure().empty()
                                   ? ""
                                   : R"( <a class="figure-link" href="#figure-)" +
                                         EscapeHtml(claim.figure()) + "\">" +
                                         EscapeHtml(FigureName(claim.figure())) + "</a>";
    html += "<tr data-claim=\"" + EscapeHtml(claim.id()) + "\"><td><b>" + EscapeHtml(claim.id()) +
            "</b>: " + EscapeHtml(claim.statement()) + " <span class=\"note\">(" +
            EscapeHtml(claim.source()) + "; level " + Level(claim.level()) + ", " +
            TestName(claim.test()) + ")</span>" + figure + "</td><td>" + EscapeHtml(claim.paper()) +
            "</td><td>" + figures + "</td><td>" + tests + "</td><td class=\"" +
            VerdictClass(last.verdict()) + "\">" + EscapeHtml(verdict) + "</td></tr>\n";
  }
  return html + "</table>\n";
}

std::string Chart(const PageParts& parts, const std::string& name) {
  const auto svg = parts.chart_svgs.find(name);
  if (svg == parts.chart_svgs.end()) return "";
  const auto title = parts.chart_titles.find(name);
  return R"(<figure class="chart" id="figure-)" + name + "\" data-figure=\"" + name + "\">" +
         InlineSvg(svg->second) + "<figcaption>" +
         EscapeHtml(title == parts.chart_titles.end() ? name : title->second) +
         " (<a href=\"figures/" + name + ".svg\">SVG</a>, <a href=\"figures/" + name +
         ".gp\">gnuplot</a>)</figcaption></figure>\n";
}

std::string Gallery(const pb::Report& report, const std::set<std::string>& videos) {
  std::string html;
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (t.runs().empty()) continue;
    html += "<h3>" + EscapeHtml(t.name()) + " <span class=\"note\">" + EscapeHtml(t.ribbon()) +
            "</span></h3>\n<div class=\"gallery\">\n";
    for (const pb::RunResult& run : t.runs()) {
      if (!run.has_best_robot()) continue;
      const std::string name = GalleryName(t.name(), run.run());
      const std::string video =
          !videos.contains(name) ? ""
                                 : R"(<a class="video" href="videos/)" + name +
                                       ".mp4\"><img alt=\"run " + std::to_string(run.run()) +
                                       " walking (video)\" src=\"gallery/" + name + ".gif\"></a>";
      html += "<figure><img alt=\"best robot of run " + std::to_string(run.run()) +
              "\" src=\"gallery/" + name + ".svg\">" + video + "<figcaption>run " +
              std::to_string(run.run()) + ": fitness " + Fixed(run.final_best_fitness(), 2) + ", " +
              Count(run.best_segments(), "segment") + ", " + Count(run.best_motors(), "motor") +
              (run.best_robot().fold_collision() ? ", rejected by the fold check" : "") +
              (run.finished() ? "" : " (running)") + "</figcaption></figure>\n";
    }
    html += "</div>\n";
  }
  return html;
}

bool HasSearch(const pb::Report& report) {
  return std::any_of(report.treatments().begin(), report.treatments().end(),
                     [](const pb::TreatmentResult& t) { return t.has_search(); });
}

// Every treatment's runs that never left fitness 0 and when the others did, with the search
// modes' archive figures, so that each mode is read beside the paper's search.
std::string SearchTable(const pb::Report& report) {
  std::string html =
      "<table><tr><th>treatment</th><th>search</th><th>runs</th><th>never viable</th><th>first "
      "viable generation (mean)</th><th>final best (mean)</th><th>archive (mean)</th>"
      "<th>coverage (mean)</th><th>QD-score (mean)</th></tr>\n";
  for (const pb::TreatmentResult& t : report.treatments()) {
    double first = 0.0;
    int viable = 0;
    for (const pb::RunResult& run : t.runs()) {
      if (!run.has_first_viable_generation()) continue;
      first += run.first_viable_generation();
      ++viable;
    }
    const pb::SearchResult& search = t.search();
    const std::string mode =
        !t.has_search() ? "paper"
                        : search.mode() + (search.graded_rejection() ? ", graded rejection" : "");
    const auto mean = [](bool has, const pb::SampleSummary& s) {
      return has ? Fixed(s.mean(), 2) : std::string();
    };
    html += "<tr><td>" + EscapeHtml(t.name()) + "</td><td>" + EscapeHtml(mode) + "</td><td>" +
            std::to_string(t.runs_size()) + "</td><td>" + std::to_string(t.runs_never_viable()) +
            "</td><td>" + (viable ? Fixed(first / viable, 1) : std::string()) + "</td><td>" +
            Fixed(t.final_best().mean(), 2) + "</td><td>" +
            mean(search.has_final_archive_size(), search.final_archive_size()) + "</td><td>" +
            mean(search.has_final_coverage(), search.final_coverage()) + "</td><td>" +
            mean(search.has_final_qd_score(), search.final_qd_score()) + "</td></tr>\n";
  }
  return html + "</table>\n";
}

// A MAP-Elites treatment's map: rows of height bins (the tallest on top), columns of fold bins;
// each filled cell shaded by its fitness and linked to a drawing of its robot.
std::string HeatMap(const pb::TreatmentResult& t) {
  const pb::SearchResult& search = t.search();
  std::map<std::pair<std::uint32_t, std::uint32_t>, const pb::GridCell*> cells;
  double top = 0.0;
  for (const pb::GridCell& cell : search.grid()) {
    cells[{cell.height_bin(), cell.fold_bin()}] = &cell;
    top = std::max(top, cell.fitness());
  }
  std::string html = "<h3>" + EscapeHtml(t.name()) + " <span class=\"note\">" +
                     std::to_string(search.grid_size()) + " of " +
                     std::to_string(search.height_bins() * search.fold_bins()) +
                     " cells filled, the best elite of " + std::to_string(t.runs_size()) +
                     " runs in each</span></h3>\n<table class=\"heat-map\" data-treatment=\"" +
                     EscapeHtml(t.name()) + "\">\n";
  const double height_step =
      search.max_height_ratio() / std::max<std::uint32_t>(search.height_bins(), 1);
  for (std::uint32_t h = search.height_bins(); h-- > 0;) {
    html += "<tr><th>" + Fixed(h * height_step, 2) + "</th>";
    for (std::uint32_t f = 0; f < search.fold_bins(); ++f) {
      const auto it = cells.find({h, f});
      if (it == cells.end()) {
        html += "<td></td>";
        continue;
      }
      const pb::GridCell& cell = *it->second;
      // Light to dark blue with the fitness; a cell of fitness 0 stays white.
      const double share = top > 0.0 ? std::clamp(cell.fitness() / top, 0.0, 1.0) : 0.0;
      const int lightness = static_cast<int>(std::lround(97.0 - 62.0 * share));
      html += "<td style=\"background:hsl(215,70%," + std::to_string(lightness) +
              "%)\"><a href=\"gallery/" + GridCellName(t.name(), h, f) + ".svg\" title=\"fitness " +
              Fixed(cell.fitness(), 2) + ", run " + std::to_string(cell.run()) +
              ", height/length " + Fixed(cell.height_ratio(), 2) + ", folded " +
              Fixed(cell.fold_share(), 2) + "\">" + Fixed(cell.fitness(), 1) + "</a></td>";
    }
    html += "</tr>\n";
  }
  html += "<tr><th></th>";
  for (std::uint32_t f = 0; f < search.fold_bins(); ++f) {
    html += "<th>" + Fixed(static_cast<double>(f) / search.fold_bins(), 2) + "</th>";
  }
  return html +
         "</tr>\n</table>\n<p class=\"note\">Rows: the robot's height over its length, from "
         "the row's value up. Columns: the share of its segments that fold, from the column's "
         "value up. Each number is the cell's best fitness; click it for the robot.</p>\n";
}

}  // namespace

namespace {

// A treatment's name as part of a file's: SWEEP/TREATMENT (a report of several sweeps) as
// SWEEP+TREATMENT, since no plain name holds a '+'.
std::string FileStem(std::string treatment) {
  std::replace(treatment.begin(), treatment.end(), '/', '+');
  return treatment;
}

}  // namespace

std::string GridCellName(const std::string& treatment, std::uint32_t height_bin,
                         std::uint32_t fold_bin) {
  return "grid-" + FileStem(treatment) + "-" + std::to_string(height_bin) + "-" +
         std::to_string(fold_bin);
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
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

std::string GalleryName(const std::string& treatment, std::uint32_t run) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "run-%02u", run);
  return FileStem(treatment) + "-" + buffer;
}

namespace {

// A sweep not done says so first: its numbers are of the runs so far.
std::string InProgressNote(const pb::Report& report) {
  const std::optional<std::string> progress = InProgress(report);
  if (!progress) return "";
  std::string line = *progress;
  line[0] = 'I';
  return "<p class=\"in-progress\">" + EscapeHtml(line) +
         ". Every number below is of the runs so far: a run not finished counts at its best so "
         "far, and a treatment with no run started has no sample.</p>";
}

// Where the numbers come from: each sweep's base seed, model and the masters that ran it, and the
// program that wrote the report.
std::string ProvenanceNote(const pb::Report& report) {
  std::string note;
  for (const pb::SweepProvenance& s : report.sweeps()) {
    std::string masters;
    for (const std::string& m : s.masters()) masters += (masters.empty() ? "" : "; ") + m;
    note += "<li>" + EscapeHtml(s.name().empty() ? s.sweep_id() : s.name()) + ": base seed " +
            std::to_string(s.base_seed()) +
            (s.has_model_version() ? ", model " + std::to_string(s.model_version()) : "") +
            ", sweep id " + EscapeHtml(s.sweep_id()) + ", run by " +
            (masters.empty() ? std::string("masters not recorded") : EscapeHtml(masters)) + "</li>";
  }
  if (note.empty() && report.written_by().empty()) return "";
  return "<ul class=\"note provenance\">" + note +
         (report.written_by().empty()
              ? std::string()
              : "<li>report written by " + EscapeHtml(report.written_by()) + "</li>") +
         "</ul>";
}

// "4 runs" or "2-4 runs": a range where treatments differ.
std::string Span(std::uint32_t low, std::uint32_t high, const std::string& noun) {
  return low == high ? Count(low, noun) : std::to_string(low) + "-" + Count(high, noun);
}

// The sweep's budget: generations, robots a generation and runs a treatment.
std::string BudgetText(const pb::Report& report) {
  std::uint32_t fewest_robots = UINT32_MAX;
  std::uint32_t most_robots = 0;
  std::uint32_t fewest_runs = UINT32_MAX;
  std::uint32_t most_runs = 0;
  for (const pb::TreatmentResult& t : report.treatments()) {
    fewest_robots = std::min(fewest_robots, t.population_size());
    most_robots = std::max(most_robots, t.population_size());
    fewest_runs = std::min(fewest_runs, t.runs_planned());
    most_runs = std::max(most_runs, t.runs_planned());
  }
  if (report.treatments().empty()) return Count(report.generations(), "generation");
  return Count(report.generations(), "generation") + " of " +
         Span(fewest_robots, most_robots, "robot") + ", " + Span(fewest_runs, most_runs, "run") +
         " a treatment";
}

// The page in one line: the best treatment, the budget beside the paper's, and how many claims
// the sweep checks, with the sweep that checks the rest.
std::string SummaryLine(const pb::Report& report) {
  const pb::TreatmentResult* best = nullptr;
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (t.runs().empty()) continue;
    if (!best || t.final_best().mean() > best->final_best().mean()) best = &t;
  }
  std::string line = best ? "Best: " + best->name() + ", " + Fixed(best->final_best().mean(), 2) +
                                " m (mean final best of " + Count(best->final_best().n(), "run") +
                                "). "
                          : "No run has finished a generation yet. ";
  line += "Budget: " + BudgetText(report);
  const pb::ClaimsReport& claims = report.claims();
  if (claims.has_paper_budget()) line += "; the paper's: " + claims.paper_budget();
  line += ".";
  if (!report.has_claims()) return line;
  std::map<std::string, int> verdicts;  // By name, alphabetically.
  int checked = 0;
  for (const pb::ClaimResult& claim : claims.claims()) {
    if (claim.final().verdict() == pb::NOT_IN_SWEEP) continue;
    ++checked;
    ++verdicts[VerdictName(claim.final().verdict())];
  }
  std::string tally;
  for (const auto& [verdict, n] : verdicts)
    tally += (tally.empty() ? "" : ", ") + std::to_string(n) + " " + verdict;
  line += " Claims: " + std::to_string(checked) + " of " + std::to_string(claims.claims_size()) +
          " checked" + (tally.empty() ? "" : " (" + tally + ")");
  if (checked < claims.claims_size() && claims.has_complete_sweep())
    line += "; " + claims.complete_sweep() + " checks them all";
  return line + ".";
}

// The robot the replay and Fig. 9 show: "60x10, run 3: fitness 17.30 m".
std::string ReplayedRobot(const pb::Report& report) {
  std::string robot = report.replay_treatment() + ", run " + std::to_string(report.replay_run());
  if (const pb::TreatmentResult* t = FindTreatment(report, report.replay_treatment())) {
    for (const pb::RunResult& run : t->runs()) {
      if (run.run() == report.replay_run())
        robot += ": fitness " + Fixed(run.final_best_fitness(), 2) + " m";
    }
  }
  return robot;
}

}  // namespace

std::string RenderPage(const pb::Report& report, const PageParts& parts) {
  std::uint32_t finished = 0;
  std::uint32_t planned = 0;
  for (const pb::TreatmentResult& t : report.treatments()) {
    planned += t.runs_planned();
    for (const pb::RunResult& run : t.runs()) finished += run.finished() ? 1 : 0;
  }
  std::string html = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" +
                     EscapeHtml("ribo report: " + report.sweep_name()) + "</title>\n<style>" +
                     kStyle + "</style></head>\n<body>\n";
  html += "<header><h1>" + EscapeHtml(report.sweep_name()) + "</h1><p class=\"summary\">" +
          EscapeHtml(SummaryLine(report)) + "</p><p class=\"note\">" + std::to_string(finished) +
          " of " + std::to_string(planned) + " runs finished, " +
          std::to_string(report.generations()) +
          " generations each. Numbers: <a href=\"report.json\">report.json</a>, "
          "<a href=\"final-best.csv\">final-best.csv</a>, <a href=\"curves.csv\">curves.csv</a>, "
          "<a href=\"comparisons.csv\">comparisons.csv</a>" +
          (report.has_claims() ? std::string(", <a href=\"claims.csv\">claims.csv</a>, "
                                             "<a href=\"claims-budget.csv\">claims-budget.csv</a>")
                               : std::string()) +
          ".</p>" + InProgressNote(report) + ProvenanceNote(report) + "</header>\n";
  html +=
      R"(<nav><a href="#final">Final fitness</a><a href="#curves">Over evaluations</a>)" +
      std::string(report.collision_contrasts().empty() ? ""
                                                       : "<a href=\"#collisions\">Collisions</a>") +
      (report.has_claims() ? "<a href=\"#claims-section\">Claims</a>" : "") +
      (HasSearch(report) ? "<a href=\"#search\">Search</a>" : "") +
      (report.physics_checks().empty() ? "" : "<a href=\"#physics\">Physics checks</a>") +
      R"(<a href="#tests">t-tests</a><a href="#gallery">Robots</a>)" +
      (parts.trajectory_json.empty() ? "" : "<a href=\"#replay\">Replay</a>") + "</nav>\n";
  html += "<section id=\"final\"><h2>Final best fitness</h2>\n" + Chart(parts, "fig5-final-best") +
          FinalBestTable(report) + "</section>\n";
  html += "<section id=\"curves\"><h2>Best fitness over evaluations</h2>\n" +
          Chart(parts, "fig6-best-over-evaluations") + "</section>\n";
  if (!report.collision_contrasts().empty()) {
    html += "<section id=\"collisions\"><h2>Collision rule on and off</h2>\n" +
            Chart(parts, "fig7-collisions") + "</section>\n";
  }
  if (parts.chart_svgs.contains("lengths-chosen")) {
    html += "<section id=\"lengths\"><h2>Lengths chosen</h2>\n" + Chart(parts, "lengths-chosen") +
            "</section>\n";
  }
  if (report.has_claims()) {
    html += "<section id=\"claims-section\"><h2>Claims</h2>\n<p class=\"note\">From " +
            EscapeHtml(report.claims().file()) +
            ". Each claim is checked on every run's best fitness so far at the last generation all "
            "its runs reached. Verdicts: holds; contradicted (the opposite is significant); not "
            "significant (neither is); not in this sweep (names the treatments it lacks).</p>\n" +
            ClaimsTable(report.claims()) + Chart(parts, "claims-budget") +
            (parts.chart_svgs.contains("claims-paper") ? Chart(parts, "claims-paper") : "") +
            "</section>\n";
  }
  if (!report.physics_checks().empty()) {
    html +=
        "<section id=\"physics\"><h2>Physics checks</h2>\n<p class=\"note\">Every run's best "
        "robot evaluated again by <code>ribo-master rescore</code>: as evolved, with its motors "
        "held (a robot should not travel then), and under other solver seeds (QuickStep's "
        "constraint order). Segment pairs inside each other: of different parts, in the folded "
        "pose (docs/model.md, \"Collisions\").</p>\n";
    for (const pb::PhysicsCheck& check : report.physics_checks()) {
      html += PhysicsCheckTable(check) + Chart(parts, "physics-" + check.name());
    }
    html += "</section>\n";
  }
  if (HasSearch(report)) {
    html += "<section id=\"search\"><h2>Search beyond the paper</h2>\n" + SearchTable(report) +
            Chart(parts, "search-archive") + Chart(parts, "map-elites-coverage") +
            Chart(parts, "map-elites-qd-score");
    for (const pb::TreatmentResult& t : report.treatments()) {
      if (t.search().grid_size() > 0) html += HeatMap(t);
    }
    html += "</section>\n";
  }
  html +=
      "<section id=\"tests\"><h2>Pairwise comparisons of final best fitness</h2>\n<p "
      "class=\"note\">Two-sample t-tests, two-sided; Student's pools the variances, Welch's "
      "does not. The interval is Welch's, of the difference of means. Mann-Whitney U is the rank "
      "test (exact without ties at 8 runs or fewer, else normal with the tie correction); A12 is "
      "the chance that a run of the first beats one of the second (0.5: none). Shaded: p &lt; "
      "0.05, uncorrected for the many comparisons. A test against a treatment whose every run "
      "scored "
      "the same is not meaningful, and is marked so.</p>\n" +
      ComparisonTable(report) + "</section>\n";
  html +=
      "<section id=\"gallery\"><h2>The best robot of every run</h2>\n<p class=\"note\">As "
      "folded, before the simulation, on their treatment's ground when it is not the plane; "
      "motors in red." +
      (parts.videos.empty() ? std::string()
                            : " Below each, its walk at three times the speed; click it for the "
                              "video.") +
      "</p>\n" + Gallery(report, parts.videos);
  if (!parts.folding_image.empty()) {
    html += "<h3>Folding, segment by segment: " + EscapeHtml(ReplayedRobot(report)) +
            "</h3>\n<figure class=\"folding\"><img alt=\"folding\" src=\"" +
            EscapeHtml(parts.folding_image) + "\" style=\"width:100%\"></figure>\n";
  }
  html += "</section>\n";
  if (!parts.trajectory_json.empty()) {
    html += "<section id=\"replay\"><h2>Replay: " + EscapeHtml(ReplayedRobot(report)) +
            "</h2>\n<div id=\"replay-view\"></div>\n<div id=\"replay-controls\"><button "
            "id=\"replay-play\">pause</button> <input id=\"replay-step\" type=\"range\" min=\"0\" "
            "value=\"0\"> <span id=\"replay-label\"></span></div>\n<p class=\"note\">Drag to turn "
            "the view, scroll to zoom. Recorded by <code>ribo-worker replay</code>.</p>\n"
            "<script id=\"replay-data\" type=\"application/json\">" +
            ScriptSafe(parts.trajectory_json) + "</script>\n</section>\n";
  }
  if (!parts.viewer_script.empty()) html += "<script>" + parts.viewer_script + "</script>\n";
  return html + "</body></html>\n";
}

}  // namespace ribo
