// test_deck.cpp — the strict case deck: defaults, units, every error class of issue 2 (exit 2 is the
// InputError mapping, tested end to end in cli/test_cli.sh), --set overrides, partial decks (--with),
// resolved.toml round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "detfrac/core/deck.hpp"
#include "detfrac/core/errors.hpp"
#include "detfrac/run/pipeline.hpp"

using namespace detfrac;

namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    deck::load_text(text, "deck.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, std::initializer_list<const char*> needles,
                  const std::vector<std::string>& sets = {}) {
  const std::string msg = error_of(text, sets);
  ASSERT_FALSE(msg.empty()) << "no error for:\n" << text;
  for (const char* n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
}

}  // namespace

TEST(Deck, DefaultsAreChaoTube) {
  const Case c = deck::load_text("", "empty.toml").value;
  EXPECT_DOUBLE_EQ(c.tube.inner_radius_m, 0.01975);
  EXPECT_DOUBLE_EQ(c.tube.wall_thickness_m, 0.00089);
  EXPECT_DOUBLE_EQ(c.tube.length_m, 0.914);
  EXPECT_DOUBLE_EQ(c.notch.depth_m, 0.0006);
  EXPECT_DOUBLE_EQ(c.notch.z_center_m, 0.457);
  EXPECT_EQ(c.particles.layers, 3);
  EXPECT_EQ(c.load.source, LoadSource::none);
  EXPECT_DOUBLE_EQ(c.material.yield_stress_Pa, 275e6);
  EXPECT_DOUBLE_EQ(c.boundary.ramp_s, 1e-6);
}

TEST(Deck, UnitsAndSiNumbers) {
  const Case c = deck::load_text(
                     "[tube]\ninner_radius = \"0.75 in\"\nlength = 0.5\n[notch]\ntheta = \"90 "
                     "deg\"\nz_center=\"25 cm\"\n",
                     "d.toml")
                     .value;
  EXPECT_NEAR(c.tube.inner_radius_m, 0.01905, 1e-15);
  EXPECT_DOUBLE_EQ(c.tube.length_m, 0.5);
  EXPECT_NEAR(c.notch.theta_rad, std::numbers::pi / 2, 1e-15);
}

TEST(Deck, UnknownKeyWithSuggestionAndLine) {
  expect_error("[tube]\ninner_radius = \"19 mm\"\ninner_radus = \"1 mm\"\n",
               {"deck.toml:3", "tube.inner_radus", "unknown key", "did you mean 'tube.inner_radius'"});
  expect_error("[tueb]\nlength = 1\n", {"deck.toml:1", "tueb", "unknown section", "did you mean 'tube'"});
}

TEST(Deck, WrongDimensionNamesExpectedUnit) {
  expect_error("[tube]\nlength = \"3 MPa\"\n",
               {"deck.toml:2", "tube.length", "expected a length in m", "pressure"});
}

// The contract (DESIGN.md): a deck value is an SI number or a string with units. A unitless string is a
// unit left out, and taking it as SI would turn "0.35" meant in ms into a run of 0.35 s.
TEST(Deck, UnitlessStringIsRefusedForADimensionedKey) {
  expect_error("[time]\nend = \"0.35\"\n",
               {"deck.toml:2", "time.end", "\"0.35\" has no unit", "time", "number 0.35 (in s)"});
  expect_error("[notch]\ntheta = \"1.5\"\n", {"notch.theta", "has no unit", "(in rad)"});
  expect_error("", {"time.end", "has no unit"}, {"time.end=\"0.35\""});
  expect_error("[tube]\nlength = \"3 m/m\"\n", {"tube.length", "\"3 m/m\" is dimensionless", "(in m)"});
  // the number stays SI, and the string with its unit is read as before
  EXPECT_DOUBLE_EQ(deck::load_text("[time]\nend = 0.35\n", "d.toml").value.time.end_s, 0.35);
  EXPECT_NEAR(deck::load_text("[time]\nend = \"0.35 ms\"\n", "d.toml").value.time.end_s, 3.5e-4, 1e-18);
}

