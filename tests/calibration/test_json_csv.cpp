// SPDX-License-Identifier: MIT
// The JSON writer and parser (numbers round-trip, NaN becomes null, errors say where) and the
// CSV reader (quoting, line endings, messages with file, line and column).

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "test_support.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/json.hpp"
#include "tilth_calibrate/model_json.hpp"
#include "tilth_calibrate/random.hpp"

using namespace tilth::calibration;

namespace {
std::string error_of(auto&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_SUITE("json_csv") {
  TEST_CASE("JSON numbers round-trip bit for bit; NaN and infinities become null") {
    SeededRandom rng(2024);
    json::Value values = json::Value::array();
    std::vector<double> originals{0.1, 1.0 / 3.0, 112592.59, -1e-300, 1e300, 5e-324, 0.0, -2.5, 36.03,
                                  std::numeric_limits<double>::max(), std::numeric_limits<double>::min()};
    for (int i = 0; i < 500; ++i) {
      std::uint64_t bits = (static_cast<std::uint64_t>(rng.below(1ull << 32)) << 32) | rng.below(1ull << 32);
      double d;
      std::memcpy(&d, &bits, sizeof d);
      if (std::isfinite(d)) originals.push_back(d);
    }
    for (double d : originals) values.push_back(d);
    const json::Value back = json::parse(json::dump(values));
    REQUIRE(back.items().size() == originals.size());
    for (std::size_t i = 0; i < originals.size(); ++i) {
      const double got = back.items()[i].as_number();
      CHECK(std::memcmp(&got, &originals[i], sizeof got) == 0);
    }
    json::Value special = json::Value::object();
    special.set("nan", std::numeric_limits<double>::quiet_NaN());
    special.set("inf", std::numeric_limits<double>::infinity());
    const std::string text = json::dump(special, -1);
    CHECK(text == R"({"nan":null,"inf":null})");
    CHECK(json::parse(text).at("nan").is_null());
  }

  TEST_CASE("JSON strings, nesting and member order survive a round trip") {
    json::Value doc = json::Value::object();
    doc.set("text", "quote \" backslash \\ tab \t newline \n control \x01 unicode \xCE\xB3");
    doc.set("flag", true);
    doc.set("nothing", nullptr);
    json::Value inner = json::Value::array();
    inner.push_back(1);
    inner.push_back(json::Value::object());
    inner.push_back(json::Value::array());
    doc.set("list", inner);
    const json::Value back = json::parse(json::dump(doc));
    CHECK(back == doc);
    CHECK(back.members().front().first == "text");
    CHECK(json::parse(R"("\u00e9\ud83d\ude00")").as_string() == "\xC3\xA9\xF0\x9F\x98\x80");
  }

  TEST_CASE("JSON parse errors name the line and column") {
    const std::string bad = "{\n  \"a\": 1,\n  \"b\": [1, 2,, 3]\n}";
    const std::string message = error_of([&] { json::parse(bad, "model.json"); });
    CHECK(message.find("model.json: line 3, column") != std::string::npos);
    CHECK_THROWS_AS(json::parse("{\"a\": 1} x"), InputError);
    CHECK_THROWS_AS(json::parse("[01]"), InputError);
    CHECK_THROWS_AS(json::parse("{\"a\": 1, \"a\": 2}"), InputError);
    CHECK_THROWS_AS(json::parse("\"unterminated"), InputError);
    CHECK_THROWS_AS(json::parse(std::string(1000, '[')), InputError);  // too deep, no stack overflow
    CHECK_THROWS_AS(json::parse("nul"), InputError);
  }

  TEST_CASE("a fitted model written as JSON reads back and predicts the same") {
    const Design d = box_behnken(3, 3);
    const std::vector<FactorRange> ranges{{"G", 0.2, 0.5}, {"C", 0.02, 0.05}, {"E", 0.3, 0.6}};
    SeededRandom rng(5);
    Eigen::VectorXd y(d.runs());
    for (Eigen::Index r = 0; r < y.size(); ++r) y(r) = 30 + 5 * d.coded(r, 0) - 2 * d.coded(r, 1) * d.coded(r, 2) + rng.uniform();
    const ModelFit fit = fit_model(ranges, model_terms("quadratic", factor_names(ranges)), coded_to_actual(d.coded, ranges), y, "Y_deg");
    const json::Value doc = json::parse(json::dump(model_fit_to_json(fit)));
    CHECK(doc.at("terms").items().front().at("name").as_string() == "Intercept");
    const PolynomialModel back = polynomial_from_json(doc, "fit.json");
    const PolynomialModel original = fit.polynomial();
    CHECK(back.response == "Y_deg");
    CHECK(back.response_min == original.response_min);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> x{rng.uniform() * 2 - 1, rng.uniform() * 2 - 1, rng.uniform() * 2 - 1};
      CHECK(back.predict_coded(x) == original.predict_coded(x));  // exact: the numbers round-trip
    }
    json::Value tampered = doc;
    tampered.set("factors", json::Value::array());
    CHECK_THROWS_AS(polynomial_from_json(tampered, "fit.json"), InputError);
  }

  TEST_CASE("CSV: quoting, CRLF, byte-order mark, blank lines") {
    const std::string text = "\xEF\xBB\xBFname,value,note\r\n\"a, b\",1.5,\"say \"\"hi\"\"\"\r\n\r\nc, +2 ,\"two\nlines\"\r\n";
    const CsvTable t = parse_csv(text, "t.csv");
    REQUIRE(t.header == std::vector<std::string>{"name", "value", "note"});
    REQUIRE(t.rows.size() == 2);
    CHECK(t.rows[0][0] == "a, b");
    CHECK(t.rows[0][2] == "say \"hi\"");
    CHECK(t.rows[1][2] == "two\nlines");
    CHECK(t.numeric_column("value") == std::vector<double>{1.5, 2.0});
    CHECK(t.line_numbers == std::vector<std::size_t>{2, 4});
    const CsvTable again = parse_csv(to_csv(t.header, t.rows), "again.csv");
    CHECK(again.rows == t.rows);
  }

  TEST_CASE("CSV errors name the file, the line and the column") {
    const CsvTable t = parse_csv("G,Y\n0.2,31.5\n0.35,abc\n", "runs.csv");
    const std::string bad_number = error_of([&] { t.numeric_column("Y"); });
    CHECK(bad_number == "runs.csv:3: column 'Y': 'abc' is not a number");
    const std::string missing = error_of([&] { t.column("C"); });
    CHECK(missing == "runs.csv: no column 'C' (the columns are: G, Y)");
    const std::string ragged = error_of([] { parse_csv("a,b\n1,2,3\n", "r.csv"); });
    CHECK(ragged == "r.csv:2: 3 fields, but the header has 2 columns");
    CHECK(error_of([] { parse_csv("a,a\n1,2\n", "d.csv"); }).find("appears twice") != std::string::npos);
    CHECK(error_of([] { parse_csv("", "e.csv"); }) == "e.csv: the file is empty");
    const CsvTable empty_value = parse_csv("G,Y\n0.2,\n", "m.csv");
    CHECK(error_of([&] { empty_value.numeric_column("Y"); }) == "m.csv:2: column 'Y': the value is missing");
    CHECK(error_of([] { read_csv("/nonexistent/dir/x.csv"); }).find("/nonexistent/dir/x.csv") != std::string::npos);
  }

  TEST_CASE("number formatting") {
    CHECK(format_number(0.35) == "0.35");
    CHECK(format_number(-0.0) == "0");
    CHECK(format_number(std::numeric_limits<double>::quiet_NaN()).empty());
    CHECK(format_level(0.2 + 0.15) == "0.35");
    CHECK(parse_number(" 1e-3 ") == 0.001);
    CHECK_FALSE(parse_number("1.2.3"));
    CHECK_FALSE(parse_number("nan"));
    CHECK_FALSE(parse_number(""));
  }
}
