// pipeline.hpp — builds the stages a Case asks for and runs them in order (DESIGN.md "Data flow"):
// geometry -> neighbours -> solid (+ fracture) -> report; with load.source = "gas" the gas stage first.
// Writes nothing before the deck has validated; every file goes through io::AtomicFile.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/core/timer.hpp"
#include "detfrac/fracture/cohesive.hpp"
#include "detfrac/fracture/links.hpp"
#include "detfrac/geometry/tube.hpp"
#include "detfrac/meshfree/mls.hpp"
#include "detfrac/meshfree/neighbours.hpp"
#include "detfrac/solid/solid.hpp"

namespace detfrac::run {

// Everything derived from the Case before time stepping.
struct Setup {
  geometry::TubeParticles tube;
  meshfree::Cylindrical cyl;
  meshfree::Support support;
  meshfree::NeighbourList neighbours;
  meshfree::ShapeTable shapes;
};

// The fracture model of a run with fracture.enabled: the link breaker, and the cohesive ties when
// fracture.energy > 0. attach_fracture builds it and attaches it to the solid (empty when disabled).
struct FractureModel {
  std::unique_ptr<fracture::LinkBreaker> breaker;
  std::unique_ptr<fracture::CohesiveZones> cohesive;
};
FractureModel attach_fracture(const Case& c, Setup& s, solid::Solid& sol);

// Throws InputError for combinations the schema cannot check key by key (a table load without a file, a CJ
// pressure below the initial pressure).
void require_supported(const Case& c);

Setup build_setup(const Case& c, PhaseTimers& timers);

// `detfrac check`: the derived figures, human-readable.
void print_derived(const Case& c, const Setup& s, std::ostream& os);

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 1;
  // Continue from out_dir/checkpoint.h5 (the deck must match it except time.end and the [output] keys).
  bool restart = false;
};

// --restart: compares the resolved deck a checkpoint was written with (`saved`) with this run's (`now`),
// ignoring the header comments, time.end, [output] and [provenance]. Returns the lines ("[section] key =
// value") of keys the checkpoint's build did not have yet, which a newer build may add (they take their
// values from the restart on), or nullopt when the decks differ in anything else.
std::optional<std::vector<std::string>> restart_new_keys(const std::string& saved, const std::string& now);
// When restart_new_keys refuses: each key of `saved` that `now` changes or lacks, as "[section] key: was
// V, now W" (or "... (gone: ...)"), for the error to name.
std::vector<std::string> restart_changed_keys(const std::string& saved, const std::string& now);
// The --set options that give `now` the values `saved` had for the keys it changed ("--set
// section.key='value'"), so that a checkpoint whose deck default has changed since (fracture.
// cohesive_unloading: "bounded" in sessions 40-42, "mixed" from 43) can be continued as it was run. Keys of
// an array of tables, keys gone from this build and values a shell quote cannot carry are left out.
std::vector<std::string> restart_continue_sets(const std::string& saved, const std::string& now);
// Among the keys restart_new_keys found added, one whose default differs from the behaviour before it was
// added (gas.ignition: "hot_region" before session 26) and that the deck does not set to that behaviour: the
// error's text (the key, the value it must take, how to set it), or nothing.
std::optional<std::string> restart_legacy_conflict(const std::vector<std::string>& added);

// `detfrac run`: returns the exit code. The deck has been validated by the caller. With gas.only the
// rigid-tube detonation alone runs (run_gas_only); with load.source = "gas" it runs before the solid.
int run_gas_only(const Case& c, const std::string& resolved_toml, const RunOptions& opt);
int run_case(const Case& c, const std::string& resolved_toml, const RunOptions& opt);

// `detfrac bench`: an intact Chao tube of about `nodes` particles, `steps` explicit steps under a uniform
// radial kick; prints the per-phase timers and, last, `node_steps_per_s=<value>`.
int run_bench(std::int64_t nodes, int layers, int steps, int threads, std::ostream& os);

}  // namespace detfrac::run
