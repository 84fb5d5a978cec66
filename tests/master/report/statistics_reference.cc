// The report's statistics of two samples, printed for tests/master/report/
// statistics_reference_test.py to compare with SciPy. Reads three lines from stdin: the values of
// a, of b, and the equivalence margin; prints `name value` lines, and `name none` where a
// statistic gives nothing.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "master/report/statistics.h"

namespace {

std::vector<double> ReadLine() {
  std::string line;
  std::getline(std::cin, line);
  std::istringstream in(line);
  std::vector<double> values;
  for (double v; in >> v;) values.push_back(v);
  return values;
}

void Print(const char* name, double value) { std::printf("%s %.17g\n", name, value); }
void None(const char* name) { std::printf("%s none\n", name); }

}  // namespace

int main() {
  const std::vector<double> a = ReadLine();
  const std::vector<double> b = ReadLine();
  const std::vector<double> margin = ReadLine();
  if (const auto t = ribo::StudentTTest(a, b)) {
    Print("student_t", t->t);
    Print("student_p", t->p);
  } else {
    None("student_p");
  }
  if (const auto t = ribo::WelchTTest(a, b)) {
    Print("welch_t", t->t);
    Print("welch_df", t->df);
    Print("welch_p", t->p);
  } else {
    None("welch_p");
  }
  if (const auto d = ribo::WelchInterval(a, b)) {
    Print("difference", d->difference);
    Print("ci_low", d->low);
    Print("ci_high", d->high);
  } else {
    None("ci_low");
  }
  if (const auto e = margin.empty() ? std::nullopt : ribo::WelchEquivalence(a, b, margin[0])) {
    Print("tost_p", e->p);
    Print("tost_p_lower", e->p_lower);
    Print("tost_p_upper", e->p_upper);
  } else {
    None("tost_p");
  }
  const ribo::SampleSummary sa = ribo::Summarize(a);
  if (const auto half = ribo::MeanHalfWidth(sa.n, sa.sd)) {
    Print("mean_half_width", *half);
  } else {
    None("mean_half_width");
  }
  if (const auto u = ribo::MannWhitneyU(a, b)) {
    Print("mwu_u", u->u);
    Print("mwu_p", u->p);
    Print("mwu_exact", u->exact ? 1 : 0);
  } else {
    None("mwu_p");
  }
  if (const auto a12 = ribo::VarghaDelaneyA12(a, b)) {
    Print("a12", *a12);
  } else {
    None("a12");
  }
  // Holm over the family of this run's p-values that exist, in this order.
  std::vector<double> family;
  for (const auto& t : {ribo::StudentTTest(a, b), ribo::WelchTTest(a, b)}) {
    if (t) family.push_back(t->p);
  }
  if (const auto u = ribo::MannWhitneyU(a, b)) family.push_back(u->p);
  const std::vector<double> holm = ribo::HolmAdjusted(family);
  for (std::size_t i = 0; i < holm.size(); ++i) {
    std::printf("holm_%zu %.17g\n", i, holm[i]);
  }
  return 0;
}
