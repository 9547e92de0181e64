#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "rt/yaml_fields.hpp"

namespace poise::yaml {
namespace {

Fields parse(const std::string& text, const std::string& path = "") {
  return Fields(YAML::Load(text), "f.yaml", path);
}

// Runs f, expects a ConfigError and returns "field: reason".
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    return e.field() + ": " + e.reason();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

TEST(YamlFields, required_and_optional_scalars_read_with_the_dotted_path) {
  const Fields f = parse("a: 1.5\nb: {c: 2, s: hi}\nn:\n");
  EXPECT_DOUBLE_EQ(f.number("a", 0, 2), 1.5);
  EXPECT_DOUBLE_EQ(f.number("z", 0, 2, 0.25), 0.25);
  const Fields b = f.map("b");
  EXPECT_EQ(b.path(), "b");
  EXPECT_EQ(b.integer("c", 0, 5), 2);
  EXPECT_EQ(b.get<std::string>("s"), "hi");
  EXPECT_EQ(b.get<std::string>("t", "dflt"), "dflt");
  int out = 7;
  f.opt("n", out);  // null counts as absent
  EXPECT_EQ(out, 7);
  EXPECT_EQ(error_of([&] { b.get<double>("x"); }), "b.x: is missing");
  EXPECT_EQ(error_of([&] { f.map("q"); }), "q: is missing");
}

TEST(YamlFields, wrong_types_and_ranges_say_what_was_found) {
  const Fields f = parse("r: {a: x, i: 2.5, j: 3.0, k: 12, b: maybe, l: [1]}", "top");
  const Fields r = f.map("r");
  EXPECT_EQ(error_of([&] { r.number("a", 0, 1); }), "top.r.a: not a number, got 'x'");
  EXPECT_EQ(error_of([&] { r.integer("i", 0, 10); }), "top.r.i: not an integer, got '2.5'");
  EXPECT_EQ(r.integer("j", 0, 10), 3);
  EXPECT_EQ(error_of([&] { r.integer("k", 0, 10); }), "top.r.k: must be in [0, 10], got 12");
  EXPECT_EQ(error_of([&] { r.number("k", 0, 1.5); }), "top.r.k: must be in [0, 1.5], got 12");
  EXPECT_EQ(error_of([&] { r.get<bool>("b"); }), "top.r.b: not true or false, got 'maybe'");
  EXPECT_EQ(error_of([&] { r.get<std::string>("l"); }), "top.r.l: not a string, got a list");
  EXPECT_EQ(error_of([&] { r.map("a"); }), "top.r.a: must be a mapping");
  EXPECT_EQ(error_of([&] { r.at("a").has("x"); }), "top.r.a: must be a mapping");
}

TEST(YamlFields, non_finite_numbers_are_refused) {
  const Fields f = parse("a: .nan\nb: .inf\n");
  EXPECT_EQ(error_of([&] { f.number("a", -1e9, 1e9); }), "a: not finite");
  EXPECT_EQ(error_of([&] { f.number("b", -1e9, 1e9); }), "b: not finite");
}

TEST(YamlFields, fixed_length_lists_name_the_bad_element) {
  const Fields f = parse("v: [1, 2, 3]\nw: [1, x]\n");
  EXPECT_EQ(f.numbers("v", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(error_of([&] { f.numbers("v", 2); }), "v: must be a list of 2 numbers");
  EXPECT_EQ(error_of([&] { f.numbers("v", 3, 0, 2); }), "v[2]: must be in [0, 2], got 3");
  EXPECT_EQ(error_of([&] { f.numbers("w", 2); }), "w[1]: not a number, got 'x'");
  EXPECT_EQ(error_of([&] { f.list("v", 4); }), "v: must list at least 4 entries");
  EXPECT_EQ(f.list("v")[1].finite(), 2.0);
  EXPECT_EQ(f.list("v")[1].path(), "v[1]");
}

TEST(YamlFields, choices_and_unknown_keys_list_what_is_allowed) {
  const Fields f = parse("kind: lda\ntypo: 1\n");
  EXPECT_EQ(f.choice("kind", {"rules", "lda"}), "lda");
  EXPECT_EQ(f.choice("mode", {"a", "b"}, "b"), "b");
  EXPECT_EQ(error_of([&] {
              f.choice("kind", {"rules", "forest"});
            }),
            "kind: must be one of rules, forest, got 'lda'");
  EXPECT_EQ(error_of([&] { f.known({"kind"}); }), "typo: unknown field");
  EXPECT_NO_THROW(f.known({"kind", "typo"}));
}

TEST(YamlFields, map_entries_come_in_file_order_with_their_paths) {
  const Fields f = parse("poses: {b: 1, a: 2}\n");
  std::string seen;
  f.map("poses").each([&](const std::string& key, const Fields& v) {
    seen += key + "=" + v.path() + ":" + std::to_string(v.value<int>()) + " ";
  });
  EXPECT_EQ(seen, "b=poses.b:1 a=poses.a:2 ");
}

TEST(YamlFields, lookups_do_not_add_keys_to_the_document) {
  const YAML::Node root = YAML::Load("a: 1\n");
  const Fields f(root, "f.yaml");
  EXPECT_FALSE(f.has("b"));
  EXPECT_EQ(root.size(), 1u);
}

TEST(YamlFields, files_missing_or_malformed_are_named) {
  const auto dir = std::filesystem::temp_directory_path() / "poise_yaml_fields_test";
  std::filesystem::create_directories(dir);
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "a: [1, 2\nb: 3\n";
  try {
    load_file(bad);
    ADD_FAILURE() << "loaded malformed YAML";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.field().rfind("line ", 0), 0u) << e.what();
    EXPECT_NE(e.reason().find("malformed YAML"), std::string::npos) << e.what();
  }
  try {
    load_file((dir / "none.yaml").string());
    ADD_FAILURE() << "loaded a missing file";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.reason(), "not found");
  }
  const std::string ok = (dir / "ok.yaml").string();
  std::ofstream(ok) << "urdf: ../x/robot.urdf\n";
  EXPECT_EQ(Fields::load(ok).file_path("urdf"),
            (std::filesystem::temp_directory_path() / "x/robot.urdf").lexically_normal().string());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace poise::yaml
