// detfrac_main.cpp — the `detfrac` command line (CLI11): run, check, deck-doc, --version.
// Parses arguments and hands over to run/; exit codes follow DESIGN.md "Contracts":
// 0 success, 2 invalid input, 3 numerical failure, 1 anything else.
#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "detfrac/core/deck.hpp"
#include "detfrac/core/errors.hpp"
#include "detfrac/core/log.hpp"
#include "detfrac/core/timer.hpp"
#include "detfrac/core/version.hpp"
#include "detfrac/gas/stage.hpp"
#include "detfrac/run/material_driver.hpp"
#include "detfrac/run/pipeline.hpp"

namespace {

int dispatch(int argc, char** argv) {
  using namespace detfrac;
  CLI::App app{"detfrac — detonation-driven fracture of notched thin-walled tubes (3D EFG)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("detfrac ") + version() + " (" + git_hash() + ")");
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "More log output");

  std::string case_path;
  std::string out_dir;
  std::vector<std::string> sets;
  std::vector<std::string> withs;
  int threads = 0;
  const char* with_help =
      "A partial deck (TOML) merged over the case, before --set; repeatable, later files win "
      "(e.g. --with cases/partial/release_set_140k.toml)";
  // One value per --with, so that the positional case after it is not taken as a second file.
  const auto add_with = [&](CLI::App* sub) {
    sub->add_option("--with", withs, with_help)
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };

  auto* run = app.add_subcommand("run",
                                 "Run a case: writes resolved.toml, summary.json, history.csv, probes.csv, "
                                 "particles.pvd + VTU into the output folder");
  run->add_option("case", case_path, "Case deck (TOML)")->required();
  run->add_option("--out", out_dir, "Output folder (default: out/<case.name>)");
  add_with(run);
  run->add_option("--set", sets, "Override a deck key: key.path=value (TOML value, or a bare string)")
      ->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  bool restart = false;
  run->add_flag("--restart", restart,
                "Continue the run in the output folder from its checkpoint.h5 (same deck; time.end and "
                "the [output] keys may change)");

  auto* check = app.add_subcommand(
      "check", "Validate a case and print the resolved deck and derived figures; writes nothing");
  check->add_option("case", case_path, "Case deck (TOML)")->required();
  add_with(check);
  check->add_option("--set", sets, "Override a deck key: key.path=value")->take_all();

  std::int64_t bench_nodes = 140000;
  int bench_layers = 3, bench_steps = 200;
  auto* bench = app.add_subcommand(
      "bench",
      "Throughput of the explicit solid solver on an intact Chao tube; last line node_steps_per_s=<value>");
  bench->add_option("--nodes", bench_nodes, "About this many particles")
      ->check(CLI::Range(std::int64_t{1000}, std::int64_t{100000000}));
  bench->add_option("--layers", bench_layers, "Layers through the wall")->check(CLI::Range(2, 16));
  bench->add_option("--steps", bench_steps, "Time steps")->check(CLI::Range(1, 10000000));
  bench->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));

  auto* mat =
      app.add_subcommand("material",
                         "Drive one thermo-viscoplastic material point along the deck's [path]; writes "
                         "material.csv and material.png");
  mat->add_option("case", case_path, "Case deck (TOML) with [material] and [path]")->required();
  mat->add_option("--out", out_dir, "Output folder (default: out/<case.name>_material)");
  add_with(mat);
  mat->add_option("--set", sets, "Override a deck key: key.path=value")->take_all();

  auto* doc = app.add_subcommand(
      "deck-doc", "Print the deck reference (docs/deck.md) generated from the parser's schema");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitInput;
  }
  log::init(verbose);

  if (doc->parsed()) {
    std::cout << deck::markdown_reference();
    return kExitOk;
  }

  if (threads > 0) omp_set_num_threads(threads);
  if (bench->parsed())
    return run::run_bench(bench_nodes, bench_layers, bench_steps, omp_get_max_threads(), std::cout);

  auto loaded =
      deck::load_file(case_path, sets, std::vector<std::filesystem::path>(withs.begin(), withs.end()));
  if (mat->parsed())
    return run::run_material(loaded.value, loaded.resolved_toml,
                             out_dir.empty()
                                 ? std::filesystem::path("out") / (loaded.value.meta.name + "_material")
                                 : std::filesystem::path(out_dir));
  run::require_supported(loaded.value);
  if (check->parsed()) {
    std::cout << loaded.resolved_toml << "\n";
    if (loaded.value.gas.only) {  // a gas-only case has no solid to set up
      gas::print_gas_derived(loaded.value, std::cout);
      return kExitOk;
    }
    PhaseTimers timers;
    auto setup = run::build_setup(loaded.value, timers);
    run::print_derived(loaded.value, setup, std::cout);
    return kExitOk;
  }
  run::RunOptions opt;
  opt.out_dir = out_dir.empty() ? std::filesystem::path("out") / loaded.value.meta.name
                                : std::filesystem::path(out_dir);
  opt.threads = omp_get_max_threads();
  opt.restart = restart;
  return run::run_case(loaded.value, loaded.resolved_toml, opt);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const detfrac::InputError& e) {
    std::cerr << "detfrac: error: " << e.what() << "\n";
    return detfrac::kExitInput;
  } catch (const detfrac::NumericalError& e) {
    std::cerr << "detfrac: numerical failure: " << e.what() << "\n";
    return detfrac::kExitNumerical;
  } catch (const std::exception& e) {
    std::cerr << "detfrac: failed: " << e.what() << "\n";
    return detfrac::kExitOther;
  }
}
