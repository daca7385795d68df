#pragma once
// The line rules VAL's two links share (shared/PROTOCOLS.md "robotalk", and "probocom":
// "Invalid replies follow the robotalk rules above (same length, count and range checks)").

#include "gazed/common/enum_names.hpp"
#include "gazed/drivers/protocol_types.hpp"
#include "gazed/drivers/wire_text.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace gazed::drivers {

/// Longest VAL line accepted, in bytes before its terminator (PROTOCOLS.md).
inline constexpr std::size_t kValLineMaxBytes = 96;
/// Range checks of PROTOCOLS.md: |X|, |Y|, |Z| <= 3000 mm; every angle within [-360, 360] deg.
inline constexpr double kValPositionMaxMm = 3000.0;
inline constexpr double kValAngleMaxDeg = 360.0;

/// Why a VAL line was dropped. Checked in this order; the first failing rule is counted.
enum class ValLineReject : std::uint8_t {
  too_long,        ///< more than 96 bytes before the terminator
  unknown_tag,     ///< probocom only: the first field is not L, J or ?
  field_count,     ///< not exactly six numbers after the tag (six in all when untagged)
  not_a_number,    ///< a field that is not a finite decimal (parse_decimal)
  position_range,  ///< |X|, |Y| or |Z| > 3000 mm (compound lines)
  angle_range,     ///< an angle (O, A, T or a joint) outside [-360, 360] deg
};
constexpr auto enum_names(ValLineReject) {
  return common::make_enum_names<ValLineReject>(
      {"too_long", "unknown_tag", "field_count", "not_a_number", "position_range", "angle_range"});
}
inline constexpr const auto& kValLineRejectNames = common::enum_table<ValLineReject>();
inline constexpr std::size_t kValLineRejectCount = kValLineRejectNames.size();
using ValLineRejectCounters = Counters<ValLineReject>;

/// The tags of one of VAL's links.
struct ValLineSyntax {
  char compound_tag;   ///< 'C' (robotalk) or 'L' (probocom)
  char precision_tag;  ///< 'P' (robotalk) or 'J' (probocom)
  bool
      untagged_is_compound;  ///< robotalk: six untagged numbers are a compound (older VAL programs)
  bool refusal;              ///< probocom: a line "?" is VAL's answer to a request it did not know
};
inline constexpr ValLineSyntax kRobotalkSyntax{'C', 'P', true, false};
inline constexpr ValLineSyntax kProbocomSyntax{'L', 'J', false, true};

struct ValLine {
  enum class Kind : std::uint8_t { sample, refusal, rejected };
  Kind kind = Kind::rejected;
  ValSample sample;                                ///< Kind::sample
  ValLineReject reason = ValLineReject::too_long;  ///< Kind::rejected
};

/// Parses one line without its terminator. Tags are single fields ("C 1300.0 ..."; "C1300.0"
/// is not tagged); fields are separated by runs of spaces or tabs; leading and trailing blanks
/// are ignored. Any number of decimals and an optional '+' are accepted (parse_decimal).
ValLine parse_val_line(std::string_view line, const ValLineSyntax& syntax);

/// Whether a sample passes the range checks (what every encoder checks before writing).
bool val_sample_in_range(const ValSample& sample);
/// The first range rule a sample breaks (position_range, angle_range), if any.
std::optional<ValLineReject> val_sample_range_error(const ValSample& sample);

}  // namespace gazed::drivers
