// The operating window's parameter backup and restore, and its PLC objects panel, through
// HTTP on a ticking unit (tests/io/web_rig.hpp): a backup restores every block in one
// request to the page (the objects are too far apart for one Modbus write), a restore is
// all or nothing (a bad row anywhere writes nothing and is named with what is allowed),
// the PLC objects the page may set are the settings, not the command objects. And the
// step test's figures from the unit's samples (io/web/step_metrics.hpp).
#include <gtest/gtest.h>
#include <httplib.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "firmware/unit/parameters/unit_parameters.hpp"
#include "io/web/step_metrics.hpp"
#include "tests/io/web_rig.hpp"

namespace {

using json = nlohmann::json;
using servopneu::test::WebRig;
namespace fw = servopneu::fw;
namespace web = servopneu::io::web;

json get(httplib::Client& c, const char* path) {
  auto r = c.Get(path);
  EXPECT_TRUE(r);
  return r ? json::parse(r->body, nullptr, false) : json();
}

// {status, body}
std::pair<int, json> post(httplib::Client& c, const char* path, const std::string& body) {
  auto r = c.Post(path, body, "application/json");
  EXPECT_TRUE(r);
  if (!r) return {0, json()};
  return {r->status, json::parse(r->body, nullptr, false)};
}

double value_of(httplib::Client& c, const std::string& name) {
  // Held in a local: a range-for over a member of the temporary get() returns would read
  // it after its destruction.
  const json reply = get(c, "/api/parameters");
  for (const json& p : reply["parameters"])
    if (p["name"] == name) return p["value"].get<double>();
  ADD_FAILURE() << "no parameter " << name;
  return NAN;
}

json& entry(json& backup, const std::string& name) {
  for (json& e : backup["objects"])
    if (e["name"] == name) return e;
  throw std::out_of_range(name);
}

// The first and the last object of the table: the farthest apart there are.
const char* first_name() {
  return fw::unit::kParameterTable<float>.front().name;
}
const auto& last_row() {
  return fw::unit::kParameterTable<float>.back();
}

TEST(ParameterBackup, TheWholeSetRestoresAcrossEveryBlock) {
  WebRig rig;
  auto c = rig.client();
  auto b = c->Get("/api/parameters/backup");
  ASSERT_TRUE(b);
  ASSERT_EQ(b->status, 200);
  EXPECT_NE(b->get_header_value("Content-Disposition").find("attachment"), std::string::npos);
  const json backup = json::parse(b->body);
  ASSERT_EQ(backup["objects"].size(), fw::unit::kParameterCount<float>);
  EXPECT_EQ(backup["format"], "servopneu.parameters");
  for (const json& e : backup["objects"]) {
    ASSERT_TRUE(e.contains("name") && e.contains("address") && e.contains("unit") &&
                e.contains("value"));
  }
  // Change rows of two blocks far apart (the unit's limits, a PID gain), then restore.
  const double limit = value_of(*c, "soft_limit_max");
  const double kp = value_of(*c, "pid.kp");
  const auto [changed, why] = post(
      *c, "/api/parameters", json{{"soft_limit_max", limit - 1e6}, {"pid.kp", kp * 2 + 1}}.dump());
  ASSERT_EQ(changed, 200) << why.dump();
  ASSERT_EQ(value_of(*c, "pid.kp"), static_cast<float>(kp * 2 + 1));
  ASSERT_EQ(value_of(*c, "soft_limit_max"), limit - 1e6);
  const auto [status, reply] = post(*c, "/api/parameters/restore", backup.dump());
  EXPECT_EQ(status, 200) << reply.dump();
  EXPECT_NE(reply["message"].get<std::string>().find("restored"), std::string::npos);
  EXPECT_EQ(value_of(*c, "soft_limit_max"), limit);
  EXPECT_EQ(value_of(*c, "pid.kp"), kp);
  // And the restored set reads back as the same file.
  auto again = c->Get("/api/parameters/backup");
  ASSERT_TRUE(again);
  EXPECT_EQ(json::parse(again->body), backup);
}

TEST(ParameterBackup, ARestoreIsAllOrNothing) {
  WebRig rig;
  auto c = rig.client();
  json backup = json::parse(c->Get("/api/parameters/backup")->body);
  const double before_first = value_of(*c, first_name());
  const double before_limit = value_of(*c, "soft_limit_max");
  // A good change early in the set, a bad one at the very end: nothing may be written.
  entry(backup, "soft_limit_max")["value"] = before_limit - 2e6;
  entry(backup, last_row().name)["value"] = last_row().max * 2 + 1;
  auto [status, reply] = post(*c, "/api/parameters/restore", backup.dump());
  EXPECT_EQ(status, 409);
  const std::string message = reply["message"];
  EXPECT_NE(message.find(std::string("'") + last_row().name + "'"), std::string::npos) << message;
  EXPECT_NE(message.find("outside ["), std::string::npos) << message;
  EXPECT_NE(message.find("nothing written"), std::string::npos) << message;
  EXPECT_EQ(value_of(*c, "soft_limit_max"), before_limit) << "a refused restore wrote a row";
  EXPECT_EQ(value_of(*c, first_name()), before_first);
}

TEST(ParameterBackup, EveryBadRowIsNamedWithWhatIsAllowed) {
  WebRig rig;
  auto c = rig.client();
  const json good = json::parse(c->Get("/api/parameters/backup")->body);
  const auto refused = [&](const std::function<void(json&)>& spoil) {
    json file = good;
    spoil(file);
    const auto [status, reply] = post(*c, "/api/parameters/restore", file.dump());
    EXPECT_GE(status, 400);
    return reply.value("message", std::string());
  };
  // An unknown name, a PLC object and an input object (read-only), each named.
  const std::string unknown = refused([](json& f) {
    f["objects"].push_back({{"name", "no_such_object"}, {"value", 1}});
  });
  EXPECT_NE(unknown.find("unknown parameter 'no_such_object'"), std::string::npos) << unknown;
  const std::string plc = refused([](json& f) {
    f["objects"].push_back({{"name", fw::unit::kPlcObjects[0].object.name}, {"value", 1}});
  });
  EXPECT_NE(plc.find("a PLC object"), std::string::npos) << plc;
  const std::string input = refused([](json& f) {
    f["objects"].push_back({{"name", "statusword"}, {"value", 1}});
  });
  EXPECT_NE(input.find("read-only"), std::string::npos) << input;
  // An address that is not the dictionary's, a value that is no number, a row twice.
  const std::string moved = refused([](json& f) { entry(f, "soft_limit_max")["address"] = 1; });
  EXPECT_NE(moved.find("soft_limit_max"), std::string::npos) << moved;
  EXPECT_NE(moved.find("address 1 in the file"), std::string::npos) << moved;
  const std::string text = refused([](json& f) { entry(f, "soft_limit_max")["value"] = "x"; });
  EXPECT_NE(text.find("must be a number"), std::string::npos) << text;
  const std::string twice = refused([](json& f) { f["objects"].push_back(f["objects"][0]); });
  EXPECT_NE(twice.find("given twice"), std::string::npos) << twice;
  // An i32 row with a fraction, and a set whose rows break a rule across rows.
  const std::string fraction = refused([](json& f) { entry(f, "sensor_kind")["value"] = 0.5; });
  EXPECT_NE(fraction.find("(integer)"), std::string::npos) << fraction;
  const std::string crossed = refused([](json& f) {
    entry(f, "soft_limit_min")["value"] = entry(f, "soft_limit_max")["value"].get<double>() + 1;
  });
  EXPECT_NE(crossed.find("cross-row rule"), std::string::npos) << crossed;
  // Two problems in one file: both named.
  const std::string both = refused([](json& f) {
    entry(f, "sensor_kind")["value"] = 7;
    f["objects"].push_back({{"name", "no_such_object"}, {"value", 1}});
  });
  EXPECT_NE(both.find("sensor_kind"), std::string::npos) << both;
  EXPECT_NE(both.find("no_such_object"), std::string::npos) << both;
  // Not a backup at all.
  const auto [status, reply] = post(*c, "/api/parameters/restore", "{\"soft_limit_max\": 1}");
  EXPECT_EQ(status, 400);
  EXPECT_NE(reply["message"].get<std::string>().find("not a parameter backup"), std::string::npos);
  // After all of it the unit holds the backup's set.
  EXPECT_EQ(json::parse(c->Get("/api/parameters/backup")->body), good);
}

TEST(ParameterBackup, RefusedWhileEnabledWithNothingWritten) {
  WebRig rig;
  auto c = rig.client();
  json backup = json::parse(c->Get("/api/parameters/backup")->body);
  const double limit = value_of(*c, "soft_limit_max");
  entry(backup, "soft_limit_max")["value"] = limit - 1e6;
  ASSERT_EQ(post(*c, "/api/command", json{{"command", "enable"}}.dump()).first, 200);
  const auto [status, reply] = post(*c, "/api/parameters/restore", backup.dump());
  EXPECT_EQ(status, 409);
  EXPECT_NE(reply["message"].get<std::string>().find("refused while enabled"), std::string::npos);
  EXPECT_EQ(value_of(*c, "soft_limit_max"), limit);
}

TEST(PlcObjects, ThePageSetsTheSettingsNotTheCommandObjects) {
  WebRig rig;
  auto c = rig.client();
  const json objects = get(*c, "/api/plc_objects")["objects"];
  ASSERT_EQ(objects.size(), fw::unit::kPlcObjectCount);
  std::set<std::string> settable;
  for (const json& o : objects) {
    EXPECT_TRUE(o.contains("doc") && o.contains("unit") && o.contains("min") && o.contains("max"));
    if (o["settable"]) settable.insert(o["name"]);
  }
  // Holding 10-17: the windows, their times, the watchdog and the record a record-select
  // start runs (the page has no record command); the controlword, the mode, the set-point
  // and its profile belong to the commands.
  EXPECT_EQ(settable, (std::set<std::string>{"position_window", "position_window_time",
                                             "following_error_window", "following_error_timeout",
                                             "record_number", "watchdog"}));
  auto [ok, written] = post(*c, "/api/plc_objects", json{{"position_window", 30000}}.dump());
  EXPECT_EQ(ok, 200) << written.dump();
  for (const json& o : get(*c, "/api/plc_objects")["objects"]) {
    if (o["name"] == "position_window") {
      EXPECT_EQ(o["value"], 30000);
    }
  }
  const auto refused = [&](const json& body, const char* expect) {
    const auto [status, reply] = post(*c, "/api/plc_objects", body.dump());
    EXPECT_EQ(status, 409) << body.dump();
    const std::string m = reply.value("message", "");
    EXPECT_NE(m.find(expect), std::string::npos) << m;
  };
  refused({{"controlword", 15}}, "written by the page's commands");
  refused({{"position_window_time", 70000}}, "an integer in [0, 65535] ms");
  refused({{"watchdog", 100}}, "the page writes only 0");
  refused({{"soft_limit_max", 1}}, "a parameter object");
  // Neither of a set with one bad object is written.
  refused({{"following_error_timeout", 300}, {"position_window_time", 0.5}},
          "position_window_time");
  for (const json& o : get(*c, "/api/plc_objects")["objects"]) {
    if (o["name"] == "following_error_timeout") {
      EXPECT_NE(o["value"], 300);
    }
  }
  EXPECT_EQ(post(*c, "/api/plc_objects", json{{"watchdog", 0}}.dump()).first, 200);
}

// A first-order step 100 -> 110 mm (time constant 50 ms) sampled every 2 ms.
std::vector<web::Sample> first_order_step(double overshoot_m) {
  std::vector<web::Sample> samples;
  for (int i = 0; i < 1000; ++i) {
    web::Sample s;
    const double t = i * 0.002;
    s.snapshot.time_us = static_cast<std::uint32_t>(1'000'000 + i * 2000);
    s.snapshot.y_d_m = i == 0 ? 0.100f : 0.110f;
    s.snapshot.target_nm = 110'000'000;
    const double x = 0.100 + 0.010 * (1 - std::exp(-t / 0.05));
    const double bump = t > 0.2 && t < 0.3 ? overshoot_m : 0.0;
    s.snapshot.x_meas_m = static_cast<float>(std::round((x + bump) / 10e-6) * 10e-6);
    samples.push_back(s);
  }
  return samples;
}

TEST(StepMetrics, TheProjectsDefinitionsOnTheMeasuredPosition) {
  const auto step = web::measure_step(first_order_step(0.0), fw::PositionSensorKind::incremental);
  ASSERT_TRUE(step);
  const auto& m = step->metrics;
  // 10-90 % of a first-order response: tau ln 9 = 110 ms (within a sample and a count).
  EXPECT_NEAR(m.rise_time_s, 0.05 * std::log(9.0), 0.005);
  // Into the 10 um band (one count) for good: tau ln(10 mm / 10 um), rounded to counts.
  EXPECT_NEAR(m.settling_time_s, 0.05 * std::log(1000.0), 0.03);
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.final_error_counts, 0);
  EXPECT_DOUBLE_EQ(step->band_m, 10e-6);
  EXPECT_NEAR(m.overshoot_mm, 0.0, 1e-9);
  const auto bumped =
      web::measure_step(first_order_step(0.5e-3), fw::PositionSensorKind::incremental);
  ASSERT_TRUE(bumped);
  // The bump's last sample (t = 0.298 s) is where the response is highest: 0.5 mm above
  // the first-order curve, which still lies 10 mm e^(-0.298/0.05) = 26 um below the target.
  const double bumped_peak_mm = 0.5 - 10.0 * std::exp(-0.298 / 0.05);
  EXPECT_NEAR(bumped->metrics.overshoot_mm, bumped_peak_mm, 0.011);
  // One count of the fine sensor is 3.9 nm; the band stays 0.01 mm.
  const auto fine =
      web::measure_step(first_order_step(0.0), fw::PositionSensorKind::fine_incremental);
  EXPECT_NEAR(fine->resolution_m, 3.90625e-9, 1e-15);
  EXPECT_DOUBLE_EQ(fine->band_m, 10e-6);
  // No move: no figures.
  auto still = first_order_step(0.0);
  for (auto& s : still) s.snapshot.target_nm = 100'000'000, s.snapshot.y_d_m = 0.100f;
  EXPECT_FALSE(web::measure_step(still, fw::PositionSensorKind::incremental));
}

}  // namespace
