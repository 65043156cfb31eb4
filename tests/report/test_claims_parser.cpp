// The claims file parser: every bad input names the key, value and what is
// allowed; the paper's claims file parses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "report/claims.hpp"
#include "report/expression.hpp"

namespace granlift::report {
namespace {

const std::string kGood = R"(
[[claim]]
id = "a"
figure = "fig2"
statement = "s"
quantity = "scaled.lift"
above = 0
justification = "j"
)";

std::string error_of(const std::string& text) {
  try {
    parse_claims(text, "c.toml");
  } catch (const ClaimsError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string with(const std::string& extra) { return kGood + extra; }

TEST(ClaimsParser, GoodClaimParses) {
  const auto f = parse_claims(kGood, "c.toml");
  ASSERT_EQ(f.claims.size(), 1u);
  EXPECT_EQ(f.claims[0].id, "a");
  EXPECT_EQ(f.claims[0].lo, 0.0);
  EXPECT_TRUE(std::isinf(f.claims[0].hi));
  EXPECT_EQ(f.claims[0].sigma, 2.0);
  EXPECT_EQ(f.claims[0].kind, Kind::Band);
}

TEST(ClaimsParser, UnknownKeyListsAllowed) {
  const auto e = error_of(with("colour = 1\n"));
  EXPECT_NE(e.find("c.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("claim 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;
  EXPECT_NE(e.find("'quantity'"), std::string::npos) << e;
}

TEST(ClaimsParser, BadKindNamesValueAndAllowed) {
  const auto e = error_of(with("kind = \"guess\"\n"));
  EXPECT_NE(e.find("kind = 'guess'"), std::string::npos) << e;
  EXPECT_NE(e.find("'not_measurable_yet'"), std::string::npos) << e;
}

TEST(ClaimsParser, BadSourceAndOver) {
  EXPECT_NE(error_of(with("source = \"web\"\n")).find("source = 'web'"), std::string::npos);
  EXPECT_NE(error_of(with("over = \"median\"\n")).find("over = 'median'"), std::string::npos);
}

TEST(ClaimsParser, BandFormsExclusive) {
  EXPECT_NE(error_of(with("band = [0, 1]\n")).find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
quantity = "q"
justification = "j"
)").find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
quantity = "q"
justification = "j"
band = [2, 1]
)").find("band = [2, 1]: needs lo <= hi"), std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
quantity = "q"
justification = "j"
tolerance = 0.1
)").find("tolerance needs paper"), std::string::npos);
}

TEST(ClaimsParser, RequiredFields) {
  EXPECT_NE(error_of("[[claim]]\nid = \"a\"\nstatement = \"s\"\n").find("'figure' is required"),
            std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
above = 0
justification = "j"
)").find("'quantity' is required"), std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
quantity = "q"
above = 0
)").find("'justification' is required"), std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
kind = "not_measurable_yet"
)").find("'missing' is required"), std::string::npos);
  EXPECT_NE(error_of("title = \"x\"\n").find("no [[claim]]"), std::string::npos);
}

TEST(ClaimsParser, DuplicateAndBadIds) {
  EXPECT_NE(error_of(kGood + kGood).find("id = 'a' is used by an earlier claim"), std::string::npos);
  EXPECT_NE(error_of(R"([[claim]]
id = "a b"
)").find("id = 'a b'"), std::string::npos);
}

TEST(ClaimsParser, BadFilters) {
  auto e = error_of(with("where = [\"flow.pressure 1000\"]\n"));
  EXPECT_NE(e.find("where 'flow.pressure 1000': no operator"), std::string::npos) << e;
  e = error_of(with("where = [\"flow.pressure in 1000\"]\n"));
  EXPECT_NE(e.find("[v1, v2, ...]"), std::string::npos) << e;
  e = error_of(with("where = [\"flow.pressure <=\"]\n"));
  EXPECT_NE(e.find("no value after '<='"), std::string::npos) << e;
  e = error_of(with("where = \"flow.pressure = 1\"\n"));
  EXPECT_NE(e.find("where must be an array"), std::string::npos) << e;
  const auto f = parse_claims(with("where = [\"flow.slip_velocity_scaled <= 1\", \"intruder.motion in [fixed, \\\"free_z\\\"]\"]\n"),
                              "c.toml");
  ASSERT_EQ(f.claims[0].cases.where.size(), 2u);
  EXPECT_EQ(f.claims[0].cases.where[0].op, "<=");
  EXPECT_EQ(f.claims[0].cases.where[0].key, "flow.slip_velocity_scaled");
  EXPECT_EQ(f.claims[0].cases.where[1].op, "in");
  EXPECT_EQ(f.claims[0].cases.where[1].values, (std::vector<std::string>{"fixed", "free_z"}));
}

TEST(ClaimsParser, BadQuantityExpression) {
  const auto e = error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
quantity = "scaled.lift * (1 +"
above = 0
justification = "j"
)");
  EXPECT_NE(e.find("quantity 'scaled.lift * (1 +'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected"), std::string::npos) << e;
}

TEST(ClaimsParser, KindSpecificKeys) {
  auto e = error_of(with("along = \"flow.pressure\"\n"));
  EXPECT_NE(e.find("'along' belongs to kind = \"monotonic\""), std::string::npos) << e;
  e = error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
kind = "paired"
quantity = "q"
above = 0
justification = "j"
)");
  EXPECT_NE(e.find("needs against"), std::string::npos) << e;
  e = error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
kind = "paired"
quantity = "q"
against = { group = "g", colour = 2 }
above = 0
justification = "j"
)");
  EXPECT_NE(e.find("unknown key 'colour' in 'against'"), std::string::npos) << e;
  e = error_of(R"([[claim]]
id = "a"
figure = "f"
statement = "s"
source = "fluid"
group = "fig2"
quantity = "lift"
above = 0
justification = "j"
)");
  EXPECT_NE(e.find("group has no meaning for source = \"fluid\""), std::string::npos) << e;
}