TEST(Deck, NonPositiveSizes) {
  expect_error("[tube]\nwall_thickness = \"-0.89 mm\"\n", {"tube.wall_thickness", "out of range", "> 0 m"});
  expect_error("[particles]\nspacing = 0\n", {"particles.spacing", "> 0 m"});
  expect_error("[notch]\nlength = \"0 mm\"\n", {"notch.length", "> 0 m"});
}

TEST(Deck, CoupledVentingNeedsTheGasRun) {
  expect_error("[load]\nsource = \"cj_tz\"\nventing = \"coupled\"\n",
               {"deck.toml:3", "load.venting", "load.source = \"gas\"", "\"none\", \"exponential\""});
  expect_error("[load]\ndischarge_coefficient = 0\n", {"load.discharge_coefficient", "(0, 1]"});
  expect_error("[load]\nsource = \"gas\"\nventing = \"coupled\"\n[gas]\nsolver = \"particles\"\n",
               {"deck.toml:5", "gas.solver", "squeezed", "\"finite_volume\""});
}

TEST(Deck, ThroughWallInertiaIsAFactorAndNotWithDamping) {
  expect_error("[time]\nthrough_wall_inertia = 0.5\n", {"time.through_wall_inertia", "[1, 1000]"});
  expect_error("[time]\nthrough_wall_inertia = 9\ndamping = \"1e3 1/s\"\n",
               {"deck.toml:2", "time.through_wall_inertia", "time.damping", "allowed with damping: 1"});
}

TEST(Deck, MaxEnergyErrorIsPositive) {
  expect_error("[time]\nmax_energy_error = 0\n", {"deck.toml:2", "time.max_energy_error", "[1e-12, 1e+09]"});
}

TEST(Deck, SpringEndsNeedTheirStiffnessAndOnlyThem) {
  expect_error("[tube]\nends = \"spring\"\n",
               {"deck.toml:2", "tube.end_rotational_stiffness", "needs the springs' stiffness"});
  expect_error("[tube]\nend_rotational_stiffness = \"2 kN m/rad\"\n",
               {"deck.toml:2", "tube.end_rotational_stiffness", "tube.ends = \"spring\""});
  expect_error("[tube]\nends = \"spring\"\nend_rotational_stiffness = \"2 kN m\"\n",
               {"tube.end_rotational_stiffness", "rotational stiffness"});
  expect_error(
      "[tube]\nends = \"spring\"\nend_rotational_stiffness = \"2 kN m/rad\"\n[boundary]\n"
      "downstream_velocity = \"1 m/s\"\n",
      {"tube.ends", "cannot turn", "\"pinned\""});
  const auto c = deck::load_text("[tube]\nends = \"spring\"\nend_rotational_stiffness = \"2 kN m/rad\"\n",
                                 "deck.toml", {});
  EXPECT_EQ(c.value.tube.ends, TubeEnds::spring);
  EXPECT_DOUBLE_EQ(c.value.tube.end_rotational_stiffness_N_m_per_rad, 2000.0);
}

TEST(Deck, TooFewLayers) {
  expect_error("[particles]\nlayers = 1\n", {"deck.toml:2", "particles.layers", "[2, 16]"});
}

TEST(Deck, WrongTypes) {
  expect_error("[particles]\nlayers = 2.5\n", {"particles.layers", "integer"});
  expect_error("[notch]\nenabled = \"yes\"\n", {"notch.enabled", "true or false"});
  expect_error("[case]\nname = 3\n", {"case.name", "string"});
}

TEST(Deck, UnknownEnumValue) {
  expect_error("[load]\nsource = \"stepp\"\n",
               {"load.source", "none | static | step", "did you mean \"step\""});
  expect_error("[output]\nfields = [\"stres\"]\n", {"output.fields", "did you mean \"stress\""});
}

