// JsonFields: every reader names the file, the field path and the value, and what is allowed;
// nothing escapes as a JSON library exception.
#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace vfit;

namespace {
/// The message of the InputError that `f` throws ("" when it throws nothing or another type).
template <class F>
std::string message(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (...) {
    return "<another exception>";
  }
  return "";
}
}  // namespace

TEST(JsonFields, ReadsValidFieldsAndFallsBackOnlyWhenAbsent) {
  const nlohmann::json doc = {{"a", 1.5}, {"n", 7}, {"s", "M"}, {"v", {1, 2, 3}}, {"b", true}, {"o", {{"x", 2}}}};
  const JsonFields j(doc, "f.json");
  EXPECT_DOUBLE_EQ(j.at("a").number(0, 2), 1.5);
  EXPECT_EQ(j.at("n").integer(0, 10), 7);
  EXPECT_EQ(j.at("s").one_of({"S", "M", "L"}), "M");
  EXPECT_EQ(j.at("v").vec3(-5, 5), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(j.at("b").boolean());
  EXPECT_EQ(j.at("o").keys(4), std::vector<std::string>{"x"});
  EXPECT_DOUBLE_EQ(j.number("missing", 0, 1, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(j.number("a", 0, 2, 0.25), 1.5);
  EXPECT_EQ(j.at("o").at("x").path(), "o.x");
  // A present field with a fallback is still checked.
  EXPECT_NE(message([&] { j.number("a", 0, 1, 0.25); }).find("f.json: a = 1.5: allowed 0 to 1"), std::string::npos);
}

TEST(JsonFields, NamesTheFileTheFieldTheValueAndWhatIsAllowed) {
  const nlohmann::json doc = {{"rows", {{{"id", 5}}, {{"id", "x"}}}},
                              {"w", 3},
                              {"f", 2.5},
                              {"big", std::numeric_limits<std::uint64_t>::max()},
                              {"s", "XXL"},
                              {"v", {1, 2}},
                              {"e", ""}};
  const JsonFields j(doc, "dir/index.json");
  EXPECT_EQ(message([&] { j.at("rows").at(0).at("id").string(); }), "dir/index.json: rows[0].id = 5: must be a string");
  EXPECT_EQ(message([&] { j.at("rows").at(2); }), "dir/index.json: rows[2]: missing");
  EXPECT_EQ(message([&] { j.at("rows").at(1).at("split"); }), "dir/index.json: rows[1].split: missing");
  EXPECT_EQ(message([&] { j.at("w").number(0, 1, "kg"); }), "dir/index.json: w = 3: allowed 0 to 1 kg");
  EXPECT_EQ(message([&] { j.at("f").integer(0, 10); }), "dir/index.json: f = 2.5: must be a whole number");
  EXPECT_EQ(message([&] { j.at("big").integer(0, 100); }), "dir/index.json: big = 18446744073709551615: allowed 0 to 100");
  EXPECT_EQ(message([&] { j.at("s").one_of({"S", "M"}); }), "dir/index.json: s = \"XXL\": allowed S, M");
  EXPECT_EQ(message([&] { j.at("v").vec3(-1, 1, "m"); }), "dir/index.json: v = [1,2]: must be [x, y, z] in m");
  EXPECT_EQ(message([&] { j.at("e").string(); }), "dir/index.json: e = \"\": must not be empty");
  EXPECT_EQ(message([&] { j.at("rows").array_size(1); }).substr(0, 33), "dir/index.json: rows = [{\"id\":5},");
  EXPECT_NE(message([&] { j.at("rows").array_size(1); }).find("2 elements; at most 1"), std::string::npos);
  EXPECT_EQ(message([&] { j.at("w").at("x"); }), "dir/index.json: w = 3: must be an object");
  EXPECT_EQ(message([&] { j.at("w").boolean(); }), "dir/index.json: w = 3: must be true or false");
  // Without a file, the message starts at the field.
  EXPECT_EQ(message([&] { JsonFields(doc, {}, "sliders").at("w").number(0, 1); }), "sliders.w = 3: allowed 0 to 1");
}
