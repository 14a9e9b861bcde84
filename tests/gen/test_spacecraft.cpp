// The spacecraft description reader: every validation rule of the formats
// README gives a clear error naming the source and JSON path; the built-in
// default is the shipped file (its calibration: test_calibration.cpp).
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/text.hpp"
#include "model/spacecraft.hpp"

#include "bt_test.h"

using namespace boomtab;
using nlohmann::json;

static json base() {
  std::ifstream f("tables/mms-like.json");
  std::stringstream ss;
  ss << f.rdbuf();
  return json::parse(ss.str());
}

// Parse `j`; the error must contain every fragment.
static void expect_error(const json& j, const std::vector<std::string>& fragments) {
  try {
    spacecraft_from_json_text(j.dump(), "sc.json");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& f : fragments)
      if (msg.find(f) == std::string::npos)
        fail_msg("message \"%s\" lacks \"%s\"", msg.c_str(), f.c_str());
    return;
  }
  fail_msg("no error for %s", fragments.back().c_str());
}

static void test_default_parses(void**) {
  const Spacecraft sc = spacecraft_from_json_text(base().dump(), "sc.json");
  assert_int_equal(sc.booms.size(), 4);
  assert_int_equal(sc.tanks.size(), 4);
  assert_near(sc.fuel_capacity_kg(), 410.0, 1e-9);
  assert_near(sc.booms[0].parts.length(), 58.901, 1e-12);
  // Extension keys are kept and ignored.
  json j = base();
  j["x-note"] = "ignored";
  j["body"]["x-source"] = 3;
  spacecraft_from_json_text(j.dump(), "sc.json");
  // The built-in default is the shipped file.
  assert_int_equal(spacecraft_hash(default_spacecraft()),
                   spacecraft_hash(spacecraft_from_json_text(base().dump(), "x")));
}

static void test_every_rule(void**) {
  json j;
  expect_error(json::parse("[1]"), {"sc.json", "$", "must be an object"});
  j = base();
  j["colour"] = 1;
  expect_error(j, {"sc.json", "$.colour", "unknown key"});
  j = base();
  j["format"] = "boomtab.spacecraft/2";
  expect_error(j, {"$.format", "boomtab.spacecraft/1"});
  j = base();
  j.erase("body");
  expect_error(j, {"$.body", "required key is missing"});
  j = base();
  j["name"] = "";
  expect_error(j, {"$.name", "must be 1 to 63 characters"});
  j = base();
  j["body"]["dry_mass_kg"] = -1;
  expect_error(j, {"$.body.dry_mass_kg", "must be > 0"});
  j = base();
  j["body"]["dry_mass_kg"] = "heavy";
  expect_error(j, {"$.body.dry_mass_kg", "must be a number"});
  j = base();
  j["body"]["dry_cm_m"] = json::array({0, 0});
  expect_error(j, {"$.body.dry_cm_m", "3 numbers"});
  j = base();
  j["body"]["dry_inertia_kgm2"][0][1] = 5.0;
  expect_error(j, {"$.body.dry_inertia_kgm2", "symmetric"});
  j = base();
  j["body"]["dry_inertia_kgm2"] = json::parse("[[1,0,0],[0,-1,0],[0,0,1]]");
  expect_error(j, {"$.body.dry_inertia_kgm2", "positive definite"});
  j = base();
  j["body"]["dry_inertia_kgm2"] = json::parse("[[1,0,0],[0,1,0],[0,0,5]]");
  expect_error(j, {"$.body.dry_inertia_kgm2", "triangle inequality"});
  j = base();
  j["tanks"][1]["capacity_kg"] = -3;
  expect_error(j, {"$.tanks[1].capacity_kg", ">= 0"});
  j = base();
  j["tanks"][0]["radius_m"] = 0;
  expect_error(j, {"$.tanks[0].radius_m", "> 0"});
  j = base();
  j["tanks"][2]["volume"] = 1;
  expect_error(j, {"$.tanks[2].volume", "unknown key"});
  j = base();
  j["booms"] = json::array();
  expect_error(j, {"$.booms", "non-empty"});
  j = base();
  j["booms"][2]["parts"] = json::array();
  expect_error(j, {"$.booms[2].parts", "empty boom"});
  j = base();
  j["booms"][0]["attachment_m"] = json::array({0, 0, 1});
  expect_error(j, {"$.booms[0].attachment_m", "off the Z axis"});
  j = base();
  j["booms"][1]["parts"][0]["kind"] = "tube";
  expect_error(j, {"$.booms[1].parts[0].kind", "rod"});
  j = base();
  j["booms"][1]["parts"][1]["mass_kg"] = -0.1;
  expect_error(j, {"$.booms[1].parts[1].mass_kg", ">= 0"});
  j = base();
  j["booms"][1]["parts"][3].erase("diameter_m");
  expect_error(j, {"$.booms[1].parts[3].diameter_m", "missing"});
  j = base();
  j["booms"][3]["parts"][0]["length_m"] = 0;
  expect_error(j, {"$.booms[3].parts[0].length_m", "> 0"});
  j = base();
  j["booms"][3]["parts"][2]["radius_m"] = 1;
  expect_error(j, {"$.booms[3].parts[2].radius_m", "unknown key"});
  j = base();
  for (auto& p : j["booms"][0]["parts"]) {
    if (p.contains("mass_kg")) p["mass_kg"] = 0;
    if (p.contains("linear_density_kg_per_m")) p["linear_density_kg_per_m"] = 0;
  }
  expect_error(j, {"$.booms[0].parts", "no mass"});
  j = base();
  while (j["booms"].size() < 9) j["booms"].push_back(j["booms"][0]);
  expect_error(j, {"$.booms", "at most 8"});
  try {
    spacecraft_from_json_text("{\"format\": ", "broken.json");
    fail_msg("no error for broken JSON");
  } catch (const InputError& e) {
    assert_non_null(std::strstr(e.what(), "broken.json:1:12: not valid JSON"));
  }
}

