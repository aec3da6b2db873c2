// Capture metadata: what a replay needs to know of the run that made a capture (the scenario
// epoch, the seed, the simulated truth), in a sidecar file beside the capture, so that the
// capture itself holds nothing but candump lines and every common reader opens it (python-can's
// CanutilsLogReader stops with a ValueError on a comment line; canplayer and log2asc skip
// them). docs/protocols/capture.md, "Metadata".
//
// The sidecar of `run.log` is `run.log.meta`: text lines, each a run of blank-separated
// `key=value` pairs (keys of letters, digits, '_', '.' and '-'; values without blanks), or a
// comment (`#` first), or blank. A later key replaces an earlier one. The same pairs in a
// capture's `# gimbal: key=value ...` comment lines (the form captures had before, "legacy")
// are still read: nothing recorded before is lost.
// Host-only; no exceptions on bad input: a line that is not pairs is counted, not fatal.
#pragma once

#include <cstdint>
#include <istream>
#include <map>
#include <string>
#include <string_view>

namespace gimbal::capture {

/// `capture_path` with ".meta" appended.
[[nodiscard]] std::string metadata_path(std::string_view capture_path);

struct CaptureMetadata {
  std::map<std::string, std::string> values;
  std::uint64_t lines = 0;           ///< lines read
  std::uint64_t bad_lines = 0;       ///< lines with a token that is not key=value
  std::uint64_t first_bad_line = 0;  ///< 1-based; 0: none
};

/// Adds the pairs of one line of pairs to `values`; false (nothing added) when a token is not
/// `key=value` with a valid key and a non-empty value.
bool parse_metadata_pairs(std::string_view line, std::map<std::string, std::string>& values);

/// The pairs of a legacy header comment line (`# gimbal: key=value ...`) into `values`; false
/// when the line is not one (another comment).
bool parse_legacy_header(std::string_view comment_line, std::map<std::string, std::string>& values);

/// Reads a sidecar (bounded: a line over 4096 characters is a bad line, read past).
[[nodiscard]] CaptureMetadata read_metadata(std::istream& in);

/// The sidecar line for a recorder comment: "gimbal: k=v ..." gives "k=v ..."; any other text
/// gives "# text" (a comment); newlines become blanks. Ends with '\n'.
[[nodiscard]] std::string metadata_line(std::string_view text);

/// The first line a writer puts in a sidecar (a comment naming this format).
inline constexpr std::string_view kMetadataBanner =
    "# gimbal capture metadata: key=value pairs (docs/protocols/capture.md, \"Metadata\")\n";

}  // namespace gimbal::capture