TEST(ClaimsParser, TomlSyntaxErrorHasLine) {
  const auto e = error_of("[[claim]]\nid = \n");
  EXPECT_NE(e.find("c.toml:2: TOML syntax"), std::string::npos) << e;
}

TEST(Expression, ValueAndPropagatedError) {
  Expression e("a * (b + 1) / 2 - -c");
  EXPECT_EQ(e.columns(), (std::vector<std::string>{"a", "b", "c"}));
  const auto m = e.evaluate([](const std::string& c) -> Measured {
    if (c == "a") return {2.0, 0.1};
    if (c == "b") return {3.0, 0.2};
    return {1.0, 0.0};
  });
  EXPECT_DOUBLE_EQ(m.value, 2.0 * 4.0 / 2.0 + 1.0);
  // d/da = (b+1)/2 = 2, d/db = a/2 = 1.
  EXPECT_NEAR(m.se, std::hypot(2.0 * 0.1, 1.0 * 0.2), 1e-12);
}

TEST(PaperClaims, FileParsesAndCoversThePaper) {
  const auto f = load_claims(std::string(GRANLIFT_TEST_SOURCE_DIR) + "/examples/paper-claims.toml");
  EXPECT_GE(f.claims.size(), 40u);
  int not_yet = 0;
  for (const auto& c : f.claims) {
    EXPECT_FALSE(c.statement.empty()) << c.id;
    EXPECT_FALSE(c.paper_figure.empty()) << c.id;
    if (c.kind == Kind::NotMeasurableYet) {
      ++not_yet;
      EXPECT_FALSE(c.missing.empty()) << c.id;  // says what granlift would have to write
    } else {
      EXPECT_FALSE(c.justification.empty()) << c.id;
    }
  }
  EXPECT_LE(4 * not_yet, static_cast<int>(f.claims.size())) << "most claims are judged";
}

}  // namespace
}  // namespace granlift::report
