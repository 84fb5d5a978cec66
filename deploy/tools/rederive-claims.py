#!/usr/bin/env python3
"""Claims' verdicts re-derived under today's statistics from a report's claims.csv, for sweeps
whose run directories are gone.

A claims.csv keeps each comparison's means, standard deviations and run counts, and each share
claim's count, total, share and p. Those are enough for every statistic of the t distribution:
Student's and Welch's p, the Welch interval of the difference, the two one-sided tests of a
claim of no difference, and Holm's adjustment over the claims file's family (as
master/report/claims.cc builds it). They are not enough for the Mann-Whitney U test or A12,
which need each run's value: those columns stay empty. Levels, tests, margins and the paper's
means come from the claims file; a claim of the CSV the file lacks is an error.

    deploy/tools/rederive-claims.py CLAIMS.txtpb REPORT/claims.csv > rederived.csv

Needs python3-scipy (one of the test packages, deploy/debian-packages.txt).
"""
import argparse
import csv
import math
import re
import sys

from scipy import optimize, stats


def blocks(text, keyword):
    """The bodies of `keyword { ... }` at the top level of text, braces balanced."""
    out = []
    for match in re.finditer(r"(?m)^\s*" + keyword + r"\s*\{", text):
        depth, i = 1, match.end()
        while depth:
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        out.append(text[match.end():i - 1])
    return out


def field(body, name, default=None, kind=str):
    match = re.search(r"\b" + name + r"\s*:\s*(\"[^\"]*\"|[^\s}]+)", body)
    return kind(match.group(1).strip('"')) if match else default


def read_claims(path):
    """Per claim id: its level, test, margin, paper means and min_share; and the correction."""
    text = re.sub(r"#[^\n]*", "", open(path).read())
    claims = {}
    for body in blocks(text, "claim"):
        claim_id = field(body, "id")
        margin = None
        margin_body = re.search(r"margin\s*\{([^}]*)\}", body)
        if margin_body:
            m = margin_body.group(1)
            margin = {"absolute": field(m, "absolute", kind=float),
                      "share": field(m, "share_of_paper", kind=float),
                      "reference": field(m, "reference")}
        paper = {}
        for p in re.finditer(r"paper\s*\{([^}]*)\}", body):
            if field(p.group(1), "mean") is not None:
                paper[field(p.group(1), "treatment")] = field(p.group(1), "mean", kind=float)
        claims[claim_id] = {"level": field(body, "level", 0.05, float),
                            "test": field(body, "test", "STUDENT"),
                            "margin": margin, "paper": paper,
                            "min_share": field(body, "min_share", 0.5, float),
                            "min_holding": field(body, "min_holding", 0, int),
                            "min_significant": field(body, "min_significant", 0, int),
                            "length_share": "length_share" in body}
    correction = field(re.sub(r"(?s)claim\s*\{.*", "", text), "correction", "HOLM")
    return claims, correction


def t_quantile(upper, df):
    return optimize.brentq(lambda t: stats.t.sf(t, df) - upper, -1e3, 1e3, xtol=1e-15, rtol=1e-15)


def compare(m1, s1, n1, m2, s2, n2, margin):
    """The t-based statistics of a comparison from its two summaries."""
    out = {"difference_of_means": m1 - m2}
    if n1 < 2 or n2 < 2:
        small = ("first", n1) if n1 < 2 else ("second", n2)
        out["untestable"] = f"{small[0]} has {small[1]} run(s); a test needs 2 of each"
        return out
    v1, v2 = s1 * s1 / n1, s2 * s2 / n2
    d = m1 - m2
    if v1 + v2 == 0:  # No spread: the difference is known exactly.
        out.update(ci_low=d, ci_high=d, p_student=0.0 if d else 1.0, p_welch=0.0 if d else 1.0)
        if margin is not None:
            out["equivalence_p"] = 0.0 if abs(d) < margin else 1.0
        return out
    pooled = ((n1 - 1) * s1 * s1 + (n2 - 1) * s2 * s2) / (n1 + n2 - 2)
    t_student = d / math.sqrt(pooled * (1 / n1 + 1 / n2))
    out["p_student"] = 2 * stats.t.sf(abs(t_student), n1 + n2 - 2)
    se = math.sqrt(v1 + v2)
    df = (v1 + v2) ** 2 / (v1 * v1 / (n1 - 1) + v2 * v2 / (n2 - 1))
    out["p_welch"] = 2 * stats.t.sf(abs(d / se), df)
    half = t_quantile(0.025, df) * se
    out.update(ci_low=d - half, ci_high=d + half)
    if margin is not None:
        out["equivalence_p"] = max(stats.t.sf((d + margin) / se, df),
                                   stats.t.sf((margin - d) / se, df))
    return out