TEST(Deck, NotchDeeperThanWall) {
  expect_error("[notch]\ndepth = \"0.9 mm\"\n",
               {"deck.toml:2", "notch.depth", "deeper than the wall", "tube.wall_thickness"});
  EXPECT_EQ(error_of("[notch]\ndepth = \"0.89 mm\"\n"), "");  // a through-wall slot is allowed
}

TEST(Deck, NotchLongerThanTubeOrOutside) {
  expect_error("[tube]\nlength = \"40 mm\"\n[notch]\nlength = \"50.8 mm\"\nz_center = \"20 mm\"\n",
               {"notch.length", "shorter than the tube", "tube.length"});
  expect_error("[notch]\nz_center = \"10 mm\"\n", {"notch.z_center", "runs past the tube ends", "allowed"});
}

TEST(Deck, ProbesRequiredKeysAndRanges) {
  expect_error("[[probe]]\nz = \"1 m\"\n", {"probe[0].name", "required"});
  expect_error("[[probe]]\nname = \"a\"\nz = \"2 m\"\n", {"probe[0].z", "outside the tube"});
  expect_error("[[probe]]\nname = \"a\"\nz = \"0.1 m\"\nr = \"5 mm\"\n", {"probe[0].r", "outside the wall"});
  expect_error("[[probe]]\nname = \"a\"\nz = \"0.1 m\"\n[[probe]]\nname = \"a\"\nz = \"0.2 m\"\n",
               {"used twice"});
  expect_error("[[probe]]\nname = \"a\"\nz = \"0.1 m\"\nquantity = \"hoop\"\n",
               {"probe[0].quantity", "hoop_strain"});
  expect_error("[[probe]]\nname = \"a\"\nz = \"0.1 m\"\nthetta = 1\n",
               {"probe[0].thetta", "did you mean 'theta'"});
}

TEST(Deck, ProbeDefaults) {
  const Case c = deck::load_text("[[probe]]\nname = \"h\"\nz = \"30 mm\"\n", "d.toml").value;
  ASSERT_EQ(c.probes.size(), 1u);
  EXPECT_DOUBLE_EQ(c.probes[0].r_m, 0.01975 + 0.000445);
  EXPECT_EQ(c.probes[0].quantity, ProbeQuantity::hoop_strain);
}

TEST(Deck, AllProblemsReportedTogether) {
  const std::string msg = error_of("[tube]\nlenght = 1\n[particles]\nlayers = 0\n");
  EXPECT_NE(msg.find("2 problems"), std::string::npos) << msg;
}

TEST(Deck, SyntaxErrorNamesLine) {
  expect_error("[tube]\nlength = = 3\n", {"deck.toml:2"});
}

TEST(DeckSet, ReachesTypedCaseWithSameValidation) {
  const Case c = deck::load_text("", "d.toml",
                                 {"tube.length=\"0.2 m\"", "notch.z_center=0.1", "particles.layers=4",
                                  "load.source=static", "notch.enabled=false"})
                     .value;
  EXPECT_DOUBLE_EQ(c.tube.length_m, 0.2);
  EXPECT_DOUBLE_EQ(c.notch.z_center_m, 0.1);
  EXPECT_EQ(c.particles.layers, 4);
  EXPECT_EQ(c.load.source, LoadSource::static_pressure);  // bare string fallback
  EXPECT_FALSE(c.notch.enabled);
  expect_error("", {"(--set)", "particles.layers", "[2, 16]"}, {"particles.layers=1"});
  expect_error("", {"(--set)", "tube.lenght", "did you mean 'tube.length'"}, {"tube.lenght=1"});
  expect_error("", {"load.source", "allowed"}, {"load.source=\"nonsense\""});
  expect_error("", {"expected key.path=value"}, {"tube.length"});
}

TEST(DeckSet, UnitsWithoutQuotesFallBackToString) {
  const Case c = deck::load_text("", "d.toml", {"tube.length=200 mm", "notch.z_center=100 mm"}).value;
  EXPECT_DOUBLE_EQ(c.tube.length_m, 0.2);
}

