// The spacecraft description reader: every validation rule of the formats
// README gives a clear error naming the source and JSON path; the built-in
// default is the shipped file (its calibration: test_calibration.cpp).
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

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
  expect_error(j, {"$.name", "non-empty string"});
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
    assert_non_null(std::strstr(e.what(), "broken.json: not valid JSON"));
  }
}

static void test_round_trip(void**) {
  const Spacecraft a = default_spacecraft();
  const Spacecraft b = spacecraft_from_json_text(spacecraft_to_json_text(a), "rt");
  assert_int_equal(spacecraft_hash(a), spacecraft_hash(b));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_parses),
      cmocka_unit_test(test_every_rule),
      cmocka_unit_test(test_round_trip),
  };
  return cmocka_run_group_tests_name("spacecraft", tests, NULL, NULL);
}
