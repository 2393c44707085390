// SPDX-License-Identifier: MIT
#include "tilth_calibrate/model_json.hpp"

#include <fmt/format.h>

#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration {

json::Value anova_line_to_json(const AnovaLine& line) {
  json::Value v = json::Value::object();
  v.set("ss", line.ss);
  v.set("df", line.df);
  v.set("ms", line.ms);
  v.set("f", line.f);
  v.set("p", line.p);
  return v;
}

json::Value model_fit_to_json(const ModelFit& fit) {
  json::Value doc = json::Value::object();
  doc.set("response", fit.response);
  json::Value factors = json::Value::array();
  for (const auto& f : fit.factors) {
    json::Value fv = json::Value::object();
    fv.set("name", f.name);
    fv.set("low", f.low);
    fv.set("high", f.high);
    factors.push_back(std::move(fv));
  }
  doc.set("factors", std::move(factors));
  doc.set("coding", fit.coding == Coding::coded ? "coded" : "actual");
  std::string formula = "terms:";
  for (std::size_t j = 1; j < fit.terms.size(); ++j) formula += (j > 1 ? "," : "") + fit.terms[j].name;
  if (fit.terms.size() <= 1) formula += "1";  // the intercept alone, as --model reads it
  doc.set("formula", formula);
  doc.set("hierarchical", fit.hierarchical);
  doc.set("actual_equation_exact", fit.actual_equation_exact);

  json::Value terms = json::Value::array();
  for (const auto& t : fit.terms) {
    json::Value tv = json::Value::object();
    tv.set("name", t.name);
    json::Value powers = json::Value::array();
    for (int p : t.term.powers) powers.push_back(p);
    tv.set("powers", std::move(powers));
    tv.set("coef_coded", t.coef_coded);
    tv.set("se_coded", t.se_coded);
    tv.set("coef_actual", t.coef_actual);
    tv.set("se_actual", t.se_actual);
    tv.set("vif", t.vif);
    tv.set("ss", t.anova.ss);
    tv.set("df", t.anova.df);
    tv.set("ms", t.anova.ms);
    tv.set("f", t.anova.f);
    tv.set("p", t.anova.p);
    terms.push_back(std::move(tv));
  }
  doc.set("terms", std::move(terms));
  doc.set("model", anova_line_to_json(fit.model));
  doc.set("residual", anova_line_to_json(fit.residual));
  doc.set("lack_of_fit", fit.lack_of_fit ? anova_line_to_json(*fit.lack_of_fit) : json::Value());
  doc.set("pure_error", fit.pure_error ? anova_line_to_json(*fit.pure_error) : json::Value());
  doc.set("cor_total", anova_line_to_json(fit.cor_total));
  doc.set("r2", fit.r2);
  doc.set("adj_r2", fit.adj_r2);
  doc.set("pred_r2", fit.pred_r2);
  doc.set("press", fit.press);
  doc.set("adeq_precision", fit.adeq_precision);
  doc.set("std_dev", fit.std_dev);
  doc.set("mean", fit.mean);
  doc.set("cv_percent", fit.cv_percent);
  doc.set("saturated", fit.saturated);
  doc.set("runs", fit.runs());
  doc.set("distinct_points", fit.distinct_points);
  doc.set("parameters", fit.parameters());
  json::Value range = json::Value::array();
  range.push_back(fit.observed.size() ? fit.observed.minCoeff() : not_available);
  range.push_back(fit.observed.size() ? fit.observed.maxCoeff() : not_available);
  doc.set("response_range", std::move(range));
  json::Value notes = json::Value::array();
  for (const auto& n : fit.notes) notes.push_back(n);
  doc.set("notes", std::move(notes));
  return doc;
}

json::Value reduced_fit_to_json(const ReducedFit& reduced) {
  json::Value doc = model_fit_to_json(reduced.fit);
  json::Value r = json::Value::object();
  r.set("method", "backward elimination by p-value, hierarchy kept");
  r.set("alpha_out", reduced.alpha_out);
  json::Value removed = json::Value::array();
  for (const auto& s : reduced.removed) {
    json::Value sv = json::Value::object();
    sv.set("term", s.term);
    sv.set("p", s.p);
    removed.push_back(std::move(sv));
  }
  r.set("removed", std::move(removed));
  doc.set("reduction", std::move(r));
  return doc;
}

PolynomialModel polynomial_from_json(const json::Value& doc, std::string_view source) {
  auto where = [&](std::string_view what) { return fmt::format("{}: {}", source, what); };
  try {
    PolynomialModel m;
    if (const auto* r = doc.find("response"); r && r->is_string()) m.response = r->as_string();
    const auto& factors = doc.at("factors").items(where("factors"));
    for (std::size_t i = 0; i < factors.size(); ++i) {
      const std::string at = where(fmt::format("factors[{}]", i));
      FactorRange f;
      f.name = factors[i].at("name").as_string(at + ".name");
      f.low = factors[i].at("low").as_number(at + ".low");
      f.high = factors[i].at("high").as_number(at + ".high");
      m.factors.push_back(std::move(f));
    }
    validate_factors(m.factors);
    const std::vector<std::string> names = factor_names(m.factors);
    const auto& terms = doc.at("terms").items(where("terms"));
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const std::string at = where(fmt::format("terms[{}]", i));
      const std::string& name = terms[i].at("name").as_string(at + ".name");
      Term t = parse_term(name, names);
      if (const auto* powers = terms[i].find("powers")) {
        Term from_powers{std::vector<int>()};
        for (const auto& pv : powers->items(at + ".powers")) {
          const double p = pv.as_number(at + ".powers");
          if (p < 0 || p > 99 || p != static_cast<int>(p)) throw InputError(at + ".powers: not a small whole number");
          from_powers.powers.push_back(static_cast<int>(p));
        }
        if (!(from_powers == t))
          throw InputError(fmt::format("{}: name '{}' and powers disagree", at, name));
      }
      m.terms.push_back(std::move(t));
      m.coef_coded.push_back(terms[i].at("coef_coded").as_number(at + ".coef_coded"));
    }
    if (m.terms.empty()) throw InputError(where("the model has no terms"));
    if (const auto* range = doc.find("response_range"); range && range->is_array() && range->items().size() == 2 &&
                                                        range->items()[0].is_number() && range->items()[1].is_number()) {
      m.response_min = range->items()[0].as_number();
      m.response_max = range->items()[1].as_number();
    }
    return m;
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind(std::string(source), 0) == 0) throw;
    throw InputError(fmt::format("{}: {}", source, what));
  }
}

}  // namespace tilth::calibration