def holm(p):
    order = sorted(range(len(p)), key=lambda i: p[i])
    adjusted, running = [0.0] * len(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def verdict(expect, r, level):
    """A comparison's verdict, as master/report/claims.cc's ComparisonVerdict reads it."""
    if "untestable" in r:
        return "not testable"
    sign = 0
    if r["adjusted_p"] < level:
        sign = (r["difference_of_means"] > 0) - (r["difference_of_means"] < 0)
    if expect == "=":
        if r.get("adjusted_equivalence_p", 1.0) < level:
            return "equivalent"
        return "different" if sign else "inconclusive"
    if expect == "mean >":
        if sign < 0:
            return "contradicted"
        return "holds" if r["difference_of_means"] > 0 else "not significant"
    if expect == ">=":
        return "contradicted" if sign < 0 else "holds"
    return "holds" if sign > 0 else ("contradicted" if sign < 0 else "not significant")


def claim_verdict(claim, verdicts, significant):
    """A comparisons claim's verdict from its comparisons', as claims.cc's Decide."""
    required = claim["min_holding"] or len(verdicts)
    holding = sum(v in ("holds", "equivalent") for v in verdicts)
    if any(v in ("contradicted", "different") for v in verdicts):
        return "contradicted"
    if holding >= required and significant >= claim["min_significant"]:
        return "holds"
    if "not testable" in verdicts:
        return "not testable"
    if "inconclusive" in verdicts and holding + verdicts.count("inconclusive") == len(verdicts):
        return "inconclusive"
    return "not significant"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("claims_file")
    parser.add_argument("claims_csv")
    args = parser.parse_args()
    claims, correction = read_claims(args.claims_file)
    rows = [r for r in csv.DictReader(open(args.claims_csv)) if r["verdict"] != "not in this sweep"]
    for r in rows:
        if r["claim"] not in claims:
            sys.exit(f"{args.claims_csv}: claim {r['claim']} is not in {args.claims_file}")
    tests = []  # (row, key of the p, raw p), the family.
    results = []
    for r in rows:
        c = claims[r["claim"]]
        if r["test"] == "share":
            p = float(r["p"])
            count, total = int(r["count"]), int(r["total"])
            # The opposite direction: P(X <= count) for a length share, 1 - p for a t-test.
            opposite = (stats.binom.cdf(count, total, c["min_share"]) if c["length_share"]
                        else 1.0 - p)
            res = {"row": r, "share": True, "p": p, "opposite_p": opposite}
            tests += [(res, "p"), (res, "opposite_p")]
            results.append(res)
            continue
        expect = re.fullmatch(r"\S+ (>|>=|=|mean >) \S+", r["test"].strip('"')).group(1)
        margin = None
        if expect == "=":
            m = c["margin"]
            if m is None:
                sys.exit(f"claim {r['claim']}: no margin in {args.claims_file}")
            if m["absolute"] is not None:
                margin = m["absolute"]
            else:
                margin = m["share"] * abs(c["paper"][m["reference"] or r["second"]])
        res = compare(float(r["first_mean"]), float(r["first_sd"]), int(r["first_runs"]),
                      float(r["second_mean"]), float(r["second_sd"]), int(r["second_runs"]),
                      margin)
        res.update(row=r, share=False, expect=expect, margin=margin)
        if "untestable" not in res:
            res["p"] = res["p_welch"] if c["test"] == "WELCH" else res["p_student"]
            tests.append((res, "p"))
            if margin is not None:
                tests.append((res, "equivalence_p"))
        results.append(res)
    raw = [res[key] for res, key in tests]
    adjusted = raw if correction == "NONE" else holm(raw)
    for (res, key), a in zip(tests, adjusted):
        res["adjusted_" + key] = a
    # Each comparison's verdict, then each claim's.
    by_claim = {}
    for res in results:
        r = res["row"]
        level = claims[r["claim"]]["level"]
        if res["share"]:
            res["verdict"] = ("holds" if res["adjusted_p"] < level else "contradicted"
                              if res["adjusted_opposite_p"] < level else "not significant")
        else:
            res["verdict"] = verdict(res["expect"], res, level)
            res["significant"] = (res["expect"] != "=" and "untestable" not in res and
                                  res["adjusted_p"] < level and res["difference_of_means"] > 0)
        by_claim.setdefault(r["claim"], []).append(res)
    for claim_id, group in by_claim.items():
        if group[0]["share"]:
            overall = group[0]["verdict"]
        else:
            overall = claim_verdict(claims[claim_id], [g["verdict"] for g in group],
                                    sum(g["significant"] for g in group))
        for res in group:
            res["claim_verdict"] = overall
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(["claim", "test", "runs", "generation", "difference_of_means", "ci_low",
                  "ci_high", "student_p", "welch_p", "p", "adjusted_p", "margin",
                  "equivalence_p", "adjusted_equivalence_p", "family_size", "test_verdict",
                  "old_test_verdict", "verdict", "old_verdict"])
    for res in results:
        r = res["row"]
        g = lambda k: "" if res.get(k) is None else f"{res[k]:.6g}"
        if res["share"]:
            out.writerow([r["claim"], "share", r["total"], r["generation"], "", "", "", "", "",
                          g("p"), g("adjusted_p"), "", "", "", len(raw), res["verdict"],
                          r["test_verdict"], res["claim_verdict"], r["verdict"]])
            continue
        out.writerow([r["claim"], r["test"], f"{r['first_runs']}/{r['second_runs']}",
                      r["generation"], g("difference_of_means"), g("ci_low"), g("ci_high"),
                      g("p_student"), g("p_welch"), g("p"), g("adjusted_p"), g("margin"),
                      g("equivalence_p"), g("adjusted_equivalence_p"), len(raw), res["verdict"],
                      r["test_verdict"], res["claim_verdict"], r["verdict"]])


if __name__ == "__main__":
    main()