TEST(DeckSet, InlineProbeArray) {
  const Case c =
      deck::load_text(
          "[[probe]]\nname = \"old\"\nz = \"1 mm\"\n", "d.toml",
          {R"(probe=[{name="h", z="30 mm", theta="90 deg", quantity="hoop_strain"}, {name="u", z="0.1 m", quantity="radial_displacement"}])"})
          .value;
  ASSERT_EQ(c.probes.size(), 2u);
  EXPECT_EQ(c.probes[0].name, "h");
  EXPECT_DOUBLE_EQ(c.probes[0].z_m, 0.03);
  EXPECT_NEAR(c.probes[0].theta_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(c.probes[1].quantity, ProbeQuantity::radial_displacement);
}

namespace {

// A deck file in a fresh temporary folder, removed with the fixture.
struct DeckFiles {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("detfrac_deck_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  DeckFiles() { std::filesystem::create_directories(dir); }
  ~DeckFiles() { std::filesystem::remove_all(dir); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

std::string file_error(const std::filesystem::path& deck, const std::vector<std::filesystem::path>& overlays,
                       const std::vector<std::string>& sets = {}) {
  try {
    deck::load_file(deck, sets, overlays);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// A partial deck merges table by table: its keys replace the case's, the case's other keys of the same table
// stay, a later partial deck wins over an earlier one, and --set wins over all of them.
TEST(DeckWith, MergesTableByTableLaterFilesAndSetWin) {
  DeckFiles f;
  const auto base =
      f.write("base.toml",
              "[tube]\nlength = \"0.3 m\"\nends = \"clamped\"\n[notch]\nz_center = \"150 mm\"\n"
              "[[probe]]\nname = \"a\"\nz = \"30 mm\"\n[[probe]]\nname = \"b\"\nz = \"40 mm\"\n");
  const auto one =
      f.write("one.toml",
              "[tube]\nends = \"pinned\"\n[particles]\nspacing = \"2 mm\"\n[time]\nsafety = 0.7\n"
              "[[probe]]\nname = \"c\"\nz = \"50 mm\"\n");
  const auto two = f.write("two.toml", "[particles]\nspacing = \"3 mm\"\n");
  const auto loaded = deck::load_file(base, {"time.safety=0.6"}, {one, two});
  const Case& c = loaded.value;
  EXPECT_DOUBLE_EQ(c.tube.length_m, 0.3);          // the case's key beside the partial deck's
  EXPECT_EQ(c.tube.ends, TubeEnds::pinned);        // the partial deck's
  EXPECT_DOUBLE_EQ(c.particles.spacing_m, 0.003);  // the later partial deck's
  EXPECT_DOUBLE_EQ(c.time.safety, 0.6);            // --set's
  ASSERT_EQ(c.probes.size(), 1u);                  // an array replaces the case's whole array
  EXPECT_EQ(c.probes[0].name, "c");
  EXPECT_NE(loaded.resolved_toml.find("overlays = [ \"" + one.string() + "\", \"" + two.string() + "\" ]"),
            std::string::npos)
      << loaded.resolved_toml;
  // The same case written out in full resolves to the same deck (provenance aside).
  const auto full = f.write("full.toml",
                            "[tube]\nlength = \"0.3 m\"\nends = \"pinned\"\n[notch]\nz_center = \"150 mm\"\n"
                            "[particles]\nspacing = \"3 mm\"\n[time]\nsafety = 0.6\n"
                            "[[probe]]\nname = \"c\"\nz = \"50 mm\"\n");
  const auto body = [](const std::string& r) { return r.substr(0, r.find("[provenance]")); };
  EXPECT_EQ(body(loaded.resolved_toml), body(deck::load_file(full).resolved_toml));
  // resolved.toml with its overlays line runs again as it is.
  EXPECT_DOUBLE_EQ(deck::load_text(loaded.resolved_toml, "resolved.toml").value.particles.spacing_m, 0.003);
}

// A bad key in a partial deck is reported at that file's line, not the case's; an unreadable or malformed
// partial deck is named as such.
TEST(DeckWith, ErrorsNameThePartialDeckAndItsLine) {
  DeckFiles f;
  const auto base = f.write("base.toml", "[tube]\nlength = \"0.3 m\"\n[notch]\nz_center = \"150 mm\"\n");
  const auto typo = f.write("typo.toml", "# a comment\n[tube]\nends = \"pinned\"\nlenght = \"1 m\"\n");
  std::string msg = file_error(base, {typo});
  EXPECT_NE(msg.find(typo.string() + ":4: tube.lenght: unknown key; did you mean 'tube.length'"),
            std::string::npos)
      << msg;
  const auto range = f.write("range.toml", "[particles]\nlayers = 1\n");
  msg = file_error(base, {range});
  EXPECT_NE(msg.find(range.string() + ":2: particles.layers"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2, 16]"), std::string::npos) << msg;
  msg = file_error(base, {f.dir / "missing.toml"});
  EXPECT_NE(msg.find("cannot read partial deck (--with)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing.toml"), std::string::npos) << msg;
  const auto broken = f.write("broken.toml", "[tube\n");
  msg = file_error(base, {broken});
  EXPECT_NE(msg.find("invalid partial deck (--with) " + broken.string() + ":1"), std::string::npos) << msg;
  // The case's own keys are still reported at the case's lines.
  const auto bad_base = f.write("bad_base.toml", "[tube]\nlength = \"-1 m\"\n");
  msg = file_error(bad_base, {range});
  EXPECT_NE(msg.find(bad_base.string() + ":2: tube.length"), std::string::npos) << msg;
}

TEST(DeckResolved, RoundTripGivesTheSameCase) {
  const auto first = deck::load_text(
      "[tube]\nlength = \"0.3 m\"\n[notch]\nz_center = \"150 mm\"\n[[probe]]\nname = \"h\"\nz = \"30 mm\"\n",
      "d.toml", {"particles.spacing=\"1.2 mm\""});
  const auto second = deck::load_text(first.resolved_toml, "resolved.toml");
  const Case& a = first.value;
  const Case& b = second.value;
  EXPECT_DOUBLE_EQ(a.tube.length_m, b.tube.length_m);
  EXPECT_DOUBLE_EQ(a.notch.z_center_m, b.notch.z_center_m);
  EXPECT_DOUBLE_EQ(a.particles.spacing_m, b.particles.spacing_m);
  EXPECT_DOUBLE_EQ(a.material.youngs_modulus_Pa, b.material.youngs_modulus_Pa);
  ASSERT_EQ(b.probes.size(), 1u);
  EXPECT_DOUBLE_EQ(a.probes[0].r_m, b.probes[0].r_m);
  EXPECT_NE(first.resolved_toml.find("[provenance]"), std::string::npos);
  EXPECT_NE(first.resolved_toml.find("git_hash"), std::string::npos);
  // Every schema key appears in resolved.toml.
  for (const auto& k : deck::schema()) {
    if (k.path.rfind("provenance.", 0) == 0) continue;
    const std::string key = k.path.substr(k.path.find('.') + 1) + " = ";
    EXPECT_NE(first.resolved_toml.find(key), std::string::npos) << k.path;
  }
}

TEST(DeckDoc, DocumentsEveryKey) {
  const std::string md = deck::markdown_reference();
  for (const auto& k : deck::schema()) EXPECT_NE(md.find("`" + k.path + "`"), std::string::npos) << k.path;
  for (const auto& k : deck::probe_schema())
    EXPECT_NE(md.find("`" + k.path + "`"), std::string::npos) << k.path;
}

TEST(DeckDidYouMean, EditDistance) {
  EXPECT_EQ(deck::did_you_mean("lenght", {"length", "ends"}).value_or(""), "length");
  EXPECT_FALSE(deck::did_you_mean("zzzzzz", {"length", "ends"}).has_value());
}

// --restart's deck comparison (run::restart_new_keys): the resolved decks of the checkpoint and of the
// continuing run must agree except in time.end, [output] and [provenance]; a key the checkpoint's build did
// not have (here: its line removed from the saved deck) is accepted and reported; a changed value, or a key
// the new build dropped, is refused; the comments the resolved deck adds ("# default", units) do not count.
TEST(Deck, RestartAcceptsOnlyNewKeysBesidesTheFreeOnes) {
  const std::string now = deck::load_text("", "a.toml").resolved_toml;
  EXPECT_EQ(run::restart_new_keys(now, now), std::vector<std::string>{});
  const std::string later =
      deck::load_text("", "a.toml", {"time.end=\"1 ms\"", "output.interval=\"3 us\""}).resolved_toml;
  EXPECT_EQ(run::restart_new_keys(now, later), std::vector<std::string>{})
      << "time.end and [output] are free";
  // A checkpoint's build without a key: its line removed from the resolved deck ("" if it is not there).
  const auto without_line = [](std::string deck_text, const std::string& line_start) {
    const auto k = deck_text.find("\n" + line_start);
    if (k == std::string::npos) return std::string();
    deck_text.erase(k, deck_text.find('\n', k + 1) - k);
    return deck_text;
  };
  // The checkpoint's build without fracture.erosion_temperature.
  const std::string older = without_line(now, "erosion_temperature = ");
  ASSERT_FALSE(older.empty());
  const auto added = run::restart_new_keys(older, now);
  ASSERT_TRUE(added.has_value());
  ASSERT_EQ(added->size(), 1u);
  EXPECT_EQ(added->front().rfind("[fracture] erosion_temperature = ", 0), 0u) << added->front();
  EXPECT_FALSE(run::restart_new_keys(now, older).has_value()) << "a key dropped by the new build";
  const std::string changed = deck::load_text("", "a.toml", {"fracture.erosion=false"}).resolved_toml;
  EXPECT_FALSE(run::restart_new_keys(now, changed).has_value()) << "a changed value";
  EXPECT_EQ(run::restart_changed_keys(now, changed),
            std::vector<std::string>{"[fracture] erosion: was true, now false"});
  EXPECT_EQ(run::restart_changed_keys(now, older),
            std::vector<std::string>{"[fracture] erosion_temperature (gone: this build has no such key)"});
  // The refusal says how to continue as written: the saved values as --set options, ready for a shell.
  EXPECT_EQ(run::restart_continue_sets(now, changed),
            std::vector<std::string>{"--set fracture.erosion='true'"});
  EXPECT_EQ(run::restart_continue_sets(now, older), std::vector<std::string>{})
      << "a key gone has no value to set";
  // A checkpoint of sessions 40-42 recorded the default of then, "bounded"; this build's default differs.
  const std::string bounded =
      deck::load_text("", "a.toml", {"fracture.cohesive_unloading=\"bounded\""}).resolved_toml;
  EXPECT_EQ(run::restart_continue_sets(bounded, now),
            std::vector<std::string>{"--set fracture.cohesive_unloading='\"bounded\"'"});
  // The hint as the shell passes it on (the single quotes gone) continues the run.
  std::string as_passed = run::restart_continue_sets(bounded, now).at(0).substr(6);  // drop "--set "
  as_passed.erase(std::remove(as_passed.begin(), as_passed.end(), '\''), as_passed.end());
  const std::string continued = deck::load_text("", "a.toml", {as_passed}).resolved_toml;
  EXPECT_EQ(run::restart_new_keys(bounded, continued), std::vector<std::string>{}) << as_passed;
  // The probes' blocks share a section name; each is compared with its own counterpart.
  const std::string two_probes =
      "[[probe]]\nname = \"a\"\nz = \"10 mm\"\n[[probe]]\nname = \"b\"\nz = \"20 mm\"\n";
  std::string moved = two_probes;
  moved.replace(moved.rfind("20 mm"), 5, "30 mm");
  EXPECT_FALSE(run::restart_new_keys(two_probes, moved).has_value());
  EXPECT_EQ(run::restart_changed_keys(two_probes, moved),
            std::vector<std::string>{"[[probe]]#2 z: was \"20 mm\", now \"30 mm\""});
  EXPECT_EQ(run::restart_continue_sets(two_probes, moved), std::vector<std::string>{})
      << "no --set for a probe";
  EXPECT_EQ(run::restart_new_keys(two_probes, two_probes), std::vector<std::string>{});
  // The resolved deck annotates a key left at its default ("  # default"); set to that value explicitly, it
  // is the same deck.
  const std::string explicit_default =
      deck::load_text("", "a.toml", {"fracture.erosion=true", "fracture.corrected_forces=\"conjugate\""})
          .resolved_toml;
  ASSERT_NE(explicit_default, now) << "premise: the annotations differ";
  EXPECT_EQ(run::restart_new_keys(now, explicit_default), std::vector<std::string>{});
  // gas.ignition came with a default ("similarity") other than the start before it (the hot region): a
  // checkpoint without it must be continued with "hot_region", said so by name, value and how to set it.
  const std::string before_ignition = without_line(now, "ignition = ");
  ASSERT_FALSE(before_ignition.empty());
  const auto added_ignition = run::restart_new_keys(before_ignition, now);
  ASSERT_TRUE(added_ignition.has_value());
  const auto conflict = run::restart_legacy_conflict(*added_ignition);
  ASSERT_TRUE(conflict.has_value());
  EXPECT_NE(conflict->find("gas.ignition = \"hot_region\""), std::string::npos) << *conflict;
  EXPECT_NE(conflict->find("--set gas.ignition='\"hot_region\"'"), std::string::npos) << *conflict;
  const std::string hot = deck::load_text("", "a.toml", {"gas.ignition=\"hot_region\""}).resolved_toml;
  const auto added_hot = run::restart_new_keys(before_ignition, hot);
  ASSERT_TRUE(added_hot.has_value());
  EXPECT_FALSE(run::restart_legacy_conflict(*added_hot).has_value()) << "continued the old way";
  EXPECT_FALSE(run::restart_legacy_conflict(*added).has_value()) << "a key without a legacy value";
  // fracture.cohesive_unloading: "branch" before session 38, the default "bounded" from session 40 and
  // "mixed" from session 43.
  const auto added_law = run::restart_new_keys(without_line(now, "cohesive_unloading = "), now);
  ASSERT_TRUE(added_law.has_value());
  const auto law_conflict = run::restart_legacy_conflict(*added_law);
  ASSERT_TRUE(law_conflict.has_value()) << "the default is mixed, the checkpoint ran branch";
  EXPECT_NE(law_conflict->find("--set fracture.cohesive_unloading='\"branch\"'"), std::string::npos)
      << *law_conflict;
  const std::string branch =
      deck::load_text("", "a.toml", {"fracture.cohesive_unloading=\"branch\""}).resolved_toml;
  const auto added_branch = run::restart_new_keys(without_line(now, "cohesive_unloading = "), branch);
  ASSERT_TRUE(added_branch.has_value());
  EXPECT_FALSE(run::restart_legacy_conflict(*added_branch).has_value()) << "continued with the branch law";
  EXPECT_EQ(run::restart_new_keys(explicit_default, now), std::vector<std::string>{});
  // A '#' inside a string is not a comment: what follows it still counts.
  const std::string hash_a = deck::load_text("", "a.toml", {"case.description=\"shot # 1\""}).resolved_toml;
  const std::string hash_b = deck::load_text("", "a.toml", {"case.description=\"shot # 2\""}).resolved_toml;
  EXPECT_EQ(run::restart_new_keys(hash_a, hash_a), std::vector<std::string>{});
  EXPECT_FALSE(run::restart_new_keys(hash_a, hash_b).has_value()) << "a changed string after a '#'";
}