// The text of the shipped default with `from` replaced by `to` (once).
static std::string edited(const std::string& from, const std::string& to) {
  std::string t = base().dump(1);
  const size_t at = t.find(from);
  if (at == std::string::npos) fail_msg("\"%s\" not in the default", from.c_str());
  return t.replace(at, from.size(), to);
}

static void expect_text_error(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    spacecraft_from_json_text(text, "sc.json");
  } catch (const InputError& e) {
    for (const std::string& f : fragments)
      if (std::string(e.what()).find(f) == std::string::npos)
        fail_msg("message \"%s\" lacks \"%s\"", e.what(), f.c_str());
    return;
  }
  fail_msg("no error for %s", fragments.back().c_str());
}

// Strict JSON: what a plain parser takes silently (the last duplicate key
// wins) or reports without a place is an error naming the JSON path.
static void test_strict_json(void**) {
  const std::string dup = "duplicate key";
  expect_text_error(edited("\"format\":", "\"format\": \"x\", \"format\":"),
                    {"sc.json: $.format: ", dup});
  expect_text_error(edited("\"dry_mass_kg\":", "\"dry_mass_kg\": 5000.0, \"dry_mass_kg\":"),
                    {"sc.json: $.body.dry_mass_kg: ", dup});
  expect_text_error(edited("\"booms\":", "\"booms\": [], \"booms\":"), {"sc.json: $.booms: ", dup});
  expect_text_error(edited("\"capacity_kg\":", "\"capacity_kg\": 1, \"capacity_kg\":"),
                    {"sc.json: $.tanks[0].capacity_kg: ", dup});
  // The fourth part of the second boom: paths count array elements that are
  // objects, arrays and numbers alike.
  std::string t = base().dump();
  size_t at = t.find("\"diameter_m\"", t.find("\"diameter_m\"") + 1);
  t.insert(at, "\"mass_kg\": 1, ");
  expect_text_error(t, {"sc.json: $.booms[1].parts[3].mass_kg: ", dup});
  // Keys that are not identifiers are quoted in the path.
  expect_text_error(edited("\"body\": {", "\"body\": {\"x-a b\": 1, \"x-a b\": 2,"),
                    {"$.body[\"x-a b\"]: ", dup});
  // Out-of-range numbers name the path, also inside arrays.
  expect_text_error(edited("\"dry_mass_kg\":", "\"dry_mass_kg\": 1e400, \"x-was\":"),
                    {"sc.json: $.body.dry_mass_kg: number out of range"});
  json j = base();
  j["body"]["dry_cm_m"][1] = 12345.0;
  std::string cm = j.dump();
  cm.replace(cm.find("12345.0"), 7, "-1e999");
  expect_text_error(cm, {"sc.json: $.body.dry_cm_m[1]: number out of range"});
  // A subnormal is a number.
  j = base();
  j["body"]["dry_cm_m"][0] = 0.0;
  std::string sub = j.dump();
  sub.replace(sub.find("[0.0,"), 5, "[1e-310,");
  const Spacecraft sc = spacecraft_from_json_text(sub, "sc.json");
  assert_true(sc.dry_cm_m[0] > 0 && sc.dry_cm_m[0] < 1e-300);
  // Nesting beyond any description, a byte-order mark, bad UTF-8, line:column.
  expect_text_error(edited("\"body\": {", "\"x-deep\": " + std::string(100, '[') +
                                              std::string(100, ']') + ", \"body\": {"),
                    {"sc.json: $.x-deep[0][0]", "nested deeper than 64 levels"});
  spacecraft_from_json_text("\xef\xbb\xbf" + base().dump(), "bom.json");
  expect_text_error(edited("\"mms-like\"", "\"mms\xff\""), {"sc.json:", "not valid JSON"});
  try {  // the parser's echo of the bad byte is escaped, the message stays UTF-8
    spacecraft_from_json_text(edited("\"mms-like\"", "\"mms\xff\""), "sc.json");
  } catch (const InputError& e) {
    assert_true(io::valid_utf8(e.what()));
  }
  expect_text_error("{\n  \"format\": \"boomtab.spacecraft/1\",\n  \"name\" 1\n}",
                    {"sc.json:3:10: not valid JSON"});
}

