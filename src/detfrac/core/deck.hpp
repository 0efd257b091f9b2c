// deck.hpp — the case deck: one schema table drives parsing, validation, defaults, resolved.toml
// and docs/deck.md, so the documentation cannot drift from the parser (DESIGN.md "The deck").
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/core/units.hpp"

namespace detfrac::deck {

enum class Kind { quantity, real, integer, boolean, enumeration, string, string_list };

using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<std::string>>;

// Allowed interval of a numeric key, in SI.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe(const std::string& unit) const;  // "> 0 m", "[0, 0.5)", "any"
};

struct KeySpec {
  std::string path;  // "tube.inner_radius" (for probe keys: "name", "z", ...)
  Kind kind = Kind::real;
  units::Dimension dim;         // quantities only
  std::string default_literal;  // TOML literal; empty = required (probe keys) or derived
  Range range;
  std::vector<std::string> choices;  // enumeration / string_list
  std::string doc;
  std::function<void(Case&, const Value&)> apply;         // top-level keys
  std::function<void(Probe&, const Value&)> apply_probe;  // probe keys
};

const std::vector<KeySpec>& schema();        // every top-level key, in document order
const std::vector<KeySpec>& probe_schema();  // keys of one [[probe]] entry

struct Loaded {
  Case value;
  std::string resolved_toml;  // every key, defaults included, plus [provenance]
};

// Reads and validates a deck file. The partial decks `overlays` (`--with FILE`) are merged over it in order,
// table by table (a value or array in a later file replaces the earlier one), then the `--set key.path=value`
// overrides are applied on top. Throws InputError listing every problem found (file, line, key path, allowed
// values); a key from a partial deck is reported at that file's line.
Loaded load_file(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
                 const std::vector<std::filesystem::path>& overlays = {});
// Same, from text; `source_name` is what messages call the deck.
Loaded load_text(std::string_view toml_text, const std::string& source_name,
                 const std::vector<std::string>& overrides = {});

// docs/deck.md, generated from the schema.
std::string markdown_reference();

// Closest candidate by edit distance, if close enough to be a plausible typo.
std::optional<std::string> did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace detfrac::deck
