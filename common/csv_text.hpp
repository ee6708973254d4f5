#pragma once
// CSV text, one way for the whole project: how a field is written (engine's run files, campaign
// tables) and how a line is split back (run folders, pictures, the browser view).

#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::common {

/// One CSV field: line breaks flattened to " | " (a trailing one dropped, CRs removed), then in
/// double quotes with quotes doubled when it holds a comma or a quote, else as is.
std::string csv_field(std::string_view text);

/// The fields of one CSV line as csv_field writes them: quoted fields unquoted, CRs dropped.
std::vector<std::string> csv_fields(std::string_view line);

/// The fields of one line of a numeric CSV (no quoting), split at every comma, as views into line.
std::vector<std::string_view> plain_csv_fields(std::string_view line);

}  // namespace hybridnav::common