// Names become file names: checked at load, before any work.
static void test_names(void**) {
  const std::string rule = "characters from A-Z a-z 0-9 . _ - not beginning with a dot";
  for (const std::string& bad :
       {std::string("../../escaped"), std::string("a/b"), std::string(".hidden"),
        std::string("tab\there"), std::string("esc\x1b[2J"), std::string("na\xc3\xafve"),
        std::string("sp ace"), std::string(64, 'n'), std::string("q'uote"), std::string("$(x)")}) {
    json j = base();
    j["name"] = bad;
    expect_error(j, {"sc.json: $.name: must be 1 to 63 " + rule});
  }
  json j = base();
  j["name"] = std::string(63, 'n');
  assert_int_equal(spacecraft_from_json_text(j.dump(), "sc.json").name.size(), 63);
  j["name"] = "Sat_2.b-1";
  spacecraft_from_json_text(j.dump(), "sc.json");
  // A control character is shown escaped in the message, never raw.
  j["name"] = "esc\x1b";
  try {
    spacecraft_from_json_text(j.dump(), "sc.json");
  } catch (const InputError& e) {
    assert_null(std::strchr(e.what(), '\x1b'));
    assert_non_null(std::strstr(e.what(), "got \"esc\\x1b\""));
  }
}

// load_spacecraft reads regular files of a bounded size only.
static void test_load_bounded(void**) {
  auto expect = [](const std::string& path, const std::string& part) {
    try {
      load_spacecraft(path);
    } catch (const InputError& e) {
      if (std::string(e.what()).find(part) == std::string::npos)
        fail_msg("message \"%s\" lacks \"%s\"", e.what(), part.c_str());
      return;
    }
    fail_msg("no error for %s", path.c_str());
  };
  expect("/dev/zero", "/dev/zero: not a regular file");
  expect("tables", "tables: not a regular file (a directory)");
  expect("no/such.json", "no/such.json: cannot open the spacecraft description");
  char path[] = "/tmp/boomtab-test-sc.XXXXXX";
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  assert_int_equal(ftruncate(fd, static_cast<off_t>(kMaxSpacecraftBytes + 1)), 0);
  close(fd);
  expect(path, "larger than the limit of 1048576 bytes");
  unlink(path);
  assert_int_equal(load_spacecraft("tables/mms-like.json").name.size(), 8);
}

static void test_round_trip(void**) {
  const Spacecraft a = default_spacecraft();
  const Spacecraft b = spacecraft_from_json_text(spacecraft_to_json_text(a), "rt");
  assert_int_equal(spacecraft_hash(a), spacecraft_hash(b));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_parses), cmocka_unit_test(test_every_rule),
      cmocka_unit_test(test_strict_json),    cmocka_unit_test(test_names),
      cmocka_unit_test(test_load_bounded),   cmocka_unit_test(test_round_trip),
  };
  return cmocka_run_group_tests_name("spacecraft", tests, NULL, NULL);
}
